// LayerNorm over one row (MODEL.md: eps = 1e-5, weight and bias), two-pass mean/variance in
// float, vectorised through Eigen::Map.
//   layer_norm(x, n, weight, bias, y);   // y may alias x
// Thread safety: pure function.
#pragma once

namespace curbside {

inline constexpr float kLayerNormEps = 1e-5f;

void layer_norm(const float* x, int n, const float* weight, const float* bias, float* y) noexcept;

}  // namespace curbside
