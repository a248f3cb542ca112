// A held-out feature dataset (e.g. another curbside-synth draw) as one split: its splits pooled
// in order into a split named "holdout", after checking that it was featurised with the
// training dataset's schema and extractor state (`curbside-data extract --state`), so that the
// same inputs mean the same thing. It is scored only, never used for a choice.
//   Result<data::FeatureSplit> h = load_holdout("draw7_features", training_dataset);
// Thread safety: pure functions (reads files only).
#pragma once

#include <string>

#include "curbside/base/status.hpp"
#include "curbside/data/feature_dataset.hpp"

namespace curbside::baselines {

// Every split of `ds` in order, one after the other, renamed `name`. The synthetic columns are
// kept only when every split has them.
data::FeatureSplit pool_splits(const data::FeatureDataset& ds, const std::string& name);

// load_feature_dataset(dir)'s errors; invalid_argument naming dir/manifest.json and the field
// when schema_hash or extractor_state differ from `reference`'s, or when it has no windows.
Result<data::FeatureSplit> load_holdout(const std::string& dir, const data::FeatureDataset& reference);

}  // namespace curbside::baselines
