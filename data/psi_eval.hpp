// The official PSI competition scores, computed as evaluate_results.py does (FORMAT.md §9):
// intent (Track 1) Acc / macro F1 / mAcc, driving decision (Track 3) Acc / mAcc per head.
//   auto s = evaluate_intent(*gt, *pred, "pred.json");   // Result<IntentScore>
//   std::cout << format_intent_score(*s);                // "Acc 0.544498" ...
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "curbside/base/status.hpp"
#include "curbside/data/prediction_json.hpp"

namespace curbside::data {

// numpy.round / Python round for one value: nearest integer, ties to even (0.5 → 0, 1.5 → 2).
[[nodiscard]] double round_half_even(double x) noexcept;

// Confusion matrix over the sorted union of labels in GT and prediction (sklearn's
// unique_labels); rows are GT, columns predicted.
struct Confusion {
  std::vector<int> labels;
  std::vector<std::vector<int64_t>> counts;
  int64_t n = 0;

  static Confusion build(const std::vector<int>& gt, const std::vector<int>& pred);
  double accuracy() const noexcept;
  // sklearn f1_score(average='macro'): per label 2tp/(2tp+fp+fn), 0 where that is 0/0.
  double macro_f1() const noexcept;
  // Mean over rows of diag / row sum. `min_row_one` uses max(1, row sum) (the driving script);
  // without it an empty row gives NaN, as numpy does.
  double mean_class_accuracy(bool min_row_one) const noexcept;
};

struct IntentScore {
  Confusion confusion;
  double accuracy = 0;
  double macro_f1 = 0;  // the ranking score
  double mean_class_accuracy = 0;
};

// Loops over the GT keys (extra predictions are ignored); a missing prediction is a not_found
// error naming "<pred_name>: video.track.frame". GT `intent` must be an integer class.
[[nodiscard]] Result<IntentScore> evaluate_intent(const IntentTable& gt, const IntentTable& pred,
                                                  const std::string& pred_name = "prediction");

struct DrivingScore {
  Confusion speed, direction;
  double speed_accuracy = 0, direction_accuracy = 0;
  double speed_mean_class_accuracy = 0, direction_mean_class_accuracy = 0;
  double score = 0;  // (speed mAcc + direction mAcc) / 2
};

// Loops over the PREDICTION keys (omitted frames are not scored); a prediction key absent from
// the GT is a not_found error naming "<gt_name>: video.frame".
[[nodiscard]] Result<DrivingScore> evaluate_driving(const DrivingTable& gt, const DrivingTable& pred,
                                                    const std::string& gt_name = "ground truth");

// Multi-line reports, 6 decimals:
//   samples 14922
//   Acc 0.544498
//   macro_F1 0.527039
//   mAcc 0.601491
//   confusion [[2629,1053],[5744,5496]] (rows = GT 0,1; columns = predicted)
[[nodiscard]] std::string format_intent_score(const IntentScore& s);
[[nodiscard]] std::string format_driving_score(const DrivingScore& s);
[[nodiscard]] std::string format_confusion(const Confusion& c);  // "[[2629,1053],[5744,5496]]"

}  // namespace curbside::data
