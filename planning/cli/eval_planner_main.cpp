// curbside-eval-planner: scores planner decisions along each pedestrian's timeline against the
// synthetic truth (docs/planning.md): Curbside's answers (curbside-infer's CSV) through the
// planner's policy, beside a kinematic rule, logistic regression, the generator's Bayes
// posterior, always-YIELD and always-GO, each at the threshold matched on validation to a target
// false-yield rate, scored on test with bootstrap intervals over videos; trade-off curves as PNG.
// --fit-policy FILE chooses the planner's policy on validation (planning/cli/policy_search.hpp),
// writes it, and scores it with each of its rules toggled.
//   curbside-eval-planner --features FEATURES --predictions infer.csv --out DIR [--tree TREE]
//   curbside-eval-planner --features FEATURES --predictions infer.csv --out DIR --fit-policy BUNDLE/policy.json
// Exit codes: 0 done, 1 unreadable/corrupt input or a failed fit (named on stderr), 2 bad command line.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "curbside/baselines/logistic_regression.hpp"
#include "curbside/data/feature_dataset.hpp"
#include "curbside/data/synthetic_truth.hpp"
#include "curbside/eval/group_bootstrap.hpp"
#include "curbside/planning/cli/curbside_policy_decisions.hpp"
#include "curbside/planning/cli/policy_search.hpp"
#include "curbside/planning/operating_point.hpp"
#include "curbside/planning/tradeoff_figure.hpp"

