// curbside-eval-live: scores a live run — the planner's JSON-lines log of a replay through
// curbsided (scripts/curbside-sim.sh) — with the same scorer as curbside-eval-planner
// (planning/decision_tally.hpp), beside the offline answers of the same windows (curbside-infer
// on the extracted features) through the same policy. Every window of a replayed frame is
// counted: answered, or not answered in time and YIELDed under a fallback
// (planning/cli/live_decisions.hpp); on the answered windows the live p_cal and action must
// equal the offline ones (docs/planning.md, "Live scoring").
//   curbside-eval-live --features FEATURES --predictions infer.csv --planner-log planner.jsonl
//                      --manifest manifest.csv --model model/default [--split test] [--require-parity]
// Exit codes: 0 done, 1 unreadable/corrupt input, 2 bad command line, 3 --require-parity and an
// answered window differs from offline.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "curbside/data/feature_dataset.hpp"
#include "curbside/planning/cli/curbside_policy_decisions.hpp"
#include "curbside/planning/cli/live_decisions.hpp"

namespace {

using namespace curbside;
using namespace curbside::planning;

struct Args {
  std::string features, predictions, log, manifest, policy, model, split = "test", json;
  double fps = 30, p_cal_tolerance = 1e-5;
  bool require_parity = false;
};

int fail(const Status& s) {
  std::cerr << "curbside-eval-live: " << s.to_string() << "\n";
  return 1;
}

struct Group {
  const char* name;
  CellMask cells;
};
const Group kGroups[] = {{"ego/normal", {true, false, false, false}},
                         {"bystander/normal", {false, true, false, false}},
                         {"shifted (all roles)", {false, false, true, true}},
                         {"all", kAllCells}};

std::string f3(double v) {
  if (!std::isfinite(v)) return "—";
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

// The windows `keep` of a split as timelines, with their decisions.
Result<PedestrianTimelines> subset_timelines(const data::FeatureSplit& sp, const std::vector<size_t>& keep) {
  std::vector<data::SampleKey> keys;
  std::vector<int> label, bystander, shifted;
  for (size_t i : keep) {
    keys.push_back(sp.keys[i]);
    label.push_back(sp.label[i] > 0.5f ? 1 : 0);
    bystander.push_back(sp.bystander.empty() ? 0 : sp.bystander[i]);
    shifted.push_back(sp.shifted.empty() ? 0 : sp.shifted[i]);
  }
  return PedestrianTimelines::from_keys(keys, label, bystander, shifted);
}

std::vector<FrameDecision> pick(const std::vector<FrameDecision>& d, const std::vector<size_t>& keep) {
  std::vector<FrameDecision> out;
  for (size_t i : keep) out.push_back(d[i]);
  return out;
}

struct Row {
  std::string name;
  std::vector<FrameDecision> decisions;
  const PedestrianTimelines* tl;
};

Status write_tables(const Args& a, const std::vector<Row>& rows, int n_rules, std::ostream& md, nlohmann::json& js) {
  const std::vector<std::string> names = live_rule_names();
  const int fallbacks[] = {static_cast<int>(client::Rule::frame_status), static_cast<int>(client::Rule::stale),
                           static_cast<int>(client::Rule::service_down), static_cast<int>(client::Rule::service_state),
                           kNoAnswerRule};
  for (const Group& g : kGroups) {
    md << "\n**" << g.name << "**\n\n| decisions | frames | false-yield | false-caution | recall | "
       << "caution while crossing | mean delay (s) | miss rate | onsets | under a fallback |\n"
       << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const Row& r : rows) {
      auto t = TallyTable::tally(*r.tl, r.decisions, n_rules);
      if (!t) return t.status();
      const PlanningMeasures m = measures(t->sum(g.cells), a.fps);
      double fb = 0;
      for (int k : fallbacks) fb += m.frames > 0 ? m.rule_share[static_cast<size_t>(k)] : 0;
      md << "| " << r.name << " | " << m.frames << " | " << f3(m.false_yield) << " | " << f3(m.false_caution) << " | "
         << f3(m.recall) << " | " << f3(m.caution_label1) << " | " << f3(m.mean_delay_s) << " | " << f3(m.miss_rate)
         << " | " << m.onsets << " | " << f3(m.frames > 0 ? fb : NAN) << " |\n";
      nlohmann::json& e = js["groups"][g.name][r.name];
      e = {{"frames", m.frames},
           {"false_yield", m.false_yield},
           {"false_caution", m.false_caution},
           {"recall", m.recall},
           {"mean_delay_s", m.mean_delay_s},
           {"miss_rate", m.miss_rate},
           {"onsets", m.onsets},
           {"under_fallback", fb}};
      for (auto it = e.begin(); it != e.end(); ++it) {
        if (it->is_number_float() && !std::isfinite(it->get<double>())) *it = nullptr;
      }
      for (int k : fallbacks) {
        e["rules"][names[static_cast<size_t>(k)]] = m.frames > 0 ? m.rule_share[static_cast<size_t>(k)] : 0.0;
      }
    }
  }
  return Status::ok_status();
}

int run(const Args& a) {
  auto ds = data::load_feature_dataset(a.features);
  if (!ds) return fail(ds.status());
  const data::FeatureSplit& sp = ds->split(a.split);
  if (sp.n == 0) return fail(invalid_argument(a.features + ": no " + a.split + " split"));
  auto offline = read_infer_answers(a.predictions, sp);
  if (!offline) return fail(offline.status());
  auto policy = client::resolve_policy(a.policy, a.model);
  if (!policy) return fail(policy.status());
  auto manifest = read_replay_manifest(a.manifest);
  if (!manifest) return fail(manifest.status());
  auto live = read_live_decisions(a.log, *manifest, sp, policy->thresholds);
  if (!live) return fail(live.status());
  const std::vector<FrameDecision> off = policy_decisions(*offline, policy->thresholds, std::nullopt);
  std::vector<FrameDecision> on(sp.keys.size());
  std::vector<size_t> sent, answered;
  int64_t action_differs = 0, p_cal_differs = 0, compared = 0;
  double max_dp = 0;
  for (size_t i = 0; i < sp.keys.size(); ++i) {
    const LiveWindow& w = live->windows[i];
    on[i] = w.decision;
    if (w.outcome == LiveOutcome::not_sent) continue;
    sent.push_back(i);
    if (w.outcome != LiveOutcome::answered) continue;
    answered.push_back(i);
    if (!w.history_answered) continue;  // built over a frame the service may never have had
    ++compared;
    const double dp = (*offline)[i].ok ? std::fabs(static_cast<double>(w.p_cal) - (*offline)[i].p_cal) : INFINITY;
    max_dp = std::max(max_dp, dp);
    p_cal_differs += dp > a.p_cal_tolerance;
    action_differs += w.decision.action != off[i].action || w.decision.rule != off[i].rule;
  }
  auto tl_sent = subset_timelines(sp, sent);
  if (!tl_sent) return fail(tl_sent.status());
  auto tl_answered = subset_timelines(sp, answered);
  if (!tl_answered) return fail(tl_answered.status());
  const int n_rules = static_cast<int>(live_rule_names().size());
  const std::vector<Row> rows = {
      {"offline, every window replayed", pick(off, sent), &*tl_sent},
      {"live, every window replayed (unanswered: fallback YIELD)", pick(on, sent), &*tl_sent},
      {"offline, windows answered live", pick(off, answered), &*tl_answered},
      {"live, windows answered live", pick(on, answered), &*tl_answered}};
  std::ostringstream md;
  nlohmann::json js;
  md << "Live scoring, split " << a.split << " (policy: " << policy->source << "): " << sp.n << " windows, "
     << sent.size() << " in replayed frames, " << answered.size() << " answered; " << live->frames_sent
     << " frames replayed, " << live->frames_answered << " with a decision line\n\n| outcome | windows |\n|---|---:|\n";
  for (int o = 0; o < kNumLiveOutcomes; ++o) {
    md << "| " << to_string(static_cast<LiveOutcome>(o)) << " | " << live->outcomes[static_cast<size_t>(o)] << " |\n";
    js["outcomes"][to_string(static_cast<LiveOutcome>(o))] = live->outcomes[static_cast<size_t>(o)];
  }
  md << "\nAnswered windows compared with offline: " << compared
     << " (not compared: " << static_cast<int64_t>(answered.size()) - compared
     << " with an observed frame that has no decision line, which the service may never have had)."
     << " Of those, whose action or rule differs: " << action_differs << "; whose p_cal differs by "
     << "more than " << a.p_cal_tolerance << ": " << p_cal_differs << " (largest difference " << max_dp
     << "). Pedestrians answered live with no window offline: " << live->unmatched_pedestrians
     << ". The planner's fallback transitions:";
  if (live->fallback_lines.empty()) md << " none";
  for (const auto& [rule, n] : live->fallback_lines) md << " " << rule << " " << n;
  md << ".\n";
  js["windows"] = sp.n;
  js["windows_replayed"] = sent.size();
  js["windows_answered"] = answered.size();
  js["frames_replayed"] = live->frames_sent;
  js["frames_answered"] = live->frames_answered;
  js["windows_compared"] = compared;
  js["action_differs"] = action_differs;
  js["p_cal_differs"] = p_cal_differs;
  js["max_p_cal_difference"] = max_dp;
  js["unmatched_pedestrians"] = live->unmatched_pedestrians;
  js["fallback_lines"] = live->fallback_lines;
  const Status tables = write_tables(a, rows, n_rules, md, js);
  if (!tables.ok()) return fail(tables);
  std::cout << md.str();
  if (!a.json.empty()) {
    std::ofstream jo(a.json);
    jo << js.dump(1) << "\n";
    if (!jo) return fail(unavailable(a.json + ": cannot write"));
  }
  if (a.require_parity && (action_differs > 0 || p_cal_differs > 0)) {
    std::cerr << "curbside-eval-live: " << action_differs << " answered windows decided otherwise than offline, "
              << p_cal_differs << " with another p_cal\n";
    return 3;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "curbside-eval-live: the planner's log of a live replay scored like curbside-eval-planner, beside "
      "the offline answers of the same windows (docs/planning.md, \"Live scoring\").",
      "curbside-eval-live"};
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  Args a;
  app.add_option("--features", a.features, "feature dataset of the replayed curbside-synth tree (truth and keys)")
      ->type_name("DIR")
      ->required();
  app.add_option("--predictions", a.predictions, "curbside-infer's CSV over --features (the offline answers)")
      ->type_name("CSV")
      ->required();
  app.add_option("--planner-log", a.log, "curbside-planner --format json's output during the replay")
      ->type_name("JSONL")
      ->required();
  app.add_option("--manifest", a.manifest, "curbside-replay --observations --manifest's CSV")
      ->type_name("CSV")
      ->required();
  app.add_option("--policy", a.policy, "the planner's policy file (default: --model's policy.json, else built-in)")
      ->type_name("FILE");
  app.add_option("--model", a.model, "the bundle the planner ran with (its policy.json)")->type_name("BUNDLE");
  app.add_option("--split", a.split, "the split replayed (default test)")
      ->check(CLI::IsMember({"train", "val", "test"}));
  app.add_option("--fps", a.fps, "frame rate of the timelines (default 30)")->check(CLI::Range(1.0, 1000.0));
  app.add_option("--json", a.json, "also write the counts and measures as JSON")->type_name("FILE");
  app.add_flag("--require-parity", a.require_parity,
               "exit 3 when an answered window's p_cal (beyond 1e-5) or action differs from offline");
  app.footer("Exit codes: 0 done, 1 unreadable/corrupt input, 2 bad command line, 3 parity failed (--require-parity).");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "curbside-eval-live: " << e.what() << " (see --help)\n";
    return 2;
  }
  return run(a);
}
