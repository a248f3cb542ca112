#include "curbside/model/bundle.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "curbside/base/sha256.hpp"
#include "curbside/model/tensor_names.hpp"

namespace curbside {
namespace {

std::string index_text(const std::vector<int64_t>& shape, size_t flat) {
  // Flat index -> "[i,j]" so a bad value can be found in the trainer's tensor.
  std::vector<int64_t> idx(shape.size(), 0);
  for (size_t k = shape.size(); k-- > 0;) {
    idx[k] = static_cast<int64_t>(flat % static_cast<size_t>(shape[k]));
    flat /= static_cast<size_t>(shape[k]);
  }
  return shape_to_string(idx);
}

Result<int> get_int(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_number_integer())
    return invalid_argument(where + "." + key + " must be an integer");
  return j[key].get<int>();
}

Result<double> get_number(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_number()) return invalid_argument(where + "." + key + " must be a number");
  return j[key].get<double>();
}

// A float as the shortest decimal that reads back to the same float ("0.9", not 0.8999999761).
double float_for_json(float f) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof(buf), f);
  return std::strtod(std::string(buf, r.ptr).c_str(), nullptr);
}

nlohmann::json dims_to_json(const ModelDims& m) {
  nlohmann::json in;
  for (int s = 0; s < kNumStreams; ++s) in[short_name(static_cast<Stream>(s))] = m.in[s];
  return {{"d", m.d}, {"heads", m.heads}, {"layers", m.layers}, {"ff", m.ff}, {"d_z", m.d_z}, {"inputs", in}};
}

Result<ModelDims> dims_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) return invalid_argument(where + " must be an object");
  ModelDims m;
  int* fields[] = {&m.d, &m.heads, &m.layers, &m.ff, &m.d_z};
  const char* names[] = {"d", "heads", "layers", "ff", "d_z"};
  for (int k = 0; k < 5; ++k) {
    auto v = get_int(j, names[k], where);
    if (!v) return v.status();
    *fields[k] = *v;
  }
  if (!j.contains("inputs") || !j["inputs"].is_object()) return invalid_argument(where + ".inputs must be an object");
  for (int s = 0; s < kNumStreams; ++s) {
    auto v = get_int(j["inputs"], short_name(static_cast<Stream>(s)), where + ".inputs");
    if (!v) return v.status();
    m.in[s] = *v;
  }
  if (auto st = validate(m); !st.ok()) return invalid_argument(where + ": " + st.message());
  return m;
}

nlohmann::json table_to_json(const QuantileTable& t) {
  nlohmann::json a = nlohmann::json::array();
  for (float v : t.knots) a.push_back(float_for_json(v));
  return a;
}

nlohmann::json uncertainty_to_json(const UncertaintyReference& u) {
  return {
      {"split", u.split},
      {"n", u.n},
      {"ambiguity", {{"margin", float_for_json(u.ambiguity_margin)}, {"coverage", float_for_json(u.decided_coverage)}}},
      {"quantiles", {{"kl", table_to_json(u.kl)}, {"d2", table_to_json(u.d2)}, {"d2_cc", table_to_json(u.d2_cc)}}}};
}

Result<QuantileTable> table_from_json(const nlohmann::json& j, const char* key, const std::string& where) {
  const std::string field = where + "." + key;
  if (!j.contains(key) || !j[key].is_array()) return invalid_argument(field + " must be an array of numbers");
  QuantileTable t;
  for (size_t k = 0; k < j[key].size(); ++k) {
    const auto& v = j[key][k];
    if (!v.is_number()) return invalid_argument(field + "[" + std::to_string(k) + "] must be a number");
    t.knots.push_back(static_cast<float>(v.get<double>()));
  }
  return t;
}

