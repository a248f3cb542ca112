// On-disk format (docs/data.md, "Feature dataset format"):
//   DIR/manifest.json               format, version, schema, schema_hash, extractor_state, splits
//   DIR/<split>.<array>.f32 / .u8   raw little-endian row-major arrays, no header
//   DIR/<split>.keys.tsv            one "video<TAB>track<TAB>frame" line per sample
// Every array's byte size and FNV-1a 64 checksum are recorded in the manifest and checked on load.
#include "curbside/data/feature_dataset.hpp"

#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "curbside/data/json_file.hpp"

namespace curbside::data {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "the feature dataset format is little-endian; add byte swapping for this target"
#endif

constexpr const char* kFormat = "curbside-features";
constexpr int kVersion = 1;

uint64_t fnv1a64(const char* data, size_t n, uint64_t h = 1469598103934665603ULL) {
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ULL;
  }
  return h;
}

std::string hex64(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

const FeatureSplit kEmptySplit{};

Status write_bytes(const fs::path& path, const std::string& bytes, json& files_entry, const std::string& key) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return unavailable(path.string() + ": cannot open for writing");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.flush();
  if (!out) return unavailable(path.string() + ": write failed");
  files_entry[key] = json{{"file", path.filename().string()},
                          {"bytes", bytes.size()},
                          {"fnv1a64", hex64(fnv1a64(bytes.data(), bytes.size()))}};
  return Status::ok_status();
}

template <typename T>
std::string as_bytes(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

Result<std::string> read_checked(const fs::path& dir, const json& entry, const std::string& where) {
  if (!entry.is_object() || !entry.contains("file") || !entry["file"].is_string() || !entry.contains("bytes") ||
      !entry["bytes"].is_number_unsigned() || !entry.contains("fnv1a64") || !entry["fnv1a64"].is_string()) {
    return invalid_argument("manifest.json: " + where + ": expected {file, bytes, fnv1a64}");
  }
  const std::string name = entry["file"].get<std::string>();
  if (name.find('/') != std::string::npos || name.find("..") != std::string::npos) {
    return invalid_argument("manifest.json: " + where + ".file: must be a plain file name");
  }
  const fs::path path = dir / name;
  std::ifstream in(path, std::ios::binary);
  if (!in) return not_found(path.string() + ": cannot open file (listed in manifest.json " + where + ")");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string bytes = buffer.str();
  const uint64_t expected = entry["bytes"].get<uint64_t>();
  if (bytes.size() != expected) {
    return invalid_argument(path.string() + ": " + std::to_string(bytes.size()) + " bytes, manifest.json " + where +
                            ".bytes says " + std::to_string(expected));
  }
  if (hex64(fnv1a64(bytes.data(), bytes.size())) != entry["fnv1a64"].get<std::string>()) {
    return invalid_argument(path.string() + ": checksum mismatch with manifest.json " + where + ".fnv1a64");
  }
  return bytes;
}

template <typename T>
Status read_array(const fs::path& dir, const json& files, const std::string& key, const std::string& split,
                  size_t expected_elems, std::vector<T>& out) {
  const std::string where = "splits." + split + ".files." + key;
  if (!files.contains(key)) return not_found("manifest.json: " + where + ": missing");
  auto bytes = read_checked(dir, files[key], where);
  if (!bytes) return bytes.status();
  if (bytes->size() != expected_elems * sizeof(T)) {
    return invalid_argument((dir / files[key]["file"].get<std::string>()).string() + ": " +
                            std::to_string(bytes->size()) + " bytes, expected " + std::to_string(expected_elems) +
                            " × " + std::to_string(sizeof(T)) + " for n and the schema's dimension");
  }
  out.resize(expected_elems);
  if (!bytes->empty()) std::memcpy(out.data(), bytes->data(), bytes->size());
  return Status::ok_status();
}

}  // namespace

const std::vector<float>& FeatureSplit::stream(Stream s) const {
  switch (s) {
    case Stream::attention:
      return attention;
    case Stream::positional:
      return positional;
    case Stream::situational:
      return situational;
    case Stream::interaction:
      break;
  }
  static const std::vector<float> kNone;
  return kNone;
}

const FeatureSplit& FeatureDataset::split(const std::string& name) const {
  for (const FeatureSplit& s : splits) {
    if (s.name == name) return s;
  }
  // An empty split carrying the requested name; one per name, kept for the process lifetime.
  static thread_local std::vector<std::unique_ptr<FeatureSplit>> empties;
  for (const auto& e : empties) {
    if (e->name == name) return *e;
  }
  empties.push_back(std::make_unique<FeatureSplit>());
  empties.back()->name = name;
  return *empties.back();
}

