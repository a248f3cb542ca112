// The evaluation report of a multi-seed training run: metrics.json, report.md, the per-sample
// test CSV and PNG figures (reliability diagram, risk–coverage curve, ROC, 4×4 attention
// heatmaps of a low-risk and a high-risk test sample), computed from the seeds' results.
//   nlohmann::json s = summarise_seed(result, data.test);
//   Status st = write_report(results, best, data, run_info, "out/report");
//   Status st2 = write_report(results, best, data, run_info, "out/report", comparisons);  // + reference learners
// Thread safety: pure functions over values (writes files only under the given directory).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "curbside/base/status.hpp"
#include "curbside/train/seed_result.hpp"
#include "curbside/train/training_data.hpp"

namespace curbside::train {

// Every scalar test metric of one seed, by name ("accuracy", "f1", "auc", "ece_class1_cal", ...).
// NaN where undefined (e.g. AUC with one class; Bayes metrics without a posterior).
nlohmann::json summarise_seed(const SeedResult& r, const ScaledSplit& test);

// mean and sample standard deviation (n - 1) per metric over seeds.
nlohmann::json mean_std(const std::vector<nlohmann::json>& per_seed);

// What the report compares the model with beyond the Bayes posterior, all optional.
struct ReportComparisons {
  // baselines::evaluate_references() of the training dataset's val and test splits (and the
  // held-out one, named "holdout"); null: no reference learners in the report.
  nlohmann::json references;
  // A held-out dataset scaled with the training scalers (named "holdout"), and each seed's
  // predictions on it after that seed's fits (apply_fits), in the order of `seeds`; scored
  // only, never used for a choice.
  const ScaledSplit* holdout = nullptr;
  std::vector<Predictions> holdout_predictions;
};

// Writes metrics.json, report.md, predictions_test.csv, reliability.png, risk_coverage.png,
// roc.png, attention_low_risk.png, attention_high_risk.png into `dir` (created).
// `run` is free-form provenance (preset, options, data dir, timings) copied into metrics.json.
// With `comparisons`, metrics.json and report.md also carry the reference learners and the
// model's scores beside them ("comparison"), and the held-out dataset.
Status write_report(const std::vector<SeedResult>& seeds, size_t best, const TrainingData& data,
                    const nlohmann::json& run, const std::string& dir, const ReportComparisons& comparisons = {});

}  // namespace curbside::train