// `where` is "<json path>: uncertainty"; every message names the field under it.
Result<UncertaintyReference> uncertainty_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) return invalid_argument(where + " must be an object");
  UncertaintyReference u;
  if (!j.contains("split") || !j["split"].is_string()) return invalid_argument(where + ".split must be a string");
  u.split = j["split"].get<std::string>();
  if (!j.contains("n") || !j["n"].is_number_integer()) return invalid_argument(where + ".n must be an integer");
  u.n = j["n"].get<int64_t>();
  if (!j.contains("ambiguity") || !j["ambiguity"].is_object())
    return invalid_argument(where + ".ambiguity must be an object");
  // Bundles fitted before the gate read the decision margin have ambiguity.threshold instead.
  if (!j["ambiguity"].contains("margin") && j["ambiguity"].contains("threshold")) {
    return invalid_argument(where +
                            ".ambiguity.margin: missing (the bundle's ambiguity gate predates the decision "
                            "margin; refit it: curbside-model fit-uncertainty BUNDLE --features DIR)");
  }
  auto th = get_number(j["ambiguity"], "margin", where + ".ambiguity");
  if (!th) return th.status();
  auto cov = get_number(j["ambiguity"], "coverage", where + ".ambiguity");
  if (!cov) return cov.status();
  u.ambiguity_margin = static_cast<float>(*th);
  u.decided_coverage = static_cast<float>(*cov);
  if (!j.contains("quantiles") || !j["quantiles"].is_object())
    return invalid_argument(where + ".quantiles must be an object");
  QuantileTable* tables[] = {&u.kl, &u.d2, &u.d2_cc};
  const char* names[] = {"kl", "d2", "d2_cc"};
  for (int k = 0; k < 3; ++k) {
    auto t = table_from_json(j["quantiles"], names[k], where + ".quantiles");
    if (!t) return t.status();
    *tables[k] = std::move(t.value());
  }
  return u;
}

Status check_schema_matches_dims(const FeatureSchema& schema, const ModelDims& dims, const std::string& where) {
  for (int s = 0; s < kNumStreams; ++s) {
    const auto st = static_cast<Stream>(s);
    if (schema.dim(st) != dims.in[s]) {
      return invalid_argument(where + ": dims.inputs." + short_name(st) + " = " + std::to_string(dims.in[s]) +
                              " but feature_schema has " + std::to_string(schema.dim(st)) + " " + to_string(st) +
                              (st == Stream::interaction ? " pairs" : " features"));
    }
  }
  return Status();
}

}  // namespace

Status check_tensors(const ModelDims& dims, const TensorMap& tensors, const std::string& where) {
  const auto expected = expected_tensors(dims);
  std::set<std::string> names;
  for (const auto& spec : expected) {
    names.insert(spec.name);
    auto it = tensors.find(spec.name);
    if (it == tensors.end()) return not_found(where + ": tensor " + spec.name + " is missing");
    const Tensor& t = it->second;
    if (t.shape != spec.shape) {
      return invalid_argument(where + ": tensor " + spec.name + " has shape " + shape_to_string(t.shape) +
                              ", expected " + shape_to_string(spec.shape));
    }
    if (static_cast<int64_t>(t.data.size()) != spec.numel()) {
      return invalid_argument(where + ": tensor " + spec.name + " holds " + std::to_string(t.data.size()) +
                              " values, shape needs " + std::to_string(spec.numel()));
    }
    for (size_t i = 0; i < t.data.size(); ++i) {
      if (!std::isfinite(t.data[i])) {
        return invalid_argument(where + ": tensor " + spec.name + index_text(t.shape, i) + " is " +
                                (std::isnan(t.data[i]) ? "NaN" : "infinite"));
      }
    }
    const bool is_iqr = spec.name.size() > 4 && spec.name.compare(spec.name.size() - 4, 4, ".iqr") == 0;
    if (is_iqr) {
      for (size_t i = 0; i < t.data.size(); ++i) {
        if (t.data[i] < 0.0f) {
          return invalid_argument(where + ": tensor " + spec.name + "[" + std::to_string(i) +
                                  "] is negative (an IQR is >= 0)");
        }
      }
    }
  }
  for (const auto& [name, t] : tensors) {
    if (!names.count(name))
      return invalid_argument(where + ": unexpected tensor " + name + " (not in MODEL.md §8 for these dims)");
  }
  return Status();
}

