// The uncertainty head (MODEL.md §6) after its linear part: KL of N(mu, exp(logvar)) against
// N(0, I), and the class-agnostic and class-conditional Mahalanobis distances of mu. mu and
// logvar come from the fused `z_proj` product (model.hpp).
//   uncertainty_head_forward(u, mu, logvar, ld, rows, diff, kl, d2, d2_cc);
// Thread safety: weights immutable; the forward writes only the buffers it is given.
#pragma once

namespace curbside {

struct UncertaintyHead {
  int d_z = 0;
  const float* mean = nullptr;             // maha.mean [d_z]
  const float* precision = nullptr;        // maha.precision [d_z,d_z] (Σ⁻¹, row-major)
  const float* class_means = nullptr;      // maha.class_means [2,d_z]
  const float* class_precision = nullptr;  // maha.class_precision [d_z,d_z]
};

// mu, logvar: rows × ld. diff: d_z floats of scratch. Outputs: rows floats each.
void uncertainty_head_forward(const UncertaintyHead& u, const float* mu, const float* logvar, int ld, int rows,
                              float* diff, float* kl, float* d2, float* d2_cc) noexcept;

}  // namespace curbside
