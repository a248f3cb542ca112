#include "curbside/eval/group_bootstrap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "curbside/eval/selective.hpp"

namespace curbside::eval {

std::vector<std::vector<double>> group_bootstrap_weights(int groups, int replicates, uint64_t seed) {
  std::vector<std::vector<double>> w;
  if (groups <= 0 || replicates <= 0) return w;
  std::mt19937_64 engine(seed);
  w.assign(static_cast<size_t>(replicates), std::vector<double>(static_cast<size_t>(groups), 0.0));
  for (auto& row : w) {
    for (int k = 0; k < groups; ++k) row[engine() % static_cast<uint64_t>(groups)] += 1.0;
  }
  return w;
}

Interval percentile_interval(std::vector<double> values, double level) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (values.empty()) return {nan, nan};
  return {quantile(values, (1 - level) / 2), quantile(values, 1 - (1 - level) / 2)};
}

}  // namespace curbside::eval
