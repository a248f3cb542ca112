// Decision-threshold search and selective prediction: the validation threshold of MODEL.md §7
// (0.01 grid maximising F1, ties to higher MCC), quantiles (linear interpolation, as numpy's
// default), accuracy at a coverage and the risk–coverage curve ranked by an uncertainty score.
//   double t = curbside::eval::search_threshold(p_val, y_val).threshold;
//   double a90 = curbside::eval::accuracy_at_coverage(d2_cc, correct, 0.9);
// Thread safety: pure functions; safe to call concurrently.
#pragma once

#include <vector>

namespace curbside::eval {

struct ThresholdChoice {
  double threshold = 0.5;
  double f1 = 0, mcc = 0;
};
// Candidates t = k / 100, k = 1..99; prediction is p >= t. Maximises F1; ties go to the higher
// MCC, then to the candidate closest to 0.5.
ThresholdChoice search_threshold(const std::vector<double>& p, const std::vector<int>& label);

// q-quantile with linear interpolation between order statistics (numpy "linear"):
// h = (n - 1) q, x[floor h] + (h - floor h)(x[floor h + 1] - x[floor h]). Requires n >= 1.
double quantile(std::vector<double> values, double q);

// Keeps the ceil(coverage × n) samples with the lowest uncertainty (stable for ties: input
// order) and returns the fraction of them that are correct (correct[i] is 0/1).
double accuracy_at_coverage(const std::vector<double>& uncertainty, const std::vector<int>& correct, double coverage);

struct RiskCoveragePoint {
  double coverage = 0;  // k / n
  double risk = 0;      // error rate among the k most certain samples
};
// One point per k = 1..n, in the same ranking as accuracy_at_coverage.
std::vector<RiskCoveragePoint> risk_coverage_curve(const std::vector<double>& uncertainty,
                                                   const std::vector<int>& correct);
// Area under the risk–coverage curve (mean of the risks over k = 1..n).
double aurc(const std::vector<RiskCoveragePoint>& curve);

}  // namespace curbside::eval
