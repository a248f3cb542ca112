// The trainer's view of a feature dataset: interactions computed from the raw streams
// (MODEL.md §1), per-stream RobustScalers fitted on the training split, and the four scaled
// streams of each split as row-major float matrices. Plain C++ (no LibTorch).
//   auto td = prepare_training_data(dataset, /*ablate=*/-1);   // Result<TrainingData>
//   const ScaledSplit& tr = td->train;  float x = tr.x[0][i * tr.dim[0] + j];
// Thread safety: immutable after preparation; share const.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "curbside/base/status.hpp"
#include "curbside/data/feature_dataset.hpp"
#include "curbside/model/feature_schema.hpp"

namespace curbside::train {

// x' = (x - median) / iqr per column; iqr = q75 - q25 (linear-interpolated), 0 replaced by 1.
struct RobustScaler {
  std::vector<float> median, iqr;
  // rows: n × cols row-major.
  static RobustScaler fit(const std::vector<float>& rows, int64_t n, int cols);
  void apply(std::vector<float>& rows) const;
};

struct ScaledSplit {
  std::string name;
  int64_t n = 0;
  std::array<int, 4> dim = {0, 0, 0, 0};
  std::array<std::vector<float>, 4> x;  // scaled a, p, s, i; n × dim[j]
  std::vector<int> label;               // 0/1
  std::vector<float> soft_label;
  std::vector<float> bayes_posterior;  // synthetic data only, else empty
  std::vector<uint8_t> shifted;        // synthetic data only, else empty
  std::vector<uint8_t> bystander;      // synthetic data with roles only, else empty
  std::vector<data::SampleKey> keys;
};

struct TrainingData {
  FeatureSchema schema;
  std::array<RobustScaler, 4> scalers;
  int ablated_stream = -1;  // -1 none, else the Stream index whose information was removed
  ScaledSplit train, val, test;
};

// Raw interaction stream of a split: i_k = raw[u_k] * raw[v_k], n × pairs.size().
std::vector<float> compute_interactions(const data::FeatureSplit& split, const FeatureSchema& schema);

// Rejects non-finite raw values (naming split, stream, sample and feature), a missing or empty
// train/val split, and labels outside {0, 1}. ablate in -1..3: that stream is zeroed after
// scaling in every split and, for a raw stream, so are the interaction features built from it.
Result<TrainingData> prepare_training_data(const data::FeatureDataset& dataset, int ablate);

// Dense 0-based group ids of the split's samples, in order of first appearance of their key:
// one per video (the jackknife's groups in epoch selection) or one per pedestrian segment,
// (video, track) (the report's within-segment AUC). One id per key, so empty without keys.
std::vector<int> video_ids(const ScaledSplit& split);
std::vector<int> segment_ids(const ScaledSplit& split);

// "att"/"attention" ... -> Stream index; -1 for "" or "none"; invalid_argument otherwise.
Result<int> parse_stream_name(const std::string& name);

}  // namespace curbside::train
