#include "curbside/clients/planner_policy.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

namespace curbside::client {
namespace {

constexpr const char* kPolicyFormat = "curbside-planner-policy";
constexpr int kPolicyFormatVersion = 1;

// A CAUTION rule's threshold in the file: a number in [0, 1], or null (off: +infinity here).
Status read_unit_or_off(const nlohmann::json& rules, const std::string& where, const char* name, float& out,
                        bool null_is_nan) {
  const std::string field = where + ": rules." + name;
  if (!rules.contains(name)) return invalid_argument(field + " is missing");
  const nlohmann::json& v = rules.at(name);
  if (v.is_null()) {
    out = null_is_nan ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity();
    return Status::ok_status();
  }
  if (!v.is_number()) return invalid_argument(field + " must be a number in [0, 1] or null");
  const double x = v.get<double>();
  if (!(x >= 0.0 && x <= 1.0)) {
    return invalid_argument(field + ": " + std::to_string(x) + " must be in [0, 1] (null: off)");
  }
  out = static_cast<float>(x);
  return Status::ok_status();
}

// Written with the float's shortest round-trip digits (0.15, not 0.15000000596046448).
nlohmann::json unit_or_null(float v) {
  if (!(std::isfinite(v) && v <= 1.0f)) return nlohmann::json(nullptr);
  char b[32];
  for (int digits = 6; digits <= 9; ++digits) {
    std::snprintf(b, sizeof b, "%.*g", digits, static_cast<double>(v));
    if (std::strtof(b, nullptr) == v) break;
  }
  return nlohmann::json(std::strtod(b, nullptr));
}

}  // namespace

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

const char* to_string(AmbiguousAction a) noexcept {
  switch (a) {
    case AmbiguousAction::yield:
      return "YIELD";
    case AmbiguousAction::caution:
      return "CAUTION";
    case AmbiguousAction::rules:
      return "rules";
  }
  return "?";
}

bool is_fallback(Rule r) noexcept {
  return r == Rule::frame_status || r == Rule::stale || r == Rule::service_down || r == Rule::service_state;
}

PedestrianVerdict decide_pedestrian(const msg::PedestrianIntent& p, const PolicyThresholds& th) {
  if (p.decision() == msg::DECISION_ABSTAIN) {
    if (p.reason() != msg::REASON_AMBIGUOUS) return {Action::yield, Rule::abstained};
    if (th.ambiguous == AmbiguousAction::yield) return {Action::yield, Rule::ambiguous};
    if (th.ambiguous == AmbiguousAction::caution) return {Action::caution, Rule::ambiguous};
    // AmbiguousAction::rules: decided below, like a row that did not abstain.
  }
  const bool crossing = std::isnan(th.cross_p_cal) ? p.decision() == msg::DECISION_CROSS : p.p_cal() >= th.cross_p_cal;
  if (crossing) return {Action::yield, Rule::crossing};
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

Result<PolicyThresholds> parse_policy_json(const std::string& text, const std::string& origin) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    return invalid_argument(origin + ": not JSON: " + e.what());
  }
  if (!j.is_object()) return invalid_argument(origin + ": must be a JSON object");
  if (!j.contains("format") || j["format"] != kPolicyFormat) {
    return invalid_argument(origin + ": format must be \"" + kPolicyFormat + "\"");
  }
  if (!j.contains("format_version") || !j["format_version"].is_number_integer() ||
      j["format_version"].get<int>() != kPolicyFormatVersion) {
    return invalid_argument(origin + ": format_version must be " + std::to_string(kPolicyFormatVersion));
  }
  if (!j.contains("rules") || !j["rules"].is_object()) return invalid_argument(origin + ": rules must be an object");
  if (j.contains("evidence") && !j["evidence"].is_object()) {
    return invalid_argument(origin + ": evidence must be an object");
  }
  for (const auto& [key, value] : j.items()) {
    if (key != "format" && key != "format_version" && key != "rules" && key != "evidence") {
      std::string m = origin;
      m += ": unknown field " + key;
      return invalid_argument(std::move(m));
    }
  }
  const nlohmann::json& r = j["rules"];
  static const char* const kFields[] = {
      "ambiguous", "cross_p_cal", "caution_p_cal", "caution_kl_percentile", "caution_d2_class_percentile", "stale_ms"};
  for (const auto& [key, value] : r.items()) {
    bool known = false;
    for (const char* f : kFields) known = known || key == f;
    if (!known) {
      std::string m = origin;
      m += ": rules." + key;
      m += " is not a policy field";
      return invalid_argument(std::move(m));
    }
  }
  PolicyThresholds th;
  if (!r.contains("ambiguous") || !r["ambiguous"].is_string()) {
    return invalid_argument(origin + ": rules.ambiguous must be \"YIELD\", \"CAUTION\" or \"rules\"");
  }
  const std::string amb = r["ambiguous"].get<std::string>();
  if (amb == "YIELD") {
    th.ambiguous = AmbiguousAction::yield;
  } else if (amb == "CAUTION") {
    th.ambiguous = AmbiguousAction::caution;
  } else if (amb == "rules") {
    th.ambiguous = AmbiguousAction::rules;
  } else {
    return invalid_argument(origin + ": rules.ambiguous: \"" + amb + "\" is not YIELD, CAUTION or rules");
  }
  CURBSIDE_RETURN_IF_ERROR(read_unit_or_off(r, origin, "cross_p_cal", th.cross_p_cal, true));
  CURBSIDE_RETURN_IF_ERROR(read_unit_or_off(r, origin, "caution_p_cal", th.caution_p_cal, false));
  CURBSIDE_RETURN_IF_ERROR(read_unit_or_off(r, origin, "caution_kl_percentile", th.caution_kl_percentile, false));
  CURBSIDE_RETURN_IF_ERROR(
      read_unit_or_off(r, origin, "caution_d2_class_percentile", th.caution_d2_class_percentile, false));
  if (!r.contains("stale_ms") || !r["stale_ms"].is_number_integer() || r["stale_ms"].get<int64_t>() <= 0) {
    return invalid_argument(origin + ": rules.stale_ms must be a positive integer (milliseconds)");
  }
  th.stale_ms = r["stale_ms"].get<int64_t>();
  if (th.ambiguous == AmbiguousAction::rules && std::isnan(th.cross_p_cal)) {
    return invalid_argument(origin +
                            ": rules.cross_p_cal must be a number when rules.ambiguous is \"rules\" "
                            "(an ambiguous row has no CROSS decision of its own)");
  }
  return th;
}

