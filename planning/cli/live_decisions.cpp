#include "curbside/planning/cli/live_decisions.hpp"

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "curbside/planning/cli/curbside_policy_decisions.hpp"

namespace curbside::planning {
namespace {

// "track_13" or "track_13-0" -> 13; -1 for any other name.
int track_number(const std::string& name) {
  const std::string prefix = "track_";
  if (name.compare(0, prefix.size(), prefix) != 0) return -1;
  char* end = nullptr;
  const long n = std::strtol(name.c_str() + prefix.size(), &end, 10);
  if (end == name.c_str() + prefix.size() || (*end != '\0' && *end != '-')) return -1;
  return static_cast<int>(n);
}

bool parse_rule(const std::string& s, int& out) {
  for (int r = 0; r < client::kNumRules; ++r) {
    if (s == client::to_string(static_cast<client::Rule>(r))) return out = r, true;
  }
  return false;
}

bool parse_action(const std::string& s, PlanAction& out) {
  for (int a = 0; a <= static_cast<int>(client::Action::yield); ++a) {
    if (s == client::to_string(static_cast<client::Action>(a))) return out = static_cast<PlanAction>(a), true;
  }
  return false;
}

struct Answer {  // one decision line
  std::string status, rule;
  double latency_us = 0;
  nlohmann::json pedestrians;
};

Status line_error(const std::string& path, int line_no, const std::string& what) {
  return invalid_argument(path + ": line " + std::to_string(line_no) + ": " + what);
}

LiveOutcome status_outcome(const std::string& status) {
  if (status == "EXPIRED") return LiveOutcome::expired;
  if (status == "OVERLOADED") return LiveOutcome::shed;
  if (status == "INVALID_ARGUMENT") return LiveOutcome::invalid;
  return LiveOutcome::other_status;
}

// One window's outcome from the line that answered its frame (nullptr: none did).
Result<LiveWindow> decide(const Answer* a, int track, const client::PolicyThresholds& th, const std::string& path) {
  constexpr FrameDecision kYield{PlanAction::yield, static_cast<int>(client::Rule::frame_status)};
  LiveWindow w;
  w.decision = kYield;
  if (a == nullptr) {
    w.outcome = LiveOutcome::no_answer;
    w.decision.rule = kNoAnswerRule;
    return w;
  }
  if (a->status != "OK") {
    w.outcome = status_outcome(a->status);
    return w;
  }
  const nlohmann::json* p = nullptr;
  for (const auto& x : a->pedestrians) {
    if (x.is_object() && x.value("track", -1LL) == track) p = &x;
  }
  if (p == nullptr) {
    w.outcome = LiveOutcome::no_answer;
    w.decision.rule = kNoAnswerRule;
    return w;
  }
  if (!p->contains("p_cal") || !(*p)["p_cal"].is_number() || !p->contains("policy") || !p->contains("rule")) {
    return invalid_argument(path + ": a pedestrian without p_cal, policy or rule (curbside-planner --format json)");
  }
  w.p_cal = (*p)["p_cal"].get<float>();
  if (a->rule == "service_down" || a->rule == "service_state") {
    w.outcome = a->rule == "service_down" ? LiveOutcome::service_down : LiveOutcome::service_state;
    w.decision.rule =
        static_cast<int>(a->rule == "service_down" ? client::Rule::service_down : client::Rule::service_state);
    return w;
  }
  if (th.stale_ms >= 0 && a->latency_us > static_cast<double>(th.stale_ms) * 1e3) {
    w.outcome = LiveOutcome::stale;
    w.decision.rule = static_cast<int>(client::Rule::stale);
    return w;
  }
  int rule = 0;
  PlanAction action = PlanAction::go;
  const std::string rs = (*p)["rule"].is_string() ? (*p)["rule"].get<std::string>() : "";
  const std::string as = (*p)["policy"].is_string() ? (*p)["policy"].get<std::string>() : "";
  if (!parse_rule(rs, rule)) return invalid_argument(path + ": unknown rule '" + rs + "'");
  if (!parse_action(as, action)) return invalid_argument(path + ": unknown action '" + as + "'");
  w.outcome = LiveOutcome::answered;
  w.decision = {action, rule};
  return w;
}

}  // namespace

const char* to_string(LiveOutcome o) noexcept {
  switch (o) {
    case LiveOutcome::answered:
      return "answered";
    case LiveOutcome::no_answer:
      return "no_answer";
    case LiveOutcome::expired:
      return "expired";
    case LiveOutcome::shed:
      return "shed";
    case LiveOutcome::invalid:
      return "invalid";
    case LiveOutcome::other_status:
      return "other_status";
    case LiveOutcome::stale:
      return "stale";
    case LiveOutcome::service_down:
      return "service_down";
    case LiveOutcome::service_state:
      return "service_state";
    case LiveOutcome::not_sent:
      return "not_sent";
  }
  return "?";
}

std::vector<std::string> live_rule_names() {
  std::vector<std::string> names = policy_rule_names();
  names.emplace_back("no_answer");
  return names;
}

Result<ReplayManifestRows> read_replay_manifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) return not_found(path + ": cannot open (curbside-replay --observations --manifest)");
  std::string line;
  if (!std::getline(in, line) || line != "vehicle,frame_seq,video,frame_index") {
    return invalid_argument(path + ": line 1: expected the header vehicle,frame_seq,video,frame_index");
  }
  ReplayManifestRows rows;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    std::istringstream cells(line);
    std::string v, seq, video, frame;
    if (!std::getline(cells, v, ',') || !std::getline(cells, seq, ',') || !std::getline(cells, video, ',') ||
        !std::getline(cells, frame) || video.empty()) {
      return line_error(path, line_no, "expected 4 cells");
    }
    char *e1 = nullptr, *e2 = nullptr, *e3 = nullptr;
    ReplayManifestRow r;
    r.vehicle = static_cast<uint32_t>(std::strtoul(v.c_str(), &e1, 10));
    r.frame_seq = std::strtoull(seq.c_str(), &e2, 10);
    r.frame_index = std::strtoll(frame.c_str(), &e3, 10);
    if (v.empty() || seq.empty() || frame.empty() || *e1 != '\0' || *e2 != '\0' || *e3 != '\0') {
      return line_error(path, line_no, "vehicle, frame_seq and frame_index must be integers");
    }
    r.video = std::move(video);
    rows.push_back(std::move(r));
  }
  return rows;
}

