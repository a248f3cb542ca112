#include "curbside/service/spsc_ring.hpp"

#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace curbside::service {
namespace {

TEST(SpscRing, SaysFullAtCapacityAndEmptyWhenDrained) {
  SpscRing<int> r(3);  // rounded up to 4
  EXPECT_EQ(r.capacity(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(r.push(i));
  EXPECT_FALSE(r.push(99));
  EXPECT_EQ(r.size(), 4u);
  int v = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(r.pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(r.pop(v));
  EXPECT_TRUE(r.push(5));  // wraps
  ASSERT_TRUE(r.pop(v));
  EXPECT_EQ(v, 5);
}

TEST(SpscRing, TwoThreadsPassTwentyThousandValuesInOrder) {
  SpscRing<uint64_t> r(256);
  constexpr uint64_t kN = 20'000;
  std::thread producer([&] {
    for (uint64_t i = 0; i < kN;) {
      if (r.push(i)) ++i;
    }
  });
  uint64_t expected = 0;
  uint64_t v = 0;
  while (expected < kN) {
    if (r.pop(v)) {
      ASSERT_EQ(v, expected);
      ++expected;
    }
  }
  producer.join();
  EXPECT_EQ(r.size(), 0u);
}

}  // namespace
}  // namespace curbside::service
