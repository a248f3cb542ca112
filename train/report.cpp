#include "curbside/train/report.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <ostream>
#include <utility>

#include "curbside/eval/calibration.hpp"
#include "curbside/eval/classification.hpp"
#include "curbside/eval/selective.hpp"
#include "curbside/train/report_comparison.hpp"
#include "curbside/train/report_figures.hpp"

namespace curbside::train {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// sigmoid((logit + bias) / tau) per sample.
std::vector<double> sigmoid_all(const std::vector<double>& logit, double bias = 0.0, double tau = 1.0) {
  std::vector<double> p(logit.size());
  for (size_t i = 0; i < logit.size(); ++i) p[i] = 1.0 / (1.0 + std::exp(-(logit[i] + bias) / tau));
  return p;
}

std::vector<int> predictions_at(const std::vector<double>& p, double t) {
  std::vector<int> out(p.size());
  for (size_t i = 0; i < p.size(); ++i) out[i] = p[i] >= t ? 1 : 0;
  return out;
}

// JSON has no NaN: store null.
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

double get(const nlohmann::json& j, const std::string& k) {
  return j.contains(k) && j[k].is_number() ? j[k].get<double>() : kNaN;
}

double mean_of(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x;
  return v.empty() ? std::numeric_limits<double>::quiet_NaN() : m / static_cast<double>(v.size());
}

// One group of test samples (all of them, a scene family, a role), with what its metrics need.
struct Group {
  std::vector<double> logit, p_cal, bayes, abstain;  // bayes empty without a posterior
  std::vector<int> label;
  std::vector<int> segment;  // the sample's pedestrian segment (video, track); empty without keys
};

// `segment`: segment_ids(test), or empty when the split has no keys.
template <class Keep>
Group gather(const SeedResult& r, const ScaledSplit& test, const std::vector<int>& segment, Keep keep) {
  Group g;
  for (size_t i = 0; i < test.label.size(); ++i) {
    if (!keep(i)) continue;
    if (!segment.empty()) g.segment.push_back(segment[i]);
    g.logit.push_back(r.test.logit[i]);
    g.p_cal.push_back(r.test.p_cal[i]);
    g.abstain.push_back(r.test.abstain[i]);
    g.label.push_back(test.label[i]);
    if (!test.bayes_posterior.empty()) g.bayes.push_back(test.bayes_posterior[i]);
  }
  return g;
}

double mean_of(const std::vector<int>& v) { return mean_of(std::vector<double>(v.begin(), v.end())); }

// A group's metrics as keys with `suffix`: label base rate, mean p_cal, AUC (and the Bayes
// posterior's), the AUC within pedestrian segments (eval::within_group_auc), class-1 ECE,
// abstain rate, and ece_class1_test_fit_bound, the class-1 ECE after a bias and tau fitted on
// this group itself: how far temperature scaling could go at best. The bound is a diagnostic and
// never decides anything (the bundle's tau is fitted on validation).
void add_group_metrics(const Group& g, const std::string& suffix, nlohmann::json& j) {
  j["n" + suffix] = g.label.size();
  j["base_rate" + suffix] = num(mean_of(g.label));
  j["mean_p_cal" + suffix] = num(mean_of(g.p_cal));
  j["auc" + suffix] = num(eval::auc_roc(g.p_cal, g.label));
  if (!g.bayes.empty()) j["bayes_auc" + suffix] = num(eval::auc_roc(g.bayes, g.label));
  if (!g.segment.empty()) {
    j["auc_within_segment" + suffix] = num(eval::within_group_auc(g.p_cal, g.label, g.segment));
    if (!g.bayes.empty())
      j["bayes_auc_within_segment" + suffix] = num(eval::within_group_auc(g.bayes, g.label, g.segment));
  }
  j["abstain_rate" + suffix] = num(mean_of(g.abstain));
  double ece = kNaN, bound = kNaN;
  if (!g.label.empty()) {
    ece = eval::ece_class1(g.p_cal, g.label);
    const eval::BiasTemperature bt = eval::fit_bias_temperature(g.logit, g.label);
    bound = eval::ece_class1(sigmoid_all(g.logit, bt.bias, bt.tau), g.label);
  }
  j["ece_class1_cal" + suffix] = num(ece);
  j["ece_class1_test_fit_bound" + suffix] = num(bound);
}

std::string pm(const nlohmann::json& ms, const std::string& k, int prec = 3) {
  if (!ms.contains(k) || ms[k]["mean"].is_null()) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f ± %.*f", prec, ms[k]["mean"].get<double>(), prec,
                ms[k]["std"].is_null() ? 0.0 : ms[k]["std"].get<double>());
  return buf;
}

}  // namespace

