// Curbside's planner policy applied offline: reads the per-window answers `curbside-infer` writes
// for a feature dataset (its CSV, ids "split/video/track/frame"), lines them up with a split's
// windows, and passes each through the planner's own decide_pedestrian (clients/planner_policy)
// as the planner would see it in an IntentFrame. A row the engine rejected is what the service
// answers with a status other than OK: the planner's frame_status YIELD. The CROSS decision is
// taken as the policy says (its cross_p_cal, or the bundle's threshold: the `crossing` column,
// as served) or, to trace the policy's trade-off, at any threshold t on p_cal; abstentions
// follow the policy and the CAUTION rules stay as they are.
//   auto a = read_infer_answers("infer.csv", dataset.split("val"));   // Result<InferAnswers>
//   std::vector<planning::FrameDecision> d = policy_decisions(*a, client::PolicyThresholds{}, 0.4);
// Thread safety: immutable values and pure functions.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "curbside/base/status.hpp"
#include "curbside/clients/planner_policy.hpp"
#include "curbside/data/feature_dataset.hpp"
#include "curbside/planning/decision_tally.hpp"

namespace curbside::planning {

struct InferAnswer {
  bool ok = false;  // status column "ok"
  float p_cal = 0, kl_score = 0, d2_cc = 0, kl_percentile = 0, d2_cc_percentile = 0;
  bool crossing = false, abstain = false;
  std::string reason;  // "none", "out_of_distribution", "ambiguous"
};
using InferAnswers = std::vector<InferAnswer>;  // one per window of the split, split row order

// not_found for a missing file or a window of the split with no row; invalid_argument naming the
// file, line and column for a missing column or a cell that is not a number.
[[nodiscard]] Result<InferAnswers> read_infer_answers(const std::string& csv_path, const data::FeatureSplit& split);

// The served IntentFrame entry of one answer, CROSS at p_cal >= threshold (nullopt: the
// bundle's own decision, the `crossing` column).
[[nodiscard]] msg::PedestrianIntent to_intent(const InferAnswer& a, std::optional<double> threshold);

// Rule indices are client::Rule's values (rule_names() gives their names). `threshold`, when
// given, is the policy's cross_p_cal (CROSS at p_cal >= threshold). OodRule::falls_through is
// the policy without its out-of-distribution rule, for measuring what that rule buys: such a row
// is decided like one that did not abstain (the planner itself always YIELDs on it).
enum class OodRule { yield, falls_through };
[[nodiscard]] std::vector<FrameDecision> policy_decisions(const InferAnswers& answers,
                                                          const client::PolicyThresholds& th,
                                                          std::optional<double> threshold,
                                                          OodRule ood = OodRule::yield);
[[nodiscard]] std::vector<std::string> policy_rule_names();  // client::to_string of every Rule, by value

}  // namespace curbside::planning
