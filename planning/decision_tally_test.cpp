#include "curbside/planning/decision_tally.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace curbside::planning {
namespace {

constexpr PlanAction G = PlanAction::go, C = PlanAction::caution, Y = PlanAction::yield;

// One segment of video_0001 with these labels at frames 10, 11, ...
PedestrianTimelines one_segment(const std::vector<int>& labels, bool bystander = false) {
  std::vector<data::SampleKey> keys;
  for (size_t k = 0; k < labels.size(); ++k) keys.push_back({"video_0001", "track_1", static_cast<int>(10 + k)});
  const std::vector<int> roles(labels.size(), bystander ? 1 : 0), family(labels.size(), 0);
  return PedestrianTimelines::from_keys(keys, labels, roles, family).value();
}

std::vector<FrameDecision> acts(const std::vector<PlanAction>& a) {
  std::vector<FrameDecision> d;
  for (PlanAction x : a) d.push_back({x, x == Y ? 1 : 0});
  return d;
}

TEST(DecisionTally, RatesAreTimeWeightedOverLabelFrames) {
  // labels 0 0 0 1 1 1 1 0; actions G C Y G Y Y Y G
  const auto tl = one_segment({0, 0, 0, 1, 1, 1, 1, 0});
  auto t = TallyTable::tally(tl, acts({G, C, Y, G, Y, Y, Y, G}), 2);
  ASSERT_TRUE(t) << t.status().to_string();
  const PlanningMeasures m = measures(t->sum(kAllCells), 30);
  EXPECT_EQ(m.frames, 8);
  EXPECT_DOUBLE_EQ(m.recall, 3.0 / 4);         // YIELD at 3 of the 4 label-1 frames
  EXPECT_DOUBLE_EQ(m.false_yield, 1.0 / 4);    // YIELD at 1 of the 4 label-0 frames
  EXPECT_DOUBLE_EQ(m.false_caution, 1.0 / 4);  // CAUTION at 1 of them
  EXPECT_DOUBLE_EQ(m.caution_label1, 0.0);     // the label-1 frame not yielded is GO
  EXPECT_EQ(m.onsets, 1);
  EXPECT_DOUBLE_EQ(m.mean_delay_s, 1.0 / 30);  // onset at frame 13, first YIELD at 14
  auto c = TallyTable::tally(tl, acts({G, C, Y, C, Y, Y, Y, G}), 2);
  ASSERT_TRUE(c);
  EXPECT_DOUBLE_EQ(measures(c->sum(kAllCells), 30).caution_label1, 1.0 / 4);
  EXPECT_DOUBLE_EQ(m.miss_rate, 0.0);
  EXPECT_DOUBLE_EQ(m.rule_share[1], 4.0 / 8);
}

TEST(DecisionTally, AYieldAtTheOnsetFrameIsNoDelayAndAnUnansweredRunIsAMiss) {
  // Two onsets: at frame 11 (YIELD at once) and at frame 14 (no YIELD before the label drops).
  const auto tl = one_segment({0, 1, 1, 0, 1, 1, 0, 0});
  auto t = TallyTable::tally(tl, acts({Y, Y, G, G, G, G, Y, G}), 2);
  ASSERT_TRUE(t);
  const PlanningMeasures m = measures(t->sum(kAllCells), 30);
  EXPECT_EQ(m.onsets, 2);
  EXPECT_DOUBLE_EQ(m.miss_rate, 0.5);
  EXPECT_DOUBLE_EQ(m.mean_delay_s, 0.0);  // over the detected onset only
}

TEST(DecisionTally, ASegmentThatStartsAtLabel1HasNoOnsetAndAGapEndsARun) {
  // The PSI label is 1 before annotation starts: no change 0 -> 1 there. A gap (frame 12 -> 20)
  // ends a run: the YIELD after it does not answer the onset before it.
  std::vector<data::SampleKey> keys = {{"v", "t", 10}, {"v", "t", 11}, {"v", "t", 12}, {"v", "t", 20}, {"v", "t", 21}};
  auto tl = PedestrianTimelines::from_keys(keys, {1, 0, 1, 1, 1}, {0, 0, 0, 0, 0}, {0, 0, 0, 0, 0});
  ASSERT_TRUE(tl);
  auto t = TallyTable::tally(*tl, acts({G, G, G, Y, Y}), 2);
  ASSERT_TRUE(t);
  const PlanningMeasures m = measures(t->sum(kAllCells), 30);
  EXPECT_EQ(m.onsets, 1);  // 11 -> 12 only
  EXPECT_DOUBLE_EQ(m.miss_rate, 1.0);
  EXPECT_TRUE(std::isnan(m.mean_delay_s));
}

TEST(DecisionTally, CellsAndVideoWeightsSumTallies) {
  // Video A: an ego-relevant segment; video B: a bystander's.
  std::vector<data::SampleKey> keys = {{"A", "t1", 1}, {"A", "t1", 2}, {"B", "t2", 1}, {"B", "t2", 2}};
  auto tl = PedestrianTimelines::from_keys(keys, {0, 1, 0, 1}, {0, 0, 1, 1}, {0, 0, 0, 0});
  ASSERT_TRUE(tl);
  auto t = TallyTable::tally(*tl, acts({G, Y, Y, G}), 2);
  ASSERT_TRUE(t);
  EXPECT_EQ(t->videos(), 2);
  const CellMask ego = {true, false, false, false}, by = {false, true, false, false};
  EXPECT_DOUBLE_EQ(measures(t->sum(ego), 30).recall, 1.0);
  EXPECT_DOUBLE_EQ(measures(t->sum(by), 30).recall, 0.0);
  EXPECT_DOUBLE_EQ(measures(t->sum(by), 30).false_yield, 1.0);
  // Video A drawn twice, B once: recall (2 * 1 + 0) / 3.
  EXPECT_DOUBLE_EQ(measures(t->sum(kAllCells, {2.0, 1.0}), 30).recall, 2.0 / 3);
  EXPECT_DOUBLE_EQ(measures(t->sum(kAllCells, {0.0, 1.0}), 30).onsets, 1);
  EXPECT_TRUE(std::isnan(measures(t->sum({false, false, true, false}), 30).recall));  // no frames
}

TEST(DecisionTally, RefusesDecisionsThatDoNotFitNamingTheField) {
  const auto tl = one_segment({0, 1});
  auto wrong_size = TallyTable::tally(tl, acts({G}), 2);
  ASSERT_FALSE(wrong_size);
  EXPECT_EQ(wrong_size.status().message(), "decisions: 1 for 2 windows");
  auto bad_rule = TallyTable::tally(tl, {{G, 0}, {Y, 5}}, 2);
  ASSERT_FALSE(bad_rule);
  EXPECT_EQ(bad_rule.status().code(), ErrorCode::invalid_argument);
  EXPECT_EQ(bad_rule.status().message(), "decisions[1].rule: 5 is not in [0, 2)");
}

}  // namespace
}  // namespace curbside::planning