nlohmann::json summarise_seed(const SeedResult& r, const ScaledSplit& test) {
  nlohmann::json j;
  const std::vector<int>& y = test.label;
  if (y.empty()) return j;
  const std::vector<double> p_raw = sigmoid_all(r.test.logit);
  const auto pred = predictions_at(r.test.p_cal, r.threshold);
  const eval::Confusion c = eval::confusion(pred, y);
  j["seed"] = r.seed;
  j["accuracy"] = num(eval::accuracy(c));
  j["f1"] = num(eval::f1(c));
  // PSI's ranking score: the mean of both classes' F1 (data/psi_eval.hpp).
  j["macro_f1"] = num((eval::per_class(c).cls[0].f1 + eval::per_class(c).cls[1].f1) / 2);
  j["ap"] = num(eval::average_precision(r.test.p_cal, y));
  j["mcc"] = num(eval::mcc(c));
  const auto pc = eval::per_class(c);
  for (int k = 0; k < 2; ++k) {
    const std::string s = "class" + std::to_string(k) + "_";
    j[s + "precision"] = num(pc.cls[k].precision);
    j[s + "recall"] = num(pc.cls[k].recall);
    j[s + "f1"] = num(pc.cls[k].f1);
  }
  j["brier_raw"] = num(eval::brier(p_raw, y));
  j["brier_cal"] = num(eval::brier(r.test.p_cal, y));
  j["ece_class1_raw"] = num(eval::ece_class1(p_raw, y));
  j["ece_conf_raw"] = num(eval::ece_confidence(p_raw, y));
  j["ece_conf_cal"] = num(eval::ece_confidence(r.test.p_cal, y));
  j["nll_raw"] = num(eval::nll_logits(r.test.logit, y, 1.0));
  j["nll_cal"] = num(eval::nll_logits(r.test.logit, y, r.tau));
  j["tau"] = r.tau;
  j["logit_bias"] = r.logit_bias;
  j["threshold"] = r.threshold;
  j["abstain_threshold"] = r.abstain_threshold;
  j["val_f1"] = r.val_f1;
  j["val_auc"] = num(r.val_auc);
  // Error detection: does the score flag wrong predictions?
  std::vector<int> wrong(y.size()), correct(y.size());
  for (size_t i = 0; i < y.size(); ++i) {
    wrong[i] = pred[i] != y[i];
    correct[i] = 1 - wrong[i];
  }
  const std::pair<const char*, const std::vector<double>*> scores[3] = {
      {"kl_score", &r.test.kl_score}, {"d2", &r.test.d2}, {"d2_cc", &r.test.d2_cc}};
  for (const auto& [name, s] : scores) {
    j[std::string("error_auroc_") + name] = num(eval::auc_roc(*s, wrong));
    j[std::string("error_auprc_") + name] = num(eval::average_precision(*s, wrong));
  }
  for (int cov : {100, 90, 80}) {
    j["acc_at_" + std::to_string(cov)] = num(eval::accuracy_at_coverage(r.test.d2_cc, correct, cov / 100.0));
  }
  j["aurc_d2_cc"] = num(eval::aurc(eval::risk_coverage_curve(r.test.d2_cc, correct)));
  // n, auc, bayes_auc, ece_class1_cal, abstain_rate, base_rate, ... of the whole split.
  const std::vector<int> segment = test.keys.size() == y.size() ? segment_ids(test) : std::vector<int>{};
  const Group all = gather(r, test, segment, [](size_t) { return true; });
  add_group_metrics(all, "", j);
  if (!all.bayes.empty()) {
    const eval::ThresholdChoice best = eval::search_threshold(all.bayes, y);
    const eval::PerClassReport bc = eval::per_class(eval::confusion_at(all.bayes, y, best.threshold));
    j["bayes_f1_best_threshold"] = num(best.f1);
    j["bayes_macro_f1_best_threshold"] = num((bc.cls[0].f1 + bc.cls[1].f1) / 2);
  }
  if (!test.shifted.empty()) {
    std::vector<int> sh(test.shifted.begin(), test.shifted.end());
    j["ood_auroc_d2"] = num(eval::auc_roc(r.test.d2, sh));
    j["ood_auroc_d2_cc"] = num(eval::auc_roc(r.test.d2_cc, sh));
    add_group_metrics(gather(r, test, segment, [&](size_t i) { return !test.shifted[i]; }), "_in_distribution", j);
    add_group_metrics(gather(r, test, segment, [&](size_t i) { return test.shifted[i]; }), "_shifted", j);
    // By role, on non-shifted scenes only, so that the family shift does not blur the roles.
    if (!test.bystander.empty()) {
      add_group_metrics(gather(r, test, segment, [&](size_t i) { return !test.shifted[i] && !test.bystander[i]; }),
                        "_ego_relevant", j);
      add_group_metrics(gather(r, test, segment, [&](size_t i) { return !test.shifted[i] && test.bystander[i]; }),
                        "_bystander", j);
    }
  }
  return j;
}