namespace {

using namespace curbside;
using namespace curbside::planning;

struct Args {
  std::string features, predictions, out, tree, fit_on, policy, fit_policy, model;
  double target = 0.10, fps = 30, level = 0.95, l2 = 10, caution_budget = 0.15;
  int replicates = 1000, curve_points = 101;
  uint64_t seed = 1;
};

int usage_error(const std::string& message) {
  std::cerr << "curbside-eval-planner: " << message << " (see --help)\n";
  return 2;
}

int fail(const Status& s) {
  std::cerr << "curbside-eval-planner: " << s.to_string() << "\n";
  return 1;
}

std::string non_empty(const std::string& value) { return value.empty() ? "must not be empty" : ""; }

// Rule names: the planner's (client::Rule by value), then the score and constant policies'.
struct Rules {
  std::vector<std::string> names = policy_rule_names();
  int above = 0, below = 0, constant = 0;
  Rules() {
    above = static_cast<int>(names.size());
    names.emplace_back("score_above_threshold");
    below = above + 1;
    names.emplace_back("score_below_threshold");
    constant = above + 2;
    names.emplace_back("constant");
  }
  int n() const { return static_cast<int>(names.size()); }
};

struct Group {
  const char* name;
  CellMask cells;
};
const Group kGroups[] = {{"ego/normal", {true, false, false, false}},
                         {"bystander/normal", {false, true, false, false}},
                         {"shifted (all roles)", {false, false, true, true}},
                         {"all", kAllCells}};

struct Policy {
  std::string name, threshold_on;
  std::array<int, 3> rgb{};
  bool matched = false;  // threshold chosen on validation; else fixed decisions
  bool in_figure = true;
  std::string rule;  // a variant of the fitted policy: the rule it toggles
  DecisionsAt val_at, test_at;
  std::vector<double> candidates, grid;  // from validation scores (label-0 windows for the grid)
  // Results.
  MatchedThreshold threshold;
  PlanningMeasures val_measures;  // every validation pedestrian, at the threshold used
  std::optional<TallyTable> test_table;
  std::vector<std::vector<CurvePoint>> curves;  // per group, on test
};

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string f3(double v) {
  if (std::isinf(v)) return v > 0 ? "∞" : "-∞";
  if (!std::isfinite(v)) return "—";
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}
std::string ci(double v, const eval::Interval& i) {
  if (!std::isfinite(i.lo)) return f3(v);
  return f3(v) + " [" + f3(i.lo) + ", " + f3(i.hi) + "]";
}

std::vector<double> label0_scores(const std::vector<double>& score, const data::FeatureSplit& split) {
  std::vector<double> s;
  for (size_t i = 0; i < score.size(); ++i) {
    if (split.label[i] <= 0.5f) s.push_back(score[i]);
  }
  return s;
}

Status check_sidecar(const std::string& tree, const data::FeatureDataset& ds) {
  auto truth = data::read_synthetic_truth(tree);
  if (!truth) return truth.status();
  if (!*truth) return not_found(tree + "/synthetic_truth.json: no sidecar (a curbside-synth tree is needed)");
  for (const char* name : {"val", "test"}) {
    const data::FeatureSplit& sp = ds.split(name);
    if (sp.bayes_posterior.size() != sp.keys.size()) {
      return invalid_argument(std::string("split ") + name + ": bayes_posterior: not a synthetic feature dataset");
    }
    for (size_t i = 0; i < sp.keys.size(); ++i) {
      auto p = (*truth)->p_label(sp.keys[i].video, sp.keys[i].track, sp.keys[i].frame);
      if (!p) return Status(p.status().code(), tree + "/" + p.status().message() + " (another draw?)");
      if (std::fabs(*p - sp.bayes_posterior[i]) > 1e-6) {
        return invalid_argument(tree + "/synthetic_truth.json: " + sp.keys[i].video + "/" + sp.keys[i].track + "/" +
                                std::to_string(sp.keys[i].frame) + ": p_label " + std::to_string(*p) +
                                " differs from the feature dataset's bayes_posterior " +
                                std::to_string(sp.bayes_posterior[i]) + " (another draw?)");
      }
    }
  }
  return Status::ok_status();
}

// Bootstrap replicates of the five measures: [policy][group][measure][replicate], measures in
// the order of kMeasures. Every policy uses the same replicate weights, so differences are paired.
constexpr int kNumMeasures = 6;
const char* const kMeasures[kNumMeasures] = {"recall",       "false_yield", "false_caution",
                                             "mean_delay_s", "miss_rate",   "caution_label1"};
using Replicates = std::vector<std::vector<std::array<std::vector<double>, kNumMeasures>>>;
std::array<double, kNumMeasures> pick(const PlanningMeasures& m) {
  return {m.recall, m.false_yield, m.false_caution, m.mean_delay_s, m.miss_rate, m.caution_label1};
}
constexpr size_t kNumGroups = std::size(kGroups);

// Everything read from disk; policies point into it, so it outlives them and never moves.
struct Inputs {
  data::FeatureDataset ds, fit_ds;
  const data::FeatureSplit *val = nullptr, *test = nullptr, *fit_train = nullptr;
  std::optional<PedestrianTimelines> tl_val, tl_test;
  InferAnswers ans_val, ans_test;
  client::ResolvedPolicy policy;       // --policy, else the built-in one (replaced by a fit)
  std::optional<FittedPolicy> fitted;  // --fit-policy
};

Status load_inputs(const Args& a, Inputs& in) {
  auto ds = data::load_feature_dataset(a.features);
  if (!ds) return ds.status();
  in.ds = std::move(*ds);
  in.val = &in.ds.split("val");
  in.test = &in.ds.split("test");
  in.fit_train = &in.ds.split("train");
  if (in.val->n == 0 || in.test->n == 0 || in.fit_train->n == 0) {
    return invalid_argument(a.features + ": needs train, val and test splits");
  }
  for (const data::FeatureSplit* sp : {in.val, in.test}) {
    if (sp->bayes_posterior.size() != static_cast<size_t>(sp->n)) {
      return invalid_argument(a.features + ": split " + sp->name + ": bayes_posterior missing (not a synthetic tree)");
    }
  }
  if (!a.tree.empty()) CURBSIDE_RETURN_IF_ERROR(check_sidecar(a.tree, in.ds));
  auto tl_val = PedestrianTimelines::from_split(*in.val);
  if (!tl_val) return tl_val.status();
  in.tl_val = std::move(*tl_val);
  auto tl_test = PedestrianTimelines::from_split(*in.test);
  if (!tl_test) return tl_test.status();
  in.tl_test = std::move(*tl_test);
  auto ans_val = read_infer_answers(a.predictions, *in.val);
  if (!ans_val) return ans_val.status();
  in.ans_val = std::move(*ans_val);
  auto ans_test = read_infer_answers(a.predictions, *in.test);
  if (!ans_test) return ans_test.status();
  in.ans_test = std::move(*ans_test);
  if (a.fit_policy.empty()) {  // a fit replaces it
    auto policy = client::resolve_policy(a.policy, a.model);
    if (!policy) return policy.status();
    in.policy = std::move(*policy);
  }
  // LR is fitted on --features' train split, or on --fit-on's (e.g. the draw the bundle was trained on).
  if (!a.fit_on.empty()) {
    auto f = data::load_feature_dataset(a.fit_on);
    if (!f) return f.status();
    if (f->schema.hash() != in.ds.schema.hash()) {
      return invalid_argument(a.fit_on + ": feature schema hash " + std::to_string(f->schema.hash()) +
                              " differs from " + a.features + "'s " + std::to_string(in.ds.schema.hash()));
    }
    in.fit_ds = std::move(*f);
    in.fit_train = &in.fit_ds.split("train");
    if (in.fit_train->n == 0) return invalid_argument(a.fit_on + ": no train split");
  }
  return Status::ok_status();
}

// Minus one positional feature: sooner at the midline, or nearer to it, scores higher.
Result<std::vector<double>> kinematic_score(const data::FeatureSplit& sp, const FeatureSchema& schema,
                                            const std::string& feature) {
  const int f = schema.index_of(Stream::positional, feature);
  if (f < 0) return invalid_argument("schema: no positional feature " + feature);
  const int dp = schema.dim(Stream::positional);
  std::vector<double> s(static_cast<size_t>(sp.n));
  for (int64_t i = 0; i < sp.n; ++i) s[static_cast<size_t>(i)] = -sp.positional[static_cast<size_t>(i * dp + f)];
  return s;
}

std::vector<double> p_cal_score(const InferAnswers& an) {
  std::vector<double> s;
  for (const auto& x : an) s.push_back(x.ok ? x.p_cal : std::nan(""));
  return s;
}

Policy score_policy(const Args& a, const Rules& rules, const data::FeatureSplit& val, const std::string& name,
                    const std::string& on, std::array<int, 3> rgb, const std::vector<double>& sv,
                    const std::vector<double>& st) {
  Policy p;
  p.name = name;
  p.threshold_on = on;
  p.rgb = rgb;
  p.matched = true;
  p.candidates = candidate_thresholds(sv);
  p.grid = quantile_thresholds(label0_scores(sv, val), a.curve_points);
  const int above = rules.above, below = rules.below;
  p.val_at = [sv, above, below](double t) { return threshold_decisions(sv, t, above, below); };
  p.test_at = [st, above, below](double t) { return threshold_decisions(st, t, above, below); };
  return p;
}

// The planner's own policy on Curbside's answers: at the bundle's threshold (what is served), and
// with CROSS at a threshold matched on validation.
void curbside_policies(const Args& a, const Inputs& in, std::vector<Policy>& out) {
  const client::PolicyThresholds th = in.policy.thresholds;  // what the planner reads (docs/clients.md)
  const InferAnswers *av = &in.ans_val, *at = &in.ans_test;
  Policy served;
  served.name = "Curbside policy (served)";
  served.threshold_on = std::isnan(th.cross_p_cal) ? "p_cal (bundle)" : "p_cal (policy)";
  served.rgb = {120, 0, 160};
  served.val_at = [av, th](double) { return policy_decisions(*av, th, std::nullopt); };
  served.test_at = [at, th](double) { return policy_decisions(*at, th, std::nullopt); };
  out.push_back(std::move(served));
  Policy matched;
  matched.name = "Curbside policy";
  matched.threshold_on = "p_cal (CROSS)";
  matched.rgb = {220, 0, 120};
  matched.matched = true;
  const std::vector<double> sv = p_cal_score(in.ans_val);
  matched.candidates = candidate_thresholds(sv);
  matched.grid = quantile_thresholds(label0_scores(sv, *in.val), a.curve_points);
  matched.val_at = [av, th](double t) { return policy_decisions(*av, th, t); };
  matched.test_at = [at, th](double t) { return policy_decisions(*at, th, t); };
  out.push_back(std::move(matched));
  // The served policy with one rule toggled at a time.
  for (const PolicyVariant& v : policy_variants(th)) {
    Policy p;
    p.name = "served, " + v.name;
    p.rule = v.rule;
    p.threshold_on = "—";
    p.in_figure = false;
    const client::PolicyThresholds vt = v.thresholds;
    const OodRule ood = v.ood;
    p.val_at = [av, vt, ood](double) { return policy_decisions(*av, vt, std::nullopt, ood); };
    p.test_at = [at, vt, ood](double) { return policy_decisions(*at, vt, std::nullopt, ood); };
    out.push_back(std::move(p));
  }
}

Result<std::vector<Policy>> make_policies(const Args& a, const Inputs& in, const Rules& rules) {
  std::vector<Policy> out;
  curbside_policies(a, in, out);
  const data::FeatureSplit &val = *in.val, &test = *in.test;
  const FeatureSchema& schema = in.ds.schema;
  out.push_back(score_policy(a, rules, val, "Curbside p_cal alone", "p_cal", {255, 140, 0}, p_cal_score(in.ans_val),
                             p_cal_score(in.ans_test)));
  const struct {
    const char *name, *on, *feature;
    std::array<int, 3> rgb;
  } kinematic[] = {{"kinematic: time to midline", "-time_to_midline_s", "time_to_midline_s", {0, 140, 0}},
                   {"kinematic: distance to path", "-midline_distance_h", "midline_distance_h", {120, 200, 0}}};
  for (const auto& k : kinematic) {
    auto sv = kinematic_score(val, schema, k.feature);
    auto st = kinematic_score(test, schema, k.feature);
    if (!sv || !st) {  // a feature set without it (another bundle's schema): no such baseline
      std::cerr << "curbside-eval-planner: " << a.features << ": " << sv.status().message() << ": no \"" << k.name
                << "\" row\n";
      continue;
    }
    out.push_back(score_policy(a, rules, val, k.name, k.on, k.rgb, *sv, *st));
  }
  const baselines::LogisticBaseline lr = baselines::fit_logistic(*in.fit_train, schema, baselines::kAllStreams, a.l2);
  out.push_back(score_policy(a, rules, val, "logistic regression", "P(label 1)", {0, 90, 220}, lr.predict(val, schema),
                             lr.predict(test, schema)));
  out.push_back(score_policy(a, rules, val, "Bayes posterior", "p_label", {0, 0, 0},
                             {val.bayes_posterior.begin(), val.bayes_posterior.end()},
                             {test.bayes_posterior.begin(), test.bayes_posterior.end()}));
  for (int yes = 1; yes >= 0; --yes) {
    Policy p;
    p.name = yes ? "always YIELD" : "always GO";
    p.threshold_on = "—";
    p.rgb = yes ? std::array<int, 3>{150, 150, 150} : std::array<int, 3>{200, 170, 120};
    const size_t nv = val.keys.size(), nt = test.keys.size();
    const FrameDecision d{yes ? PlanAction::yield : PlanAction::go, rules.constant};
    p.val_at = [nv, d](double) { return std::vector<FrameDecision>(nv, d); };
    p.test_at = [nt, d](double) { return std::vector<FrameDecision>(nt, d); };
    out.push_back(std::move(p));
  }
  return out;
}

// Thresholds on validation, then decisions, tallies and curves on test.
Status operate(const Args& a, const Inputs& in, const Rules& rules, Policy& p) {
  if (p.matched) {
    auto m = match_false_yield(*in.tl_val, p.val_at, p.candidates, a.target, kAllCells, rules.n());
    if (!m) return m.status();
    p.threshold = *m;
  }
  auto val_table = TallyTable::tally(*in.tl_val, p.val_at(p.matched ? p.threshold.threshold : 0), rules.n());
  if (!val_table) return val_table.status();
  p.val_measures = measures(val_table->sum(kAllCells), a.fps);
  if (!p.matched) p.threshold = {std::nan(""), p.val_measures.false_yield, true};
  auto table = TallyTable::tally(*in.tl_test, p.test_at(p.threshold.threshold), rules.n());
  if (!table) return table.status();
  p.test_table = std::move(*table);
  for (const Group& g : kGroups) {
    std::vector<CurvePoint> c;
    if (p.matched) {
      auto cv = trade_off_curve(*in.tl_test, p.test_at, p.grid, g.cells, rules.n(), a.fps);
      if (!cv) return cv.status();
      c = std::move(*cv);
    } else {
      c.push_back({p.threshold.threshold, measures(p.test_table->sum(g.cells), a.fps)});
    }
    p.curves.push_back(std::move(c));
  }
  std::cerr << "curbside-eval-planner: " << p.name << ": threshold " << p.threshold.threshold
            << ", validation false-yield " << p.threshold.false_yield
            << (p.threshold.reached ? "" : " (target not reached)") << "\n";
  return Status::ok_status();
}

Replicates bootstrap(const Args& a, const std::vector<Policy>& policies, const std::vector<std::vector<double>>& w) {
  Replicates rep(policies.size(), std::vector<std::array<std::vector<double>, kNumMeasures>>(kNumGroups));
  for (size_t pi = 0; pi < policies.size(); ++pi) {
    for (size_t g = 0; g < kNumGroups; ++g) {
      for (const auto& weights : w) {
        const auto v = pick(measures(policies[pi].test_table->sum(kGroups[g].cells, weights), a.fps));
        for (int k = 0; k < kNumMeasures; ++k) rep[pi][g][k].push_back(v[k]);
      }
    }
  }
  return rep;
}

// What the report writers share.
struct Report {
  const Args& a;
  const Rules& rules;
  const std::vector<Policy>& policies;
  Replicates rep;
  std::ostringstream md;
  nlohmann::json js;

