// The model's p_cal for a split's windows, read from what `curbside-infer --input FEATURES`
// writes (ids "split/video/track/frame"), so that curbside-baselines scores the model on the same
// groups and bootstrap as the reference learners. Rows are matched by video, track and frame, so a
// pooled holdout (holdout.hpp) finds its rows whatever split each came from.
//   ModelPredictions m = *read_model_predictions("infer_test.csv", ds.split("test"));
//   nlohmann::json j = score_groups(m.p_cal, window_set(ds.split("test")), {});
// Thread safety: pure function (reads the file only).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "curbside/base/status.hpp"
#include "curbside/data/feature_dataset.hpp"

namespace curbside::baselines {

struct ModelPredictions {
  std::vector<double> p_cal;  // one per window of the split, in its order
  // Windows the engine refused (status other than ok): they have no p_cal and are scored 0.5,
  // the value that ranks them with neither class; the count is reported beside the scores.
  int64_t rejected = 0;
};

// not_found naming the file for a missing file, and the id for a window with no row;
// invalid_argument naming the file, the line and the column for a missing column or a p_cal that
// is not a number in [0, 1].
[[nodiscard]] Result<ModelPredictions> read_model_predictions(const std::string& csv_path,
                                                              const data::FeatureSplit& split);

}  // namespace curbside::baselines
