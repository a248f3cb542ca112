// The feature dataset: per-split feature matrices written by `curbside-data extract` and read by
// the trainer, the report and `curbside-infer`. Contract between data/ and the trainer; the
// on-disk format (compact binary, memory-mappable) is documented in docs/data.md.
//   auto ds = load_feature_dataset("out/features");        // Result<FeatureDataset>
//   const FeatureSplit& train = ds->split("train");
//   float x = train.attention[i * train.dim(Stream::attention) + j];
// Thread safety: immutable after loading; share const.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "curbside/base/status.hpp"
#include "curbside/model/feature_schema.hpp"

namespace curbside::data {

// Identifies one sample exactly as the PSI evaluation does (FORMAT.md §9.1).
struct SampleKey {
  std::string video;  // "video_0112"
  std::string track;  // baseline segment name: "track_13" or "track_13-0"
  int frame = 0;      // frame id of the label (the 16th frame of the window)
};

struct FeatureSplit {
  std::string name;  // "train", "val" or "test"
  int64_t n = 0;
  // Raw (unscaled) primary streams, row-major n × dim(stream). Interactions are not stored: the
  // model computes them (MODEL.md §1).
  std::vector<float> attention, positional, situational;
  std::vector<float> label;         // binary label at the 16th frame (mean rule, FORMAT.md §6.1)
  std::vector<float> soft_label;    // mean annotator vote, not_sure = 0.5
  std::vector<float> disagreement;  // fraction of annotators disagreeing with `label`
  // Synthetic data only (empty for real PSI): P(label = 1 | window) from the generator,
  // 1 for samples of the `shifted` (out-of-distribution) scene family, and 1 for bystanders'
  // samples (empty too when the sidecar predates roles).
  std::vector<float> bayes_posterior;
  std::vector<uint8_t> shifted;
  std::vector<uint8_t> bystander;
  std::vector<SampleKey> keys;

  const std::vector<float>& stream(Stream s) const;  // attention, positional or situational
};

struct FeatureDataset {
  FeatureSchema schema;
  // Fitted extractor state (TF-IDF vocabulary, idf, SVD components, ...) that serving-side
  // clients need to compute identical features; copied verbatim into the model bundle.
  nlohmann::json extractor_state;
  std::vector<FeatureSplit> splits;

  // Returns the split with this name; an empty split named `name` if absent.
  const FeatureSplit& split(const std::string& name) const;
};

[[nodiscard]] Result<FeatureDataset> load_feature_dataset(const std::string& dir);
[[nodiscard]] Status save_feature_dataset(const FeatureDataset& dataset, const std::string& dir);

}  // namespace curbside::data
