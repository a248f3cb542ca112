// The planner's risk-aware policy: one action per pedestrian (GO / CAUTION / YIELD) from the
// service's answer, and the fallbacks that force YIELD when the answer cannot be trusted.
// docs/clients.md has the table; every threshold is a PolicyThresholds field. The anomaly rules
// read the percentile fields (each score's percentile of the bundle's validation windows), so
// their thresholds mean the same for every bundle and need nothing from it.
//   PolicyThresholds th;  th.caution_kl_percentile = 0.99f;
//   PedestrianVerdict v = decide_pedestrian(ped, th);               // from a msg::PedestrianIntent
//   Action worst = vehicle_action(frame, th).action;                // most cautious over pedestrians
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <string>

#include "curbside/idl/curbside.h"

namespace curbside::client {

enum class Action : int { go = 0, caution = 1, yield = 2 };  // ordered: larger = more cautious
[[nodiscard]] const char* to_string(Action a) noexcept;      // "GO", "CAUTION", "YIELD"

// Why the action was taken (the first rule of the table that fired).
enum class Rule : int {
  crossing,   // decision CROSS (p_cal >= the model's threshold)                -> YIELD
  abstained,  // decision ABSTAIN, reason OUT_OF_DISTRIBUTION                    -> YIELD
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
[[nodiscard]] const char* to_string(Rule r) noexcept;  // "crossing", "abstained", ...
[[nodiscard]] bool is_fallback(Rule r) noexcept;       // frame_status, stale, service_down, service_state

struct PolicyThresholds {
  float caution_p_cal = 0.25f;  // NO_CROSS but p_cal at least this: CAUTION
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
