// LatencyHistogram: fixed-size log-linear histogram of durations in microseconds (8 sub-buckets
// per power of two, 0.5 us .. ~2^31 us, relative bucket error <= 12.5 %), recorded by one thread
// and read by another with relaxed atomics: no allocation, no locks.
//   LatencyHistogram h;  h.record_us(137.0);
//   LatencyHistogram::Counts c{};  const double max = h.add_to(c);  LatencySummary s = summarize(c, max);
// Thread safety: record_us() from one thread at a time; add_to()/summarize() from any thread
// (they see a slightly stale but consistent-enough picture for monitoring).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace curbside::service {

struct LatencySummary {
  uint64_t count = 0;
  float p50_us = 0, p90_us = 0, p99_us = 0, p999_us = 0, max_us = 0;
};

class LatencyHistogram {
 public:
  static constexpr int kSubBits = 3;
  static constexpr int kSub = 1 << kSubBits;
  static constexpr int kBuckets = 32 * kSub;

  void record_us(double us) noexcept;
  using Counts = std::array<uint64_t, kBuckets>;
  // Adds this histogram's counts into `into`; returns the max recorded.
  double add_to(Counts& into) const noexcept;
  // Bucket index of a value and the value a bucket stands for (its upper edge).
  static int bucket_of(double us) noexcept;
  static double upper_us(int bucket) noexcept;

 private:
  std::array<std::atomic<uint64_t>, kBuckets> counts_{};
  std::atomic<double> max_us_{0.0};
};

// Quantiles of the merged counts (upper bucket edges, capped at the max seen).
LatencySummary summarize(const LatencyHistogram::Counts& counts, double max_us) noexcept;

}  // namespace curbside::service
