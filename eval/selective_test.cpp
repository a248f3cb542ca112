#include "curbside/eval/selective.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace curbside::eval {
namespace {

TEST(Selective, ThresholdMaximisesF1AndBreaksFullTiesTowardHalf) {
  // F1 = 0.8 for every t in (0.1, 0.305]: pred [0,1,1,1]. Closest grid point to 0.5 is 0.30.
  const ThresholdChoice c = search_threshold({0.1, 0.305, 0.6, 0.8}, {0, 1, 0, 1});
  EXPECT_DOUBLE_EQ(c.threshold, 0.30);
  EXPECT_DOUBLE_EQ(c.f1, 0.8);
  EXPECT_NEAR(c.mcc, 2.0 / std::sqrt(12.0), 1e-15);
}

TEST(Selective, ThresholdF1TieGoesToHigherMcc) {
  // Cut after 1 sample: tp1 fp0 fn1 tn4, F1 2/3, MCC 4/sqrt(40).
  // Cut after 4 samples: tp2 fp2 fn0 tn2, F1 2/3, MCC 0.5 (and t = 0.5 would win on closeness).
  const ThresholdChoice c = search_threshold({0.9, 0.8, 0.7, 0.6, 0.2, 0.1}, {1, 0, 0, 1, 0, 0});
  EXPECT_DOUBLE_EQ(c.threshold, 0.81);
  EXPECT_NEAR(c.f1, 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(c.mcc, 4.0 / std::sqrt(40.0), 1e-15);
}

TEST(Selective, QuantileInterpolatesLinearly) {
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.9), 3.7);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.75), 3.25);
  EXPECT_DOUBLE_EQ(quantile({7}, 0.3), 7.0);
}

TEST(Selective, AccuracyAtCoverageKeepsTheMostCertain) {
  const std::vector<double> u = {0.1, 0.5, 0.2, 0.9, 0.3};
  const std::vector<int> ok = {1, 0, 1, 0, 1};
  EXPECT_DOUBLE_EQ(accuracy_at_coverage(u, ok, 1.0), 0.6);
  EXPECT_DOUBLE_EQ(accuracy_at_coverage(u, ok, 0.8), 0.75);
  EXPECT_DOUBLE_EQ(accuracy_at_coverage(u, ok, 0.6), 1.0);
}

TEST(Selective, RiskCoverageCurveCountsErrorsInRankOrder) {
  const auto curve = risk_coverage_curve({0.1, 0.5, 0.2, 0.9, 0.3}, {1, 0, 1, 0, 1});
  ASSERT_EQ(curve.size(), 5u);
  const double risk[] = {0, 0, 0, 0.25, 0.4};
  for (int k = 0; k < 5; ++k) {
    EXPECT_DOUBLE_EQ(curve[k].coverage, (k + 1) / 5.0);
    EXPECT_DOUBLE_EQ(curve[k].risk, risk[k]);
  }
  EXPECT_DOUBLE_EQ(aurc(curve), 0.65 / 5.0);
}

}  // namespace
}  // namespace curbside::eval
