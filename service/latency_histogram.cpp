#include "curbside/service/latency_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace curbside::service {

// Values are counted in half-microsecond units v = round(2 * us). v < kSub goes to bucket v
// (exact); otherwise bucket = kSub * (e - kSubBits + 1) + mantissa, e = floor(log2 v).
int LatencyHistogram::bucket_of(double us) noexcept {
  if (!(us > 0.0)) return 0;
  const double units = us * 2.0;
  if (units >= 4.0e9) return kBuckets - 1;
  const auto v = static_cast<uint64_t>(units);
  if (v < static_cast<uint64_t>(kSub)) return static_cast<int>(v);
  int e = 63 - __builtin_clzll(v);
  const int mantissa = static_cast<int>((v >> (e - kSubBits)) & (kSub - 1));
  const int b = kSub * (e - kSubBits + 1) + mantissa;
  return std::min(b, kBuckets - 1);
}

double LatencyHistogram::upper_us(int b) noexcept {
  if (b < kSub) return (b + 1) * 0.5;
  const int e = b / kSub + kSubBits - 1;
  const int mantissa = b % kSub;
  const double lower = std::ldexp(static_cast<double>(kSub + mantissa), e - kSubBits);
  const double width = std::ldexp(1.0, e - kSubBits);
  return (lower + width) * 0.5;
}

void LatencyHistogram::record_us(double us) noexcept {
  counts_[static_cast<size_t>(bucket_of(us))].fetch_add(1, std::memory_order_relaxed);
  if (us > max_us_.load(std::memory_order_relaxed)) max_us_.store(us, std::memory_order_relaxed);
}

double LatencyHistogram::add_to(Counts& into) const noexcept {
  for (int b = 0; b < kBuckets; ++b)
    into[static_cast<size_t>(b)] += counts_[static_cast<size_t>(b)].load(std::memory_order_relaxed);
  return max_us_.load(std::memory_order_relaxed);
}

LatencySummary summarize(const LatencyHistogram::Counts& counts, double max_us) noexcept {
  LatencySummary s;
  for (uint64_t c : counts) s.count += c;
  s.max_us = static_cast<float>(max_us);
  if (s.count == 0) return s;
  const double qs[4] = {0.5, 0.9, 0.99, 0.999};
  float* outs[4] = {&s.p50_us, &s.p90_us, &s.p99_us, &s.p999_us};
  for (int q = 0; q < 4; ++q) {
    // Smallest bucket whose cumulative count reaches ceil(q * count).
    const auto rank = static_cast<uint64_t>(std::ceil(qs[q] * static_cast<double>(s.count)));
    uint64_t cum = 0;
    for (int b = 0; b < LatencyHistogram::kBuckets; ++b) {
      cum += counts[static_cast<size_t>(b)];
      if (cum >= rank) {
        *outs[q] = static_cast<float>(std::min(LatencyHistogram::upper_us(b), max_us));
        break;
      }
    }
  }
  return s;
}

}  // namespace curbside::service
