// GELU, exact erf form: gelu(x) = 0.5 x (1 + erf(x / sqrt 2)), vectorised over a float span.
// erf comes from Eigen's SpecialFunctions packet math (a 13/8 rational interpolant, a couple of
// ulp on [-4, 4], ±1 outside); gelu_test checks |error| <= 1e-6 · max(1, |x|) against std::erf.
//   gelu_inplace(row, n);
// Thread safety: pure functions.
#pragma once

namespace curbside {

void gelu_inplace(float* x, int n) noexcept;
// y = gelu(x) + add  (the head's residual branches); y may alias x.
void gelu_add(const float* x, const float* add, float* y, int n) noexcept;

}  // namespace curbside
