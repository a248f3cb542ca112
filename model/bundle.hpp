// The model bundle: a directory holding `model.safetensors` (weights, MODEL.md §8 names) and
// `model.json` (format version, dims, feature schema + hash, extractor state, calibration,
// Mahalanobis ridge, provenance, metrics, SHA-256 of the weights file). docs/model.md has the
// model.json reference.
//   auto b = load_bundle("model/default");      // Result<Bundle>; checks everything
//   if (!b) { std::cerr << b.status().to_string(); return 1; }
//   Status st = save_bundle(*b, "out/copy");
// Thread safety: free functions over values; a loaded Bundle is immutable data.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "curbside/base/safetensors.hpp"
#include "curbside/base/status.hpp"
#include "curbside/model/feature_schema.hpp"
#include "curbside/model/model_config.hpp"

namespace curbside {

inline constexpr int kBundleFormatVersion = 1;
inline constexpr const char* kBundleFormatName = "curbside-model-bundle";
inline constexpr const char* kBundleWeightsFile = "model.safetensors";
inline constexpr const char* kBundleJsonFile = "model.json";

struct Bundle {
  ModelConfig config;
  FeatureSchema schema;
  nlohmann::json extractor_state = nlohmann::json::object();  // opaque; kept verbatim for clients
  nlohmann::json provenance = nlohmann::json::object();       // data, git commit, seed, epochs, ...
  nlohmann::json metrics = nlohmann::json::object();          // validation/test metrics
  TensorMap tensors;                                          // exactly expected_tensors(config.dims), all finite
  std::string weights_sha256;                                 // set by load_bundle and save_bundle
};

// Checks a tensor set against the §8 table for these dims: no missing or extra names, shapes
// equal, every value finite, scaler iqr >= 0. `where` prefixes messages ("x/model.safetensors").
[[nodiscard]] Status check_tensors(const ModelDims& dims, const TensorMap& tensors, const std::string& where);

// Checks everything load_bundle checks except the checksum, without touching the disk.
[[nodiscard]] Status check_bundle(const Bundle& bundle);

// Validates, then writes dir/model.safetensors and dir/model.json (creating dir). Output is
// byte-reproducible for the same Bundle. On success *sha256_out (optional) gets the checksum.
[[nodiscard]] Status save_bundle(const Bundle& bundle, const std::string& dir, std::string* sha256_out = nullptr);

// Loads and checks a bundle: format name and version, dims, calibration, schema (and its hash),
// schema dims == dims.inputs, SHA-256 of the weights file, safetensors structure and dtype,
// tensor names / shapes / finiteness. Errors name the file and the field.
[[nodiscard]] Result<Bundle> load_bundle(const std::string& dir);

// model.json alone (no weights), e.g. for inspection tools.
[[nodiscard]] nlohmann::json bundle_json(const Bundle& bundle);

}  // namespace curbside
