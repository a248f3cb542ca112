#include "curbside/planning/cli/policy_search.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace curbside::planning {
namespace {

// One ego pedestrian of the normal family: ten label-0 frames, then ten label-1 frames.
PedestrianTimelines timeline() {
  std::vector<data::SampleKey> keys;
  std::vector<int> labels;
  for (int k = 0; k < 20; ++k) {
    keys.push_back({"video_0001", "track_1", 15 + k});
    labels.push_back(k < 10 ? 0 : 1);
  }
  return PedestrianTimelines::from_keys(keys, labels, std::vector<int>(20, 0), std::vector<int>(20, 0)).value();
}

InferAnswer answer(float p_cal, const char* reason = "none") {
  InferAnswer a;
  a.ok = true;
  a.p_cal = p_cal;
  a.crossing = p_cal >= 0.33f;
  a.abstain = std::string(reason) != "none";
  a.reason = reason;
  a.kl_percentile = a.d2_cc_percentile = 0.5f;
  return a;
}

// Label 0: p_cal 0.1 (eight), 0.5 (one) and an out-of-distribution abstention; label 1: 0.8
// (nine) and 0.3 (one).
InferAnswers answers() {
  InferAnswers a;
  for (int k = 0; k < 8; ++k) a.push_back(answer(0.1f));
  a.push_back(answer(0.5f));
  a.push_back(answer(0.1f, "out_of_distribution"));
  for (int k = 0; k < 9; ++k) a.push_back(answer(0.8f));
  a.push_back(answer(0.3f));
  return a;
}

TEST(PolicySearch, MatchesCrossToTheTargetAndSpendsTheCautionBudgetOnCrossingTime) {
  auto fit = fit_policy(timeline(), answers(), {0.10, 0.15, 30}, client::kNumRules);
  ASSERT_TRUE(fit) << fit.status().to_string();
  EXPECT_TRUE(fit->target_reached);
  EXPECT_TRUE(fit->budget_met);
  // The OOD abstention alone uses the 10 % target, so CROSS moves above the label-0 row at 0.5.
  EXPECT_FLOAT_EQ(fit->thresholds.cross_p_cal, 0.8f);
  EXPECT_DOUBLE_EQ(fit->validation.false_yield, 0.1);
  EXPECT_DOUBLE_EQ(fit->validation.recall, 0.9);
  // CAUTION at p_cal in (0.1, 0.3] catches the label-1 row at 0.3 for one false caution (0.1).
  EXPECT_GT(fit->thresholds.caution_p_cal, 0.1f);
  EXPECT_LE(fit->thresholds.caution_p_cal, 0.3f);
  EXPECT_DOUBLE_EQ(fit->validation.caution_label1, 0.1);
  EXPECT_DOUBLE_EQ(fit->validation.false_caution, 0.1);
  // The anomaly rules buy nothing here, so they stay off.
  EXPECT_TRUE(std::isinf(fit->thresholds.caution_kl_percentile));
  EXPECT_TRUE(std::isinf(fit->thresholds.caution_d2_class_percentile));
}

TEST(PolicySearch, AnUnreachableTargetIsSaidAndCrossIsOff) {
  auto fit = fit_policy(timeline(), answers(), {0.05, 0.15, 30}, client::kNumRules);
  ASSERT_TRUE(fit);
  EXPECT_FALSE(fit->target_reached);  // the OOD abstention alone is 10 % of label-0 frames
  EXPECT_FLOAT_EQ(fit->thresholds.cross_p_cal, 1.0f);
}

TEST(PolicySearch, RefusesAnswersThatDoNotMatchTheTimelines) {
  auto fit = fit_policy(timeline(), InferAnswers(3), {0.10, 0.15, 30}, client::kNumRules);
  ASSERT_FALSE(fit);
  EXPECT_EQ(fit.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(fit.status().message().find("3 for 20 validation windows"), std::string::npos);
}

TEST(PolicySearch, EachVariantTogglesOneRule) {
  client::PolicyThresholds th;
  th.ambiguous = client::AmbiguousAction::caution;
  th.cross_p_cal = 0.6f;
  th.caution_kl_percentile = std::numeric_limits<float>::infinity();
  const auto v = policy_variants(th);
  ASSERT_EQ(v.size(), 7u);  // OOD, ambiguous x2, CROSS as served, uncertain, KL, D2
  EXPECT_EQ(v[0].ood, OodRule::falls_through);
  EXPECT_EQ(v[1].thresholds.ambiguous, client::AmbiguousAction::yield);
  EXPECT_EQ(v[2].thresholds.ambiguous, client::AmbiguousAction::rules);
  EXPECT_TRUE(std::isnan(v[3].thresholds.cross_p_cal));
  EXPECT_TRUE(std::isinf(v[4].thresholds.caution_p_cal));  // on -> off
  EXPECT_FLOAT_EQ(v[5].thresholds.caution_kl_percentile,
                  client::PolicyThresholds{}.caution_kl_percentile);  // off -> on
  EXPECT_EQ(v[5].name, "with anomalous (KL) at the built-in value");
  // Without the OOD rule, an out-of-distribution row is decided by p_cal like any other.
  InferAnswers a{answer(0.9f, "out_of_distribution")};
  EXPECT_EQ(policy_decisions(a, v[0].thresholds, std::nullopt, v[0].ood)[0].rule,
            static_cast<int>(client::Rule::crossing));
  EXPECT_EQ(policy_decisions(a, th, std::nullopt)[0].rule, static_cast<int>(client::Rule::abstained));
}

}  // namespace
}  // namespace curbside::planning