Result<LiveDecisions> read_live_decisions(const std::string& log_path, const ReplayManifestRows& manifest,
                                          const data::FeatureSplit& split, const client::PolicyThresholds& th) {
  std::ifstream in(log_path);
  if (!in) return not_found(log_path + ": cannot open (curbside-planner --format json's output)");
  LiveDecisions out;
  // The decision lines by (vehicle, frame_seq); the planner deduplicates, so the first one counts.
  std::map<std::pair<uint32_t, uint64_t>, Answer> answers;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) continue;  // not a JSON line (the planner's stdout is only these)
    const std::string type = j.value("type", "");
    if (type == "fallback") ++out.fallback_lines[j.value("rule", "?")];
    if (type != "decision") continue;
    if (!j.contains("vehicle") || !j.contains("frame_seq") || !j.contains("status") || !j.contains("pedestrians") ||
        !j["vehicle"].is_number_unsigned() || !j["frame_seq"].is_number_unsigned() || !j["status"].is_string()) {
      return line_error(log_path, line_no, "a decision without vehicle, frame_seq, status or pedestrians");
    }
    Answer a;
    a.status = j["status"].get<std::string>();
    a.rule = j.value("rule", "");
    a.latency_us = j.value("latency_us", 0.0);
    a.pedestrians = j["pedestrians"];
    answers.emplace(std::make_pair(j["vehicle"].get<uint32_t>(), j["frame_seq"].get<uint64_t>()), std::move(a));
  }
  // The split's windows by (video, label frame), each with its track number.
  std::map<std::pair<std::string, int>, std::vector<std::pair<size_t, int>>> at;
  for (size_t i = 0; i < split.keys.size(); ++i) {
    at[{split.keys[i].video, split.keys[i].frame}].push_back({i, track_number(split.keys[i].track)});
  }
  std::set<std::string> videos;
  for (const auto& k : split.keys) videos.insert(k.video);
  out.windows.assign(split.keys.size(), LiveWindow{});
  // The frames sent without a decision line, by (video, frame index).
  std::set<std::pair<std::string, int64_t>> unanswered;
  for (const ReplayManifestRow& r : manifest) {
    if (answers.count({r.vehicle, r.frame_seq}) == 0) unanswered.insert({r.video, r.frame_index});
  }
  std::map<std::pair<uint32_t, uint64_t>, int> seen;
  for (const ReplayManifestRow& r : manifest) {
    if (!seen.emplace(std::make_pair(r.vehicle, r.frame_seq), 0).second) {
      return invalid_argument("manifest: vehicle " + std::to_string(r.vehicle) + " frame_seq " +
                              std::to_string(r.frame_seq) + " appears twice");
    }
    const auto it = at.find({r.video, static_cast<int>(r.frame_index + 1)});
    const auto ans = answers.find({r.vehicle, r.frame_seq});
    const Answer* a = ans == answers.end() ? nullptr : &ans->second;
    if (videos.count(r.video) == 0) continue;  // another split's video
    ++out.frames_sent;
    out.frames_answered += a != nullptr;
    if (it == at.end()) {
      if (a != nullptr && a->status == "OK") out.unmatched_pedestrians += static_cast<int64_t>(a->pedestrians.size());
      continue;
    }
    // Pedestrians answered for no window of this frame (another role, or a window offline has not).
    if (a != nullptr && a->status == "OK") {
      for (const auto& p : a->pedestrians) {
        const long long t = p.is_object() ? p.value("track", -1LL) : -1LL;
        bool found = false;
        for (const auto& [w, track] : it->second) found = found || track == t;
        out.unmatched_pedestrians += !found;
      }
    }
    for (const auto& [w, track] : it->second) {
      if (out.windows[w].outcome != LiveOutcome::not_sent) continue;  // a shared video: the first replay counts
      auto lw = decide(a, track, th, log_path);
      if (!lw) return lw.status();
      // The window's observed frames: the 15 up to and including this one.
      for (int64_t f = r.frame_index - 14; f <= r.frame_index && lw->history_answered; ++f) {
        lw->history_answered = unanswered.count({r.video, f}) == 0;
      }
      out.windows[w] = *lw;
    }
  }
  for (const LiveWindow& w : out.windows) ++out.outcomes[static_cast<size_t>(w.outcome)];
  return out;
}

}  // namespace curbside::planning
