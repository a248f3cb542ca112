// curbside-planner: subscribes to curbside/intent and curbside/status and applies the risk-aware
// policy (clients/planner_policy.hpp, docs/clients.md) per pedestrian and per vehicle. Stale
// answers, lost liveliness of the intent writer, or a DEGRADED/DRAINING/STOPPED (or silent)
// service force YIELD. The thresholds come from --policy FILE, else BUNDLE/policy.json, else
// the built-in policy (said loudly on stderr). Live table on a TTY, JSON lines otherwise; a
// summary on exit.
//   curbside-planner --model BUNDLE --duration-s 30
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "curbside/clients/client_participant.hpp"
#include "curbside/clients/frame_dedup.hpp"
#include "curbside/clients/latency_stats.hpp"
#include "curbside/clients/planner_policy.hpp"
#include "curbside/clients/subscription.hpp"
#include "curbside/dds/enum_names.hpp"
#include "curbside/dds/probe_frames.hpp"
#include "curbside/model/bundle.hpp"

namespace {

using namespace curbside;
using namespace curbside::client;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

const char* status_name(msg::StatusCode c) {
  switch (c) {
    case msg::STATUS_OK:
      return "OK";
    case msg::STATUS_INVALID_ARGUMENT:
      return "INVALID_ARGUMENT";
    case msg::STATUS_NOT_FOUND:
      return "NOT_FOUND";
    case msg::STATUS_UNAVAILABLE:
      return "UNAVAILABLE";
    case msg::STATUS_EXPIRED:
      return "EXPIRED";
    case msg::STATUS_INTERNAL:
      return "INTERNAL";
    case msg::STATUS_OVERLOADED:
      return "OVERLOADED";
  }
  return "?";
}
const char* decision_name(msg::Decision d) {
  return d == msg::DECISION_CROSS ? "CROSS" : d == msg::DECISION_NO_CROSS ? "NO_CROSS" : "ABSTAIN";
}
const char* reason_name(msg::DecisionReason r) {
  switch (r) {
    case msg::REASON_CONFIDENT:
      return "CONFIDENT";
    case msg::REASON_AMBIGUOUS:
      return "AMBIGUOUS";
    case msg::REASON_INSUFFICIENT_HISTORY:
      return "INSUFFICIENT_HISTORY";
    default:
      return "OUT_OF_DISTRIBUTION";
  }
}

int64_t steady_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct VehicleState {
  uint64_t frame_seq = 0;
  int64_t received_ms = -1;
  std::string status;
  PedestrianVerdict verdict;
  size_t pedestrians = 0;
  double latency_us = 0;
  Rule fallback = Rule::clear;  // the fallback in force, clear if none
  struct Ped {
    uint32_t track;
    const char* decision;
    float p_cal, kl_percentile, d2_class_percentile;
    PedestrianVerdict v;
  };
  std::vector<Ped> peds;  // of the newest answer (table view)
};

struct Planner {
  PolicyThresholds th;
  std::string policy_source;
  bool json = true;
  int64_t status_stale_ms = 3000;
  std::mutex mu;
  FrameDedup dedup;
  LatencyStats latency_us;
  std::map<uint32_t, VehicleState> vehicles;
  bool status_seen = false;
  msg::ServiceState state = msg::STATE_STARTING;
  int64_t status_received_ms = -1;
  std::string instance;
  uint64_t svc_received = 0, svc_answered = 0, svc_expired = 0, svc_shed = 0;
  uint64_t frames = 0, non_ok = 0, pedestrians = 0, abstentions = 0, fallbacks = 0, fallback_decisions = 0;
  std::map<std::string, uint64_t> actions, rules, fallback_rules;
  int64_t t0_ms = steady_ms();

  ServiceView view(bool alive, int64_t now) const {
    ServiceView v;
    v.writer_alive = alive;
    v.status_seen = status_seen && now - status_received_ms <= status_stale_ms;
    v.state = state;
    return v;
  }

  void on_status(const msg::ServiceStatus& s) {
    std::lock_guard<std::mutex> lock(mu);
    status_seen = true;
    state = s.state();
    status_received_ms = steady_ms();
    instance = s.instance_id();
    svc_received = s.received();
    svc_answered = s.answered();
    svc_expired = s.expired();
    svc_shed = s.shed();
  }

