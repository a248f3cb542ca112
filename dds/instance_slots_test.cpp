// InstanceSlots: a live vehicle keeps its own slot, ids beyond the slots share the buckets, and a
// slot goes to a new id only once its vehicle has been quiet for the idle time.
#include "curbside/dds/instance_slots.hpp"

#include <map>
#include <random>

#include <gtest/gtest.h>

namespace curbside::dds {
namespace {

constexpr int64_t kIdle = 1000;

TEST(InstanceSlots, EachVehicleGetsASlotUntilTheyRunOut) {
  InstanceSlots s(4, 2, kIdle, 1);
  for (uint32_t v = 0; v < 4; ++v) EXPECT_EQ(s.instance_of(100 + v, 0), v);
  EXPECT_EQ(s.instance_of(102, 10), 2u);  // the same slot again
  const uint32_t b = s.instance_of(999, 10);
  EXPECT_GE(b, 4u);
  EXPECT_LT(b, 6u);
  EXPECT_EQ(s.instances(), 6u);
}

TEST(InstanceSlots, AQuietVehiclesSlotGoesToTheNextNewId) {
  InstanceSlots s(2, 1, kIdle, 1);
  EXPECT_EQ(s.instance_of(1, 0), 0u);
  EXPECT_EQ(s.instance_of(2, 500), 1u);
  EXPECT_EQ(s.instance_of(3, 900), 2u);   // both live: the bucket
  EXPECT_EQ(s.instance_of(3, 1001), 0u);  // vehicle 1 quiet for > kIdle: its slot
  EXPECT_EQ(s.instance_of(1, 1002), 2u);  // and vehicle 1, back, waits in the bucket
  EXPECT_EQ(s.instance_of(2, 1003), 1u);  // vehicle 2 still has its own
}

TEST(InstanceSlots, ChurnKeepsEveryLiveVehicleOnItsSlot) {
  InstanceSlots s(64, 8, kIdle, 7);
  std::map<uint32_t, uint32_t> slot_of;
  std::mt19937 rng(3);
  int64_t now = 0;
  for (int step = 0; step < 100000; ++step) {
    now += 1;
    // About 50 vehicles live at a time: each id lives for ~50 steps, then goes quiet for good.
    const uint32_t id = static_cast<uint32_t>(step / 50 * 50 + rng() % 50) * 2654435761u;
    const uint32_t i = s.instance_of(id, now);
    auto it = slot_of.find(id);
    if (i < 64) {
      if (it != slot_of.end()) {
        ASSERT_EQ(it->second, i) << step;  // a live vehicle keeps its slot
      }
      slot_of[id] = i;
    }
  }
}

}  // namespace
}  // namespace curbside::dds