  PlanningMeasures at(size_t pi, size_t g) const {
    return measures(policies[pi].test_table->sum(kGroups[g].cells), a.fps);
  }
  eval::Interval interval(size_t pi, size_t g, int k) const {
    return eval::percentile_interval(rep[pi][g][k], a.level);
  }
  eval::Interval diff_interval(size_t pi, size_t pj, size_t g, int k) const {
    std::vector<double> d;
    for (size_t r = 0; r < rep[pi][g][k].size(); ++r) d.push_back(rep[pi][g][k][r] - rep[pj][g][k][r]);
    return eval::percentile_interval(d, a.level);
  }
  size_t index_of(const std::string& name) const {
    size_t k = 0;
    while (k < policies.size() && policies[k].name != name) ++k;
    return k;
  }
};

void write_policy_json(Report& r, size_t pi, size_t g) {
  const Policy& p = r.policies[pi];
  const PlanningMeasures m = r.at(pi, g);
  const auto v = pick(m);
  nlohmann::json& e = r.js["groups"][kGroups[g].name][p.name];
  e["threshold"] = num(p.threshold.threshold);
  e["threshold_on"] = p.threshold_on;
  e["val_false_yield"] = num(p.threshold.false_yield);
  e["target_reached"] = p.threshold.reached;
  e["frames"] = m.frames;
  e["label1_frames"] = m.label1_frames;
  e["label0_frames"] = m.label0_frames;
  e["onsets"] = m.onsets;
  for (int k = 0; k < kNumMeasures; ++k) {
    const auto iv = r.interval(pi, g, k);
    e[kMeasures[k]] = {{"value", num(v[k])}, {"lo", num(iv.lo)}, {"hi", num(iv.hi)}};
  }
  for (int k = 0; k < r.rules.n(); ++k) {
    if (m.rule_share[k] > 0) e["rule_share"][r.rules.names[k]] = m.rule_share[k];
  }
  for (const CurvePoint& q : p.curves[g]) {
    e["curve"].push_back({{"threshold", num(q.threshold)},
                          {"false_yield", num(q.measures.false_yield)},
                          {"recall", num(q.measures.recall)},
                          {"mean_delay_s", num(q.measures.mean_delay_s)},
                          {"miss_rate", num(q.measures.miss_rate)}});
  }
}

void write_group_tables(Report& r) {
  for (size_t g = 0; g < kNumGroups; ++g) {
    r.md << "\n**test, " << kGroups[g].name << "**\n\n"
         << "| policy | threshold on | threshold | val false-yield | false-yield | false-caution | recall | "
            "mean delay (s) | miss rate | onsets |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (size_t pi = 0; pi < r.policies.size(); ++pi) {
      const Policy& p = r.policies[pi];
      const PlanningMeasures m = r.at(pi, g);
      const auto v = pick(m);
      r.md << "| " << p.name << " | " << p.threshold_on << " | " << (p.matched ? f3(p.threshold.threshold) : "—")
           << " | " << f3(p.threshold.false_yield) << (p.threshold.reached ? "" : " (target not reached)") << " | "
           << ci(v[1], r.interval(pi, g, 1)) << " | " << ci(v[2], r.interval(pi, g, 2)) << " | "
           << ci(v[0], r.interval(pi, g, 0)) << " | " << ci(v[3], r.interval(pi, g, 3)) << " | "
           << ci(v[4], r.interval(pi, g, 4)) << " | " << m.onsets << " |\n";
      write_policy_json(r, pi, g);
    }
  }
}

