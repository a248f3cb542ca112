#include "curbside/eval/group_bootstrap.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace curbside::eval {
namespace {

TEST(GroupBootstrapWeights, EachReplicateDrawsAsManyGroupsAsThereAre) {
  const auto w = group_bootstrap_weights(7, 50, 3);
  ASSERT_EQ(w.size(), 50u);
  for (const auto& row : w) {
    ASSERT_EQ(row.size(), 7u);
    double sum = 0;
    for (double v : row) {
      EXPECT_GE(v, 0.0);
      EXPECT_EQ(v, std::floor(v));
      sum += v;
    }
    EXPECT_EQ(sum, 7.0);
  }
}

TEST(GroupBootstrapWeights, DrawsTheVideosOfTheBaselinesBootstrap) {
  // baselines/video_bootstrap.cpp draws engine() % G, G times per replicate, from one engine.
  std::mt19937_64 engine(11);
  const auto w = group_bootstrap_weights(5, 3, 11);
  for (int r = 0; r < 3; ++r) {
    std::vector<double> expected(5, 0.0);
    for (int k = 0; k < 5; ++k) expected[engine() % 5] += 1.0;
    EXPECT_EQ(w[r], expected) << "replicate " << r;
  }
}

TEST(GroupBootstrapWeights, SameSeedSameDrawsAndNothingForNoGroups) {
  EXPECT_EQ(group_bootstrap_weights(9, 20, 4), group_bootstrap_weights(9, 20, 4));
  EXPECT_NE(group_bootstrap_weights(9, 20, 4), group_bootstrap_weights(9, 20, 5));
  EXPECT_TRUE(group_bootstrap_weights(0, 20, 1).empty());
  EXPECT_TRUE(group_bootstrap_weights(3, 0, 1).empty());
}

TEST(PercentileInterval, IsTheCentralQuantilePairOfTheFiniteValues) {
  // 0..100: numpy-linear quantiles 2.5 and 97.5; NaN and inf entries are left out.
  std::vector<double> v;
  for (int k = 0; k <= 100; ++k) v.push_back(k);
  v.push_back(std::numeric_limits<double>::quiet_NaN());
  v.push_back(std::numeric_limits<double>::infinity());
  const Interval ci = percentile_interval(v, 0.95);
  EXPECT_NEAR(ci.lo, 2.5, 1e-12);
  EXPECT_NEAR(ci.hi, 97.5, 1e-12);
  const Interval none = percentile_interval({std::numeric_limits<double>::quiet_NaN()}, 0.95);
  EXPECT_TRUE(std::isnan(none.lo));
  EXPECT_TRUE(std::isnan(none.hi));
}

}  // namespace
}  // namespace curbside::eval
