#include "curbside/model/classification_head.hpp"

#include "curbside/model/gelu.hpp"
#include "curbside/model/layer_norm.hpp"

namespace curbside {

void classification_head_forward(const ClassificationHead& h, float* z0_pre, int ld0, int rows, const HeadScratch& s,
                                 float* logits) noexcept {
  const int d = h.d;
  for (int r = 0; r < rows; ++r) {
    float* z = z0_pre + static_cast<std::ptrdiff_t>(r) * ld0;
    layer_norm(z, 3 * d, h.ln0_w, h.ln0_b, z);
    gelu_inplace(z, 3 * d);
  }
  const float* in = z0_pre;
  int ld_in = ld0;
  const int width[3] = {2 * d, d, d / 2};
  for (int k = 0; k < 3; ++k) {
    linear_forward(h.rq[k], in, ld_in, rows, s.h[k], s.ld_h[k], Epilogue::store);
    const int w = width[k];
    for (int r = 0; r < rows; ++r) {
      float* row = s.h[k] + static_cast<std::ptrdiff_t>(r) * s.ld_h[k];
      layer_norm(row, w, h.ln_w[k], h.ln_b[k], row);
      gelu_add(row, row + w, row, w);  // z_k = GELU(LN(r)) + q
    }
    in = s.h[k];
    ld_in = s.ld_h[k];
  }
  linear_forward(h.c1, in, ld_in, rows, s.c1, s.ld_c1, Epilogue::store);
  for (int r = 0; r < rows; ++r) gelu_inplace(s.c1 + static_cast<std::ptrdiff_t>(r) * s.ld_c1, h.c1.out);
  linear_forward(h.c2, s.c1, s.ld_c1, rows, s.c2, s.ld_c2, Epilogue::store);
  for (int r = 0; r < rows; ++r) logits[r] = s.c2[static_cast<std::ptrdiff_t>(r) * s.ld_c2];
}

}  // namespace curbside
