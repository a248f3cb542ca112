#include "curbside/clients/planner_policy.hpp"

#include <gtest/gtest.h>

#include "curbside/clients/frame_dedup.hpp"

namespace curbside::client {
namespace {

msg::PedestrianIntent ped(msg::Decision d, float p_cal, float kl_score = 0.5f, float d2_class = 0.0f) {
  msg::PedestrianIntent p;
  p.decision(d);
  p.p_cal(p_cal);
  p.kl_score(kl_score);
  p.d2_class(d2_class);
  return p;
}

PolicyThresholds thresholds() {
  PolicyThresholds th;  // caution_p_cal 0.25, caution_kl_score 0.75, caution_d2_fraction 0.8
  th.abstain_threshold = 10.0f;
  return th;
}

TEST(PlannerPolicy, FollowsTheDocumentedTableInOrder) {
  const PolicyThresholds th = thresholds();
  struct Case {
    msg::PedestrianIntent p;
    Action a;
    Rule r;
  };
  const Case cases[] = {
      {ped(msg::DECISION_CROSS, 0.9f), Action::yield, Rule::crossing},
      {ped(msg::DECISION_CROSS, 0.51f, 0.99f, 9.9f), Action::yield, Rule::crossing},  // crossing wins over anomaly
      {ped(msg::DECISION_ABSTAIN, 0.05f), Action::yield, Rule::abstained},
      {ped(msg::DECISION_NO_CROSS, 0.25f), Action::caution, Rule::uncertain},  // boundary: >= caution_p_cal
      {ped(msg::DECISION_NO_CROSS, 0.2499f), Action::go, Rule::clear},
      {ped(msg::DECISION_NO_CROSS, 0.1f, 0.75f), Action::caution, Rule::anomalous},  // kl_score boundary
      {ped(msg::DECISION_NO_CROSS, 0.1f, 0.7499f), Action::go, Rule::clear},
      {ped(msg::DECISION_NO_CROSS, 0.1f, 0.5f, 8.0f), Action::caution, Rule::anomalous},  // 0.8 x 10
      {ped(msg::DECISION_NO_CROSS, 0.1f, 0.5f, 7.99f), Action::go, Rule::clear},
  };
  for (size_t i = 0; i < std::size(cases); ++i) {
    const PedestrianVerdict v = decide_pedestrian(cases[i].p, th);
    EXPECT_EQ(v.action, cases[i].a) << "case " << i;
    EXPECT_EQ(v.rule, cases[i].r) << "case " << i;
  }
}

TEST(PlannerPolicy, D2RuleIsOffWithoutAnAbstainThreshold) {
  PolicyThresholds th;
  th.abstain_threshold = 0.0f;
  EXPECT_EQ(decide_pedestrian(ped(msg::DECISION_NO_CROSS, 0.1f, 0.5f, 1e6f), th).action, Action::go);
}

TEST(PlannerPolicy, VehicleTakesTheMostCautiousPedestrianAndYieldsOnBadStatus) {
  const PolicyThresholds th = thresholds();
  msg::IntentFrame f;
  f.status(msg::STATUS_OK);
  EXPECT_EQ(vehicle_action(f, th).rule, Rule::no_pedestrians);
  f.pedestrians() = {ped(msg::DECISION_NO_CROSS, 0.1f), ped(msg::DECISION_NO_CROSS, 0.3f),
                     ped(msg::DECISION_NO_CROSS, 0.05f)};
  EXPECT_EQ(vehicle_action(f, th).action, Action::caution);
  f.pedestrians().push_back(ped(msg::DECISION_ABSTAIN, 0.1f));
  EXPECT_EQ(vehicle_action(f, th).rule, Rule::abstained);
  f.status(msg::STATUS_EXPIRED);
  EXPECT_EQ(vehicle_action(f, th).action, Action::yield);
  EXPECT_EQ(vehicle_action(f, th).rule, Rule::frame_status);
}

TEST(PlannerPolicy, FallbacksInPriorityOrder) {
  const PolicyThresholds th = thresholds();  // stale_ms 300
  ServiceView s{true, true, msg::STATE_READY};
  EXPECT_EQ(fallback_rule(s, 0, th), Rule::clear);
  EXPECT_EQ(fallback_rule(s, 300, th), Rule::clear);
  EXPECT_EQ(fallback_rule(s, 301, th), Rule::stale);
  EXPECT_EQ(fallback_rule(s, -1, th), Rule::stale);
  for (auto st : {msg::STATE_DEGRADED, msg::STATE_DRAINING, msg::STATE_STOPPED}) {
    EXPECT_EQ(fallback_rule({true, true, st}, 0, th), Rule::service_state);
  }
  EXPECT_EQ(fallback_rule({true, false, msg::STATE_READY}, 0, th), Rule::service_state);
  EXPECT_EQ(fallback_rule({false, true, msg::STATE_READY}, 0, th), Rule::service_down);  // liveliness first
  EXPECT_TRUE(is_fallback(Rule::service_down));
  EXPECT_FALSE(is_fallback(Rule::anomalous));
  EXPECT_STREQ(to_string(Action::caution), "CAUTION");
}

TEST(FrameDedup, AcceptsEachNewerFrameOncePerVehicle) {
  FrameDedup d;
  EXPECT_TRUE(d.accept(1, 5));
  EXPECT_FALSE(d.accept(1, 5));  // duplicate
  EXPECT_FALSE(d.accept(1, 4));  // older, late
  EXPECT_TRUE(d.accept(2, 0));   // another vehicle is independent
  EXPECT_TRUE(d.accept(1, 6));
  EXPECT_EQ(d.rejected(), 2u);
  EXPECT_EQ(d.vehicles(), 2u);
}

}  // namespace
}  // namespace curbside::client
