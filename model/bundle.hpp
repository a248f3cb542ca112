// The model bundle: a directory holding `model.safetensors` (weights, MODEL.md §8 names) and
// `model.json` (format version, dims, feature schema + hash, extractor state, calibration,
// uncertainty reference, Mahalanobis ridge, provenance, metrics, SHA-256 of the weights file).
// docs/model.md has the model.json reference.
//   auto b = load_bundle("model/default");      // Result<Bundle>; checks everything
//   if (!b) { std::cerr << b.status().to_string(); return 1; }
//   Status st = save_bundle(*b, "out/copy");
//   Status js = save_bundle_json(*b, "model/default");   // model.json only; the weights stay
// Thread safety: free functions over values; a loaded Bundle is immutable data.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "curbside/base/safetensors.hpp"
#include "curbside/base/status.hpp"
#include "curbside/model/feature_schema.hpp"
#include "curbside/model/model_config.hpp"

namespace curbside {

// 2: model.json gained `uncertainty` (issue 26). Version 1 is refused by load_bundle, or read
// without it for a refit (UncertaintySection::ignored).
inline constexpr int kBundleFormatVersion = 2;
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

// Checks everything load_bundle checks except the checksum, without touching the disk; an
// empty (unfitted) uncertainty section is refused.
[[nodiscard]] Status check_bundle(const Bundle& bundle);

// Validates, then writes dir/model.safetensors and dir/model.json (creating dir). Output is
// byte-reproducible for the same Bundle. On success *sha256_out (optional) gets the checksum.
[[nodiscard]] Status save_bundle(const Bundle& bundle, const std::string& dir, std::string* sha256_out = nullptr);

// Writes dir/model.json alone, after check_bundle, for the weights already in dir: refused
// unless dir/model.safetensors has the SHA-256 bundle.weights_sha256 (its weights stay valid).
[[nodiscard]] Status save_bundle_json(const Bundle& bundle, const std::string& dir);

// required: the uncertainty section must be present and valid (serving). ignored: it is not
// read and config.uncertainty stays empty, and format_version 1 is accepted (a refit).
enum class UncertaintySection { required, ignored };

// Loads and checks a bundle: format name and version, dims, calibration, uncertainty, schema
// (and its hash), schema dims == dims.inputs, SHA-256 of the weights file, safetensors
// structure and dtype, tensor names / shapes / finiteness. Errors name the file and the field.
[[nodiscard]] Result<Bundle> load_bundle(const std::string& dir,
                                         UncertaintySection uncertainty = UncertaintySection::required);

// model.json alone (no weights), e.g. for inspection tools.
[[nodiscard]] nlohmann::json bundle_json(const Bundle& bundle);

}  // namespace curbside
