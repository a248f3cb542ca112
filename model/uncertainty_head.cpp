#include "curbside/model/uncertainty_head.hpp"

#include <cmath>

namespace curbside {
namespace {

// (x - m)ᵀ P (x - m)
float quadratic_form(const float* x, const float* m, const float* p, int n, float* diff) noexcept {
  for (int i = 0; i < n; ++i) diff[i] = x[i] - m[i];
  float acc = 0.0f;
  for (int i = 0; i < n; ++i) {
    const float* row = p + static_cast<std::ptrdiff_t>(i) * n;
    float s = 0.0f;
    for (int j = 0; j < n; ++j) s += row[j] * diff[j];
    acc += diff[i] * s;
  }
  return acc;
}

}  // namespace

void uncertainty_head_forward(const UncertaintyHead& u, const float* mu, const float* logvar, int ld, int rows,
                              float* diff, float* kl, float* d2, float* d2_cc) noexcept {
  const int n = u.d_z;
  for (int r = 0; r < rows; ++r) {
    const float* m = mu + static_cast<std::ptrdiff_t>(r) * ld;
    const float* lv = logvar + static_cast<std::ptrdiff_t>(r) * ld;
    float s = 0.0f;
    for (int i = 0; i < n; ++i) s += 1.0f + lv[i] - m[i] * m[i] - std::exp(lv[i]);
    kl[r] = -0.5f * s;
    d2[r] = quadratic_form(m, u.mean, u.precision, n, diff);
    const float c0 = quadratic_form(m, u.class_means, u.class_precision, n, diff);
    const float c1 = quadratic_form(m, u.class_means + n, u.class_precision, n, diff);
    d2_cc[r] = c0 < c1 ? c0 : c1;
  }
}

}  // namespace curbside
