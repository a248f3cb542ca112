// The report's comparison of the model with the reference learners (curbside::baselines): the
// model's AUCs on the same groups and splits as the references, and the report.md section that
// puts them side by side.
//   nlohmann::json model = model_group_scores(seeds, best, data, comparisons);
//   md_reference_learners(md, model, comparisons.references);
// Thread safety: pure functions over values (the second writes to the given stream).
#pragma once

#include <ostream>
#include <vector>

#include <nlohmann/json.hpp>

#include "curbside/train/report.hpp"

namespace curbside::train {

// The model's p_cal scored by baselines::score_groups (non-shifted windows, ego-relevant
// targets, bystanders; pooled and within-segment AUC) on val, test and, when given, the
// holdout: {"val": {"per_seed": [groups...], "best_seed": groups with bootstrap intervals over
// videos}, ...}.
nlohmann::json model_group_scores(const std::vector<SeedResult>& seeds, size_t best, const TrainingData& data,
                                  const ReportComparisons& comparisons);

// "## Against reference learners": per split and group, the model's mean ± std over seeds and
// its best seed with a 95 % interval beside logistic regression's and boosted trees'. Writes
// nothing when `references` is null.
void md_reference_learners(std::ostream& md, const nlohmann::json& model, const nlohmann::json& references);

}  // namespace curbside::train
