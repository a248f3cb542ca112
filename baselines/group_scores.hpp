// A score's AUCs on each evaluation group (window_groups.hpp) of one split, with bootstrap
// intervals over videos (video_bootstrap.hpp): the one table the reference learners and the
// model are compared on.
//   nlohmann::json j = score_groups(p, window_set(split), {});   // {"non_shifted": {...}, ...}
//   double auc = j["non_shifted"]["auc"]["value"];
// Thread safety: pure function.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "curbside/baselines/video_bootstrap.hpp"
#include "curbside/baselines/window_groups.hpp"

namespace curbside::baselines {

// One AucEstimates::to_json() per group, keyed by the group's name. score has one value per
// window of `windows`; windows without keys count as a video and a segment each.
nlohmann::json score_groups(const std::vector<double>& score, const WindowSet& windows,
                            const BootstrapOptions& options);

}  // namespace curbside::baselines
