#include "curbside/model/highway_encoder.hpp"

#include <Eigen/Core>

#include "curbside/model/gelu.hpp"
#include "curbside/model/layer_norm.hpp"

namespace curbside {

void highway_encoder_forward(const HighwayEncoder& e, const float* x, int ldx, int rows, float* tpg, int ld_tpg,
                             float* t, int ld_t, float* h, int ld_h) noexcept {
  const int d = e.d;
  linear_forward(e.tpg, x, ldx, rows, tpg, ld_tpg, Epilogue::store);
  for (int r = 0; r < rows; ++r) {
    float* t1 = tpg + static_cast<std::ptrdiff_t>(r) * ld_tpg;
    layer_norm(t1, d, e.ln_w, e.ln_b, t1);
    gelu_inplace(t1, d);
  }
  linear_forward(e.t2, tpg, ld_tpg, rows, t, ld_t, Epilogue::store);
  const Eigen::Map<const Eigen::ArrayXf> emb(e.emb, d);
  for (int r = 0; r < rows; ++r) {
    const float* row = tpg + static_cast<std::ptrdiff_t>(r) * ld_tpg;
    const Eigen::Map<const Eigen::ArrayXf> tr(t + static_cast<std::ptrdiff_t>(r) * ld_t, d);
    const Eigen::Map<const Eigen::ArrayXf> pr(row + d, d);
    const Eigen::Map<const Eigen::ArrayXf> gr(row + 2 * d, d);
    Eigen::Map<Eigen::ArrayXf> out(h + static_cast<std::ptrdiff_t>(r) * ld_h, d);
    // g ⊙ T + (1 - g) ⊙ P = P + g ⊙ (T - P)
    out = pr + (1.0f / (1.0f + (-gr).exp())) * (tr - pr) + emb;
  }
}

}  // namespace curbside
