// Bootstrap intervals over videos for the pooled AUC and the AUC within pedestrian segments
// (eval::within_group_auc). The windows of one video are strongly correlated, so a replicate
// draws videos with replacement and keeps all their windows (a video drawn k times weighs k).
// Each replicate's AUCs are computed from per-window weights, without copying windows; the
// interval is the percentile interval of the replicates (numpy-linear quantiles).
//   AucEstimates e = bootstrap_auc(score, label, video, segment, {});
//   double lo = e.pooled.lo, hi = e.pooled.hi;
// Thread safety: pure functions; the generator is seeded from the options (deterministic).
#pragma once

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

namespace curbside::baselines {

struct BootstrapOptions {
  int replicates = 1000;  // 0: point estimates only (lo and hi are NaN)
  uint64_t seed = 1;      // std::mt19937_64; a video is drawn as engine() % videos
  double level = 0.95;    // central interval
};

struct Estimate {
  double value, lo, hi;            // NaN where undefined
  nlohmann::json to_json() const;  // {"value", "lo", "hi"}, null for NaN
};

struct AucEstimates {
  Estimate pooled, within_segment;
  int64_t n = 0;
  int videos = 0, segments = 0;
  nlohmann::json to_json() const;
};

// score, label (0/1), video and segment ids (any ints; equal id = same video / segment) have one
// entry per window. Replicates whose AUC is undefined (one class) are left out of the interval.
AucEstimates bootstrap_auc(const std::vector<double>& score, const std::vector<int>& label,
                           const std::vector<int>& video, const std::vector<int>& segment,
                           const BootstrapOptions& options);

// AUC-ROC with a weight per window (ties at their average rank): sum over positive-negative
// pairs of w_p·w_n·[s_p > s_n] (+ 1/2 for a tie), over sum w_p · sum w_n. With unit weights it
// equals eval::auc_roc. NaN when either class has zero weight.
double weighted_auc(const std::vector<double>& score, const std::vector<int>& label, const std::vector<double>& weight);

}  // namespace curbside::baselines
