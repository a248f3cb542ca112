// Reading and writing safetensors files (float32 only): an 8-byte little-endian header length,
// a JSON header {name: {dtype, shape, data_offsets}, "__metadata__": {str: str}}, then the data.
//   auto f = read_safetensors("bundle/model.safetensors");   // Result<SafetensorsFile>
//   const Tensor& w = f->tensors.at("head.c2.weight");
// Thread safety: free functions over values; no shared state.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "curbside/base/status.hpp"

namespace curbside {

// A dense float32 tensor, row-major (C order) as safetensors and PyTorch store it.
struct Tensor {
  std::vector<int64_t> shape;
  std::vector<float> data;  // size == product(shape)
};

using TensorMap = std::map<std::string, Tensor>;  // sorted by name: files are byte-reproducible

struct SafetensorsFile {
  TensorMap tensors;
  std::map<std::string, std::string> metadata;  // the optional "__metadata__" object
};

// Parses an in-memory file. `where` prefixes every error ("model.safetensors: tensor x ...").
// Rejects: short or truncated files, a bad header length or JSON, any dtype but F32, negative
// shapes, data_offsets out of range / overlapping / not matching the shape, holes or trailing
// bytes in the data buffer, non-string metadata values.
[[nodiscard]] Result<SafetensorsFile> parse_safetensors(const std::string& bytes, const std::string& where);
[[nodiscard]] Result<SafetensorsFile> read_safetensors(const std::string& path);

// Tensors are laid out in name order, the header is padded with spaces to a multiple of 8 bytes.
// Fails (invalid_argument) if a tensor's data size does not match its shape.
[[nodiscard]] Result<std::string> serialize_safetensors(const SafetensorsFile& file);
[[nodiscard]] Status write_safetensors(const std::string& path, const SafetensorsFile& file);

// "[128,12]": a shape as error messages print it.
[[nodiscard]] std::string shape_to_string(const std::vector<int64_t>& shape);

// Whole-file helpers shared by the bundle code.
[[nodiscard]] Result<std::string> read_file_bytes(const std::string& path);
[[nodiscard]] Status write_file_bytes(const std::string& path, const std::string& bytes);

}  // namespace curbside
