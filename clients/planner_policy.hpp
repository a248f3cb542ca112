// The planner's risk-aware policy: one action per pedestrian (GO / CAUTION / YIELD) from the
// service's answer, and the fallbacks that force YIELD when the answer cannot be trusted.
// docs/clients.md has the table; every threshold is a PolicyThresholds field. The values come
// from a policy file shipped with the bundle (BUNDLE/policy.json, chosen on validation by
// `curbside-eval-planner --fit-policy`, docs/planning.md); PolicyThresholds{} is the built-in
// policy, used only when neither --policy nor the bundle gives one. The anomaly rules read the
// percentile fields (each score's percentile of the bundle's validation windows).
//   auto pol = resolve_policy("", "model/default");                 // Result<ResolvedPolicy>
//   PedestrianVerdict v = decide_pedestrian(ped, pol->thresholds);  // from a msg::PedestrianIntent
//   Action worst = vehicle_action(frame, pol->thresholds).action;   // most cautious over pedestrians
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "curbside/base/status.hpp"

#include "curbside/idl/curbside.h"

namespace curbside::client {

enum class Action : int { go = 0, caution = 1, yield = 2 };  // ordered: larger = more cautious
[[nodiscard]] const char* to_string(Action a) noexcept;      // "GO", "CAUTION", "YIELD"

// Why the action was taken (the first rule of the table that fired).
enum class Rule : int {
  crossing,   // decision CROSS (p_cal >= the model's threshold)                -> YIELD
  abstained,  // decision ABSTAIN, reason OUT_OF_DISTRIBUTION or INSUFFICIENT_HISTORY -> YIELD
  ambiguous,  // decision ABSTAIN, reason AMBIGUOUS (in distribution, low confidence) -> YIELD
  uncertain,  // p_cal >= caution_p_cal                                         -> CAUTION
  anomalous,  // kl_percentile >= caution_kl_percentile or d2_class_percentile >= caution_d2_class_percentile -> CAUTION
  clear,      // none of the above                                              -> GO
  frame_status,    // the frame's status is not OK (EXPIRED, OVERLOADED, INVALID...)  -> YIELD
  stale,           // no fresh answer for this vehicle within stale_ms                -> YIELD
  service_down,    // no alive intent writer (liveliness lost)                        -> YIELD
  service_state,   // the service reports DEGRADED, DRAINING or STOPPED, or no status -> YIELD
  no_pedestrians,  // an OK answer with no pedestrians                                 -> GO
};
inline constexpr int kNumRules = static_cast<int>(Rule::no_pedestrians) + 1;
[[nodiscard]] const char* to_string(Rule r) noexcept;  // "crossing", "abstained", ...
[[nodiscard]] bool is_fallback(Rule r) noexcept;       // frame_status, stale, service_down, service_state

// What an AMBIGUOUS abstention (in distribution, p_cal within the bundle's margin of its
// threshold) becomes: YIELD, CAUTION, or `rules`: the rows below decide it as if it were not
// abstained (CROSS by cross_p_cal, which a policy file must then set).
enum class AmbiguousAction : int { yield = 0, caution = 1, rules = 2 };
[[nodiscard]] const char* to_string(AmbiguousAction a) noexcept;  // "YIELD", "CAUTION", "rules"

struct PolicyThresholds {
  // An OUT_OF_DISTRIBUTION abstention is always YIELD: not a field (docs/planning.md says why).
  AmbiguousAction ambiguous = AmbiguousAction::yield;
  // A decided row is `crossing` (YIELD) when p_cal >= cross_p_cal; NaN: the service's own
  // decision (CROSS, p_cal >= the bundle's threshold).
  float cross_p_cal = std::numeric_limits<float>::quiet_NaN();
  float caution_p_cal = 0.25f;  // not crossing but p_cal at least this: CAUTION (> 1 disables the rule)
  // KL above that of 99 % of the bundle's validation windows: CAUTION (> 1 disables the rule).
  float caution_kl_percentile = 0.99f;
  // d2_class above that of 80 % of the validation windows: CAUTION. The service abstains (out of
  // distribution) above the bundle's target coverage, 0.9 for model/default, so this is the band
  // just below that edge (> 1 disables the rule).
  float caution_d2_class_percentile = 0.8f;
  int64_t stale_ms = 300;  // older answers (by receipt time) no longer count
};

struct PedestrianVerdict {
  Action action = Action::yield;
  Rule rule = Rule::service_state;
};

// The policy file (docs/clients.md, "The policy file"): {"format": "curbside-planner-policy",
// "format_version": 1, "rules": {...every field above; null turns a CAUTION rule off and leaves
// CROSS to the service}, "evidence": {...how it was chosen}}. parse/load return invalid_argument
// naming the file and field (unknown, missing, mistyped or out of range), not_found for no file.
inline constexpr const char* kPolicyFileName = "policy.json";
[[nodiscard]] Result<PolicyThresholds> parse_policy_json(const std::string& text, const std::string& origin);
[[nodiscard]] Result<PolicyThresholds> load_policy_file(const std::string& path);
// The file's text; `evidence_json` must be a JSON object (invalid_argument otherwise).
[[nodiscard]] Result<std::string> policy_file_json(const PolicyThresholds& th, const std::string& evidence_json);

// The policy a planner runs: `policy_file` when not empty; else BUNDLE/policy.json when the
// bundle has one; else the built-in PolicyThresholds{} (built_in = true, source "built-in").
// A file that exists but does not load is an error, never a fallback.
struct ResolvedPolicy {
  PolicyThresholds thresholds;
  std::string source;  // the file read, or "built-in"
  bool built_in = false;
  // What the file's evidence says it was fitted for ("" / NaN when it does not say).
  std::string fitted_for_weights_sha256;                                         // evidence.bundle_weights_sha256
  float fitted_for_threshold = std::numeric_limits<float>::quiet_NaN();          // .bundle_decision.threshold
  float fitted_for_abstain_threshold = std::numeric_limits<float>::quiet_NaN();  // .abstain_threshold
  float fitted_for_ambiguity_margin = std::numeric_limits<float>::quiet_NaN();   // .ambiguity_margin
};
[[nodiscard]] Result<ResolvedPolicy> resolve_policy(const std::string& policy_file, const std::string& bundle_dir);

[[nodiscard]] PedestrianVerdict decide_pedestrian(const msg::PedestrianIntent& p, const PolicyThresholds& th);

// The most cautious verdict over the frame's pedestrians; frame_status/YIELD if the status is not OK.
[[nodiscard]] PedestrianVerdict vehicle_action(const msg::IntentFrame& f, const PolicyThresholds& th);

// What the planner knows about the service when it applies the policy.
struct ServiceView {
  bool writer_alive = false;  // liveliness of the intent writer
  bool status_seen = false;
  msg::ServiceState state = msg::STATE_STARTING;
};
// The fallback rule that overrides every per-pedestrian verdict, or Rule::clear when none applies.
// `age_ms` is the age of the vehicle's newest answer (receipt time), < 0 if none.
[[nodiscard]] Rule fallback_rule(const ServiceView& s, int64_t age_ms, const PolicyThresholds& th);

}  // namespace curbside::client