Status save_feature_dataset(const FeatureDataset& ds, const std::string& dir_name) {
  const fs::path dir(dir_name);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return unavailable(dir_name + ": cannot create directory: " + ec.message());
  json manifest;
  manifest["format"] = kFormat;
  manifest["version"] = kVersion;
  manifest["endianness"] = "little";
  manifest["schema"] = ds.schema.to_json();
  manifest["schema_hash"] = hex64(ds.schema.hash());
  manifest["extractor_state"] = ds.extractor_state;
  json& splits = manifest["splits"] = json::array();
  for (const FeatureSplit& s : ds.splits) {
    const std::string& name = s.name;
    if (name.empty() || name.find_first_of("/\\. \t\n") != std::string::npos) {
      return invalid_argument("feature dataset: split name '" + name + "' is not a plain word");
    }
    const size_t n = static_cast<size_t>(s.n);
    const std::string where = "feature dataset: split " + name;
    for (int st = 0; st < kNumRawStreams; ++st) {
      const auto stream = static_cast<Stream>(st);
      const size_t want = n * static_cast<size_t>(ds.schema.dim(stream));
      if (s.stream(stream).size() != want) {
        return invalid_argument(where + ": " + to_string(stream) + " has " + std::to_string(s.stream(stream).size()) +
                                " values, expected n × dim = " + std::to_string(want));
      }
    }
    for (const auto* v : {&s.label, &s.soft_label, &s.disagreement}) {
      if (v->size() != n) return invalid_argument(where + ": label/soft_label/disagreement must have n values");
    }
    if (!s.bayes_posterior.empty() && s.bayes_posterior.size() != n) {
      return invalid_argument(where + ": bayes_posterior must be empty or have n values");
    }
    if (!s.shifted.empty() && s.shifted.size() != n)
      return invalid_argument(where + ": shifted must be empty or have n values");
    if (!s.bystander.empty() && s.bystander.size() != n) {
      return invalid_argument(where + ": bystander must be empty or have n values");
    }
    if (s.keys.size() != n) return invalid_argument(where + ": keys must have n entries");

    json entry;
    entry["name"] = name;
    entry["n"] = s.n;
    entry["dims"] = json{{"attention", ds.schema.dim(Stream::attention)},
                         {"positional", ds.schema.dim(Stream::positional)},
                         {"situational", ds.schema.dim(Stream::situational)}};
    json& files = entry["files"] = json::object();
    auto put = [&](const std::string& key, const std::string& ext, const std::string& bytes) {
      return write_bytes(dir / (name + "." + key + "." + ext), bytes, files, key);
    };
    CURBSIDE_RETURN_IF_ERROR(put("attention", "f32", as_bytes(s.attention)));
    CURBSIDE_RETURN_IF_ERROR(put("positional", "f32", as_bytes(s.positional)));
    CURBSIDE_RETURN_IF_ERROR(put("situational", "f32", as_bytes(s.situational)));
    CURBSIDE_RETURN_IF_ERROR(put("label", "f32", as_bytes(s.label)));
    CURBSIDE_RETURN_IF_ERROR(put("soft_label", "f32", as_bytes(s.soft_label)));
    CURBSIDE_RETURN_IF_ERROR(put("disagreement", "f32", as_bytes(s.disagreement)));
    if (!s.bayes_posterior.empty())
      CURBSIDE_RETURN_IF_ERROR(put("bayes_posterior", "f32", as_bytes(s.bayes_posterior)));
    if (!s.shifted.empty()) CURBSIDE_RETURN_IF_ERROR(put("shifted", "u8", as_bytes(s.shifted)));
    if (!s.bystander.empty()) CURBSIDE_RETURN_IF_ERROR(put("bystander", "u8", as_bytes(s.bystander)));
    std::string keys;
    for (size_t i = 0; i < n; ++i) {
      const SampleKey& k = s.keys[i];
      if (k.video.find_first_of("\t\n") != std::string::npos || k.track.find_first_of("\t\n") != std::string::npos) {
        return invalid_argument(where + ": keys[" + std::to_string(i) + "] contains a tab or newline");
      }
      keys += k.video + '\t' + k.track + '\t' + std::to_string(k.frame) + '\n';
    }
    CURBSIDE_RETURN_IF_ERROR(put("keys", "tsv", keys));
    splits.push_back(std::move(entry));
  }
  // The manifest goes last, atomically: a directory with a manifest is complete.
  return write_json_file(manifest, (dir / "manifest.json").string(), 2);
}

