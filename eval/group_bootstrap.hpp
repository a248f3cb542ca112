// Bootstrap over groups (videos) for any statistic that is a weighted sum over groups: each
// replicate draws G groups with replacement and gives each group the number of times it was
// drawn, so a statistic recomputed with those weights needs no copy of the samples. The draws
// are those of baselines/video_bootstrap.hpp (std::mt19937_64 seeded once, a group drawn as
// engine() % G), so the same seed draws the same videos there and here.
//   auto w = group_bootstrap_weights(n_videos, 1000, 1);     // w[r][g]: replicate r, group g
//   Interval ci = percentile_interval(replicate_values, 0.95);
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <vector>

namespace curbside::eval {

// replicates × groups multiplicities (each row sums to `groups`); empty for replicates <= 0 or
// groups <= 0.
std::vector<std::vector<double>> group_bootstrap_weights(int groups, int replicates, uint64_t seed);

struct Interval {
  double lo, hi;  // NaN when no replicate value is finite
};

// The central `level` percentile interval (numpy-linear quantiles) of the finite values; the
// non-finite ones (a replicate where the statistic is undefined) are left out.
Interval percentile_interval(std::vector<double> values, double level);

}  // namespace curbside::eval
