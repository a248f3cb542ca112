#include "curbside/clients/planner_policy.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "curbside/clients/frame_dedup.hpp"
#include "curbside/model/bundle.hpp"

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

TEST(PlannerPolicy, AnAmbiguousAbstentionFollowsThePolicysChoice) {
  PolicyThresholds th;
  const msg::PedestrianIntent amb = ped(msg::DECISION_ABSTAIN, 0.45f, 0.5f, 0.5f, msg::REASON_AMBIGUOUS);
  th.ambiguous = AmbiguousAction::caution;
  EXPECT_EQ(decide_pedestrian(amb, th).action, Action::caution);
  EXPECT_EQ(decide_pedestrian(amb, th).rule, Rule::ambiguous);
  th.ambiguous = AmbiguousAction::rules;  // decided by cross_p_cal like any other row
  th.cross_p_cal = 0.4f;
  EXPECT_EQ(decide_pedestrian(amb, th).rule, Rule::crossing);
  th.cross_p_cal = 0.5f;
  EXPECT_EQ(decide_pedestrian(amb, th).rule, Rule::uncertain);
  // An out-of-distribution abstention is YIELD whatever the policy says.
  EXPECT_EQ(decide_pedestrian(ped(msg::DECISION_ABSTAIN, 0.01f), th).rule, Rule::abstained);
}

TEST(PlannerPolicy, CrossPCalReplacesTheServicesDecision) {
  PolicyThresholds th;
  th.cross_p_cal = 0.6f;
  EXPECT_EQ(decide_pedestrian(ped(msg::DECISION_CROSS, 0.59f), th).rule, Rule::uncertain);
  EXPECT_EQ(decide_pedestrian(ped(msg::DECISION_NO_CROSS, 0.6f), th).rule, Rule::crossing);
}

// A policy file in a fresh temporary directory (a bundle directory for resolve_policy).
struct PolicyDir {
  std::filesystem::path dir;
  PolicyDir() {
    dir = std::filesystem::temp_directory_path() / ("curbside_policy_test_" + std::to_string(::getpid()) + "_" +
                                                    ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir);
  }
  ~PolicyDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  std::string write(const std::string& text) const {
    std::string path = (dir / kPolicyFileName).string();
    std::ofstream(path) << text;
    return path;
  }
};

constexpr const char* kGoodRules =
    R"("rules": {"ambiguous": "CAUTION", "cross_p_cal": 0.55, "caution_p_cal": 0.2, "caution_kl_percentile": null,
                 "caution_d2_class_percentile": 0.9, "stale_ms": 300})";

std::string policy_text(const std::string& rules) {
  return std::string(R"({"format": "curbside-planner-policy", "format_version": 1, )") + rules +
         R"(, "evidence": {"objective": "test"}})";
}

TEST(PolicyFile, ReadsEveryFieldAndNullTurnsARuleOff) {
  auto th = parse_policy_json(policy_text(kGoodRules), "p.json");
  ASSERT_TRUE(th) << th.status().to_string();
  EXPECT_EQ(th->ambiguous, AmbiguousAction::caution);
  EXPECT_FLOAT_EQ(th->cross_p_cal, 0.55f);
  EXPECT_FLOAT_EQ(th->caution_p_cal, 0.2f);
  EXPECT_TRUE(std::isinf(th->caution_kl_percentile));
  EXPECT_FLOAT_EQ(th->caution_d2_class_percentile, 0.9f);
  EXPECT_EQ(th->stale_ms, 300);
  EXPECT_EQ(decide_pedestrian(ped(msg::DECISION_NO_CROSS, 0.1f, 1.0f, 0.5f), *th).action, Action::go);  // KL off
}

TEST(PolicyFile, WritesWhatItReads) {
  PolicyThresholds th;
  th.ambiguous = AmbiguousAction::rules;
  th.cross_p_cal = 0.61f;
  th.caution_kl_percentile = std::numeric_limits<float>::infinity();
  auto text = policy_file_json(th, R"({"objective": "test"})");
  ASSERT_TRUE(text) << text.status().to_string();
  auto back = parse_policy_json(*text, "back");
  ASSERT_TRUE(back) << back.status().to_string();
  EXPECT_EQ(back->ambiguous, AmbiguousAction::rules);
  EXPECT_FLOAT_EQ(back->cross_p_cal, 0.61f);
  EXPECT_FLOAT_EQ(back->caution_p_cal, th.caution_p_cal);
  EXPECT_TRUE(std::isinf(back->caution_kl_percentile));
  EXPECT_FLOAT_EQ(back->caution_d2_class_percentile, th.caution_d2_class_percentile);
  auto served = policy_file_json(PolicyThresholds{}, "{}");  // CROSS left to the service: null
  ASSERT_TRUE(served);
  EXPECT_NE(served->find("\"cross_p_cal\": null"), std::string::npos) << *served;
  EXPECT_FALSE(policy_file_json(th, "[1]"));
}