Result<FeatureDataset> load_feature_dataset(const std::string& dir_name) {
  const fs::path dir(dir_name);
  const std::string mpath = (dir / "manifest.json").string();
  auto m = read_json_file(mpath);
  if (!m) return m.status();
  const json& j = *m;
  auto bad = [&](const std::string& field, const std::string& what) {
    return invalid_argument(mpath + ": " + field + ": " + what);
  };
  if (!j.is_object()) return bad("<root>", "expected an object");
  if (j.value("format", std::string()) != kFormat) return bad("format", std::string("expected '") + kFormat + "'");
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() != kVersion) {
    return bad("version", "expected " + std::to_string(kVersion));
  }
  if (j.value("endianness", std::string()) != "little") return bad("endianness", "expected 'little'");
  if (!j.contains("schema")) return not_found(mpath + ": schema: missing");
  auto schema = FeatureSchema::from_json(j["schema"]);
  if (!schema) return invalid_argument(mpath + ": schema: " + schema.status().message());
  if (!j.contains("schema_hash") || !j["schema_hash"].is_string() ||
      j["schema_hash"].get<std::string>() != hex64(schema->hash())) {
    return bad("schema_hash", "does not match the schema (its content hashes to " + hex64(schema->hash()) + ")");
  }
  FeatureDataset ds;
  ds.schema = std::move(*schema);
  ds.extractor_state = j.value("extractor_state", json());
  if (!j.contains("splits") || !j["splits"].is_array()) return bad("splits", "expected an array");
  for (size_t si = 0; si < j["splits"].size(); ++si) {
    const json& e = j["splits"][si];
    const std::string sw = "splits[" + std::to_string(si) + "]";
    if (!e.is_object() || !e.contains("name") || !e["name"].is_string()) return bad(sw + ".name", "expected a string");
    FeatureSplit s;
    s.name = e["name"].get<std::string>();
    if (!e.contains("n") || !e["n"].is_number_integer() || e["n"].get<int64_t>() < 0) {
      return bad(sw + ".n", "expected a non-negative integer");
    }
    s.n = e["n"].get<int64_t>();
    const size_t n = static_cast<size_t>(s.n);
    if (!e.contains("dims") || !e["dims"].is_object()) return bad(sw + ".dims", "expected an object");
    for (int st = 0; st < kNumRawStreams; ++st) {
      const auto stream = static_cast<Stream>(st);
      const json& d = e["dims"].value(to_string(stream), json());
      if (!d.is_number_integer() || d.get<int>() != ds.schema.dim(stream)) {
        return bad(sw + ".dims." + to_string(stream),
                   "does not match the schema's dimension " + std::to_string(ds.schema.dim(stream)));
      }
    }
    if (!e.contains("files") || !e["files"].is_object()) return bad(sw + ".files", "expected an object");
    const json& files = e["files"];
    CURBSIDE_RETURN_IF_ERROR(
        read_array(dir, files, "attention", s.name, n * ds.schema.dim(Stream::attention), s.attention));
    CURBSIDE_RETURN_IF_ERROR(
        read_array(dir, files, "positional", s.name, n * ds.schema.dim(Stream::positional), s.positional));
    CURBSIDE_RETURN_IF_ERROR(
        read_array(dir, files, "situational", s.name, n * ds.schema.dim(Stream::situational), s.situational));
    CURBSIDE_RETURN_IF_ERROR(read_array(dir, files, "label", s.name, n, s.label));
    CURBSIDE_RETURN_IF_ERROR(read_array(dir, files, "soft_label", s.name, n, s.soft_label));
    CURBSIDE_RETURN_IF_ERROR(read_array(dir, files, "disagreement", s.name, n, s.disagreement));
    if (files.contains("bayes_posterior")) {
      CURBSIDE_RETURN_IF_ERROR(read_array(dir, files, "bayes_posterior", s.name, n, s.bayes_posterior));
    }
    if (files.contains("shifted")) CURBSIDE_RETURN_IF_ERROR(read_array(dir, files, "shifted", s.name, n, s.shifted));
    if (files.contains("bystander"))
      CURBSIDE_RETURN_IF_ERROR(read_array(dir, files, "bystander", s.name, n, s.bystander));
    const std::string kw = "splits." + s.name + ".files.keys";
    if (!files.contains("keys")) return not_found("manifest.json: " + kw + ": missing");
    auto keys = read_checked(dir, files["keys"], kw);
    if (!keys) return keys.status();
    const std::string kpath = (dir / files["keys"]["file"].get<std::string>()).string();
    std::istringstream lines(*keys);
    std::string line;
    while (std::getline(lines, line)) {
      const size_t a = line.find('\t');
      const size_t b = a == std::string::npos ? a : line.find('\t', a + 1);
      const std::string where = kpath + ": line " + std::to_string(s.keys.size() + 1);
      if (b == std::string::npos) return invalid_argument(where + ": expected video<TAB>track<TAB>frame");
      SampleKey k;
      k.video = line.substr(0, a);
      k.track = line.substr(a + 1, b - a - 1);
      const std::string frame = line.substr(b + 1);
      char* end = nullptr;
      const long f = std::strtol(frame.c_str(), &end, 10);
      if (frame.empty() || *end != '\0') return invalid_argument(where + ": frame '" + frame + "' is not an integer");
      k.frame = static_cast<int>(f);
      s.keys.push_back(std::move(k));
    }
    if (s.keys.size() != n) {
      return invalid_argument(kpath + ": " + std::to_string(s.keys.size()) +
                              " keys, manifest.json says n = " + std::to_string(n));
    }
    ds.splits.push_back(std::move(s));
  }
  return ds;
}

}  // namespace curbside::data