  void on_intent(const msg::IntentFrame& f, bool alive) {
    const uint64_t now_ns = curbside::dds::now_ns();
    std::lock_guard<std::mutex> lock(mu);
    if (!dedup.accept(f.vehicle_id(), f.frame_seq())) return;
    const int64_t now = steady_ms();
    const double lat = now_ns >= f.source_stamp_ns() ? static_cast<double>(now_ns - f.source_stamp_ns()) / 1e3 : 0.0;
    latency_us.add(lat);
    ++frames;
    if (f.status() != msg::STATUS_OK) ++non_ok;
    VehicleState& v = vehicles[f.vehicle_id()];
    v.frame_seq = f.frame_seq();
    v.received_ms = now;
    v.status = status_name(f.status());
    v.pedestrians = f.pedestrians().size();
    v.latency_us = lat;
    v.verdict = vehicle_action(f, th);
    const Rule fb = fallback_rule(view(alive, now), 0, th);
    if (is_fallback(fb)) ++fallback_decisions;
    nlohmann::json peds = nlohmann::json::array();
    v.peds.clear();
    for (const auto& p : f.pedestrians()) {
      const PedestrianVerdict pv = decide_pedestrian(p, th);
      if (!json)
        v.peds.push_back(
            {p.track_id(), decision_name(p.decision()), p.p_cal(), p.kl_percentile(), p.d2_class_percentile(), pv});
      ++pedestrians;
      if (p.decision() == msg::DECISION_ABSTAIN) ++abstentions;
      const Action effective = is_fallback(fb) ? Action::yield : pv.action;
      ++actions[to_string(effective)];
      ++rules[to_string(is_fallback(fb) ? fb : pv.rule)];
      if (json) {
        peds.push_back({{"track", p.track_id()},
                        {"policy", to_string(pv.action)},
                        {"rule", to_string(pv.rule)},
                        {"action", to_string(effective)},
                        {"decision", decision_name(p.decision())},
                        {"p_cal", p.p_cal()},
                        {"reason", reason_name(p.reason())},
                        {"kl_score", p.kl_score()},
                        {"d2_class", p.d2_class()},
                        {"kl_percentile", p.kl_percentile()},
                        {"d2_class_percentile", p.d2_class_percentile()}});
      }
    }
    if (json) {
      nlohmann::json j = {{"type", "decision"},
                          {"vehicle", f.vehicle_id()},
                          {"frame_seq", f.frame_seq()},
                          {"status", v.status},
                          {"latency_us", lat},
                          {"t_ms", now - t0_ms},
                          {"action", to_string(is_fallback(fb) ? Action::yield : v.verdict.action)},
                          {"rule", to_string(is_fallback(fb) ? fb : v.verdict.rule)},
                          {"pedestrians", peds}};
      std::printf("%s\n", j.dump().c_str());
      std::fflush(stdout);
    }
  }

  // Periodic: applies the fallbacks to every known vehicle, reports transitions.
  void tick(bool alive) {
    std::lock_guard<std::mutex> lock(mu);
    const int64_t now = steady_ms();
    for (auto& [id, v] : vehicles) {
      const Rule fb = fallback_rule(view(alive, now), v.received_ms < 0 ? -1 : now - v.received_ms, th);
      if (fb == v.fallback) continue;
      if (is_fallback(fb)) {
        ++fallbacks;
        ++fallback_rules[to_string(fb)];
      }
      if (json) {
        nlohmann::json j = {{"type", is_fallback(fb) ? "fallback" : "recovered"},
                            {"vehicle", id},
                            {"rule", to_string(is_fallback(fb) ? fb : Rule::clear)},
                            {"action", is_fallback(fb) ? "YIELD" : to_string(v.verdict.action)},
                            {"t_ms", now - t0_ms},
                            {"service_alive", alive},
                            {"service_state", status_seen ? curbside::dds::service_state_name(state) : "NONE"}};
        std::printf("%s\n", j.dump().c_str());
        std::fflush(stdout);
      }
      v.fallback = fb;
    }
  }

