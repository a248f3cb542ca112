// The feature schema: the named features of each input stream and the interaction pair list.
// One schema is shared by the extractor (data/), the trainer, the bundle and the engine; its
// 64-bit hash travels in every DDS features message so a client and a model can never disagree
// silently about what feature i means.
//   FeatureSchema s = ...;              // built by data/feature_table.cpp, or loaded from a bundle
//   uint64_t h = s.hash();              // stable across runs, machines and library versions
// Thread safety: immutable after construction; share const.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "curbside/base/status.hpp"

namespace curbside {

// Stream order is part of the model contract (MODEL.md §2: tokens a, p, s, i).
enum class Stream : int { attention = 0, positional = 1, situational = 2, interaction = 3 };
inline constexpr int kNumStreams = 4;
inline constexpr int kNumRawStreams = 3;  // interaction is computed by the model, never sent

[[nodiscard]] const char* to_string(Stream s) noexcept;   // "attention", ...
[[nodiscard]] const char* short_name(Stream s) noexcept;  // "att", "pos", "sit", "int" (MODEL.md §8)

struct FeatureSpec {
  std::string name;                   // unique within the schema, snake_case, e.g. "looking_at_vehicle"
  Stream stream = Stream::attention;  // attention, positional or situational (never interaction)
  std::string unit;                   // "1", "px", "px/frame", "km/h", "count", ...
  std::string definition;             // one sentence: how it is computed from a 15-frame window
};

// Interaction feature k = raw[u] * raw[v] (MODEL.md §1); u and v name features of two different
// raw streams, by index within their stream.
struct FeaturePair {
  Stream u_stream = Stream::attention;
  int u_index = 0;
  Stream v_stream = Stream::positional;
  int v_index = 0;
};

class FeatureSchema {
 public:
  FeatureSchema() = default;
  // Checks names are unique and non-empty, streams are raw streams, pairs are in range and
  // cross two different streams.
  static Result<FeatureSchema> create(std::string version, std::vector<FeatureSpec> features,
                                      std::vector<FeaturePair> pairs);
  static Result<FeatureSchema> from_json(const nlohmann::json& j);
  nlohmann::json to_json() const;

  const std::string& version() const noexcept { return version_; }
  // Features of one raw stream in stream order; interaction features have generated names
  // "<u_name>*<v_name>".
  const std::vector<FeatureSpec>& features() const noexcept { return features_; }
  const std::vector<FeaturePair>& pairs() const noexcept { return pairs_; }
  int dim(Stream s) const noexcept;
  // Feature spec of index i within stream s (s a raw stream).
  const FeatureSpec& feature(Stream s, int i) const;
  // Index within its stream of the feature with this name, or -1.
  int index_of(Stream s, const std::string& name) const;
  std::string interaction_name(int k) const;
  // FNV-1a 64 over a canonical text of version, names, streams, units and pairs (not the
  // definitions, which are documentation).
  uint64_t hash() const noexcept { return hash_; }

 private:
  std::string version_;
  std::vector<FeatureSpec> features_;
  std::vector<FeaturePair> pairs_;
  std::vector<std::vector<int>> by_stream_;  // indices into features_, per raw stream
  uint64_t hash_ = 0;
};

}  // namespace curbside
