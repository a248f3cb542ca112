// Hot-path rule, tested: the service's own path from a received FeatureFrame to a published
// IntentFrame — translate_frame (validate + copy into a preallocated slot), the lock-free
// hand-off to the worker, dynamic batching, Model::infer, fill_intent_* and the sink — performs
// no heap allocation in the steady state, counted on the test thread by
// tests/support/malloc_counter.hpp (every allocator entry point replaced in this binary).
// Not covered: Fast DDS itself (deserialising a sample into std::vector members, DataWriter::write),
// measured separately in docs (service/README.md, "Allocation").
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "curbside/service/service_test_util.hpp"
#include "curbside/service/worker.hpp"
#include "tests/support/malloc_counter.hpp"

namespace curbside::service {
namespace {

using namespace std::chrono_literals;

TEST(ServiceNoMalloc, CounterSeesAnAllocation) {
  curbside::testing::begin_counting_allocations();
  void* volatile p = std::malloc(16);
  const long counted = curbside::testing::end_counting_allocations();
  std::free(p);
  EXPECT_EQ(counted, 1);
}

TEST(ServiceNoMalloc, FrameToIntentPathAllocatesNothingInTheSteadyState) {
  auto registry = ModelRegistry::create(testing::golden_bundle());
  ASSERT_TRUE(registry.ok()) << registry.status().to_string();
  const auto model = (*registry)->current();
  auto table = read_sample_csv(testing::golden_inputs(), model->model->schema());
  ASSERT_TRUE(table.ok());
  testing::MemorySink sink;
  sink.set_recording(false);
  WorkerOptions o;
  o.max_batch = 128;
  o.queue_capacity = 16;
  o.deadline_ms = 100;
  Worker worker(o, **registry, sink);
  VehicleState vehicle;

  // Inputs of every kind the hot path meets: valid frames of 1..64 pedestrians, a NaN frame,
  // a wrong schema hash, an expired frame.
  std::vector<msg::FeatureFrame> frames;
  for (int n : {1, 7, 20, 64}) frames.push_back(testing::frame_from_table(*table, model->schema_hash, 3, 0, n, n));
  auto nan = testing::frame_from_table(*table, model->schema_hash, 4, 0, 0, 3);
  nan.pedestrians()[1].attention()[0] = std::nanf("");
  frames.push_back(nan);
  auto hash = testing::frame_from_table(*table, model->schema_hash, 5, 0, 0, 2);
  hash.schema_hash(1);
  frames.push_back(hash);
  auto expired = testing::frame_from_table(*table, model->schema_hash, 6, 0, 0, 2);
  frames.push_back(expired);

  auto run_round = [&](uint64_t seq) {
    int submitted = 0;
    for (auto& f : frames) {
      f.frame_seq(seq);
      f.source_stamp_ns(&f == &frames.back() ? realtime_ns() - 1'000'000'000ULL : realtime_ns());
      FrameSlot* s = worker.acquire();
      if (!s) return false;
      translate_frame(f, *model, realtime_ns(), *s);
      s->vehicle = &vehicle;
      vehicle.newest_seq.store(seq);
      worker.submit(s);
      ++submitted;
    }
    int answered = 0;
    while (answered < submitted) answered += worker.step(10ms);
    return true;
  };
  ASSERT_TRUE(run_round(0));  // warm-up
  curbside::testing::begin_counting_allocations();
  bool ok = true;
  for (uint64_t seq = 1; seq <= 50 && ok; ++seq) ok = run_round(seq);
  const long allocations = curbside::testing::end_counting_allocations();
  ASSERT_TRUE(ok);
  EXPECT_EQ(allocations, 0);
  const auto& st = worker.stats();
  EXPECT_EQ(st.ok.load(), 51u * 4u);
  EXPECT_EQ(st.invalid.load(), 51u * 2u);
  EXPECT_EQ(st.expired.load(), 51u);
}

// Observations: translate_observation_frame, the worker's StreamingExtractor push and copy into
// the slot, batching, Model::infer and the answer, once the vehicle's tracks and texts are known
// (model/default has the fitted extractor the golden fixture lacks). The vehicle's extractor is
// created on its first observation, in the warm-up. A second vehicle sends no descriptions and
// no decisions, so the perception-only companion answers it in the same batches.
TEST(ServiceNoMalloc, ObservationToIntentPathAllocatesNothingInTheSteadyState) {
  auto registry = ModelRegistry::create(std::string(CURBSIDE_SOURCE_DIR) + "/model/default",
                                        std::string(CURBSIDE_SOURCE_DIR) + "/model/perception-only");
  ASSERT_TRUE(registry.ok()) << registry.status().to_string();
  const auto model = (*registry)->current();
  ASSERT_NE(model->extractor, nullptr);
  testing::MemorySink sink;
  sink.set_recording(false);
  WorkerOptions o;
  o.max_batch = 128;
  o.queue_capacity = 8;
  o.deadline_ms = 0;
  Worker worker(o, **registry, sink);
  VehicleState vehicle, bare_vehicle;

  msg::ObservationFrame ob;
  ob.vehicle_id(12);
  ob.has_ego_speed(true);
  ob.ego_speed_kmh(25.0f);
  ob.decisions().resize(2);
  for (uint32_t t = 0; t < 12; ++t) {
    msg::ObservedRoadUser u;
    u.track_id(t);
    u.object_class(t < 10 ? msg::OBJECT_PEDESTRIAN : msg::OBJECT_CAR);
    u.box().x1(100.0f * static_cast<float>(t));
    u.box().y1(300.0f);
    u.box().x2(100.0f * static_cast<float>(t) + 40.0f);
    u.box().y2(420.0f);
    ob.road_users().push_back(u);
  }
  for (uint32_t t = 0; t < 10; t += 3) {
    msg::PedestrianDescription d;
    d.track_id(t);
    d.describer_id(1);
    d.text("The pedestrian looks at the car and waits.");
    ob.descriptions().push_back(d);
  }
  msg::ObservationFrame bare = ob;
  bare.vehicle_id(13);
  bare.decisions().clear();
  bare.descriptions().clear();
  const uint64_t t0 = realtime_ns();
  auto push = [&](int f) {
    for (auto [frame, v] : {std::pair{&ob, &vehicle}, std::pair{&bare, &bare_vehicle}}) {
      frame->frame_seq(static_cast<uint64_t>(f + 1));
      frame->frame_index(static_cast<uint64_t>(f));
      frame->source_stamp_ns(t0 + static_cast<uint64_t>(f) * 33'333'333);
      for (auto& u : frame->road_users()) {
        u.box().x1(u.box().x1() + 1.0f);
        u.box().x2(u.box().x2() + 1.0f);
      }
      FrameSlot* s = worker.acquire();
      if (!s) return false;
      translate_observation_frame(*frame, *model, realtime_ns(), *s);
      s->vehicle = v;
      worker.submit(s);
    }
    int answered = 0;
    while (answered < 2) answered += worker.step(10ms);
    return true;
  };
  for (int f = 0; f < 30; ++f) ASSERT_TRUE(push(f));  // warm-up: tracks, texts, full windows
  curbside::testing::begin_counting_allocations();
  bool ok = true;
  for (int f = 30; f < 80 && ok; ++f) ok = push(f);
  const long allocations = curbside::testing::end_counting_allocations();
  ASSERT_TRUE(ok);
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(worker.stats().ok.load(), 160u);
  // The counted frames took both paths: the same frames, recorded, name both bundles.
  sink.set_recording(true);
  ASSERT_TRUE(push(80));
  const auto got = sink.got();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].model().name().to_string(), "default");
  EXPECT_EQ(got[1].model().name().to_string(), "perception-only");
}

}  // namespace
}  // namespace curbside::service