// Curbside's two matched policies minus the kinematic rules and LR.
void write_differences(Report& r) {
  r.md << "\n**Paired differences on test (Curbside minus baseline; the same bootstrap replicates)**\n\n"
       << "| group | Curbside | baseline | Δ recall | Δ false-yield | Δ mean delay (s) | Δ miss rate |\n"
       << "|---|---|---|---:|---:|---:|---:|\n";
  const size_t ours[] = {r.index_of("Curbside policy"), r.index_of("Curbside p_cal alone")};
  const size_t theirs[] = {r.index_of("kinematic: time to midline"), r.index_of("kinematic: distance to path"),
                           r.index_of("logistic regression")};
  for (size_t g = 0; g < kNumGroups; ++g) {
    for (size_t pi : ours) {
      for (size_t pj : theirs) {
        if (pj >= r.policies.size()) continue;  // a baseline this feature set cannot have
        const auto vi = pick(r.at(pi, g)), vj = pick(r.at(pj, g));
        r.md << "| " << kGroups[g].name << " | " << r.policies[pi].name << " | " << r.policies[pj].name << " |";
        nlohmann::json& e = r.js["differences"][kGroups[g].name][r.policies[pi].name + " - " + r.policies[pj].name];
        for (int k : {0, 1, 3, 4}) {
          const auto iv = r.diff_interval(pi, pj, g, k);
          r.md << " " << ci(vi[k] - vj[k], iv) << " |";
          e[kMeasures[k]] = {{"value", num(vi[k] - vj[k])}, {"lo", num(iv.lo)}, {"hi", num(iv.hi)}};
        }
        r.md << "\n";
      }
    }
  }
}

