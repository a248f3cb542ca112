#include "curbside/base/safetensors.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "safetensors I/O assumes a little-endian host");

namespace curbside {
namespace {

constexpr uint64_t kMaxHeaderBytes = 100ull << 20;  // the reference implementation's limit

}  // namespace

Result<std::string> read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return not_found(path + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return internal_error(path + ": read error");
  return ss.str();
}

Status write_file_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return unavailable(path + ": cannot open for writing");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) return internal_error(path + ": write error");
  return Status();
}

Result<SafetensorsFile> parse_safetensors(const std::string& bytes, const std::string& where) {
  if (bytes.size() < 8) {
    return invalid_argument(where + ": file is " + std::to_string(bytes.size()) +
                            " bytes, shorter than the 8-byte header length");
  }
  uint64_t n_header = 0;
  std::memcpy(&n_header, bytes.data(), 8);
  if (n_header > kMaxHeaderBytes || n_header > bytes.size() - 8) {
    return invalid_argument(where + ": header length " + std::to_string(n_header) + " exceeds the file (" +
                            std::to_string(bytes.size()) + " bytes): truncated or not a safetensors file");
  }
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(bytes.begin() + 8, bytes.begin() + 8 + static_cast<std::ptrdiff_t>(n_header));
  } catch (const nlohmann::json::exception& e) {
    return invalid_argument(where + ": header is not valid JSON (" + e.what() + ")");
  }
  if (!header.is_object()) return invalid_argument(where + ": header must be a JSON object");

  const uint64_t data_begin = 8 + n_header;
  const uint64_t buffer_size = bytes.size() - data_begin;
  SafetensorsFile file;
  struct Span {
    uint64_t begin, end;
    std::string name;
  };
  std::vector<Span> spans;
  for (auto it = header.begin(); it != header.end(); ++it) {
    const std::string& name = it.key();
    const auto& v = it.value();
    if (name == "__metadata__") {
      if (!v.is_object()) return invalid_argument(where + ": __metadata__ must be an object");
      for (auto m = v.begin(); m != v.end(); ++m) {
        if (!m.value().is_string()) return invalid_argument(where + ": __metadata__." + m.key() + " must be a string");
        file.metadata[m.key()] = m.value().get<std::string>();
      }
      continue;
    }
    const std::string w = where + ": tensor " + name;
    if (!v.is_object()) return invalid_argument(w + " must be an object");
    if (!v.contains("dtype") || !v["dtype"].is_string()) return invalid_argument(w + ".dtype must be a string");
    if (v["dtype"] != "F32") {
      return invalid_argument(w + " has dtype " + v["dtype"].get<std::string>() + ", expected F32");
    }
    if (!v.contains("shape") || !v["shape"].is_array()) return invalid_argument(w + ".shape must be an array");
    Tensor t;
    uint64_t numel = 1;
    for (const auto& s : v["shape"]) {
      if (!s.is_number_integer() || s.get<int64_t>() < 0)
        return invalid_argument(w + ".shape has a negative or non-integer entry");
      t.shape.push_back(s.get<int64_t>());
      numel *= static_cast<uint64_t>(s.get<int64_t>());
      if (numel > (1ull << 40)) return invalid_argument(w + ".shape is implausibly large");
    }
    const auto& off = v.contains("data_offsets") ? v["data_offsets"] : nlohmann::json();
    if (!off.is_array() || off.size() != 2 || !off[0].is_number_unsigned() || !off[1].is_number_unsigned()) {
      return invalid_argument(w + ".data_offsets must be two non-negative integers");
    }
    const uint64_t b = off[0].get<uint64_t>(), e = off[1].get<uint64_t>();
    if (b > e)
      return invalid_argument(w + ".data_offsets [" + std::to_string(b) + "," + std::to_string(e) + "] are reversed");
    if (e > buffer_size) {
      return invalid_argument(w + ".data_offsets [" + std::to_string(b) + "," + std::to_string(e) +
                              "] exceed the data buffer (" + std::to_string(buffer_size) + " bytes): file truncated");
    }
    if (e - b != numel * sizeof(float)) {
      return invalid_argument(w + " has " + std::to_string(e - b) + " data bytes, shape " + shape_to_string(t.shape) +
                              " needs " + std::to_string(numel * sizeof(float)));
    }
    t.data.resize(numel);
    if (numel) std::memcpy(t.data.data(), bytes.data() + data_begin + b, numel * sizeof(float));
    spans.push_back({b, e, name});
    file.tensors.emplace(name, std::move(t));
  }
  std::sort(spans.begin(), spans.end(), [](const Span& x, const Span& y) { return x.begin < y.begin; });
  uint64_t cursor = 0;
  for (const auto& s : spans) {
    if (s.begin < cursor)
      return invalid_argument(where + ": tensor " + s.name + " overlaps the previous tensor's data");
    if (s.begin > cursor) return invalid_argument(where + ": hole in the data buffer before tensor " + s.name);
    cursor = s.end;
  }
  if (cursor != buffer_size) {
    return invalid_argument(where + ": " + std::to_string(buffer_size - cursor) +
                            " trailing bytes after the last tensor");
  }
  return file;
}

Result<SafetensorsFile> read_safetensors(const std::string& path) {
  auto bytes = read_file_bytes(path);
  if (!bytes) return bytes.status();
  return parse_safetensors(*bytes, path);
}

Result<std::string> serialize_safetensors(const SafetensorsFile& file) {
  nlohmann::json header = nlohmann::json::object();
  if (!file.metadata.empty()) header["__metadata__"] = file.metadata;
  uint64_t offset = 0;
  for (const auto& [name, t] : file.tensors) {
    if (name == "__metadata__") return invalid_argument("safetensors: tensor name __metadata__ is reserved");
    int64_t numel = 1;
    for (int64_t s : t.shape) numel *= s;
    if (numel < 0 || static_cast<uint64_t>(numel) != t.data.size()) {
      return invalid_argument("safetensors: tensor " + name + " has " + std::to_string(t.data.size()) +
                              " values, shape " + shape_to_string(t.shape) + " needs " + std::to_string(numel));
    }
    const uint64_t n_bytes = t.data.size() * sizeof(float);
    header[name] = {{"dtype", "F32"}, {"shape", t.shape}, {"data_offsets", {offset, offset + n_bytes}}};
    offset += n_bytes;
  }
  std::string text = header.dump();
  while (text.size() % 8 != 0) text.push_back(' ');
  std::string out(8, '\0');
  const uint64_t n_header = text.size();
  std::memcpy(out.data(), &n_header, 8);
  out += text;
  out.reserve(out.size() + offset);
  for (const auto& [name, t] : file.tensors) {
    out.append(reinterpret_cast<const char*>(t.data.data()), t.data.size() * sizeof(float));
  }
  return out;
}

Status write_safetensors(const std::string& path, const SafetensorsFile& file) {
  auto bytes = serialize_safetensors(file);
  if (!bytes) return bytes.status();
  return write_file_bytes(path, *bytes);
}

std::string shape_to_string(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) {
    if (i) s += ",";
    s += std::to_string(shape[i]);
  }
  return s + "]";
}

}  // namespace curbside
