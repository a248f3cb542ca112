// One pre-norm transformer encoder layer over the 4 stream tokens (MODEL.md §3):
//   X = X + MHA(LN1(X));  X = X + ff2(GELU(ff1(LN2(X)))).
//   transformer_layer_forward(layer, x, ld, n_samples, scratch);
// Thread safety: weights immutable; the forward writes only x and the scratch it is given.
#pragma once

#include "curbside/model/multihead_attention.hpp"
#include "curbside/model/packed_linear.hpp"

namespace curbside {

struct TransformerLayer {
  int d = 0;
  const float* ln1_w = nullptr;  // layers.<l>.ln1.weight [d]
  const float* ln1_b = nullptr;  // layers.<l>.ln1.bias [d]
  MultiheadAttention attn;       // layers.<l>.attn.*
  const float* ln2_w = nullptr;  // layers.<l>.ln2.weight [d]
  const float* ln2_b = nullptr;  // layers.<l>.ln2.bias [d]
  PackedLinear ff1;              // layers.<l>.ff1.weight [ff,d], .bias [ff]
  PackedLinear ff2;              // layers.<l>.ff2.weight [d,ff], .bias [d]
};

struct TransformerScratch {
  float* y = nullptr;    // n_samples·4 × ld   (LayerNorm output)
  float* qkv = nullptr;  // n_samples·4 × ld_qkv
  int ld_qkv = 0;
  float* o = nullptr;  // n_samples·4 × ld   (attention heads)
  float* f = nullptr;  // n_samples·4 × ld_f (feed-forward hidden)
  int ld_f = 0;
};

// x: n_samples·4 rows × ld, updated in place.
void transformer_layer_forward(const TransformerLayer& l, float* x, int ld, int n_samples,
                               const TransformerScratch& s) noexcept;

}  // namespace curbside