// Time under each planner rule of the two Curbside policies (ABSTAIN = abstained + ambiguous;
// of the fallbacks only frame_status, a rejected row, can happen offline).
void write_rule_times(Report& r) {
  r.md << "\n**Time under each rule on test (share of frames)**\n\n| group | policy |";
  const std::vector<std::string> planner_rules = policy_rule_names();
  for (const auto& name : planner_rules) r.md << " " << name << " |";
  r.md << "\n|---|---|";
  for (size_t k = 0; k < planner_rules.size(); ++k) r.md << "---:|";
  r.md << "\n";
  for (size_t g = 0; g < kNumGroups; ++g) {
    for (size_t pi : {r.index_of("Curbside policy (served)"), r.index_of("Curbside policy")}) {
      const PlanningMeasures m = r.at(pi, g);
      r.md << "| " << kGroups[g].name << " | " << r.policies[pi].name << " |";
      for (size_t k = 0; k < planner_rules.size(); ++k) r.md << " " << f3(m.rule_share[k]) << " |";
      r.md << "\n";
    }
  }
}

// The test curves of ego-relevant targets of the normal family, and of every pedestrian.
Status write_figures(Report& r) {
  for (size_t g : {size_t{0}, kNumGroups - 1}) {
    std::vector<FigureSeries> series;
    for (size_t pi = 0; pi < r.policies.size(); ++pi) {
      const Policy& p = r.policies[pi];
      if (!p.in_figure) continue;
      series.push_back({p.name, p.rgb, p.curves[g], {p.threshold.threshold, r.at(pi, g)}});
    }
    const std::string file = g == 0 ? "tradeoff_ego_normal.png" : "tradeoff_all.png";
    CURBSIDE_RETURN_IF_ERROR(write_tradeoff_figure(
        series, {std::string("test, ") + kGroups[g].name + " (thresholds from validation)", r.a.target},
        (std::filesystem::path(r.a.out) / file).string()));
    r.md << "\nwrote " << file << "\n";
  }
  return Status::ok_status();
}

