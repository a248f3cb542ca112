// The highway encoder of one stream (MODEL.md §2):
//   h = g ⊙ T(x) + (1 - g) ⊙ P(x) + e,  T = t2(GELU(LN(t1 x))), P = p x, g = sigmoid(g x).
// t1, p and g read the same x, so they are packed as ONE linear of width 3d (rows t1, p, g).
//   highway_encoder_forward(enc, x, ldx, rows, tpg, ld_tpg, t, ld_t, h, ld_h);
// Thread safety: weights immutable; the forward writes only the buffers it is given.
#pragma once

#include "curbside/model/packed_linear.hpp"

namespace curbside {

struct HighwayEncoder {
  int d = 0;
  PackedLinear tpg;             // [enc.<s>.t1; enc.<s>.p; enc.<s>.g] weights [3d,in], biases [3d]
  const float* ln_w = nullptr;  // enc.<s>.ln.weight [d]
  const float* ln_b = nullptr;  // enc.<s>.ln.bias [d]
  PackedLinear t2;              // enc.<s>.t2.weight [d,d], enc.<s>.t2.bias [d]
  const float* emb = nullptr;   // stream_emb row of this stream [d]
};

// x: rows × ldx (scaled stream values). tpg: rows × ld_tpg (>= pad16(3d)), t: rows × ld_t
// scratch. Writes hbar (d floats per row) to h + r*ld_h.
void highway_encoder_forward(const HighwayEncoder& e, const float* x, int ldx, int rows, float* tpg, int ld_tpg,
                             float* t, int ld_t, float* h, int ld_h) noexcept;

}  // namespace curbside
