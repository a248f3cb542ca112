// Multi-head scaled dot-product self-attention over the 4 stream tokens of each sample
// (MODEL.md §3, §4; PyTorch MultiheadAttention semantics: packed in_proj rows q, k, v).
//   multihead_attention_forward(mha, x, ld, n_samples, qkv, ld_qkv, o, y, ld, Epilogue::accumulate, a);
// Thread safety: weights immutable; the forward writes only the buffers it is given.
#pragma once

#include "curbside/model/packed_linear.hpp"

namespace curbside {

inline constexpr int kTokens = 4;  // one token per stream: a, p, s, i

struct MultiheadAttention {
  int d = 0, heads = 0;
  PackedLinear in_proj;   // <p>.in_proj_weight [3d,d], <p>.in_proj_bias [3d]
  PackedLinear out_proj;  // <p>.out_proj.weight [d,d], <p>.out_proj.bias [d]
};

// softmax(q kᵀ / sqrt(d_k)) v per sample and head, from a packed qkv buffer (row 4b+t holds
// token t of sample b: q at [0,d), k at [d,2d), v at [2d,3d)). Writes the concatenated heads to
// o (ld_o). If a_avg is not null, writes the head-averaged 4×4 weights (row-major, 16 floats per
// sample).
void attention_core(const float* qkv, int ld_qkv, int n_samples, int d, int heads, float* o, int ld_o,
                    float* a_avg) noexcept;

// y (epilogue) = out_proj(attention_core(in_proj(x))). x, o and y have row stride ld
// (n_samples·4 rows); qkv has ld_qkv. x may not alias o; y may alias x only with accumulate.
void multihead_attention_forward(const MultiheadAttention& m, const float* x, int ld, int n_samples, float* qkv,
                                 int ld_qkv, float* o, float* y, Epilogue epilogue, float* a_avg) noexcept;

}  // namespace curbside