std::string base_name(const std::string& path) {
  std::string p = path;
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  return std::filesystem::path(p).filename().string();
}

// What a policy is fitted to in the bundle (model.json): the weights checksum and the values
// the served decision and abstentions depend on. Fields model.json lacks are left out.
void record_bundle(const std::string& model, nlohmann::json& ev) {
  std::ifstream in(std::filesystem::path(model) / "model.json");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) return;
  const auto at = [&j](std::initializer_list<const char*> path) -> const nlohmann::json* {
    const nlohmann::json* v = &j;
    for (const char* k : path) {
      if (!v->is_object() || !v->contains(k)) return nullptr;
      v = &(*v)[k];
    }
    return v;
  };
  if (const auto* v = at({"weights", "sha256"}); v && v->is_string()) ev["bundle_weights_sha256"] = *v;
  if (const auto* v = at({"calibration", "threshold"}); v && v->is_number()) ev["bundle_decision"]["threshold"] = *v;
  if (const auto* v = at({"calibration", "abstain_threshold"}); v && v->is_number()) {
    ev["bundle_decision"]["abstain_threshold"] = *v;
  }
  if (const auto* v = at({"uncertainty", "ambiguity", "margin"}); v && v->is_number()) {
    ev["bundle_decision"]["ambiguity_margin"] = *v;
  }
}

nlohmann::json measures_json(const PlanningMeasures& m) {
  return {{"recall", num(m.recall)},
          {"false_yield", num(m.false_yield)},
          {"false_caution", num(m.false_caution)},
          {"caution_label1", num(m.caution_label1)},
          {"mean_delay_s", num(m.mean_delay_s)},
          {"miss_rate", num(m.miss_rate)},
          {"onsets", m.onsets},
          {"label0_frames", m.label0_frames},
          {"label1_frames", m.label1_frames}};
}

