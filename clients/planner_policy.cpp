#include "curbside/clients/planner_policy.hpp"

namespace curbside::client {

const char* to_string(Action a) noexcept {
  switch (a) {
    case Action::go:
      return "GO";
    case Action::caution:
      return "CAUTION";
    case Action::yield:
      return "YIELD";
  }
  return "?";
}

const char* to_string(Rule r) noexcept {
  switch (r) {
    case Rule::crossing:
      return "crossing";
    case Rule::abstained:
      return "abstained";
    case Rule::ambiguous:
      return "ambiguous";
    case Rule::uncertain:
      return "uncertain";
    case Rule::anomalous:
      return "anomalous";
    case Rule::clear:
      return "clear";
    case Rule::frame_status:
      return "frame_status";
    case Rule::stale:
      return "stale";
    case Rule::service_down:
      return "service_down";
    case Rule::service_state:
      return "service_state";
    case Rule::no_pedestrians:
      return "no_pedestrians";
  }
  return "?";
}

bool is_fallback(Rule r) noexcept {
  return r == Rule::frame_status || r == Rule::stale || r == Rule::service_down || r == Rule::service_state;
}

PedestrianVerdict decide_pedestrian(const msg::PedestrianIntent& p, const PolicyThresholds& th) {
  if (p.decision() == msg::DECISION_ABSTAIN) {
    return {Action::yield, p.reason() == msg::REASON_AMBIGUOUS ? Rule::ambiguous : Rule::abstained};
  }
  if (p.decision() == msg::DECISION_CROSS) return {Action::yield, Rule::crossing};
  if (p.p_cal() >= th.caution_p_cal) return {Action::caution, Rule::uncertain};
  if (p.kl_percentile() >= th.caution_kl_percentile) return {Action::caution, Rule::anomalous};
  if (p.d2_class_percentile() >= th.caution_d2_class_percentile) return {Action::caution, Rule::anomalous};
  return {Action::go, Rule::clear};
}

PedestrianVerdict vehicle_action(const msg::IntentFrame& f, const PolicyThresholds& th) {
  if (f.status() != msg::STATUS_OK) return {Action::yield, Rule::frame_status};
  if (f.pedestrians().empty()) return {Action::go, Rule::no_pedestrians};
  PedestrianVerdict worst{Action::go, Rule::clear};
  for (const auto& p : f.pedestrians()) {
    const PedestrianVerdict v = decide_pedestrian(p, th);
    if (static_cast<int>(v.action) > static_cast<int>(worst.action)) worst = v;
  }
  return worst;
}

Rule fallback_rule(const ServiceView& s, int64_t age_ms, const PolicyThresholds& th) {
  if (!s.writer_alive) return Rule::service_down;
  if (!s.status_seen || s.state == msg::STATE_DEGRADED || s.state == msg::STATE_DRAINING ||
      s.state == msg::STATE_STOPPED) {
    return Rule::service_state;
  }
  if (age_ms < 0 || age_ms > th.stale_ms) return Rule::stale;
  return Rule::clear;
}

}  // namespace curbside::client
