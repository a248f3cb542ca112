#include "curbside/service/latency_histogram.hpp"

#include <gtest/gtest.h>

namespace curbside::service {
namespace {

TEST(LatencyHistogram, BucketUpperEdgesBoundTheirValues) {
  for (double us : {0.2, 0.5, 1.0, 3.7, 10.0, 99.0, 1000.0, 123456.0}) {
    const int b = LatencyHistogram::bucket_of(us);
    EXPECT_GE(LatencyHistogram::upper_us(b), us) << us;
    EXPECT_LE(LatencyHistogram::upper_us(b), us * 1.125 + 0.5) << us;  // <= 12.5 % + one unit
  }
}

TEST(LatencyHistogram, QuantilesOfAKnownDistribution) {
  LatencyHistogram h;
  // 1..1000 us once each: p50 = 500, p90 = 900, p99 = 990, max = 1000.
  for (int i = 1; i <= 1000; ++i) h.record_us(i);
  LatencyHistogram::Counts c{};
  const double max = h.add_to(c);
  const LatencySummary s = summarize(c, max);
  EXPECT_EQ(s.count, 1000u);
  EXPECT_NEAR(s.p50_us, 500.0, 500.0 * 0.125);
  EXPECT_GE(s.p50_us, 500.0);
  EXPECT_NEAR(s.p90_us, 900.0, 900.0 * 0.125);
  EXPECT_NEAR(s.p99_us, 990.0, 990.0 * 0.125);
  EXPECT_FLOAT_EQ(s.max_us, 1000.0f);
  EXPECT_LE(s.p999_us, 1000.0f);
}

TEST(LatencyHistogram, EmptyHistogramSummarisesToZero) {
  LatencyHistogram::Counts c{};
  const LatencySummary s = summarize(c, 0.0);
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.p99_us, 0.0f);
}

}  // namespace
}  // namespace curbside::service
