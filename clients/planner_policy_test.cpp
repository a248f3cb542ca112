#include "curbside/clients/planner_policy.hpp"

#include <gtest/gtest.h>

#include "curbside/clients/frame_dedup.hpp"

namespace curbside::client {
namespace {

msg::PedestrianIntent ped(msg::Decision d, float p_cal, float kl_percentile = 0.5f, float d2_class_percentile = 0.5f,
                          msg::DecisionReason reason = msg::REASON_CONFIDENT) {
  msg::PedestrianIntent p;
  p.decision(d);
  p.reason(d == msg::DECISION_ABSTAIN && reason == msg::REASON_CONFIDENT ? msg::REASON_OUT_OF_DISTRIBUTION : reason);
  p.p_cal(p_cal);
  p.kl_percentile(kl_percentile);
  p.d2_class_percentile(d2_class_percentile);
  return p;
}

PolicyThresholds thresholds() {
  return PolicyThresholds();  // caution_p_cal 0.25, caution_kl_percentile 0.99, caution_d2_class_percentile 0.8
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
      {ped(msg::DECISION_CROSS, 0.51f, 0.999f, 0.99f), Action::yield, Rule::crossing},  // crossing wins over anomaly
      {ped(msg::DECISION_ABSTAIN, 0.05f), Action::yield, Rule::abstained},
      {ped(msg::DECISION_ABSTAIN, 0.05f, 0.5f, 0.5f, msg::REASON_OUT_OF_DISTRIBUTION), Action::yield, Rule::abstained},
      {ped(msg::DECISION_ABSTAIN, 0.45f, 0.5f, 0.5f, msg::REASON_AMBIGUOUS), Action::yield, Rule::ambiguous},
      {ped(msg::DECISION_NO_CROSS, 0.25f), Action::caution, Rule::uncertain},  // boundary: >= caution_p_cal
      {ped(msg::DECISION_NO_CROSS, 0.2499f), Action::go, Rule::clear},
      {ped(msg::DECISION_NO_CROSS, 0.1f, 0.99f), Action::caution, Rule::anomalous},  // kl_percentile boundary
      {ped(msg::DECISION_NO_CROSS, 0.1f, 0.9899f), Action::go, Rule::clear},
      {ped(msg::DECISION_NO_CROSS, 0.1f, 0.5f, 0.8f), Action::caution,
       Rule::anomalous},  // d2_class_percentile boundary
      {ped(msg::DECISION_NO_CROSS, 0.1f, 0.5f, 0.7999f), Action::go, Rule::clear},
  };
  for (size_t i = 0; i < std::size(cases); ++i) {
    const PedestrianVerdict v = decide_pedestrian(cases[i].p, th);
    EXPECT_EQ(v.action, cases[i].a) << "case " << i;
    EXPECT_EQ(v.rule, cases[i].r) << "case " << i;
  }
}

TEST(PlannerPolicy, APercentileRuleAboveOneIsOff) {
  PolicyThresholds th;
  th.caution_kl_percentile = 1.01f;
  th.caution_d2_class_percentile = 1.01f;
  EXPECT_EQ(decide_pedestrian(ped(msg::DECISION_NO_CROSS, 0.1f, 1.0f, 1.0f), th).action, Action::go);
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
  EXPECT_STREQ(to_string(Rule::ambiguous), "ambiguous");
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