nlohmann::json bundle_json(const Bundle& b) {
  const auto& c = b.config.calibration;
  nlohmann::json j;
  j["format"] = kBundleFormatName;
  j["format_version"] = kBundleFormatVersion;
  j["dims"] = dims_to_json(b.config.dims);
  j["feature_schema"] = b.schema.to_json();
  j["extractor_state"] = b.extractor_state;
  j["calibration"] = {{"tau", float_for_json(c.tau)},
                      {"threshold", float_for_json(c.threshold)},
                      {"abstain_threshold", float_for_json(c.abstain_threshold)},
                      {"target_coverage", float_for_json(c.target_coverage)}};
  j["uncertainty"] = uncertainty_to_json(b.config.uncertainty);
  j["mahalanobis"] = {{"lambda", c.maha_lambda},
                      {"class_lambda", c.maha_class_lambda},
                      {"tensors", {"maha.mean", "maha.precision", "maha.class_means", "maha.class_precision"}}};
  j["provenance"] = b.provenance;
  j["metrics"] = b.metrics;
  j["weights"] = {{"file", kBundleWeightsFile}, {"sha256", b.weights_sha256}};
  return j;
}

Status check_bundle(const Bundle& b) {
  if (auto st = validate(b.config.dims); !st.ok()) return st;
  if (auto st = validate(b.config.calibration); !st.ok()) return st;
  if (b.config.uncertainty.empty()) {
    return invalid_argument(
        "bundle: uncertainty: not fitted (no reference quantile tables or ambiguity margin; fit_uncertainty)");
  }
  if (auto st = validate(b.config.uncertainty); !st.ok()) return invalid_argument("bundle: " + st.message());
  CURBSIDE_RETURN_IF_ERROR(check_schema_matches_dims(b.schema, b.config.dims, "bundle"));
  return check_tensors(b.config.dims, b.tensors, "bundle");
}

Status save_bundle(const Bundle& bundle, const std::string& dir, std::string* sha256_out) {
  CURBSIDE_RETURN_IF_ERROR(check_bundle(bundle));
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return unavailable(dir + ": cannot create directory (" + ec.message() + ")");
  SafetensorsFile file;
  file.tensors = bundle.tensors;
  file.metadata["format"] = kBundleFormatName;
  auto bytes = serialize_safetensors(file);
  if (!bytes) return bytes.status();
  CURBSIDE_RETURN_IF_ERROR(write_file_bytes(dir + "/" + kBundleWeightsFile, *bytes));
  const std::string sha = sha256_hex(*bytes);
  nlohmann::json j = bundle_json(bundle);
  j["weights"]["sha256"] = sha;
  CURBSIDE_RETURN_IF_ERROR(write_file_bytes(dir + "/" + kBundleJsonFile, j.dump(2) + "\n"));
  if (sha256_out) *sha256_out = sha;
  return Status();
}

Status save_bundle_json(const Bundle& bundle, const std::string& dir) {
  CURBSIDE_RETURN_IF_ERROR(check_bundle(bundle));
  const std::string weights_path = dir + "/" + kBundleWeightsFile;
  auto bytes = read_file_bytes(weights_path);
  if (!bytes) return bytes.status();
  const std::string got_sha = sha256_hex(*bytes);
  if (got_sha != bundle.weights_sha256) {
    return invalid_argument(weights_path + ": SHA-256 " + got_sha + " is not the bundle's weights_sha256 " +
                            bundle.weights_sha256 + ": these are not the weights this model.json describes");
  }
  nlohmann::json j = bundle_json(bundle);
  return write_file_bytes(dir + "/" + kBundleJsonFile, j.dump(2) + "\n");
}

