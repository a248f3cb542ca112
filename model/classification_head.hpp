// The classification head (MODEL.md §5): z0 = GELU(LN0(l0 z)); three residual blocks
// z_{k} = GELU(LN_k(r_k z_{k-1})) + q_k z_{k-1}; zc = GELU(c1 z3); logit = c2 zc.
// Each block's r_k and q_k read the same input, so they are packed as one linear [r_k; q_k].
// l0 itself is packed together with the uncertainty head's mu/lv (model.hpp, `z_proj`): the
// head starts from that product's first 3d columns.
//   classification_head_forward(head, z0, ld0, rows, scratch, logits);
// Thread safety: weights immutable; the forward writes only the buffers it is given.
#pragma once

#include "curbside/model/packed_linear.hpp"

namespace curbside {

struct ClassificationHead {
  int d = 0;
  const float* ln0_w = nullptr;  // head.ln0.weight [3d]
  const float* ln0_b = nullptr;  // head.ln0.bias [3d]
  PackedLinear rq[3];            // [head.r<k>; head.q<k>] weights, bias [head.r<k>.bias; 0], k = 1..3
  const float* ln_w[3] = {};     // head.ln<k>.weight, k = 1..3: [2d], [d], [d/2]
  const float* ln_b[3] = {};     // head.ln<k>.bias
  PackedLinear c1;               // head.c1.weight [d/4,d/2], .bias [d/4]
  PackedLinear c2;               // head.c2.weight [1,d/4], .bias [1]
};

struct HeadScratch {
  float* h[3] = {};  // rows × ld_h[k]: the [r_k | q_k] products, then z_k in place
  int ld_h[3] = {};
  float* c1 = nullptr;  // rows × ld_c1
  int ld_c1 = 0;
  float* c2 = nullptr;  // rows × ld_c2
  int ld_c2 = 0;
};

// z0_pre: rows × ld0, columns [0,3d) hold l0 z (updated in place to z0). logits: rows floats.
void classification_head_forward(const ClassificationHead& h, float* z0_pre, int ld0, int rows, const HeadScratch& s,
                                 float* logits) noexcept;

}  // namespace curbside
