#include "curbside/baselines/holdout.hpp"

#include <algorithm>

namespace curbside::baselines {
namespace {

template <class T>
void append(std::vector<T>& to, const std::vector<T>& from) {
  to.insert(to.end(), from.begin(), from.end());
}

}  // namespace

data::FeatureSplit pool_splits(const data::FeatureDataset& ds, const std::string& name) {
  data::FeatureSplit out;
  out.name = name;
  auto all_have = [&](auto member) {
    return !ds.splits.empty() && std::all_of(ds.splits.begin(), ds.splits.end(), [&](const data::FeatureSplit& s) {
      return static_cast<int64_t>((s.*member).size()) == s.n;
    });
  };
  const bool bayes = all_have(&data::FeatureSplit::bayes_posterior), shifted = all_have(&data::FeatureSplit::shifted);
  const bool bystander = all_have(&data::FeatureSplit::bystander);
  for (const data::FeatureSplit& s : ds.splits) {
    out.n += s.n;
    append(out.attention, s.attention);
    append(out.positional, s.positional);
    append(out.situational, s.situational);
    append(out.label, s.label);
    append(out.soft_label, s.soft_label);
    append(out.disagreement, s.disagreement);
    append(out.keys, s.keys);
    if (bayes) append(out.bayes_posterior, s.bayes_posterior);
    if (shifted) append(out.shifted, s.shifted);
    if (bystander) append(out.bystander, s.bystander);
  }
  return out;
}

Result<data::FeatureSplit> load_holdout(const std::string& dir, const data::FeatureDataset& reference) {
  auto ds = data::load_feature_dataset(dir);
  if (!ds) return ds.status();
  const std::string manifest = dir + "/manifest.json";
  if (ds->schema.hash() != reference.schema.hash())
    return invalid_argument(manifest +
                            ": schema_hash: the held-out features use another schema than the training features'");
  if (ds->extractor_state != reference.extractor_state)
    return invalid_argument(manifest +
                            ": extractor_state: not the training features' (featurise the held-out tree with "
                            "`curbside-data extract ROOT --out DIR --state TRAINING_FEATURES`)");
  data::FeatureSplit pooled = pool_splits(*ds, "holdout");
  if (pooled.n == 0) return invalid_argument(manifest + ": splits: the held-out dataset has no windows");
  return pooled;
}

}  // namespace curbside::baselines
