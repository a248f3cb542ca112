#include "curbside/planning/operating_point.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace curbside::planning {
namespace {

// Ten one-frame segments: label 0 for the first six, 1 for the last four.
PedestrianTimelines ten_pedestrians() {
  std::vector<data::SampleKey> keys;
  std::vector<int> label;
  for (int k = 0; k < 10; ++k) {
    keys.push_back({"v" + std::to_string(k), "track_1", 16});
    label.push_back(k >= 6 ? 1 : 0);
  }
  const std::vector<int> zeros(10, 0);
  return PedestrianTimelines::from_keys(keys, label, zeros, zeros).value();
}

const std::vector<double> kScore = {0.1, 0.2, 0.3, 0.4, 0.5, 0.9, 0.6, 0.7, 0.8, 0.95};

TEST(ThresholdDecisions, YieldsAtOrAboveTheThresholdAndOnNoScore) {
  const auto d = threshold_decisions({0.2, 0.5, std::nan("")}, 0.5, 7, 8);
  EXPECT_EQ(d[0].action, PlanAction::go);
  EXPECT_EQ(d[0].rule, 8);
  EXPECT_EQ(d[1].action, PlanAction::yield);
  EXPECT_EQ(d[1].rule, 7);
  EXPECT_EQ(d[2].action, PlanAction::yield);
}

TEST(CandidateThresholds, AreTheDistinctFiniteScoresThenInfinity) {
  const auto c = candidate_thresholds({0.3, 0.1, 0.3, std::nan("")});
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0], 0.1);
  EXPECT_EQ(c[1], 0.3);
  EXPECT_TRUE(std::isinf(c[2]));
  const auto q = quantile_thresholds({0.0, 1.0}, 3);  // 0, 0.5, 1, then infinity
  EXPECT_EQ(q, (std::vector<double>{0.0, 0.5, 1.0, std::numeric_limits<double>::infinity()}));
}

TEST(MatchFalseYield, PicksTheSmallestThresholdWithinTheTarget) {
  const auto tl = ten_pedestrians();
  const DecisionsAt at = [](double t) { return threshold_decisions(kScore, t, 1, 0); };
  // Label-0 scores 0.1..0.5 and 0.9: at most 1 of 6 (0.167) is reached from t = 0.5 + ... = 0.6.
  auto m = match_false_yield(tl, at, candidate_thresholds(kScore), 1.0 / 6, kAllCells, 2);
  ASSERT_TRUE(m) << m.status().to_string();
  EXPECT_TRUE(m->reached);
  EXPECT_DOUBLE_EQ(m->threshold, 0.6);
  EXPECT_DOUBLE_EQ(m->false_yield, 1.0 / 6);
  // Zero false yields needs t above 0.9: 0.95 (recall 1 of 4).
  auto z = match_false_yield(tl, at, candidate_thresholds(kScore), 0.0, kAllCells, 2);
  ASSERT_TRUE(z);
  EXPECT_DOUBLE_EQ(z->threshold, 0.95);
}

TEST(MatchFalseYield, SaysSoWhenTheTargetCannotBeReached) {
  const auto tl = ten_pedestrians();
  // A policy that yields for the first label-0 pedestrian whatever the threshold (as an abstention would).
  const DecisionsAt at = [](double t) {
    auto d = threshold_decisions(kScore, t, 1, 0);
    d[0] = {PlanAction::yield, 1};
    return d;
  };
  auto m = match_false_yield(tl, at, candidate_thresholds(kScore), 0.1, kAllCells, 2);
  ASSERT_TRUE(m);
  EXPECT_FALSE(m->reached);
  EXPECT_TRUE(std::isinf(m->threshold));
  EXPECT_DOUBLE_EQ(m->false_yield, 1.0 / 6);
  auto none = match_false_yield(tl, at, {}, 0.1, kAllCells, 2);
  ASSERT_FALSE(none);
  EXPECT_EQ(none.status().code(), ErrorCode::invalid_argument);
}

TEST(TradeOffCurve, FalseYieldAndRecallFallAsTheThresholdRises) {
  const auto tl = ten_pedestrians();
  const DecisionsAt at = [](double t) { return threshold_decisions(kScore, t, 1, 0); };
  auto c = trade_off_curve(tl, at, {0.0, 0.55, 2.0}, kAllCells, 2, 30);
  ASSERT_TRUE(c);
  ASSERT_EQ(c->size(), 3u);
  EXPECT_DOUBLE_EQ((*c)[0].measures.false_yield, 1.0);
  EXPECT_DOUBLE_EQ((*c)[0].measures.recall, 1.0);
  EXPECT_DOUBLE_EQ((*c)[1].measures.false_yield, 1.0 / 6);
  EXPECT_DOUBLE_EQ((*c)[1].measures.recall, 1.0);
  EXPECT_DOUBLE_EQ((*c)[2].measures.recall, 0.0);
}

}  // namespace
}  // namespace curbside::planning