nlohmann::json mean_std(const std::vector<nlohmann::json>& per_seed) {
  nlohmann::json out = nlohmann::json::object();
  if (per_seed.empty()) return out;
  for (const auto& kv : per_seed[0].items()) {
    if (!kv.value().is_number() && !kv.value().is_null()) continue;
    std::vector<double> v;
    for (const auto& s : per_seed) {
      const double x = get(s, kv.key());
      if (std::isfinite(x)) v.push_back(x);
    }
    if (v.empty()) {
      out[kv.key()] = {{"mean", nullptr}, {"std", nullptr}, {"n", 0}};
      continue;
    }
    double m = 0;
    for (double x : v) m += x;
    m /= static_cast<double>(v.size());
    double ss = 0;
    for (double x : v) ss += (x - m) * (x - m);
    const double sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
    out[kv.key()] = {{"mean", m}, {"std", sd}, {"n", v.size()}};
  }
  return out;
}

namespace {

// The label base rate of each split: a validation split whose rate differs from test's moves
// the intercept fitted there (--fit-bias) away from what test needs.
nlohmann::json split_base_rates(const TrainingData& data) {
  nlohmann::json splits = nlohmann::json::object();
  for (const ScaledSplit* sp : {&data.train, &data.val, &data.test}) {
    splits[sp->name] = {{"n", sp->n}, {"base_rate", num(mean_of(sp->label))}};
  }
  return splits;
}

Status write_json(const nlohmann::json& j, const fs::path& file) {
  std::ofstream out(file);
  out << j.dump(2) << "\n";
  if (!out) return internal_error(file.string() + ": write failed");
  return Status();
}

// predictions_test.csv: one row per test sample of the best seed `b`; the synthetic data's
// columns (bayes_posterior, shifted, bystander) only where the split has them.
Status write_predictions_csv(const SeedResult& b, const ScaledSplit& test, const fs::path& file) {
  std::ofstream csv(file);
  const bool synth = !test.bayes_posterior.empty(), roles = synth && !test.bystander.empty();
  csv << "video,track,frame,label,soft_label,p_raw,p_cal,kl_score,d2,d2_cc,abstain";
  if (synth) csv << ",bayes_posterior,shifted";
  if (roles) csv << ",bystander";
  csv << "\n";
  char buf[256];
  for (int64_t i = 0; i < test.n; ++i) {
    const size_t k = static_cast<size_t>(i);
    const auto& key = k < test.keys.size() ? test.keys[k] : data::SampleKey{};
    std::snprintf(buf, sizeof buf, "%s,%s,%d,%d,%.6g,%.9g,%.9g,%.9g,%.9g,%.9g,%d", key.video.c_str(), key.track.c_str(),
                  key.frame, test.label[k],
                  k < test.soft_label.size() ? test.soft_label[k] : static_cast<float>(test.label[k]),
                  1.0 / (1.0 + std::exp(-b.test.logit[k])), b.test.p_cal[k], b.test.kl_score[k], b.test.d2[k],
                  b.test.d2_cc[k], static_cast<int>(b.test.abstain[k]));
    csv << buf;
    if (synth) {
      std::snprintf(buf, sizeof buf, ",%.9g,%d", test.bayes_posterior[k],
                    k < test.shifted.size() ? static_cast<int>(test.shifted[k]) : 0);
      csv << buf;
    }
    if (roles) csv << ',' << static_cast<int>(test.bystander[k]);
    csv << "\n";
  }
  if (!csv) return internal_error(file.string() + ": write failed");
  return Status();
}

// attention_low_risk.png and attention_high_risk.png: the test samples of the lowest and the
// highest p_cal (the first of ties).
bool write_attention_figures(const SeedResult& b, const ScaledSplit& test, const fs::path& dir) {
  size_t lo = 0, hi = 0;
  for (size_t i = 0; i < b.test.p_cal.size(); ++i) {
    if (b.test.p_cal[i] < b.test.p_cal[lo]) lo = i;
    if (b.test.p_cal[i] > b.test.p_cal[hi]) hi = i;
  }
  char title[160];
  std::snprintf(title, sizeof title, "Low-risk test sample #%zu: p_cal %.3f, label %d", lo, b.test.p_cal[lo],
                test.label[lo]);
  const bool ok = plot_attention(b.test.attn.data() + lo * 16, title, dir / "attention_low_risk.png");
  std::snprintf(title, sizeof title, "High-risk test sample #%zu: p_cal %.3f, label %d", hi, b.test.p_cal[hi],
                test.label[hi]);
  return plot_attention(b.test.attn.data() + hi * 16, title, dir / "attention_high_risk.png") && ok;
}

// Every PNG figure of the best seed `b`; false if one could not be written (all are tried).
bool write_figures(const SeedResult& b, const ScaledSplit& test, const fs::path& dir) {
  const std::vector<int>& y = test.label;
  const auto pred = predictions_at(b.test.p_cal, b.threshold);
  std::vector<int> correct(y.size());
  for (size_t i = 0; i < y.size(); ++i) correct[i] = pred[i] == y[i];
  bool ok = plot_reliability(sigmoid_all(b.test.logit), b.test.p_cal, b.tau, y, dir / "reliability.png");
  ok = plot_risk_coverage(b.test.d2_cc, correct, dir / "risk_coverage.png") && ok;
  ok = plot_roc(b.test.p_cal, y, test.bayes_posterior, dir / "roc.png") && ok;
  return write_attention_figures(b, test, dir) && ok;
}

// ---- report.md, one function per section; `ms` is mean_std() over the seeds ----

void md_header(std::ostream& md, size_t n_seeds, uint64_t best_seed, const TrainingData& data,
               const nlohmann::json& run) {
  md << "# Curbside training report\n\n";
  md << "Preset `" << run.value("preset", "?") << "`, " << n_seeds << " seed(s), data `" << run.value("data", "?")
     << "`";
  if (data.ablated_stream >= 0)
    md << ", **ablated stream: " << to_string(static_cast<Stream>(data.ablated_stream)) << "**";
  md << ". Test split n = " << data.test.n << ". Best seed (by validation F1, never test): " << best_seed
     << ". Values are mean ± sample std over seeds on the test split (metrics.json has every seed).\n\n";
}

void md_classification(std::ostream& md, const nlohmann::json& ms) {
  md << "## Classification (threshold chosen on validation, applied to p_cal)\n\n";
  md << "| metric | value |\n|---|---|\n";
  for (const char* k : {"accuracy", "f1", "macro_f1", "auc", "ap", "mcc"}) {
    md << "| " << (std::string(k) == "f1" ? "f1 (class 1)" : k) << " | " << pm(ms, k) << " |\n";
  }
  md << "\n| class | precision | recall | F1 |\n|---|---|---|---|\n";
  for (int k = 0; k < 2; ++k) {
    const std::string s = "class" + std::to_string(k) + "_";
    md << "| " << (k ? "crossing (1)" : "not crossing (0)") << " | " << pm(ms, s + "precision") << " | "
       << pm(ms, s + "recall") << " | " << pm(ms, s + "f1") << " |\n";
  }
}

// The calibration table, tau, the base rates of the splits (`splits`: split_base_rates) and the
// test-fitted ECE bound.
void md_calibration(std::ostream& md, const nlohmann::json& ms, const nlohmann::json& splits,
                    const TrainingData& data) {
  md << "\n## Calibration (raw vs tau-scaled; ECE with 15 equal-width bins)\n\n";
  md << "| metric | raw | tau-scaled |\n|---|---|---|\n";
  md << "| Brier | " << pm(ms, "brier_raw") << " | " << pm(ms, "brier_cal") << " |\n";
  md << "| ECE (class-1 prob.) | " << pm(ms, "ece_class1_raw") << " | " << pm(ms, "ece_class1_cal") << " |\n";
  md << "| ECE (confidence) | " << pm(ms, "ece_conf_raw") << " | " << pm(ms, "ece_conf_cal") << " |\n";
  md << "| NLL | " << pm(ms, "nll_raw") << " | " << pm(ms, "nll_cal") << " |\n";
  md << "\ntau = " << pm(ms, "tau") << ". ![reliability](reliability.png)\n\n";
  md << "Label base rate (fraction crossing):";
  for (const ScaledSplit* sp : {&data.train, &data.val, &data.test}) {
    const auto& rate_json = splits[sp->name]["base_rate"];
    char rate[32] = "n/a";
    if (rate_json.is_number()) std::snprintf(rate, sizeof rate, "%.3f", rate_json.get<double>());
    md << " " << sp->name << " " << rate;
  }
  md << "; mean tau-scaled p on test " << pm(ms, "mean_p_cal")
     << ". Class-1 ECE after a bias and tau fitted on the test "
        "split itself (a bound on what temperature scaling can reach; never used): "
     << pm(ms, "ece_class1_test_fit_bound") << ".\n\n";
}

// Calibration by scene family (and role, where the data has bystanders); only for data with
// shifted scenes.
void md_calibration_by_group(std::ostream& md, const nlohmann::json& ms) {
  if (!ms.contains("ece_class1_cal_shifted")) return;
  std::vector<std::pair<const char*, const char*>> groups = {{"non-shifted", "_in_distribution"},
                                                             {"shifted", "_shifted"}};
  if (ms.contains("ece_class1_cal_bystander")) {
    groups.insert(groups.end(),
                  {{"non-shifted ego-relevant", "_ego_relevant"}, {"non-shifted bystanders", "_bystander"}});
  }
  md << "| by scene family and role |";
  for (const auto& g : groups) md << " " << g.first << " |";
  md << "\n|---|";
  for (size_t k = 0; k < groups.size(); ++k) md << "---|";
  md << "\n";
  for (const auto& [label, key] : std::initializer_list<std::pair<const char*, const char*>>{
           {"test windows", "n"},
           {"label base rate", "base_rate"},
           {"mean tau-scaled p", "mean_p_cal"},
           {"ECE (class-1 prob., tau-scaled)", "ece_class1_cal"},
           {"ECE bound (bias and tau fitted on this group of test)", "ece_class1_test_fit_bound"},
           {"abstain rate", "abstain_rate"}}) {
    md << "| " << label << " |";
    for (const auto& g : groups) {
      const std::string k = std::string(key) + g.second;
      // The window count is the same for every seed: no "± 0".
      const bool count = std::string(key) == "n" && ms.contains(k) && ms[k]["mean"].is_number();
      md << " " << (count ? std::to_string(std::lround(ms[k]["mean"].get<double>())) : pm(ms, k)) << " |";
    }
    md << "\n";
  }
  md << "\n";
}

// What *raw* means when an intercept was folded into the logit layer (--fit-bias).
void md_fit_bias_note(std::ostream& md, const nlohmann::json& ms) {
  if (ms.contains("logit_bias") && ms["logit_bias"]["mean"].is_number() &&
      ms["logit_bias"]["mean"].get<double>() != 0.0) {
    md << "Trained with `--fit-bias`: an intercept (" << pm(ms, "logit_bias")
       << ") was fitted with tau on validation and folded into the logit layer, so *raw* here is "
          "the exported logit with that intercept, before tau.\n\n";
  }
}

void md_error_detection(std::ostream& md, const nlohmann::json& ms) {
  md << "## Error detection and selective prediction\n\n";
  md << "| score | AUROC (flags wrong predictions) | AUPRC |\n|---|---|---|\n";
  for (const char* k : {"kl_score", "d2", "d2_cc"}) {
    md << "| " << k << " | " << pm(ms, std::string("error_auroc_") + k) << " | "
       << pm(ms, std::string("error_auprc_") + k) << " |\n";
  }
  md << "\n| coverage (ranked by D2_cc) | accuracy |\n|---|---|\n";
  for (int cov : {100, 90, 80}) md << "| " << cov << " % | " << pm(ms, "acc_at_" + std::to_string(cov)) << " |\n";
  md << "\nAbstain rate on test at the validation threshold (target coverage 0.9): " << pm(ms, "abstain_rate")
     << ". ![risk-coverage](risk_coverage.png) ![roc](roc.png)\n\n";
}

// One row of the Bayes table: the model and the posterior on test, and on the holdout when `hs`
// (the holdout's mean_std) is not null.
void md_bayes_row(std::ostream& md, const char* label, const nlohmann::json& ms, const nlohmann::json& hs,
                  const std::string& model_key, const std::string& bayes_key) {
  md << "| " << label << " | " << pm(ms, model_key) << " | " << pm(ms, bayes_key) << " |";
  if (!hs.is_null()) md << " " << pm(hs, model_key) << " | " << pm(hs, bayes_key) << " |";
  md << "\n";
}

// The model against the generator's Bayes posterior; only for synthetic data. `hs`: the
// holdout's mean_std over seeds, or null.
void md_bayes(std::ostream& md, const nlohmann::json& ms, const nlohmann::json& hs) {
  if (!ms.contains("bayes_auc")) return;
  md << "## Against the generator's Bayes posterior (synthetic data)\n\n";
  md << "| | model | Bayes posterior |";
  if (!hs.is_null()) md << " model, holdout | Bayes posterior, holdout |";
  md << "\n|---|---|---|" << (hs.is_null() ? "" : "---|---|") << "\n";
  md_bayes_row(md, "AUC (all test)", ms, hs, "auc", "bayes_auc");
  if (ms.contains("auc_in_distribution")) {
    md_bayes_row(md, "AUC (non-shifted test)", ms, hs, "auc_in_distribution", "bayes_auc_in_distribution");
    md_bayes_row(md, "AUC (shifted test)", ms, hs, "auc_shifted", "bayes_auc_shifted");
  }
  if (ms.contains("auc_bystander")) {
    md_bayes_row(md, "AUC (non-shifted, ego-relevant targets)", ms, hs, "auc_ego_relevant", "bayes_auc_ego_relevant");
    md_bayes_row(md, "AUC (non-shifted, bystanders)", ms, hs, "auc_bystander", "bayes_auc_bystander");
  }
  if (ms.contains("auc_within_segment_in_distribution")) {
    // Ranking a pedestrian's own windows over time: does the score follow the label's changes?
    md_bayes_row(md,
                 "AUC within a pedestrian segment (non-shifted; window-weighted mean over segments with both labels)",
                 ms, hs, "auc_within_segment_in_distribution", "bayes_auc_within_segment_in_distribution");
  }
  md_bayes_row(md, "F1 (class 1; Bayes: best 0.01-grid threshold on the split, an upper reference)", ms, hs, "f1",
               "bayes_f1_best_threshold");
  md_bayes_row(md, "macro F1 (PSI's score; Bayes at the same threshold)", ms, hs, "macro_f1",
               "bayes_macro_f1_best_threshold");
  md << "\n";
  if (!hs.is_null()) {
    md << "The holdout is a second dataset featurised with the training dataset's extractor state (`--holdout`); "
          "the model keeps the threshold, tau and abstain threshold fitted on validation.\n\n";
  }
}

// Out-of-distribution detection of shifted scenes (only for data with them), the attention
// figures and where the per-sample predictions are.
void md_ood_and_attention(std::ostream& md, const nlohmann::json& ms) {
  if (ms.contains("ood_auroc_d2")) {
    md << "Out-of-distribution AUROC for `shifted` scenes: D2 " << pm(ms, "ood_auroc_d2") << ", D2_cc "
       << pm(ms, "ood_auroc_d2_cc") << ".\n\n";
  }
  md << "## Attention (4×4, head-averaged cross-stream attention of the best seed)\n\n"
        "![low](attention_low_risk.png) ![high](attention_high_risk.png)\n\n";
  md << "Per-sample predictions: `predictions_test.csv` (best seed).\n";
}

// `hs`: the holdout's mean_std (or null); `comparison`: {"model", "references"} (or null).
Status write_markdown(const fs::path& file, const nlohmann::json& ms, const nlohmann::json& hs,
                      const nlohmann::json& comparison, const nlohmann::json& splits, size_t n_seeds,
                      uint64_t best_seed, const TrainingData& data, const nlohmann::json& run) {
  std::ofstream md(file);
  md_header(md, n_seeds, best_seed, data, run);
  md_classification(md, ms);
  md_calibration(md, ms, splits, data);
  md_calibration_by_group(md, ms);
  md_fit_bias_note(md, ms);
  md_error_detection(md, ms);
  md_bayes(md, ms, hs);
  if (comparison.is_object()) md_reference_learners(md, comparison["model"], comparison["references"]);
  md_ood_and_attention(md, ms);
  if (!md) return internal_error(file.string() + ": write failed");
  return Status();
}

}  // namespace

