// Calibration metrics and post-hoc temperature scaling: Brier score, expected calibration error
// (15 equal-width bins; class-1 probability and predicted-class confidence variants), NLL, and
// the temperature tau minimising validation NLL of sigmoid(logit / tau) (MODEL.md §5).
//   double tau = curbside::eval::fit_temperature(val_logits, val_labels);
//   double e = curbside::eval::ece_class1(p_cal, labels);
// Thread safety: pure functions; safe to call concurrently.
#pragma once

#include <vector>

namespace curbside::eval {

inline constexpr int kEceBins = 15;

// Mean of (p - y)^2.
double brier(const std::vector<double>& p, const std::vector<int>& label);

// One bin of a reliability diagram: bins are (lo, hi] with the first bin also holding lo itself.
struct ReliabilityBin {
  double lo = 0, hi = 0;
  long count = 0;
  double mean_confidence = 0;  // mean of the binned value (p, or max(p, 1-p))
  double mean_outcome = 0;     // fraction of y = 1 (class-1 variant) or of correct predictions
};

// Bins p itself against y = 1 (the class-1 reliability diagram).
std::vector<ReliabilityBin> reliability_class1(const std::vector<double>& p, const std::vector<int>& label,
                                               int n_bins = kEceBins);
// Bins confidence = max(p, 1-p) against correctness of the prediction (p >= 0.5) -> 1.
std::vector<ReliabilityBin> reliability_confidence(const std::vector<double>& p, const std::vector<int>& label,
                                                   int n_bins = kEceBins);
// ECE = sum_b (n_b / N) |mean_outcome_b - mean_confidence_b|.
double ece(const std::vector<ReliabilityBin>& bins);
double ece_class1(const std::vector<double>& p, const std::vector<int>& label);
double ece_confidence(const std::vector<double>& p, const std::vector<int>& label);

// Mean binary cross-entropy of probabilities, p clipped to [1e-15, 1 - 1e-15].
double nll(const std::vector<double>& p, const std::vector<int>& label);
// Mean binary cross-entropy of sigmoid(logit / tau), computed stably from the logits.
double nll_logits(const std::vector<double>& logit, const std::vector<int>& label, double tau = 1.0);

// tau in [tau_min, tau_max] minimising nll_logits. The NLL is convex in 1/tau, hence unimodal in
// log tau: golden-section search on log tau to a relative precision of about 1e-9.
double fit_temperature(const std::vector<double>& logit, const std::vector<int>& label, double tau_min = 0.05,
                       double tau_max = 20.0);

// Temperature plus an intercept: (bias, tau) minimising the NLL of sigmoid((logit + bias) / tau)
// (Platt scaling written in MODEL.md §5's form; the trainer folds bias into the logit's own bias
// so the engine's p_cal = sigmoid(logit / tau) is unchanged). Newton's method on the convex
// logistic NLL in (1/tau, bias/tau), with step halving; tau is clamped to [tau_min, tau_max].
struct BiasTemperature {
  double bias = 0.0, tau = 1.0;
};
BiasTemperature fit_bias_temperature(const std::vector<double>& logit, const std::vector<int>& label,
                                     double tau_min = 0.05, double tau_max = 20.0);

}  // namespace curbside::eval
