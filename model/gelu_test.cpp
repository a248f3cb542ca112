#include "curbside/model/gelu.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace curbside {
namespace {

TEST(Gelu, MatchesExactErfFormOverADenseRange) {
  // 2M points on [-12, 12] plus the far tails; reference in double with std::erf.
  std::vector<float> x;
  for (int i = 0; i <= 2000000; ++i) x.push_back(-12.0f + 24.0f * static_cast<float>(i) / 2000000.0f);
  for (float v : {-1e4f, -100.0f, -30.0f, 30.0f, 100.0f, 1e4f, 0.0f, -0.0f, 1e-30f}) x.push_back(v);
  std::vector<float> y = x;
  gelu_inplace(y.data(), static_cast<int>(y.size()));
  double worst = 0;
  float worst_x = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double xd = x[i];
    const double ref = 0.5 * xd * (1.0 + std::erf(xd / std::sqrt(2.0)));
    const double err = std::abs(y[i] - ref) / std::max(1.0, std::abs(xd));
    if (err > worst) {
      worst = err;
      worst_x = x[i];
    }
  }
  EXPECT_LE(worst, 1e-6) << "at x = " << worst_x;
}

TEST(Gelu, AddVariantAddsTheResidual) {
  std::vector<float> x{-1.0f, 0.0f, 2.0f}, add{1.0f, 2.0f, 3.0f}, y(3);
  gelu_add(x.data(), add.data(), y.data(), 3);
  EXPECT_NEAR(y[0], 1.0 + 0.5 * -1.0 * (1.0 + std::erf(-1.0 / std::sqrt(2.0))), 1e-6);
  EXPECT_FLOAT_EQ(y[1], 2.0f);
  EXPECT_NEAR(y[2], 3.0 + 0.5 * 2.0 * (1.0 + std::erf(2.0 / std::sqrt(2.0))), 1e-6);
}

}  // namespace
}  // namespace curbside
