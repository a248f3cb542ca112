// The vehicle table's admission, fairness and eviction: one writer cannot take the table, a
// departed writer's vehicles go, state addresses survive other vehicles' removal, and many more
// vehicles than the table holds pass through it over time.
#include "curbside/service/vehicle_table.hpp"

#include <set>

#include <gtest/gtest.h>

namespace curbside::service {
namespace {

WriterKey writer(uint8_t id) {
  WriterKey k;
  k.bytes[0] = id;
  k.bytes[15] = 1;
  return k;
}

TEST(VehicleTable, AdmitsOnceAndFindsTheSameStateAgain) {
  VehicleTable t({8, 8, 4});
  auto a = t.admit(17, writer(1), 100);
  ASSERT_NE(a.vehicle, nullptr);
  EXPECT_TRUE(a.is_new);
  auto b = t.admit(17, writer(1), 200);
  EXPECT_EQ(b.vehicle, a.vehicle);
  EXPECT_FALSE(b.is_new);
  EXPECT_EQ(b.vehicle->last_frame_ns, 200);
  EXPECT_EQ(t.size(), 1);
}

TEST(VehicleTable, AWriterOverItsQuotaCannotTakeNewVehiclesButOthersStillCan) {
  VehicleTable t({16, 4, 4});
  for (uint32_t v = 0; v < 4; ++v) ASSERT_NE(t.admit(v, writer(1), 0).vehicle, nullptr);
  auto refused = t.admit(100, writer(1), 0);
  EXPECT_EQ(refused.vehicle, nullptr);
  EXPECT_EQ(refused.refusal, VehicleRefusal::writer_quota);
  EXPECT_NE(t.admit(200, writer(2), 0).vehicle, nullptr);
  // Nor can the flooding writer take over another writer's vehicle.
  EXPECT_EQ(t.admit(200, writer(1), 0).refusal, VehicleRefusal::writer_quota);
  EXPECT_EQ(t.vehicles_of(writer(1)), 4);
  EXPECT_EQ(t.vehicles_of(writer(2)), 1);
}

TEST(VehicleTable, AFullTableRefusesNewVehiclesByName) {
  VehicleTable t({3, 3, 4});
  for (uint32_t v = 0; v < 3; ++v) ASSERT_NE(t.admit(v, writer(static_cast<uint8_t>(v)), 0).vehicle, nullptr);
  EXPECT_EQ(t.admit(9, writer(3), 0).refusal, VehicleRefusal::table_full);
}

TEST(VehicleTable, IdleVehiclesWithNothingInFlightAreEvicted) {
  VehicleTable t({8, 8, 4});
  VehicleState* quiet = t.admit(1, writer(1), 0).vehicle;
  VehicleState* busy = t.admit(2, writer(1), 0).vehicle;
  VehicleState* live = t.admit(3, writer(1), 900).vehicle;
  busy->in_flight.store(1);
  std::set<uint32_t> evicted;
  const int n = t.evict([](const VehicleState& v) { return v.last_frame_ns < 500; },
                        [&](const VehicleState& v) { evicted.insert(v.vehicle_id); });
  EXPECT_EQ(n, 1);
  EXPECT_EQ(evicted, std::set<uint32_t>{1});
  EXPECT_EQ(t.size(), 2);
  (void)quiet;
  // The others keep their states (FrameSlots point at them) and are still found.
  EXPECT_EQ(t.admit(2, writer(1), 1000).vehicle, busy);
  EXPECT_EQ(t.admit(3, writer(1), 1000).vehicle, live);
}

TEST(VehicleTable, ADepartedWritersVehiclesAreEvictedAndItsQuotaFreed) {
  VehicleTable t({8, 2, 4});
  ASSERT_NE(t.admit(1, writer(1), 0).vehicle, nullptr);
  ASSERT_NE(t.admit(2, writer(1), 0).vehicle, nullptr);
  ASSERT_NE(t.admit(3, writer(2), 0).vehicle, nullptr);
  t.writer_left(writer(1));
  std::set<uint32_t> evicted;
  EXPECT_EQ(
      t.evict([](const VehicleState&) { return false; }, [&](const VehicleState& v) { evicted.insert(v.vehicle_id); }),
      2);
  EXPECT_EQ(evicted, (std::set<uint32_t>{1, 2}));
  EXPECT_EQ(t.vehicles_of(writer(1)), 0);
  EXPECT_EQ(t.size(), 1);
}

TEST(VehicleTable, TenThousandVehiclesPassThroughATableOfAThousand) {
  VehicleTable t({1000, 1000, 4});
  int64_t now = 0;
  for (uint32_t v = 0; v < 10000; ++v) {
    now += 10;
    auto a = t.admit(v * 7919u, writer(1), now);
    ASSERT_NE(a.vehicle, nullptr) << v;
    ASSERT_TRUE(a.is_new);
    // Vehicles older than 500 time units leave, so at most ~50 are present at once.
    (void)t.evict([&](const VehicleState& s) { return now - s.last_frame_ns > 500; }, [](const VehicleState&) {});
    ASSERT_LE(t.size(), 60);
  }
  // Every vehicle still present is found under its id (deletion kept the probe runs intact).
  for (uint32_t v = 9950; v < 10000; ++v) EXPECT_FALSE(t.admit(v * 7919u, writer(1), now).is_new) << v;
}

}  // namespace
}  // namespace curbside::service
