// A score's AUCs on each evaluation group (window_groups.hpp) of one split, with bootstrap
// intervals over videos (video_bootstrap.hpp): the one table the reference learners and the
// model are compared on.
//   nlohmann::json j = score_groups(p, window_set(split), {});   // {"non_shifted": {...}, ...}
//   double auc = j["non_shifted"]["auc"]["value"];
//   std::string text = format_estimate(j["non_shifted"]["auc"]);  // "0.931 [0.899, 0.959]"
// Thread safety: pure function.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "curbside/baselines/video_bootstrap.hpp"
#include "curbside/baselines/window_groups.hpp"

namespace curbside::baselines {

// One AucEstimates::to_json() per group, keyed by the group's name. score has one value per
// window of `windows`; windows without keys count as a video and a segment each.
nlohmann::json score_groups(const std::vector<double>& score, const WindowSet& windows,
                            const BootstrapOptions& options);

// One estimate of score_groups() as text for a report table: "value [lo, hi]" to three
// decimals, "value" without an interval, "n/a" when there is no value.
std::string format_estimate(const nlohmann::json& estimate);

}  // namespace curbside::baselines