Result<PolicyThresholds> load_policy_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return not_found(path + ": cannot open the policy file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_policy_json(text.str(), path);
}

Result<std::string> policy_file_json(const PolicyThresholds& th, const std::string& evidence_json) {
  nlohmann::json evidence;
  try {
    evidence = nlohmann::json::parse(evidence_json);
  } catch (const nlohmann::json::exception& e) {
    return invalid_argument(std::string("evidence: not JSON: ") + e.what());
  }
  if (!evidence.is_object()) return invalid_argument("evidence must be a JSON object");
  nlohmann::json j;
  j["format"] = kPolicyFormat;
  j["format_version"] = kPolicyFormatVersion;
  j["rules"] = {{"ambiguous", to_string(th.ambiguous)},
                {"cross_p_cal", std::isnan(th.cross_p_cal) ? nlohmann::json(nullptr) : unit_or_null(th.cross_p_cal)},
                {"caution_p_cal", unit_or_null(th.caution_p_cal)},
                {"caution_kl_percentile", unit_or_null(th.caution_kl_percentile)},
                {"caution_d2_class_percentile", unit_or_null(th.caution_d2_class_percentile)},
                {"stale_ms", th.stale_ms}};
  j["evidence"] = std::move(evidence);
  std::string out = j.dump(2);
  out += "\n";
  // The text must read back as the same policy.
  auto back = parse_policy_json(out, "policy");
  if (!back) return back.status();
  return out;
}

Result<ResolvedPolicy> resolve_policy(const std::string& policy_file, const std::string& bundle_dir) {
  ResolvedPolicy r;
  std::string path = policy_file;
  if (path.empty() && !bundle_dir.empty()) {
    const std::filesystem::path in_bundle = std::filesystem::path(bundle_dir) / kPolicyFileName;
    std::error_code ec;
    if (std::filesystem::exists(in_bundle, ec)) path = in_bundle.string();
  }
  if (path.empty()) {
    r.source = "built-in";
    r.built_in = true;
    return r;
  }
  auto th = load_policy_file(path);
  if (!th) return th.status();
  r.thresholds = *th;
  r.source = path;
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);  // it parsed above
  if (!j.is_object() || !j.contains("evidence")) return r;
  const nlohmann::json& ev = j["evidence"];
  if (ev.contains("bundle_weights_sha256") && ev["bundle_weights_sha256"].is_string()) {
    r.fitted_for_weights_sha256 = ev["bundle_weights_sha256"].get<std::string>();
  }
  if (ev.contains("bundle_decision") && ev["bundle_decision"].is_object()) {
    const nlohmann::json& d = ev["bundle_decision"];
    const auto num = [&d](const char* k, float& out) {
      if (d.contains(k) && d[k].is_number()) out = d[k].get<float>();
    };
    num("threshold", r.fitted_for_threshold);
    num("abstain_threshold", r.fitted_for_abstain_threshold);
    num("ambiguity_margin", r.fitted_for_ambiguity_margin);
  }
  return r;
}

}  // namespace curbside::client
