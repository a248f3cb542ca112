// curbside-baselines: fits the reference learners (L2 logistic regression, gradient-boosted
// trees; baselines/README.md) on a feature dataset's train split and prints their pooled and
// within-segment AUC, with 95 % bootstrap intervals over videos, on val, test and optionally a
// held-out dataset, by group (non-shifted windows, ego-relevant targets, bystanders). Given the
// model's answers (curbside-infer --input on the same datasets), it scores the model's p_cal in
// the same table, on the same groups and bootstrap.
//   curbside-baselines --data FEATURES [--holdout FEATURES2] [--out FILE.json] [--replicates N]
//                      [--predictions INFER.csv [--holdout-predictions INFER2.csv]]
// Exit codes: 0 done, 1 unreadable/corrupt input or a failed fit (named on stderr), 2 bad command line.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "curbside/baselines/group_scores.hpp"
#include "curbside/baselines/holdout.hpp"
#include "curbside/baselines/model_predictions.hpp"
#include "curbside/baselines/reference_learners.hpp"
#include "curbside/data/feature_dataset.hpp"

namespace {

using namespace curbside;

struct Args {
  std::string data, holdout, out, predictions, holdout_predictions;
  int replicates = 1000;
};

int usage_error(const std::string& message) {
  std::cerr << "curbside-baselines: " << message << " (see --help)\n";
  return 2;
}

int fail(const Status& s) {
  std::cerr << "curbside-baselines: " << s.to_string() << "\n";
  return 1;
}

std::string non_empty(const std::string& value) { return value.empty() ? "must not be empty" : ""; }

// One markdown table: a row per split (val, test, holdout) and learner, pooled and
// within-segment AUC per group in evaluation order.
void print_table(const nlohmann::json& result) {
  std::vector<std::string> groups;
  for (const char* g : {"all", "non_shifted", "ego_relevant", "bystanders"}) {
    for (const auto& split : result["splits"]) {
      if (split["logistic"].contains(g)) {
        groups.push_back(g);
        break;
      }
    }
  }
  std::cout << "| split | learner |";
  for (const auto& g : groups) std::cout << " " << g << " AUC | " << g << " within-segment |";
  std::cout << "\n|---|---|";
  for (size_t k = 0; k < groups.size(); ++k) std::cout << "---|---|";
  std::cout << "\n";
  for (const char* name : {"val", "test", "holdout"}) {
    if (!result["splits"].contains(name)) continue;
    const nlohmann::json& split = result["splits"][name];
    for (const char* learner : {"model", "logistic", "boosted_trees"}) {
      if (!split.contains(learner)) continue;
      std::cout << "| " << name << " (n " << split["n"] << ") | " << learner << " |";
      for (const auto& g : groups) {
        const nlohmann::json& e = split[learner][g];
        std::cout << " " << baselines::format_estimate(e["auc"]) << " | "
                  << baselines::format_estimate(e["auc_within_segment"]) << " |";
      }
      std::cout << "\n";
    }
  }
}

// The model's p_cal on `split` (curbside-infer's CSV) beside the references: splits[name].model,
// and model_rejected when the engine refused windows (scored 0.5).
Status score_model(const std::string& csv, const data::FeatureSplit& split,
                   const baselines::BootstrapOptions& bootstrap, nlohmann::json& result) {
  if (split.n == 0 || !result["splits"].contains(split.name)) return {};
  auto m = baselines::read_model_predictions(csv, split);
  if (!m) return m.status();
  result["splits"][split.name]["model"] = baselines::score_groups(m->p_cal, baselines::window_set(split), bootstrap);
  result["splits"][split.name]["model_rejected"] = m->rejected;
  if (m->rejected > 0) {
    std::fprintf(stderr, "curbside-baselines: %s: %lld of %lld %s windows refused by the engine, scored 0.5\n",
                 csv.c_str(), static_cast<long long>(m->rejected), static_cast<long long>(split.n), split.name.c_str());
  }
  return {};
}

int run(const Args& a) {
  const auto t0 = std::chrono::steady_clock::now();
  auto ds = data::load_feature_dataset(a.data);
  if (!ds) return fail(ds.status());
  data::FeatureSplit holdout;
  if (!a.holdout.empty()) {
    auto h = baselines::load_holdout(a.holdout, *ds);
    if (!h) return fail(h.status());
    holdout = std::move(h.value());
  }
  baselines::ReferenceParams params;
  params.bootstrap.replicates = a.replicates;
  auto refs = baselines::ReferenceLearners::fit(ds->split("train"), ds->schema, params);
  if (!refs) return fail(Status(refs.status().code(), a.data + ": " + refs.status().message()));
  const double fit_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  auto result = baselines::evaluate_references(*refs, {&ds->split("val"), &ds->split("test"), &holdout}, params);
  if (!result) return fail(result.status());
  (*result)["data"] = a.data;
  if (!a.holdout.empty()) (*result)["holdout"] = a.holdout;
  if (!a.predictions.empty()) {
    for (const data::FeatureSplit* s : {&ds->split("val"), &ds->split("test")}) {
      if (Status st = score_model(a.predictions, *s, params.bootstrap, *result); !st.ok()) return fail(st);
    }
    (*result)["predictions"] = a.predictions;
  }
  if (!a.holdout_predictions.empty()) {
    if (Status st = score_model(a.holdout_predictions, holdout, params.bootstrap, *result); !st.ok()) return fail(st);
    (*result)["holdout_predictions"] = a.holdout_predictions;
  }
  print_table(*result);
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("\n%lld training windows, %d features; load and fit %.1f s, total %.1f s (one thread)\n",
              static_cast<long long>(refs->n_train()), refs->features(), fit_s, total_s);
  if (!a.out.empty()) {
    std::ofstream out(a.out);
    out << result->dump(2) << "\n";
    if (!out) return fail(internal_error(a.out + ": write failed"));
    std::cout << "wrote " << a.out << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "curbside-baselines: the reference learners (L2 logistic regression, gradient-boosted trees) "
      "on a feature dataset, by group, with bootstrap intervals over videos.",
      "curbside-baselines"};
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  Args a;
  app.add_option("--data", a.data, "feature dataset (curbside-data extract): fit on train, score val and test")
      ->type_name("DIR")
      ->required()
      ->check(non_empty);
  app.add_option("--holdout", a.holdout,
                 "a second feature dataset, extracted with --data's extractor state (curbside-data extract "
                 "--state); all its splits are scored together")
      ->type_name("DIR")
      ->check(non_empty);
  app.add_option("--out", a.out, "also write the results as JSON")->type_name("FILE")->check(non_empty);
  auto* predictions = app.add_option("--predictions", a.predictions,
                                     "the model's answers for --data (curbside-infer --input FEATURES): its p_cal "
                                     "is scored on val and test beside the references")
                          ->type_name("FILE")
                          ->check(non_empty);
  app.add_option("--holdout-predictions", a.holdout_predictions,
                 "the model's answers for --holdout (curbside-infer --input FEATURES2)")
      ->type_name("FILE")
      ->check(non_empty)
      ->needs(predictions)
      ->needs("--holdout");
  app.add_option("--replicates", a.replicates, "bootstrap replicates over videos (default 1000; 0: no intervals)")
      ->type_name("N")
      ->check(CLI::Range(0, 100000));
  app.footer(
      "Hyper-parameters are fixed (baselines/README.md); one thread; the same inputs give the same output.\n"
      "Exit codes: 0 done, 1 unreadable/corrupt input or a failed fit (named on stderr), 2 bad command line.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    return usage_error(e.what());
  }
  return run(a);
}