  void draw(bool alive) {
    std::lock_guard<std::mutex> lock(mu);
    const int64_t now = steady_ms();
    std::printf("\033[H\033[2J");
    std::printf("curbside-planner  service %s (%s)  liveliness %s  frames %llu  p50 %.0f us  p99 %.0f us\n\n",
                instance.empty() ? "-" : instance.c_str(),
                status_seen ? curbside::dds::service_state_name(state) : "NONE", alive ? "alive" : "LOST",
                static_cast<unsigned long long>(frames), latency_us.percentile(0.5), latency_us.percentile(0.99));
    std::printf("%-8s %-10s %-17s %-5s %-8s %-15s %10s\n", "vehicle", "frame", "status", "peds", "ACTION", "rule",
                "latency_us");
    for (const auto& [id, v] : vehicles) {
      const bool fb = is_fallback(v.fallback);
      std::printf("%-8u %-10llu %-17s %-5zu %-8s %-15s %10.0f\n", id, static_cast<unsigned long long>(v.frame_seq),
                  v.status.c_str(), v.pedestrians, fb ? "YIELD" : to_string(v.verdict.action),
                  fb ? to_string(v.fallback) : to_string(v.verdict.rule), v.latency_us);
      size_t shown = 0;
      for (const auto& p : v.peds) {
        if (++shown > 6) {
          std::printf("           ... %zu more\n", v.peds.size() - 6);
          break;
        }
        std::printf("  track %-6u %-8s p_cal %.3f  KL pct %.3f  D2_class pct %.3f  -> %s (%s)\n", p.track, p.decision,
                    static_cast<double>(p.p_cal), static_cast<double>(p.kl_percentile),
                    static_cast<double>(p.d2_class_percentile), fb ? "YIELD" : to_string(p.v.action),
                    fb ? to_string(v.fallback) : to_string(p.v.rule));
      }
    }
    (void)now;
    std::fflush(stdout);
  }
};

// What a policy file's evidence is checked against.
struct BundleFacts {
  std::string weights_sha256;
  float threshold = NAN, abstain_threshold = NAN, ambiguity_margin = NAN;
};

// The bundle must load; its uncertainty reference is logged.
Result<BundleFacts> check_bundle(const std::string& model) {
  auto b = load_bundle(model);
  if (!b) return b.status();
  const UncertaintyReference& u = b->config.uncertainty;
  std::fprintf(stderr,
               "curbside-planner: %s: percentiles of %lld %s windows; the service abstains out of distribution "
               "above d2_class %.4g, ambiguous within %.4g of p_cal threshold %.4g\n",
               model.c_str(), static_cast<long long>(u.n), u.split.c_str(),
               static_cast<double>(b->config.calibration.abstain_threshold), static_cast<double>(u.ambiguity_margin),
               static_cast<double>(b->config.calibration.threshold));
  return BundleFacts{b->weights_sha256, b->config.calibration.threshold, b->config.calibration.abstain_threshold,
                     u.ambiguity_margin};
}

// The threshold flags given on the command line override single fields of the policy file.
void apply_overrides(const CLI::App& app, const PolicyThresholds& over, PolicyThresholds& th) {
  if (app.count("--stale-ms") > 0) th.stale_ms = over.stale_ms;
  if (app.count("--caution-p-cal") > 0) th.caution_p_cal = over.caution_p_cal;
  if (app.count("--caution-kl-percentile") > 0) th.caution_kl_percentile = over.caution_kl_percentile;
  if (app.count("--caution-d2-class-percentile") > 0) th.caution_d2_class_percentile = over.caution_d2_class_percentile;
}

// A policy fitted for other weights, or for the same weights with another calibration or
// uncertainty section (they abstain elsewhere), still runs, with a warning.
void warn_if_fitted_for_another(const ResolvedPolicy& p, const std::string& model, const BundleFacts& b) {
  if (!p.fitted_for_weights_sha256.empty() && p.fitted_for_weights_sha256 != b.weights_sha256) {
    std::fprintf(stderr,
                 "curbside-planner: WARNING: %s was fitted for the bundle with weights %s, not %s's (%s): its "
                 "thresholds were not chosen for these answers\n",
                 p.source.c_str(), p.fitted_for_weights_sha256.c_str(), model.c_str(), b.weights_sha256.c_str());
  }
  const auto differs = [](float fitted, float now) {
    return !std::isnan(fitted) && std::fabs(fitted - now) > 1e-6f * std::max(1.0f, std::fabs(now));
  };
  if (differs(p.fitted_for_threshold, b.threshold) || differs(p.fitted_for_abstain_threshold, b.abstain_threshold) ||
      differs(p.fitted_for_ambiguity_margin, b.ambiguity_margin)) {
    std::fprintf(stderr,
                 "curbside-planner: WARNING: %s was fitted for decision threshold %.6g, abstain threshold %.6g and "
                 "ambiguity margin %.6g; %s has %.6g, %.6g and %.6g: refit the policy\n",
                 p.source.c_str(), static_cast<double>(p.fitted_for_threshold),
                 static_cast<double>(p.fitted_for_abstain_threshold),
                 static_cast<double>(p.fitted_for_ambiguity_margin), model.c_str(), static_cast<double>(b.threshold),
                 static_cast<double>(b.abstain_threshold), static_cast<double>(b.ambiguity_margin));
  }
}

void log_policy(const ResolvedPolicy& p, const PolicyThresholds& th, const std::string& model) {
  if (p.built_in) {
    std::fprintf(stderr,
                 "curbside-planner: WARNING: no policy file (%s): using the built-in policy, not chosen on any "
                 "evidence for this bundle; write one with curbside-eval-planner --fit-policy (docs/planning.md)\n",
                 model.empty() ? "no --model or --policy" : (model + "/" + kPolicyFileName + " absent").c_str());
  }
  std::fprintf(stderr,
               "curbside-planner: policy %s: ambiguous %s, CROSS at %s, caution p_cal %.4g, KL percentile %.4g, "
               "D2_class percentile %.4g, stale %lld ms (> 1: rule off)\n",
               p.source.c_str(), to_string(th.ambiguous),
               std::isnan(th.cross_p_cal) ? "the service's decision" : std::to_string(th.cross_p_cal).c_str(),
               static_cast<double>(th.caution_p_cal), static_cast<double>(th.caution_kl_percentile),
               static_cast<double>(th.caution_d2_class_percentile), static_cast<long long>(th.stale_ms));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"curbside-planner: risk-aware GO / CAUTION / YIELD per pedestrian from curbside/intent"};
  std::string model, policy_file, profile, format = "auto", ownership = "shared";
  int domain = -1;
  double duration_s = 0;
  Planner planner;
  app.add_option("--model", model,
                 "model bundle the answers come from (checked to load; its uncertainty reference is logged; its "
                 "policy.json is the default policy)");
  app.add_option("--policy", policy_file,
                 "policy file (docs/clients.md); default: the bundle's policy.json, else the built-in policy");
  app.add_option("--duration-s", duration_s, "stop after this many seconds (0: until SIGINT/SIGTERM)");
  app.add_option("--format", format, "auto (table on a TTY, else JSON lines), table or json")
      ->check(CLI::IsMember({"auto", "table", "json"}));
  // Overrides of single policy fields, applied over the policy file.
  PolicyThresholds over;
  app.add_option("--stale-ms", over.stale_ms, "answers older than this force YIELD (overrides the policy)");
  app.add_option("--caution-p-cal", over.caution_p_cal,
                 "not crossing with p_cal >= this is CAUTION (> 1: off; overrides the policy)");
  app.add_option("--caution-kl-percentile", over.caution_kl_percentile,
                 "kl_percentile >= this is CAUTION (> 1: off; overrides the policy)");
  app.add_option("--caution-d2-class-percentile", over.caution_d2_class_percentile,
                 "d2_class_percentile >= this is CAUTION (> 1: off; overrides the policy)");
  app.add_option("--profile", profile, "participant profile XML (default $CURBSIDE_DDS_PROFILE)");
  app.add_option("--domain", domain, "DDS domain (default $CURBSIDE_DDS_DOMAIN)");
  std::vector<std::string> partitions;
  app.add_option("--partition", partitions, "DDS partition of this client's shard (repeatable; default: none)");
  app.add_option("--ownership", ownership,
                 "intent reader OWNERSHIP: shared, or exclusive for a primary/standby shard (curbsided "
                 "--ownership-strength); it must match the service's")
      ->check(CLI::IsMember({"shared", "exclusive"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "curbside-planner: %s (see --help)\n", e.what());
    return 2;
  }
  BundleFacts facts;
  if (!model.empty()) {
    auto b = check_bundle(model);
    if (!b) return std::fprintf(stderr, "curbside-planner: %s\n", b.status().to_string().c_str()), 1;
    facts = *b;
  }
  auto policy = resolve_policy(policy_file, model);
  if (!policy) return std::fprintf(stderr, "curbside-planner: %s\n", policy.status().to_string().c_str()), 1;
  planner.th = policy->thresholds;
  apply_overrides(app, over, planner.th);
  planner.policy_source = policy->source;
  if (!model.empty()) warn_if_fitted_for_another(*policy, model, facts);
  log_policy(*policy, planner.th, model);
  planner.json = format == "json" || (format == "auto" && isatty(STDOUT_FILENO) == 0);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  auto participant = make_client_participant({"curbside-planner", profile, domain, partitions});
  if (!participant) return std::fprintf(stderr, "curbside-planner: %s\n", participant.status().to_string().c_str()), 1;
  auto status_sub = StatusSubscriber::create(**participant, [&](const msg::ServiceStatus& s) { planner.on_status(s); });
  if (!status_sub) return std::fprintf(stderr, "curbside-planner: %s\n", status_sub.status().to_string().c_str()), 1;
  IntentSubscriber::Handle* intent_raw = nullptr;
  std::atomic<bool> intent_ready{false};
  auto intent_sub = IntentSubscriber::create(
      **participant,
      [&](const msg::IntentFrame& f) { planner.on_intent(f, intent_ready && intent_raw->alive_writers() > 0); },
      ownership == "exclusive" ? IntentOwnership::exclusive : IntentOwnership::shared);
  if (!intent_sub) return std::fprintf(stderr, "curbside-planner: %s\n", intent_sub.status().to_string().c_str()), 1;
  intent_raw = intent_sub->get();
  intent_ready = true;
  std::fprintf(stderr, "curbside-planner: listening\n");

  const auto t0 = std::chrono::steady_clock::now();
  auto last_draw = t0;
  bool announced = false;
  while (!g_stop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const bool alive = intent_raw->alive_writers() > 0;
    if (!announced && intent_raw->matched() > 0) {
      announced = true;
      std::fprintf(stderr, "curbside-planner: service matched\n");
    }
    planner.tick(alive);
    const auto now = std::chrono::steady_clock::now();
    if (!planner.json && now - last_draw > std::chrono::milliseconds(250)) {
      planner.draw(alive);
      last_draw = now;
    }
    if (duration_s > 0 && now - t0 >= std::chrono::duration<double>(duration_s)) break;
  }
  intent_sub->reset();
  status_sub->reset();

  std::lock_guard<std::mutex> lock(planner.mu);
  auto& L = planner.latency_us;
  nlohmann::json summary = {{"type", "summary"},
                            {"frames", planner.frames},
                            {"non_ok_frames", planner.non_ok},
                            {"duplicates", planner.dedup.rejected()},
                            {"vehicles", planner.vehicles.size()},
                            {"policy", planner.policy_source},
                            {"pedestrian_decisions", planner.pedestrians},
                            {"actions", planner.actions},
                            {"rules", planner.rules},
                            {"abstentions", planner.abstentions},
                            {"fallbacks", planner.fallbacks},
                            {"fallback_rules", planner.fallback_rules},
                            {"decisions_under_fallback", planner.fallback_decisions},
                            {"latency_us", {{"p50", L.percentile(0.5)}, {"p99", L.percentile(0.99)}, {"max", L.max()}}},
                            {"service",
                             {{"instance", planner.instance},
                              {"received", planner.svc_received},
                              {"answered", planner.svc_answered},
                              {"expired", planner.svc_expired},
                              {"shed", planner.svc_shed}}}};
  if (planner.json) std::printf("%s\n", summary.dump().c_str());
  FILE* human = planner.json ? stderr : stdout;
  std::fprintf(
      human,
      "planner summary: %llu frames (%llu not OK, %llu duplicates) from %zu vehicles; %llu pedestrian decisions "
      "(GO %llu, CAUTION %llu, YIELD %llu); %llu abstentions; %llu fallbacks; latency source->planner "
      "p50 %.0f us, p99 %.0f us, max %.0f us\n",
      static_cast<unsigned long long>(planner.frames), static_cast<unsigned long long>(planner.non_ok),
      static_cast<unsigned long long>(planner.dedup.rejected()), planner.vehicles.size(),
      static_cast<unsigned long long>(planner.pedestrians), static_cast<unsigned long long>(planner.actions["GO"]),
      static_cast<unsigned long long>(planner.actions["CAUTION"]),
      static_cast<unsigned long long>(planner.actions["YIELD"]), static_cast<unsigned long long>(planner.abstentions),
      static_cast<unsigned long long>(planner.fallbacks), L.percentile(0.5), L.percentile(0.99), L.max());
  return 0;
}
