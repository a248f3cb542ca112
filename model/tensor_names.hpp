// The one table of weight-tensor names and shapes (MODEL.md §8), as a function of the dims.
// Shared by the trainer's exporter and the engine's loader so the two can never disagree.
//   for (const TensorSpec& t : expected_tensors(dims)) exporter.write(t.name, module[t.name]);
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "curbside/base/safetensors.hpp"  // shape_to_string
#include "curbside/model/model_config.hpp"

namespace curbside {

struct TensorSpec {
  std::string name;            // e.g. "enc.att.t1.weight"
  std::vector<int64_t> shape;  // PyTorch layout: Linear weights are [out, in]
  int64_t numel() const noexcept;
};

// Every tensor a bundle's model.safetensors holds, in MODEL.md §8 order: the encoders (per stream
// att, pos, sit, int), stream_emb, layers.<l>.* for l = 0..L-1, xattn.*, head.*, vae.*, maha.*,
// scaler.<s>.* (per stream). Stream prefixes are short_name(Stream).
[[nodiscard]] std::vector<TensorSpec> expected_tensors(const ModelDims& dims);

// Learned parameters only (everything except maha.* and scaler.*).
[[nodiscard]] int64_t parameter_count(const ModelDims& dims);

}  // namespace curbside
