// The reference learners the intent model is compared with: L2 logistic regression and
// gradient-boosted trees, fitted on a feature dataset's train split over the model's own inputs
// (raw streams and interaction products, standardised on train), with fixed hyper-parameters
// (baselines/README.md). Used by `curbside-baselines` and by curbside-train's report.
//   auto refs = ReferenceLearners::fit(ds.split("train"), ds.schema, {});   // Result<...>
//   Result<nlohmann::json> j = evaluate_references(*refs, {&ds.split("val"), &ds.split("test")}, {});
// Thread safety: a fitted ReferenceLearners is used by one thread at a time (boosted_trees.hpp).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "curbside/base/status.hpp"
#include "curbside/baselines/boosted_trees.hpp"
#include "curbside/baselines/logistic_regression.hpp"
#include "curbside/baselines/video_bootstrap.hpp"

namespace curbside::baselines {

struct ReferenceParams {
  LogisticParams logistic;
  BoostedTreeParams trees;
  BootstrapOptions bootstrap;
  nlohmann::json to_json() const;
};

class ReferenceLearners {
 public:
  // invalid_argument naming the split when train is empty, holds one class, or the learners
  // refuse their inputs.
  static Result<ReferenceLearners> fit(const data::FeatureSplit& train, const FeatureSchema& schema,
                                       const ReferenceParams& params);
  std::vector<double> predict_logistic(const data::FeatureSplit& split) const;
  Result<std::vector<double>> predict_trees(const data::FeatureSplit& split) const;
  int64_t n_train() const noexcept { return n_train_; }
  int features() const noexcept { return static_cast<int>(scaler_.mean.size()); }

 private:
  FeatureSchema schema_;
  Standardizer scaler_;
  LogisticRegression logistic_;
  BoostedTrees trees_;
  int64_t n_train_ = 0;
};

// {"logistic": score_groups(...), "boosted_trees": score_groups(...)} of each split, keyed by
// split name, with the parameters and the training size:
// {"params": ..., "n_train": N, "features": D, "splits": {"val": {...}, "holdout": {...}}}.
Result<nlohmann::json> evaluate_references(const ReferenceLearners& refs,
                                           const std::vector<const data::FeatureSplit*>& splits,
                                           const ReferenceParams& params);

}  // namespace curbside::baselines