// --fit-policy: choose on validation, write the file, and serve it in this run.
Status fit_and_write_policy(const Args& a, const Rules& rules, Inputs& in) {
  const PolicyObjective obj{a.target, a.caution_budget, a.fps};
  auto fit = fit_policy(*in.tl_val, in.ans_val, obj, rules.n());
  if (!fit) return fit.status();
  nlohmann::json ev;
  ev["chosen_by"] = "curbside-eval-planner --fit-policy (docs/planning.md, \"Choosing the policy\")";
  ev["chosen_on"] = "validation split, every pedestrian";
  ev["objective"] =
      "highest recall with false-yield <= target; then most CAUTION while the label is 1 with false-caution <= "
      "budget; then fewest CAUTION rules";
  ev["target_false_yield"] = a.target;
  ev["false_caution_budget"] = a.caution_budget;
  ev["target_reached"] = fit->target_reached;
  ev["budget_met"] = fit->budget_met;
  ev["policies_evaluated"] = fit->evaluated;
  ev["features"] = base_name(a.features);
  ev["feature_schema_hash"] = std::to_string(in.ds.schema.hash());
  ev["predictions"] = base_name(a.predictions);
  if (!a.model.empty()) {
    ev["bundle"] = base_name(a.model);
    record_bundle(a.model, ev);
  }
  ev["validation_windows"] = in.val->n;
  ev["validation_videos"] = in.tl_val->videos().size();
  ev["validation"] = measures_json(fit->validation);
  ev["not_chosen"] = {
      {"abstained",
       "OUT_OF_DISTRIBUTION is always YIELD: validation holds no shifted scene, so it cannot show what the "
       "rule buys; test shows it (docs/planning.md)"},
      {"stale_ms", "live only (answer age), not measurable offline: the built-in 300 ms, 9 frames at 30 fps"}};
  auto text = client::policy_file_json(fit->thresholds, ev.dump());
  if (!text) return text.status();
  std::ofstream out(a.fit_policy);
  out << *text;
  if (!out) return unavailable(a.fit_policy + ": cannot write the policy file");
  in.policy = client::ResolvedPolicy{};
  in.policy.thresholds = fit->thresholds;
  in.policy.source = a.fit_policy;
  in.fitted = std::move(*fit);
  std::cerr << "curbside-eval-planner: wrote " << a.fit_policy << " (" << in.fitted->evaluated
            << " policies scored on validation)\n";
  return Status::ok_status();
}

// The served policy and its variants: validation (every pedestrian) and test, per group.
void write_rule_ablation(Report& r, const Inputs& in) {
  std::vector<size_t> rows{r.index_of("Curbside policy (served)")};
  for (size_t pi = 0; pi < r.policies.size(); ++pi) {
    if (!r.policies[pi].rule.empty()) rows.push_back(pi);
  }
  r.md << "\n**Each rule of the served policy, with and without** (policy: " << in.policy.source
       << ")\n\nValidation, every pedestrian (where the policy is chosen):\n\n"
       << "| policy | false-yield | false-caution | recall | caution while crossing | mean delay (s) | miss rate |\n"
       << "|---|---:|---:|---:|---:|---:|---:|\n";
  for (size_t pi : rows) {
    const PlanningMeasures& m = r.policies[pi].val_measures;
    r.md << "| " << r.policies[pi].name << " | " << f3(m.false_yield) << " | " << f3(m.false_caution) << " | "
         << f3(m.recall) << " | " << f3(m.caution_label1) << " | " << f3(m.mean_delay_s) << " | " << f3(m.miss_rate)
         << " |\n";
    r.js["rules"][r.policies[pi].name]["validation"] = measures_json(m);
  }
  for (size_t g = 0; g < kNumGroups; ++g) {
    r.md << "\nTest, " << kGroups[g].name << ":\n\n"
         << "| policy | false-yield | false-caution | recall | caution while crossing | mean delay (s) | miss rate |\n"
         << "|---|---:|---:|---:|---:|---:|---:|\n";
    for (size_t pi : rows) {
      const auto v = pick(r.at(pi, g));
      r.md << "| " << r.policies[pi].name << " | " << ci(v[1], r.interval(pi, g, 1)) << " | "
           << ci(v[2], r.interval(pi, g, 2)) << " | " << ci(v[0], r.interval(pi, g, 0)) << " | "
           << ci(v[5], r.interval(pi, g, 5)) << " | " << ci(v[3], r.interval(pi, g, 3)) << " | "
           << ci(v[4], r.interval(pi, g, 4)) << " |\n";
    }
  }
}

