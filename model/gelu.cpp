#include "curbside/model/gelu.hpp"

#include <Eigen/Core>
#include <unsupported/Eigen/SpecialFunctions>

namespace curbside {

void gelu_inplace(float* x, int n) noexcept {
  Eigen::Map<Eigen::ArrayXf> a(x, n);
  a = 0.5f * a * (1.0f + (a * 0.70710678118654752f).erf());
}

void gelu_add(const float* x, const float* add, float* y, int n) noexcept {
  Eigen::Map<const Eigen::ArrayXf> a(x, n);
  Eigen::Map<const Eigen::ArrayXf> c(add, n);
  Eigen::Map<Eigen::ArrayXf> out(y, n);
  out = 0.5f * a * (1.0f + (a * 0.70710678118654752f).erf()) + c;
}

}  // namespace curbside
