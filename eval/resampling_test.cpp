#include "curbside/eval/resampling.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "curbside/eval/classification.hpp"

namespace curbside::eval {
namespace {

TEST(JackknifeSe, OfTheMeanIsTheClassicalStandardError) {
  // Leaving x_g out of the mean gives (sum - x_g) / (G - 1); the jackknife SE of those equals
  // s / sqrt(G) with s the (G - 1)-denominator standard deviation.
  const std::vector<double> x = {2.0, 4.0, 4.0, 5.0, 7.0, 9.0};
  double sum = 0;
  for (double v : x) sum += v;
  std::vector<double> loo;
  for (double v : x) loo.push_back((sum - v) / (x.size() - 1.0));
  const double mean = sum / x.size();
  double ss = 0;
  for (double v : x) ss += (v - mean) * (v - mean);
  const double s = std::sqrt(ss / (x.size() - 1.0));
  EXPECT_NEAR(jackknife_se(loo), s / std::sqrt(static_cast<double>(x.size())), 1e-12);
}

TEST(JackknifeSe, ByHand) {
  // t = {1, 3}: mean 2, sum of squares 2, sqrt(1/2 * 2) = 1.
  EXPECT_DOUBLE_EQ(jackknife_se({1.0, 3.0}), 1.0);
  EXPECT_DOUBLE_EQ(jackknife_se({0.5, 0.5, 0.5}), 0.0);
}

TEST(JackknifeSe, UndefinedIsNan) {
  EXPECT_TRUE(std::isnan(jackknife_se({})));
  EXPECT_TRUE(std::isnan(jackknife_se({0.7})));
  EXPECT_TRUE(std::isnan(jackknife_se({0.7, std::nan(""), 0.8})));
}

TEST(AucLeaveOneGroupOut, EqualsTheAucOfTheRest) {
  const std::vector<double> s = {0.9, 0.2, 0.6, 0.4, 0.8, 0.1, 0.7, 0.3};
  const std::vector<int> y = {1, 0, 1, 0, 0, 1, 1, 0};
  const std::vector<int> g = {0, 0, 1, 1, 2, 2, 2, 1};
  ASSERT_EQ(group_count(g), 3);
  const std::vector<double> loo = auc_leave_one_group_out(s, y, g);
  ASSERT_EQ(loo.size(), 3u);
  // Without group 0: s {0.6,0.4,0.8,0.1,0.7,0.3}, y {1,0,0,1,1,0}: positives 0.6, 0.1, 0.7
  // against negatives 0.4, 0.8, 0.3 win 2 + 0 + 2 = 4 of 9 pairs.
  EXPECT_DOUBLE_EQ(loo[0], 4.0 / 9.0);
  for (int k = 0; k < 3; ++k) {
    std::vector<double> rs;
    std::vector<int> ry;
    for (size_t i = 0; i < s.size(); ++i) {
      if (g[i] != k) {
        rs.push_back(s[i]);
        ry.push_back(y[i]);
      }
    }
    EXPECT_DOUBLE_EQ(loo[static_cast<size_t>(k)], auc_roc(rs, ry)) << "group " << k;
  }
}

TEST(AucLeaveOneGroupOut, RestWithOneClassIsNan) {
  // Group 1 holds the only negatives: without it the rest is all positive.
  const std::vector<double> loo = auc_leave_one_group_out({0.9, 0.1, 0.5, 0.7}, {1, 0, 0, 1}, {0, 1, 1, 2});
  EXPECT_TRUE(std::isnan(loo[1]));
  EXPECT_DOUBLE_EQ(loo[0], 1.0);  // 0.7 above 0.1 and 0.5
  EXPECT_DOUBLE_EQ(loo[2], 1.0);  // 0.9 above both
}

}  // namespace
}  // namespace curbside::eval
