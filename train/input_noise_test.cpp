#include "curbside/train/input_noise.hpp"

#include <gtest/gtest.h>

namespace curbside::train {
namespace {

std::array<torch::Tensor, 4> ones_batch(int64_t n) {
  return {torch::ones({n, 2}), torch::ones({n, 2}), torch::ones({n, 3}), torch::ones({n, 1})};
}

TEST(InputNoise, HasTheRequestedStdPerStreamAndLeavesQuietStreamsExact) {
  torch::manual_seed(7);
  auto xb = ones_batch(20000);
  add_input_noise(xb, {0.0, 0.5, 2.0, 0.0});
  EXPECT_TRUE(torch::equal(xb[0], torch::ones({20000, 2})));
  EXPECT_TRUE(torch::equal(xb[3], torch::ones({20000, 1})));
  const auto sd_p = (xb[1] - 1).std(0);
  const auto sd_s = (xb[2] - 1).std(0);
  for (int c = 0; c < 2; ++c) EXPECT_NEAR(sd_p[c].item<float>(), 0.5, 0.02) << c;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(sd_s[c].item<float>(), 2.0, 0.05) << c;
}

TEST(InputNoise, IsDeterministicForTorchsSeedAndDrawsNothingWithoutNoise) {
  torch::manual_seed(3);
  auto a = ones_batch(100);
  add_input_noise(a, {1.0, 1.0, 1.0, 1.0});
  torch::manual_seed(3);
  auto b = ones_batch(100);
  add_input_noise(b, {1.0, 1.0, 1.0, 1.0});
  for (size_t j = 0; j < 4; ++j) EXPECT_TRUE(torch::equal(a[j], b[j])) << j;
  // No noise anywhere: the generator is where it was (a std that rounds to float 0 counts as 0).
  torch::manual_seed(3);
  auto quiet = ones_batch(100);
  add_input_noise(quiet, {0.0, 1e-50, 0.0, 0.0});
  EXPECT_TRUE(torch::equal(quiet[1], torch::ones({100, 2})));
  const torch::Tensor next = torch::randn({4});
  torch::manual_seed(3);
  EXPECT_TRUE(torch::equal(next, torch::randn({4})));
}

}  // namespace
}  // namespace curbside::train
