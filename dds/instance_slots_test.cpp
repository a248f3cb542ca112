// InstanceSlots: a live vehicle keeps its own slot, ids beyond the slots share the buckets, and a
// slot goes to a new id only once its vehicle has been quiet for the idle time or refused by the
// service; a vehicle the service admits from a bucket takes such a slot.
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

TEST(InstanceSlots, ARefusedVehiclesSlotGoesToTheNextNewIdWhileItIsStillLive) {
  InstanceSlots s(2, 1, kIdle, 1);
  EXPECT_EQ(s.instance_of(1, 0), 0u);
  EXPECT_EQ(s.instance_of(2, 0), 1u);
  s.release(1);
  EXPECT_EQ(s.instance_of(1, 10), 0u);  // refused but not yet needed: it keeps the slot
  EXPECT_EQ(s.instance_of(3, 20), 0u);  // a newcomer takes it, though vehicle 1 is live
  EXPECT_EQ(s.instance_of(1, 30), 2u);  // vehicle 1 now waits in the bucket
  EXPECT_EQ(s.instance_of(2, 40), 1u);  // an unrefused live vehicle is never moved
  EXPECT_EQ(s.instance_of(4, 50), 2u);
  s.release(12345);  // an id with no slot: nothing to release
  EXPECT_EQ(s.instance_of(4, 60), 2u);
}

TEST(InstanceSlots, AnAdmittedVehicleInABucketTakesARefusedSlotButNeverALiveOne) {
  InstanceSlots s(2, 1, kIdle, 1);
  EXPECT_EQ(s.instance_of(1, 0), 0u);
  EXPECT_EQ(s.instance_of(2, 0), 1u);
  EXPECT_EQ(s.instance_of(7, 10), 2u);  // both slots live: vehicle 7 starts in the bucket
  s.claim(7, 20);                       // admitted, but nothing to take
  EXPECT_EQ(s.instance_of(7, 30), 2u);
  s.release(2);
  s.claim(7, 40);  // now vehicle 2's slot
  EXPECT_EQ(s.instance_of(7, 50), 1u);
  EXPECT_EQ(s.instance_of(2, 60), 2u);
  EXPECT_EQ(s.instance_of(1, 70), 0u);
}

TEST(InstanceSlots, AVehicleAdmittedAgainAfterARefusalKeepsItsSlot) {
  InstanceSlots s(1, 1, kIdle, 1);
  EXPECT_EQ(s.instance_of(1, 0), 0u);
  s.release(1);
  s.claim(1, 10);                       // admitted again (its writer's quota freed up)
  EXPECT_EQ(s.instance_of(3, 20), 1u);  // so a newcomer no longer takes its slot
  EXPECT_EQ(s.instance_of(1, 30), 0u);
}

TEST(InstanceSlots, AFloodOfRefusedIdsCannotKeepAnAdmittedNewcomerInABucket) {
  // 64 slots, 8 of them held by admitted vehicles of a flooding writer, 4,000 more invented ids
  // cycling as fast as they come, each refused when taken. A vehicle that arrives meanwhile gets
  // a slot with its first frame, and keeps it.
  InstanceSlots s(64, 4, kIdle, 9);
  for (uint32_t v = 0; v < 8; ++v) s.claim(1000 + v, 0);
  int64_t now = 0;
  uint32_t newcomer_instance = 0;
  for (int i = 0; i < 40000; ++i) {
    now += 1;
    const uint32_t id = 5000 + static_cast<uint32_t>(i % 4000);
    (void)s.instance_of(id, now);
    s.release(id);  // refused by the service
    if (i % 100 == 0) {
      for (uint32_t v = 0; v < 8; ++v) ASSERT_LT(s.instance_of(1000 + v, now), 64u) << i;  // live, admitted
    }
    if (i == 20000) newcomer_instance = s.instance_of(7, now);
    if (i > 20000 && i % 100 == 0) {
      s.claim(7, now);
      ASSERT_EQ(s.instance_of(7, now), newcomer_instance) << i;
    }
  }
  EXPECT_LT(newcomer_instance, 64u);
}

}  // namespace
}  // namespace curbside::dds
