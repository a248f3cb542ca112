// A score's reference distribution as a compact sorted quantile table, and the map from a score
// to its percentile in [0, 1] of that distribution (binary search + linear interpolation). The
// bundle stores one table per anomaly score (model.json `uncertainty.quantiles`); the engine
// maps every answered row with it on the hot path: percentile() allocates nothing and never
// throws.
//   QuantileTable t = QuantileTable::from_values(val_d2, 101);   // knot k = the k/100 quantile
//   float p = t.percentile(d2);                                   // 0 at or below knot 0, 1 at or above the last
// Thread safety: immutable after construction; percentile() is const and may run concurrently.
#pragma once

#include <string>
#include <vector>

#include "curbside/base/status.hpp"

namespace curbside {

// Knots a fitted table has (model.json, docs/model.md "Uncertainty"): knot k is the k/100
// quantile of the reference scores, so the percentiles 0.01, 0.02, ... are knots exactly.
inline constexpr int kQuantileKnots = 101;
// Bounds on the knot count a bundle may carry: two knots at least (a line), and a cap that keeps
// model.json small and the search short.
inline constexpr int kMinQuantileKnots = 2;
inline constexpr int kMaxQuantileKnots = 4097;

struct QuantileTable {
  // knots[k] = the k / (n - 1) quantile of the reference scores (linear interpolation between
  // order statistics, numpy's default); non-decreasing, finite.
  std::vector<float> knots;

  // The empirical CDF the knots describe, interpolated linearly between them:
  //   x NaN                      -> NaN
  //   x < knots[0]               -> 0        x >= knots[n-1] -> 1
  //   knots[k] <= x < knots[k+1] -> (k + (x - knots[k]) / (knots[k+1] - knots[k])) / (n - 1)
  // with k the LAST knot <= x, so at a knot value shared by several knots (ties) the result is
  // the highest of their probabilities, and at a distinct knot k exactly k / (n - 1).
  // Monotone non-decreasing in x. Requires a valid table (validate()); no allocation.
  [[nodiscard]] float percentile(float x) const noexcept;

  // n_knots >= 2 knots of the finite values given (NaN and infinities are skipped); an empty
  // table if none is finite. Allocates: not for the hot path.
  [[nodiscard]] static QuantileTable from_values(std::vector<double> values, int n_knots);

  bool empty() const noexcept { return knots.empty(); }
};

// kMinQuantileKnots..kMaxQuantileKnots knots, each finite and >= the one before. `field` names
// the table in the message ("uncertainty.quantiles.d2: knot 5 = 3.1 is below knot 4 = 3.2").
[[nodiscard]] Status validate(const QuantileTable& t, const std::string& field);

}  // namespace curbside
