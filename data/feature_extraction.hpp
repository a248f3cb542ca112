// Glue from a read PSI tree to the feature dataset: fits the extractor on the training split,
// extracts every window of every split (in parallel over videos) and, for synthetic trees,
// attaches the sidecar's Bayes posterior and `shifted` flags.
//   auto ds = read_psi_tree(root);
//   auto truth = read_synthetic_truth(root);               // nullopt for real PSI
//   ExtractionOptions opt; opt.synthetic_truth = truth->has_value() ? &**truth : nullptr;
//   Result<FeatureDataset> fd = extract_feature_dataset(*ds, opt);
//   save_feature_dataset(*fd, out_dir);
//   Result<FeatureDataset> held = extract_feature_dataset(*other, opt, FeatureExtractor::from_state(state).value());
// Thread safety: reentrant; uses opt.threads worker threads internally.
#pragma once

#include <functional>
#include <string>

#include "curbside/data/feature_dataset.hpp"
#include "curbside/data/feature_extractor.hpp"
#include "curbside/data/psi_sample.hpp"
#include "curbside/data/synthetic_truth.hpp"

namespace curbside::data {

struct ExtractionOptions {
  FeatureExtractorOptions extractor;
  int threads = 2;
  // The curbside-synth sidecar, or nullptr (real PSI). Every window must then have an entry,
  // else the extraction fails naming the missing key.
  const SyntheticTruth* synthetic_truth = nullptr;
  // Called as windows finish (serialised): done, total.
  std::function<void(size_t, size_t)> progress;
};

// The windows of one split with an already fitted extractor.
[[nodiscard]] Result<FeatureSplit> extract_split(const PsiDataset& ds, const FeatureExtractor& fx, Split split,
                                                 const SyntheticTruth* truth, int threads,
                                                 const std::function<void(size_t, size_t)>& progress = {});

// Fits on train, extracts train, val and test (splits without windows are left out).
[[nodiscard]] Result<FeatureDataset> extract_feature_dataset(const PsiDataset& ds, const ExtractionOptions& options);
// The same with an extractor fitted elsewhere (FeatureExtractor::from_state of a training
// dataset's or a bundle's extractor_state): a held-out tree featurised exactly as the training
// tree was, so its inputs mean the same; options.extractor is not used.
[[nodiscard]] Result<FeatureDataset> extract_feature_dataset(const PsiDataset& ds, const ExtractionOptions& options,
                                                             const FeatureExtractor& fitted);

}  // namespace curbside::data
