#include "curbside/train/report_comparison.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "curbside/baselines/group_scores.hpp"

namespace curbside::train {
namespace {

baselines::WindowSet window_set(const ScaledSplit& s) {
  baselines::WindowSet w;
  w.label = s.label;
  w.shifted = s.shifted;
  w.bystander = s.bystander;
  w.keys = s.keys;
  return w;
}

// The groups of one split: each seed's point values and the best seed's intervals.
nlohmann::json split_scores(const std::vector<const std::vector<double>*>& p_cal, size_t best,
                            const ScaledSplit& split) {
  const baselines::WindowSet w = window_set(split);
  nlohmann::json per_seed = nlohmann::json::array();
  for (const auto* p : p_cal) per_seed.push_back(baselines::score_groups(*p, w, {0, 1, 0.95}));
  return {{"n", split.n}, {"per_seed", per_seed}, {"best_seed", baselines::score_groups(*p_cal[best], w, {})}};
}

// mean ± sample std over seeds of per_seed[k][group][metric].value.
std::string over_seeds(const nlohmann::json& per_seed, const std::string& group, const std::string& metric) {
  std::vector<double> v;
  for (const auto& s : per_seed) {
    const auto& x = s[group][metric]["value"];
    if (x.is_number()) v.push_back(x.get<double>());
  }
  if (v.empty()) return "n/a";
  double m = 0, ss = 0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  for (double x : v) ss += (x - m) * (x - m);
  const double sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3f ± %.3f", m, sd);
  return buf;
}

}  // namespace

nlohmann::json model_group_scores(const std::vector<SeedResult>& seeds, size_t best, const TrainingData& data,
                                  const ReportComparisons& comparisons) {
  nlohmann::json out = nlohmann::json::object();
  std::vector<const std::vector<double>*> val, test, holdout;
  for (const auto& s : seeds) {
    val.push_back(&s.val.p_cal);
    test.push_back(&s.test.p_cal);
  }
  if (data.val.n > 0 && seeds[best].val.p_cal.size() == data.val.label.size())
    out["val"] = split_scores(val, best, data.val);
  if (data.test.n > 0) out["test"] = split_scores(test, best, data.test);
  if (comparisons.holdout != nullptr && comparisons.holdout_predictions.size() == seeds.size()) {
    for (const auto& p : comparisons.holdout_predictions) holdout.push_back(&p.p_cal);
    out["holdout"] = split_scores(holdout, best, *comparisons.holdout);
  }
  return out;
}

void md_reference_learners(std::ostream& md, const nlohmann::json& model, const nlohmann::json& references) {
  if (!references.is_object() || !references.contains("splits")) return;
  md << "## Against reference learners (same features, same splits)\n\n"
        "L2 logistic regression and gradient-boosted trees fitted on the training split's raw streams and "
        "interaction products, standardised (curbside::baselines, hyper-parameters fixed a priori: "
        "docs/training.md, \"Reference learners\"). Pooled AUC and AUC within a pedestrian segment; the model's "
        "p_cal, mean ± std over seeds and its best seed; [95 % bootstrap interval over videos]. The holdout is "
        "scored only, never used for a choice.\n\n";
  md << "| split | group | AUC | model, seeds | model, best seed | logistic regression | boosted trees |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const char* split : {"val", "test", "holdout"}) {
    if (!references["splits"].contains(split) || !model.contains(split)) continue;
    const nlohmann::json& ref = references["splits"][split];
    const nlohmann::json& m = model[split];
    for (const char* group : {"all", "non_shifted", "ego_relevant", "bystanders"}) {  // evaluation order
      if (!m["best_seed"].contains(group)) continue;
      const nlohmann::json& best = m["best_seed"][group];
      for (const char* metric : {"auc", "auc_within_segment"}) {
        md << "| " << split << " | " << group << " (n " << best["n"] << ") | "
           << (std::string(metric) == "auc" ? "pooled" : "within segment") << " | "
           << over_seeds(m["per_seed"], group, metric) << " | " << baselines::format_estimate(best[metric]) << " | "
           << baselines::format_estimate(ref["logistic"][group][metric]) << " | "
           << baselines::format_estimate(ref["boosted_trees"][group][metric]) << " |\n";
      }
    }
  }
  md << "\n";
}

}  // namespace curbside::train
