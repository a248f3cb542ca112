// Binary classification metrics on plain vectors: confusion counts, accuracy, F1, MCC, per-class
// precision/recall/F1, AUC-ROC (ties as average rank), Average Precision (scikit-learn's step sum).
//   double auc = curbside::eval::auc_roc(scores, labels);      // labels are 0/1
//   auto c = curbside::eval::confusion(pred, labels); double f = curbside::eval::f1(c);
// Thread safety: pure functions; safe to call concurrently.
#pragma once

#include <cstdint>
#include <vector>

namespace curbside::eval {

struct Confusion {
  int64_t tp = 0, fp = 0, tn = 0, fn = 0;
  int64_t n() const noexcept { return tp + fp + tn + fn; }
};

// pred and label are 0/1 (anything non-zero counts as 1); sizes must match.
Confusion confusion(const std::vector<int>& pred, const std::vector<int>& label);
// pred_i = score_i >= threshold.
Confusion confusion_at(const std::vector<double>& score, const std::vector<int>& label, double threshold);

double accuracy(const Confusion& c) noexcept;
// F1 of the positive class, 2TP / (2TP + FP + FN); 0 when the denominator is 0 (as scikit-learn).
double f1(const Confusion& c) noexcept;
// Matthews correlation coefficient; 0 when any marginal is empty (as scikit-learn).
double mcc(const Confusion& c) noexcept;

struct ClassReport {
  double precision = 0, recall = 0, f1 = 0;
  int64_t support = 0;  // number of samples whose true label is this class
};
// Index 0: class 0 treated as positive, index 1: class 1. Undefined ratios are 0.
struct PerClassReport {
  ClassReport cls[2];
};
PerClassReport per_class(const Confusion& c) noexcept;

// Area under the ROC curve by the Mann–Whitney statistic with tied scores given their average
// rank. NaN if either class is absent.
double auc_roc(const std::vector<double>& score, const std::vector<int>& label);

// The AUC within groups (e.g. one pedestrian track each): auc_roc over each group's samples,
// averaged with the group's sample count as weight, over the groups that hold both classes.
// It asks whether a score follows the label over time within a track, which the pooled AUC
// hides behind differences between tracks and scenes. NaN if no group holds both classes.
double within_group_auc(const std::vector<double>& score, const std::vector<int>& label, const std::vector<int>& group);

// Average precision as scikit-learn's average_precision_score: sum over distinct thresholds
// (descending) of (R_k - R_{k-1}) * P_k. NaN if there is no positive.
double average_precision(const std::vector<double>& score, const std::vector<int>& label);

// ROC curve at each distinct score (descending), starting at (0, 0); for plotting.
struct RocCurve {
  std::vector<double> fpr, tpr, threshold;
};
RocCurve roc_curve(const std::vector<double>& score, const std::vector<int>& label);

}  // namespace curbside::eval