Status write_report(const std::vector<SeedResult>& seeds, size_t best, const TrainingData& data,
                    const nlohmann::json& run, const std::string& dir_name, const ReportComparisons& comparisons) {
  const fs::path dir(dir_name);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return invalid_argument(dir_name + ": cannot create report directory: " + ec.message());
  const ScaledSplit& test = data.test;
  if (test.n == 0) return not_found("report: the dataset has no test split");
  std::vector<nlohmann::json> per_seed;
  per_seed.reserve(seeds.size());
  for (const auto& s : seeds) per_seed.push_back(summarise_seed(s, test));
  const nlohmann::json ms = mean_std(per_seed);
  const SeedResult& b = seeds[best];
  const nlohmann::json splits = split_base_rates(data);
  nlohmann::json metrics_json = {
      {"run", run},       {"best_seed", b.seed}, {"selection", "max val F1, ties max val AUC"},
      {"splits", splits}, {"test_mean_std", ms}, {"test_per_seed", per_seed}};
  nlohmann::json hs;  // the holdout's mean_std, null without one
  if (comparisons.holdout != nullptr && comparisons.holdout_predictions.size() == seeds.size()) {
    std::vector<nlohmann::json> holdout_per_seed;
    for (size_t k = 0; k < seeds.size(); ++k) {
      SeedResult on_holdout = seeds[k];
      on_holdout.test = comparisons.holdout_predictions[k];
      holdout_per_seed.push_back(summarise_seed(on_holdout, *comparisons.holdout));
    }
    hs = mean_std(holdout_per_seed);
    metrics_json["holdout"] = {{"n", comparisons.holdout->n}, {"mean_std", hs}, {"per_seed", holdout_per_seed}};
  }
  nlohmann::json comparison;  // null without reference learners
  if (comparisons.references.is_object()) {
    comparison = {{"model", model_group_scores(seeds, best, data, comparisons)},
                  {"references", comparisons.references}};
    metrics_json["comparison"] = comparison;
  }
  CURBSIDE_RETURN_IF_ERROR(write_json(metrics_json, dir / "metrics.json"));
  CURBSIDE_RETURN_IF_ERROR(write_predictions_csv(b, test, dir / "predictions_test.csv"));
  if (!write_figures(b, test, dir)) return internal_error(dir_name + ": writing a PNG figure failed");
  return write_markdown(dir / "report.md", ms, hs, comparison, splits, seeds.size(), b.seed, data, run);
}

}  // namespace curbside::train
