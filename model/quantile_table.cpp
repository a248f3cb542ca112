#include "curbside/model/quantile_table.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace curbside {

float QuantileTable::percentile(float x) const noexcept {
  if (std::isnan(x)) return std::numeric_limits<float>::quiet_NaN();
  const float* k0 = knots.data();
  const int n = static_cast<int>(knots.size());
  if (x < k0[0]) return 0.0f;
  if (x >= k0[n - 1]) return 1.0f;
  // The last knot <= x: x < knots[n-1], so it is below n - 1 and its successor exists.
  const int k = static_cast<int>(std::upper_bound(k0, k0 + n, x) - k0) - 1;
  const float lo = k0[k], hi = k0[k + 1];
  const float frac = (x - lo) / (hi - lo);  // hi > x >= lo, so hi > lo
  const float p = (static_cast<float>(k) + frac) / static_cast<float>(n - 1);
  return p < 1.0f ? p : 1.0f;
}

QuantileTable QuantileTable::from_values(std::vector<double> values, int n_knots) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  QuantileTable t;
  if (values.empty() || n_knots < kMinQuantileKnots) return t;
  std::sort(values.begin(), values.end());
  const auto n = static_cast<double>(values.size());
  t.knots.resize(static_cast<std::size_t>(n_knots));
  for (int k = 0; k < n_knots; ++k) {
    // numpy "linear": h = (n - 1) q, x[floor h] + (h - floor h)(x[floor h + 1] - x[floor h]).
    const double h = (n - 1.0) * static_cast<double>(k) / static_cast<double>(n_knots - 1);
    const auto lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    const double v = values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
    t.knots[static_cast<std::size_t>(k)] = static_cast<float>(v);
  }
  // Rounding to float can reorder nothing (the values are sorted and rounding is monotone), but
  // a double beyond float's range would round to infinity: clamp it to the largest float.
  for (float& v : t.knots) v = std::min(v, std::numeric_limits<float>::max());
  return t;
}

Status validate(const QuantileTable& t, const std::string& field) {
  const int n = static_cast<int>(t.knots.size());
  if (n < kMinQuantileKnots || n > kMaxQuantileKnots) {
    return invalid_argument(field + ": " + std::to_string(n) + " knots, expected " + std::to_string(kMinQuantileKnots) +
                            ".." + std::to_string(kMaxQuantileKnots));
  }
  for (int k = 0; k < n; ++k) {
    const float v = t.knots[static_cast<std::size_t>(k)];
    if (!std::isfinite(v)) return invalid_argument(field + ": knot " + std::to_string(k) + " is not finite");
    if (k > 0 && v < t.knots[static_cast<std::size_t>(k - 1)]) {
      return invalid_argument(field + ": knot " + std::to_string(k) + " = " + std::to_string(v) + " is below knot " +
                              std::to_string(k - 1) + " = " + std::to_string(t.knots[static_cast<std::size_t>(k - 1)]) +
                              " (knots must be non-decreasing)");
    }
  }
  return Status();
}

}  // namespace curbside
