#include "curbside/clients/latency_stats.hpp"

#include <gtest/gtest.h>

namespace curbside::client {
namespace {

TEST(LatencyStats, NearestRankPercentiles) {
  LatencyStats s;
  EXPECT_EQ(s.percentile(0.5), 0.0);
  for (int i = 100; i >= 1; --i) s.add(i);  // 1..100, unsorted
  EXPECT_EQ(s.percentile(0.5), 50.0);       // ceil(0.5 * 100) = 50th value
  EXPECT_EQ(s.percentile(0.99), 99.0);
  EXPECT_EQ(s.percentile(0.999), 100.0);  // ceil(99.9) = 100
  EXPECT_EQ(s.percentile(0.0), 1.0);
  EXPECT_EQ(s.max(), 100.0);
  s.add(1000);
  EXPECT_EQ(s.max(), 1000.0);
}

}  // namespace
}  // namespace curbside::client