TEST(PolicyFile, RejectsACorruptFileNamingTheField) {
  const std::string rules = kGoodRules;
  auto with = [&](const std::string& from, const std::string& to) {
    std::string r = rules;
    r.replace(r.find(from), from.size(), to);
    return policy_text(r);
  };
  const struct {
    std::string text, message;
  } cases[] = {
      {"{not json", "p.json: not JSON"},
      {"[1, 2]", "p.json: must be a JSON object"},
      {R"({"format": "curbside-bundle", "format_version": 1, "rules": {}})", "format must be"},
      {R"({"format": "curbside-planner-policy", "format_version": 2, "rules": {}})", "format_version must be 1"},
      {R"({"format": "curbside-planner-policy", "format_version": 1})", "rules must be an object"},
      {policy_text(kGoodRules) + " ", ""},  // trailing space is fine
      {with(R"("ambiguous": "CAUTION")", R"("ambiguous": "GO")"), "rules.ambiguous: \"GO\" is not"},
      {with(R"("ambiguous": "CAUTION")", R"("ambiguous": 1)"), "rules.ambiguous must be"},
      {with(R"("cross_p_cal": 0.55)", R"("cross_p_cal": 1.5)"), "rules.cross_p_cal: 1.500000 must be in [0, 1]"},
      {with(R"("caution_p_cal": 0.2)", R"("caution_p_cal": "0.2")"), "rules.caution_p_cal must be a number"},
      {with(R"("caution_kl_percentile": null,)", ""), "rules.caution_kl_percentile is missing"},
      {with(R"("stale_ms": 300)", R"("stale_ms": -5)"), "rules.stale_ms must be a positive integer"},
      {with(R"("stale_ms": 300)", R"("stale_ms": 300, "caution_speed": 1)"), "rules.caution_speed is not a policy"},
      {with(R"("ambiguous": "CAUTION", "cross_p_cal": 0.55)", R"("ambiguous": "rules", "cross_p_cal": null)"),
       "rules.cross_p_cal must be a number when rules.ambiguous is \"rules\""},
      {policy_text(kGoodRules).substr(0, policy_text(kGoodRules).size() - 1) + R"(, "extra": 1})",
       "p.json: unknown field extra"},
  };
  for (const auto& c : cases) {
    auto th = parse_policy_json(c.text, "p.json");
    if (c.message.empty()) {
      EXPECT_TRUE(th) << c.text;
      continue;
    }
    ASSERT_FALSE(th) << c.text;
    EXPECT_EQ(th.status().code(), ErrorCode::invalid_argument) << c.text;
    EXPECT_NE(th.status().message().find(c.message), std::string::npos) << th.status().message();
  }
}

TEST(PolicyFile, ABundleWithoutOneGetsTheBuiltInPolicyAndSaysSo) {
  const PolicyDir d;  // a directory without policy.json
  auto r = resolve_policy("", d.dir.string());
  ASSERT_TRUE(r) << r.status().to_string();
  EXPECT_TRUE(r->built_in);
  EXPECT_EQ(r->source, "built-in");
  EXPECT_FLOAT_EQ(r->thresholds.caution_p_cal, PolicyThresholds{}.caution_p_cal);
  auto none = resolve_policy("", "");
  ASSERT_TRUE(none);
  EXPECT_TRUE(none->built_in);
}

TEST(PolicyFile, TheBundlesFileIsReadAndACorruptOneIsAnErrorNotAFallback) {
  const PolicyDir d;
  const std::string path = d.write(policy_text(kGoodRules));
  auto r = resolve_policy("", d.dir.string());
  ASSERT_TRUE(r) << r.status().to_string();
  EXPECT_FALSE(r->built_in);
  EXPECT_EQ(r->source, path);
  EXPECT_EQ(r->thresholds.ambiguous, AmbiguousAction::caution);
  EXPECT_EQ(r->fitted_for_weights_sha256, "");  // its evidence names no bundle
  EXPECT_TRUE(std::isnan(r->fitted_for_ambiguity_margin));
  d.write(R"({"format": "curbside-planner-policy", "format_version": 1, "rules": {"ambiguous": "YIELD"}})");
  auto bad = resolve_policy("", d.dir.string());
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(bad.status().message().find(path + ": rules.cross_p_cal is missing"), std::string::npos)
      << bad.status().message();
  auto missing = resolve_policy((d.dir / "nope.json").string(), d.dir.string());  // --policy wins, and must exist
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.status().code(), ErrorCode::not_found);
  EXPECT_NE(missing.status().message().find("nope.json: cannot open"), std::string::npos);
}

TEST(PolicyFile, TheDefaultBundleShipsOneThatLoads) {
  auto r = resolve_policy("", std::string(CURBSIDE_SOURCE_DIR) + "/model/default");
  ASSERT_TRUE(r) << r.status().to_string();
  EXPECT_FALSE(r->built_in);
  // Fitted for these weights: a retrained bundle needs its policy refitted (docs/planning.md,
  // "Choosing the policy", the --fit-policy command).
  auto bundle = load_bundle(std::string(CURBSIDE_SOURCE_DIR) + "/model/default");
  ASSERT_TRUE(bundle) << bundle.status().to_string();
  EXPECT_EQ(r->fitted_for_weights_sha256, bundle->weights_sha256);
  EXPECT_FLOAT_EQ(r->fitted_for_threshold, bundle->config.calibration.threshold);
  EXPECT_FLOAT_EQ(r->fitted_for_abstain_threshold, bundle->config.calibration.abstain_threshold);
  EXPECT_FLOAT_EQ(r->fitted_for_ambiguity_margin, bundle->config.uncertainty.ambiguity_margin);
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