int run(const Args& a) {
  Inputs in;
  const Status loaded = load_inputs(a, in);
  if (!loaded.ok()) return fail(loaded);
  const Rules rules;
  if (!a.fit_policy.empty()) {
    const Status fitted = fit_and_write_policy(a, rules, in);
    if (!fitted.ok()) return fail(fitted);
  }
  auto policies = make_policies(a, in, rules);
  if (!policies) return fail(policies.status());
  for (Policy& p : *policies) {
    const Status s = operate(a, in, rules, p);
    if (!s.ok()) return fail(s);
  }
  const auto weights =
      eval::group_bootstrap_weights(static_cast<int>(in.tl_test->videos().size()), a.replicates, a.seed);
  Report r{a, rules, *policies, bootstrap(a, *policies, weights), {}, {}};
  r.js["features"] = a.features;
  r.js["lr_fitted_on"] = a.fit_on.empty() ? a.features : a.fit_on;
  r.js["predictions"] = a.predictions;
  r.js["target_false_yield"] = a.target;
  r.js["policy"] = in.policy.source;
  r.js["replicates"] = a.replicates;
  r.js["level"] = a.level;
  r.js["test_videos"] = in.tl_test->videos().size();
  r.md << "Thresholds matched on validation (" << in.val->n << " windows, " << in.tl_val->videos().size()
       << " videos) to a false-yield rate of at most " << f3(a.target) << "; scored on test (" << in.test->n
       << " windows, " << in.tl_test->videos().size() << " videos); " << static_cast<int>(a.level * 100)
       << " % intervals from " << a.replicates
       << " bootstrap replicates over test videos. Logistic regression fitted on the train split of "
       << (a.fit_on.empty() ? "the same draw" : a.fit_on) << " (" << in.fit_train->n << " windows).\n";
  write_group_tables(r);
  write_differences(r);
  write_rule_times(r);
  write_rule_ablation(r, in);
  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  const Status figures = write_figures(r);
  if (!figures.ok()) return fail(figures);
  const std::string md_path = (std::filesystem::path(a.out) / "report.md").string();
  const std::string js_path = (std::filesystem::path(a.out) / "report.json").string();
  std::ofstream mo(md_path);
  mo << r.md.str();
  std::ofstream jo(js_path);
  jo << r.js.dump(1) << "\n";
  if (!mo || !jo) return fail(unavailable(a.out + ": cannot write report.md / report.json"));
  std::cout << r.md.str() << "\nwrote " << md_path << ", " << js_path << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "curbside-eval-planner: planner decisions along pedestrian timelines against the synthetic truth, "
      "Curbside's policy beside a kinematic rule, logistic regression, the Bayes posterior, always-YIELD and "
      "always-GO (docs/planning.md).",
      "curbside-eval-planner"};
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  Args a;
  app.add_option("--features", a.features,
                 "feature dataset of a curbside-synth tree (curbside-data extract --state BUNDLE): the truth, "
                 "the tracks and the features; LR is fitted on its train split")
      ->type_name("DIR")
      ->required()
      ->check(non_empty);
  app.add_option("--predictions", a.predictions, "curbside-infer --input FEATURES --output CSV (val and test rows)")
      ->type_name("CSV")
      ->required()
      ->check(non_empty);
  app.add_option("--out", a.out, "directory for report.md, report.json and the PNG figures")
      ->type_name("DIR")
      ->required()
      ->check(non_empty);
  app.add_option("--tree", a.tree, "the curbside-synth tree: check its sidecar's p_label against the features")
      ->type_name("DIR")
      ->check(non_empty);
  app.add_option("--fit-on", a.fit_on,
                 "fit the logistic regression on this feature dataset's train split instead of --features' (same "
                 "schema; e.g. the draw the bundle was trained on)")
      ->type_name("DIR")
      ->check(non_empty);
  CLI::Option* policy_option =
      app.add_option("--policy", a.policy,
                     "the planner's policy file to score as served (default: --model's policy.json, else the built-in "
                     "policy)")
          ->type_name("FILE")
          ->check(non_empty);
  app.add_option("--model", a.model,
                 "the bundle the predictions came from: its policy.json is the default --policy, and a fitted "
                 "policy records its weights checksum")
      ->type_name("BUNDLE")
      ->check(non_empty);
  app.add_option("--fit-policy", a.fit_policy,
                 "choose the planner's policy on validation (docs/planning.md, \"Choosing the policy\"), write it to "
                 "FILE (e.g. BUNDLE/policy.json) and score it as served")
      ->type_name("FILE")
      ->check(non_empty)
      ->excludes(policy_option);
  app.add_option("--false-caution-budget", a.caution_budget,
                 "with --fit-policy: the false-caution rate the CAUTION rules may spend (default 0.15)")
      ->type_name("RATE")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--target-false-yield", a.target, "false-yield rate the thresholds are matched to (default 0.10)")
      ->type_name("RATE")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--replicates", a.replicates, "bootstrap replicates over test videos (default 1000; 0: none)")
      ->type_name("N")
      ->check(CLI::Range(0, 100000));
  app.add_option("--seed", a.seed, "bootstrap seed (default 1)")->type_name("N");
  app.add_option("--fps", a.fps, "frame rate of the timelines (default 30, PSI)")
      ->type_name("HZ")
      ->check(CLI::Range(1.0, 1000.0));
  app.add_option("--curve-points", a.curve_points, "thresholds per trade-off curve (default 101)")
      ->type_name("N")
      ->check(CLI::Range(2, 10000));
  app.footer(
      "Deterministic: the same inputs and seed give the same output. One thread.\n"
      "Exit codes: 0 done, 1 unreadable/corrupt input or a failed fit (named on stderr), 2 bad command line.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    return usage_error(e.what());
  }
  return run(a);
}
