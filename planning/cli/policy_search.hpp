// Choosing the planner's policy on validation (`curbside-eval-planner --fit-policy`,
// docs/planning.md "Choosing the policy"): the out-of-distribution rule stays YIELD; the
// ambiguous action (YIELD, CAUTION or decided by the rules below), the CROSS threshold on p_cal
// and the three CAUTION rules are searched over a fixed grid for the objective: the highest
// recall whose false-yield rate is at most the target, then, among those, the most CAUTION on
// label-1 frames whose false-caution rate is within the budget, then the fewest rules.
// policy_variants() gives the chosen policy with each rule toggled, to measure what it buys.
//   auto fit = fit_policy(val_timelines, val_answers, {0.10, 0.15, 30}, n_rules);  // Result<FittedPolicy>
//   for (const PolicyVariant& v : policy_variants(fit->thresholds)) ... policy_decisions(ans, v.thresholds, {}, v.ood)
// Thread safety: pure functions.
#pragma once

#include <string>
#include <vector>

#include "curbside/clients/planner_policy.hpp"
#include "curbside/planning/cli/curbside_policy_decisions.hpp"
#include "curbside/planning/decision_tally.hpp"

namespace curbside::planning {

struct PolicyObjective {
  double target_false_yield = 0.10;    // at most this YIELD rate while the label is 0
  double false_caution_budget = 0.15;  // at most this CAUTION rate while the label is 0
  double fps = 30;
};

struct FittedPolicy {
  client::PolicyThresholds thresholds;  // stale_ms: PolicyThresholds{}'s (not measurable offline)
  PlanningMeasures validation;          // over every pedestrian of the timelines it was chosen on
  bool target_reached = false;          // false: no CROSS threshold meets the target (cross_p_cal = 1)
  bool budget_met = false;              // false: even with no CAUTION rule the budget is exceeded
  int evaluated = 0;                    // policies scored
};

// invalid_argument when the answers do not match the timelines or no answer is ok.
[[nodiscard]] Result<FittedPolicy> fit_policy(const PedestrianTimelines& val, const InferAnswers& answers,
                                              const PolicyObjective& objective, int n_rules);

struct PolicyVariant {
  std::string name;  // "without the out-of-distribution rule", ...
  std::string rule;  // which rule it toggles: "abstained", "ambiguous", "crossing", "uncertain", "anomalous (KL)", ...
  client::PolicyThresholds thresholds;
  OodRule ood = OodRule::yield;
};
// The fitted policy with one rule changed at a time: out-of-distribution abstentions decided as
// if not abstained; the ambiguous action as each of the other two; the uncertain, KL and D² rules
// off (or, when the fit left one off, on at the built-in value); CROSS at the service's decision
// (then an ambiguous row decided by the rules is never crossing: the service did not decide it).
[[nodiscard]] std::vector<PolicyVariant> policy_variants(const client::PolicyThresholds& fitted);

}  // namespace curbside::planning
