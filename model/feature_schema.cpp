#include "curbside/model/feature_schema.hpp"

#include <set>

#include <nlohmann/json.hpp>

namespace curbside {
namespace {

uint64_t fnv1a64(const std::string& text) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

bool is_raw(Stream s) { return s != Stream::interaction; }

Result<Stream> stream_from_string(const std::string& name, const std::string& where) {
  for (int i = 0; i < kNumStreams; ++i) {
    const auto s = static_cast<Stream>(i);
    if (name == to_string(s) || name == short_name(s)) return s;
  }
  return invalid_argument(where + ": unknown stream '" + name + "'");
}

}  // namespace

const char* to_string(Stream s) noexcept {
  switch (s) {
    case Stream::attention:
      return "attention";
    case Stream::positional:
      return "positional";
    case Stream::situational:
      return "situational";
    case Stream::interaction:
      return "interaction";
  }
  return "unknown";
}

const char* short_name(Stream s) noexcept {
  switch (s) {
    case Stream::attention:
      return "att";
    case Stream::positional:
      return "pos";
    case Stream::situational:
      return "sit";
    case Stream::interaction:
      return "int";
  }
  return "unknown";
}

Result<FeatureSchema> FeatureSchema::create(std::string version, std::vector<FeatureSpec> features,
                                            std::vector<FeaturePair> pairs) {
  FeatureSchema s;
  if (version.empty()) return invalid_argument("feature schema: version is empty");
  s.version_ = std::move(version);
  s.by_stream_.assign(kNumRawStreams, {});
  std::set<std::string> names;
  for (size_t i = 0; i < features.size(); ++i) {
    const auto& f = features[i];
    const std::string where = "feature schema: features[" + std::to_string(i) + "]";
    if (f.name.empty()) return invalid_argument(where + ".name is empty");
    if (!names.insert(f.name).second) return invalid_argument(where + ".name '" + f.name + "' is duplicated");
    if (!is_raw(f.stream)) return invalid_argument(where + ".stream must be attention, positional or situational");
    s.by_stream_[static_cast<int>(f.stream)].push_back(static_cast<int>(i));
  }
  s.features_ = std::move(features);
  for (size_t k = 0; k < pairs.size(); ++k) {
    const auto& p = pairs[k];
    const std::string where = "feature schema: pairs[" + std::to_string(k) + "]";
    if (!is_raw(p.u_stream) || !is_raw(p.v_stream)) return invalid_argument(where + " names the interaction stream");
    if (p.u_stream == p.v_stream) return invalid_argument(where + " pairs two features of the same stream");
    if (p.u_index < 0 || p.u_index >= s.dim(p.u_stream)) return invalid_argument(where + ".u_index out of range");
    if (p.v_index < 0 || p.v_index >= s.dim(p.v_stream)) return invalid_argument(where + ".v_index out of range");
  }
  s.pairs_ = std::move(pairs);
  for (int st = 0; st < kNumRawStreams; ++st) {
    if (s.by_stream_[st].empty()) {
      return invalid_argument(std::string("feature schema: stream ") + to_string(static_cast<Stream>(st)) +
                              " has no features");
    }
  }
  if (s.pairs_.empty()) return invalid_argument("feature schema: the pair list is empty");

  std::string canon = "curbside-feature-schema\n" + s.version_ + "\n";
  for (int st = 0; st < kNumRawStreams; ++st) {
    for (int idx : s.by_stream_[st]) {
      canon += std::string(short_name(static_cast<Stream>(st))) + "|" + s.features_[idx].name + "|" +
               s.features_[idx].unit + "\n";
    }
  }
  for (const auto& p : s.pairs_) {
    canon += std::string("pair|") + short_name(p.u_stream) + ":" + std::to_string(p.u_index) + "|" +
             short_name(p.v_stream) + ":" + std::to_string(p.v_index) + "\n";
  }
  s.hash_ = fnv1a64(canon);
  return s;
}

int FeatureSchema::dim(Stream s) const noexcept {
  if (s == Stream::interaction) return static_cast<int>(pairs_.size());
  const int st = static_cast<int>(s);
  if (st < 0 || st >= static_cast<int>(by_stream_.size())) return 0;
  return static_cast<int>(by_stream_[st].size());
}

const FeatureSpec& FeatureSchema::feature(Stream s, int i) const {
  return features_.at(by_stream_.at(static_cast<int>(s)).at(i));
}

int FeatureSchema::index_of(Stream s, const std::string& name) const {
  if (!is_raw(s)) return -1;
  const auto& idx = by_stream_[static_cast<int>(s)];
  for (size_t i = 0; i < idx.size(); ++i) {
    if (features_[idx[i]].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::string FeatureSchema::interaction_name(int k) const {
  const auto& p = pairs_.at(k);
  return feature(p.u_stream, p.u_index).name + "*" + feature(p.v_stream, p.v_index).name;
}

nlohmann::json FeatureSchema::to_json() const {
  nlohmann::json j;
  j["version"] = version_;
  j["hash"] = hash_;
  auto& fs = j["features"] = nlohmann::json::array();
  for (const auto& f : features_) {
    fs.push_back({{"name", f.name}, {"stream", to_string(f.stream)}, {"unit", f.unit}, {"definition", f.definition}});
  }
  auto& ps = j["pairs"] = nlohmann::json::array();
  for (size_t k = 0; k < pairs_.size(); ++k) {
    const auto& p = pairs_[k];
    ps.push_back({{"u", feature(p.u_stream, p.u_index).name}, {"v", feature(p.v_stream, p.v_index).name}});
  }
  return j;
}

Result<FeatureSchema> FeatureSchema::from_json(const nlohmann::json& j) {
  const std::string where = "feature_schema";
  if (!j.is_object()) return invalid_argument(where + " must be an object");
  if (!j.contains("version") || !j["version"].is_string()) return invalid_argument(where + ".version must be a string");
  if (!j.contains("features") || !j["features"].is_array())
    return invalid_argument(where + ".features must be an array");
  if (!j.contains("pairs") || !j["pairs"].is_array()) return invalid_argument(where + ".pairs must be an array");
  std::vector<FeatureSpec> features;
  for (size_t i = 0; i < j["features"].size(); ++i) {
    const auto& f = j["features"][i];
    const std::string w = where + ".features[" + std::to_string(i) + "]";
    for (const char* key : {"name", "stream", "unit"}) {
      if (!f.contains(key) || !f[key].is_string()) return invalid_argument(w + "." + key + " must be a string");
    }
    auto stream = stream_from_string(f["stream"].get<std::string>(), w + ".stream");
    if (!stream) return stream.status();
    features.push_back(
        {f["name"].get<std::string>(), *stream, f["unit"].get<std::string>(), f.value("definition", std::string())});
  }
  // Pairs name features; resolve each name to (stream, index within stream).
  std::vector<FeaturePair> pairs;
  for (size_t k = 0; k < j["pairs"].size(); ++k) {
    const auto& p = j["pairs"][k];
    const std::string w = where + ".pairs[" + std::to_string(k) + "]";
    if (!p.contains("u") || !p["u"].is_string() || !p.contains("v") || !p["v"].is_string()) {
      return invalid_argument(w + " must have string fields u and v");
    }
    FeaturePair fp;
    bool found_u = false, found_v = false;
    // Linear scan over the feature list: stream order indices are the rank within each stream.
    std::vector<int> rank(kNumRawStreams, 0);
    for (const auto& f : features) {
      const int st = static_cast<int>(f.stream);
      if (f.name == p["u"].get<std::string>()) {
        fp.u_stream = f.stream;
        fp.u_index = rank[st];
        found_u = true;
      }
      if (f.name == p["v"].get<std::string>()) {
        fp.v_stream = f.stream;
        fp.v_index = rank[st];
        found_v = true;
      }
      ++rank[st];
    }
    if (!found_u) return invalid_argument(w + ".u names unknown feature '" + p["u"].get<std::string>() + "'");
    if (!found_v) return invalid_argument(w + ".v names unknown feature '" + p["v"].get<std::string>() + "'");
    pairs.push_back(fp);
  }
  auto schema = FeatureSchema::create(j["version"].get<std::string>(), std::move(features), std::move(pairs));
  if (!schema) return schema.status();
  if (j.contains("hash")) {
    if (!j["hash"].is_number_unsigned() || j["hash"].get<uint64_t>() != schema->hash()) {
      return invalid_argument(where + ".hash does not match the schema's content (expected " +
                              std::to_string(schema->hash()) + ")");
    }
  }
  return schema;
}

}  // namespace curbside
