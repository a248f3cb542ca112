#include "curbside/model/layer_norm.hpp"

#include <cmath>

#include <Eigen/Core>

namespace curbside {

void layer_norm(const float* x, int n, const float* weight, const float* bias, float* y) noexcept {
  Eigen::Map<const Eigen::ArrayXf> a(x, n);
  const float mean = a.sum() / static_cast<float>(n);
  const float var = (a - mean).square().sum() / static_cast<float>(n);  // biased, as PyTorch
  const float rstd = 1.0f / std::sqrt(var + kLayerNormEps);
  Eigen::Map<Eigen::ArrayXf> out(y, n);
  out = (a - mean) * rstd * Eigen::Map<const Eigen::ArrayXf>(weight, n) + Eigen::Map<const Eigen::ArrayXf>(bias, n);
}

}  // namespace curbside
