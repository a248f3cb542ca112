// Human-readable summaries for `curbside-data`: a feature dataset (counts, class balance,
// per-feature statistics) and a PSI tree read by the reader (videos, segments, samples, skips).
//   auto ds = load_feature_dataset(dir);  std::cout << format_dataset_report(*ds);
// Thread safety: pure functions.
#pragma once

#include <string>
#include <vector>

#include "curbside/data/feature_dataset.hpp"
#include "curbside/data/prediction_json.hpp"
#include "curbside/data/psi_sample.hpp"

namespace curbside::data {

struct FeatureStats {
  std::string name;
  Stream stream = Stream::attention;
  double mean = 0, stddev = 0, min = 0, max = 0;
  double zero_fraction = 0;  // share of samples where the value is exactly 0
  int64_t non_finite = 0;    // NaN or ±inf (the extractor must produce none)
};

struct SplitStats {
  std::string name;
  int64_t n = 0, positives = 0, shifted = 0;
  double soft_label_mean = 0, disagreement_mean = 0;
  bool has_bayes_posterior = false;
  std::vector<FeatureStats> features;  // schema order: attention, positional, situational
};

[[nodiscard]] SplitStats compute_split_stats(const FeatureSchema& schema, const FeatureSplit& split);
[[nodiscard]] std::string format_dataset_report(const FeatureDataset& ds);

// Per split: videos, segments, samples, positives, soft-label 0.5 share; then skipped videos.
[[nodiscard]] std::string format_psi_report(const PsiDataset& ds);

// The official GT file (video → track → frame → {intent, intent_prob, disagreement}, §9.1) of the
// windows of one split, as PSI-Competition's val_intent_gt.json.
[[nodiscard]] IntentTable ground_truth_table(const PsiDataset& ds, Split split);

}  // namespace curbside::data