Result<Bundle> load_bundle(const std::string& dir, UncertaintySection uncertainty) {
  const std::string json_path = dir + "/" + kBundleJsonFile;
  const std::string weights_path = dir + "/" + kBundleWeightsFile;
  auto text = read_file_bytes(json_path);
  if (!text) return text.status();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(*text);
  } catch (const nlohmann::json::exception& e) {
    return invalid_argument(json_path + ": not valid JSON (" + e.what() + ")");
  }
  if (!j.is_object()) return invalid_argument(json_path + ": must be a JSON object");
  if (!j.contains("format") || j["format"] != kBundleFormatName) {
    return invalid_argument(json_path + ": format must be \"" + kBundleFormatName + "\"");
  }
  auto version = get_int(j, "format_version", json_path);
  if (!version) return version.status();
  const bool refit = uncertainty == UncertaintySection::ignored;
  if (*version != kBundleFormatVersion && !(refit && *version == 1)) {
    std::string why;
    if (*version == 1) {
      why =
          ": a version-1 bundle has no uncertainty section (reference quantiles, ambiguity margin); "
          "`curbside-model fit-uncertainty BUNDLE --features DIR` adds it";
    }
    return invalid_argument(json_path + ": format_version " + std::to_string(*version) +
                            " is not supported (this build reads " + std::to_string(kBundleFormatVersion) + ")" + why);
  }

  Bundle b;
  auto dims = dims_from_json(j.value("dims", nlohmann::json()), json_path + ": dims");
  if (!dims) return dims.status();
  b.config.dims = *dims;

  const std::string cw = json_path + ": calibration";
  if (!j.contains("calibration") || !j["calibration"].is_object()) return invalid_argument(cw + " must be an object");
  const auto& cj = j["calibration"];
  float* cf[] = {&b.config.calibration.tau, &b.config.calibration.threshold, &b.config.calibration.abstain_threshold,
                 &b.config.calibration.target_coverage};
  const char* cn[] = {"tau", "threshold", "abstain_threshold", "target_coverage"};
  for (int k = 0; k < 4; ++k) {
    auto v = get_number(cj, cn[k], cw);
    if (!v) return v.status();
    *cf[k] = static_cast<float>(*v);
  }
  const std::string mw = json_path + ": mahalanobis";
  if (!j.contains("mahalanobis") || !j["mahalanobis"].is_object()) return invalid_argument(mw + " must be an object");
  auto lam = get_number(j["mahalanobis"], "lambda", mw);
  if (!lam) return lam.status();
  auto clam = get_number(j["mahalanobis"], "class_lambda", mw);
  if (!clam) return clam.status();
  b.config.calibration.maha_lambda = *lam;
  b.config.calibration.maha_class_lambda = *clam;
  if (auto st = validate(b.config.calibration); !st.ok()) return invalid_argument(json_path + ": " + st.message());

  if (!refit) {
    if (!j.contains("uncertainty")) {
      return invalid_argument(json_path + ": uncertainty is missing (format_version " +
                              std::to_string(kBundleFormatVersion) + " needs the reference quantiles and thresholds)");
    }
    auto u = uncertainty_from_json(j["uncertainty"], json_path + ": uncertainty");
    if (!u) return u.status();
    if (auto st = validate(*u); !st.ok()) return invalid_argument(json_path + ": " + st.message());
    b.config.uncertainty = std::move(u.value());
  }

  if (!j.contains("feature_schema")) return invalid_argument(json_path + ": feature_schema is missing");
  auto schema = FeatureSchema::from_json(j["feature_schema"]);
  if (!schema) return Status(schema.status().code(), json_path + ": " + schema.status().message());
  b.schema = std::move(schema.value());
  CURBSIDE_RETURN_IF_ERROR(check_schema_matches_dims(b.schema, b.config.dims, json_path));

  for (const char* key : {"extractor_state", "provenance", "metrics"}) {
    if (j.contains(key) && !j[key].is_object()) return invalid_argument(json_path + ": " + key + " must be an object");
  }
  b.extractor_state = j.value("extractor_state", nlohmann::json::object());
  b.provenance = j.value("provenance", nlohmann::json::object());
  b.metrics = j.value("metrics", nlohmann::json::object());

  if (!j.contains("weights") || !j["weights"].is_object() || !j["weights"].contains("sha256") ||
      !j["weights"]["sha256"].is_string()) {
    return invalid_argument(json_path + ": weights.sha256 must be a string");
  }
  if (j["weights"].value("file", std::string(kBundleWeightsFile)) != kBundleWeightsFile) {
    return invalid_argument(json_path + ": weights.file must be \"" + kBundleWeightsFile + "\"");
  }
  const std::string want_sha = j["weights"]["sha256"].get<std::string>();
  auto bytes = read_file_bytes(weights_path);
  if (!bytes) return bytes.status();
  const std::string got_sha = sha256_hex(*bytes);
  if (got_sha != want_sha) {
    return invalid_argument(weights_path + ": SHA-256 " + got_sha + " does not match model.json weights.sha256 " +
                            want_sha + ": the weights file is corrupt or belongs to another bundle");
  }
  auto file = parse_safetensors(*bytes, weights_path);
  if (!file) return file.status();
  CURBSIDE_RETURN_IF_ERROR(check_tensors(b.config.dims, file->tensors, weights_path));
  b.tensors = std::move(file->tensors);
  b.weights_sha256 = got_sha;
  return b;
}

}  // namespace curbside
