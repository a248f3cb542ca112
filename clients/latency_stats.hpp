// LatencyStats: exact percentiles of recorded latencies (kept in memory: clients run minutes, not
// days), nearest-rank on the sorted values.
//   LatencyStats s;  s.add(12.5);  double p99 = s.percentile(0.99);
// Thread safety: not thread-safe; one owner.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace curbside::client {

class LatencyStats {
 public:
  void add(double v) {
    values_.push_back(v);
    sorted_ = false;
  }
  size_t count() const noexcept { return values_.size(); }
  // Nearest rank: the smallest value with at least q of the values <= it; 0 when empty.
  double percentile(double q) {
    if (values_.empty()) return 0.0;
    if (!sorted_) {
      std::sort(values_.begin(), values_.end());
      sorted_ = true;
    }
    const double rank = std::ceil(q * static_cast<double>(values_.size()));
    const size_t i = rank < 1 ? 0 : static_cast<size_t>(rank) - 1;
    return values_[std::min(i, values_.size() - 1)];
  }
  double max() { return percentile(1.0); }
  void clear() { values_.clear(); }

 private:
  std::vector<double> values_;
  bool sorted_ = true;
};

}  // namespace curbside::client
