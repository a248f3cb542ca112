#include "curbside/baselines/reference_learners.hpp"

#include "curbside/baselines/design_matrix.hpp"
#include "curbside/baselines/group_scores.hpp"

namespace curbside::baselines {

nlohmann::json ReferenceParams::to_json() const {
  return {{"features",
           "raw attention, positional and situational streams and the schema's interaction products, "
           "standardised on train"},
          {"logistic", {{"l2", logistic.l2}, {"max_iterations", logistic.max_iterations}, {"solver", "newton"}}},
          {"boosted_trees", trees.to_json()},
          {"bootstrap",
           {{"over", "videos"},
            {"replicates", bootstrap.replicates},
            {"seed", bootstrap.seed},
            {"level", bootstrap.level}}}};
}

Result<ReferenceLearners> ReferenceLearners::fit(const data::FeatureSplit& train, const FeatureSchema& schema,
                                                 const ReferenceParams& params) {
  if (train.n == 0) return invalid_argument("reference learners: split '" + train.name + "' has no windows");
  ReferenceLearners r;
  r.schema_ = schema;
  r.n_train_ = train.n;
  const Eigen::MatrixXd x = design_matrix(train, schema, kAllStreams);
  r.scaler_ = Standardizer::fit(x);
  const Eigen::MatrixXd z = r.scaler_.apply(x);
  const std::vector<int> y = binary_labels(train);
  auto lr = LogisticRegression::fit(z, y, params.logistic);
  if (!lr) return Status(lr.status().code(), train.name + ": " + lr.status().message());
  r.logistic_ = std::move(lr.value());
  auto gbt = BoostedTrees::fit(z, y, params.trees);
  if (!gbt) return Status(gbt.status().code(), train.name + ": " + gbt.status().message());
  r.trees_ = std::move(gbt.value());
  return r;
}

std::vector<double> ReferenceLearners::predict_logistic(const data::FeatureSplit& split) const {
  return logistic_.predict(scaler_.apply(design_matrix(split, schema_, kAllStreams)));
}

Result<std::vector<double>> ReferenceLearners::predict_trees(const data::FeatureSplit& split) const {
  return trees_.predict(scaler_.apply(design_matrix(split, schema_, kAllStreams)));
}

Result<nlohmann::json> evaluate_references(const ReferenceLearners& refs,
                                           const std::vector<const data::FeatureSplit*>& splits,
                                           const ReferenceParams& params) {
  nlohmann::json out = {{"params", params.to_json()},
                        {"n_train", refs.n_train()},
                        {"features", refs.features()},
                        {"splits", nlohmann::json::object()}};
  for (const data::FeatureSplit* s : splits) {
    if (s == nullptr || s->n == 0) continue;
    const WindowSet w = window_set(*s);
    auto trees = refs.predict_trees(*s);
    if (!trees) return Status(trees.status().code(), s->name + ": " + trees.status().message());
    out["splits"][s->name] = {{"n", s->n},
                              {"logistic", score_groups(refs.predict_logistic(*s), w, params.bootstrap)},
                              {"boosted_trees", score_groups(*trees, w, params.bootstrap)}};
  }
  return out;
}

}  // namespace curbside::baselines
