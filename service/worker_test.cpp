// The worker without DDS: answers equal a direct Model::infer on the same rows, one answer per
// frame in submission order, EXPIRED past the deadline, INVALID_ARGUMENT from intake, shedding
// of older frames of a vehicle under overload, reload between batches, no waiting for company
// (a lone frame runs at once; what was queued before the wake-up is one batch).
#include "curbside/service/worker.hpp"

#include <chrono>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "curbside/base/cpu_affinity.hpp"
#include "curbside/service/frame_translation.hpp"
#include "curbside/service/service_test_util.hpp"

namespace curbside::service {
namespace {

using namespace std::chrono_literals;

class WorkerTest : public testing::GoldenServiceTest {
 protected:
  WorkerOptions options(int capacity = 16, int deadline_ms = 0) {
    WorkerOptions o;
    o.max_batch = 64;
    o.queue_capacity = capacity;
    o.deadline_ms = deadline_ms;
    return o;
  }
  void submit(Worker& w, const msg::FeatureFrame& f, VehicleState* v = nullptr) {
    FrameSlot* s = w.acquire();
    ASSERT_NE(s, nullptr);
    translate_frame(f, *model_, realtime_ns(), *s);
    s->vehicle = v;
    w.submit(s);
  }
  msg::FeatureFrame frame(uint32_t vehicle, uint64_t seq, int first_row, int n) {
    return testing::frame_from_table(table_, model_->schema_hash, vehicle, seq, first_row, n);
  }

  testing::MemorySink sink_;
};

TEST_F(WorkerTest, AnswersEqualTheEngineOnTheSameRows) {
  Worker w(options(), *registry_, sink_);
  // Three frames of 5, 1 and 7 pedestrians go into ONE batch of 13 rows.
  submit(w, frame(1, 0, 0, 5));
  submit(w, frame(2, 0, 5, 1));
  submit(w, frame(3, 0, 6, 7));
  EXPECT_EQ(w.step(100ms), 3);
  const auto got = sink_.got();
  ASSERT_EQ(got.size(), 3u);

  // Reference: the engine alone, one pedestrian at a time.
  auto ws = Workspace::create(*model_->model, 1);
  ASSERT_TRUE(ws.ok());
  const int firsts[3] = {0, 5, 6};
  for (int f = 0; f < 3; ++f) {
    const auto& a = got[static_cast<size_t>(f)];
    EXPECT_EQ(a.status(), msg::STATUS_OK) << a.status_message().to_string();
    EXPECT_EQ(a.vehicle_id(), static_cast<uint32_t>(f + 1));
    EXPECT_EQ(a.model().weights_sha256().to_string(), model_->weights_sha256);
    for (size_t p = 0; p < a.pedestrians().size(); ++p) {
      const RawSample s = table_.sample(testing::golden_row(table_, firsts[f] + static_cast<int>(p)));
      PedestrianOutput ref;
      ASSERT_EQ(model_->model->infer(&s, 1, *ws, &ref), ErrorCode::ok);
      const auto& d = a.pedestrians()[p];
      EXPECT_EQ(d.track_id(), 1000u + p);
      EXPECT_NEAR(d.p_raw(), ref.p_raw, 1e-6);
      EXPECT_NEAR(d.p_cal(), ref.p_cal, 1e-6);
      EXPECT_NEAR(d.kl_score(), ref.kl_score, 1e-6);
      EXPECT_NEAR(d.d2(), ref.d2, 1e-5 * std::max(1.0f, std::fabs(ref.d2)));
      EXPECT_NEAR(d.d2_class(), ref.d2_cc, 1e-5 * std::max(1.0f, std::fabs(ref.d2_cc)));
      EXPECT_NEAR(d.kl_percentile(), ref.kl_percentile, 1e-6);
      EXPECT_NEAR(d.d2_percentile(), ref.d2_percentile, 1e-6);
      EXPECT_NEAR(d.d2_class_percentile(), ref.d2_cc_percentile, 1e-6);
      EXPECT_EQ(d.decision(),
                ref.abstain ? msg::DECISION_ABSTAIN : (ref.crossing ? msg::DECISION_CROSS : msg::DECISION_NO_CROSS));
      EXPECT_EQ(d.reason(), decision_reason(ref));
      for (int c = 0; c < 16; ++c)
        EXPECT_NEAR(d.attention()[static_cast<size_t>(c)], ref.attention[c / 4][c % 4], 1e-6);
    }
  }
  EXPECT_EQ(w.stats().ok.load(), 3u);
  EXPECT_EQ(w.stats().batches.load(), 1u);
}

TEST_F(WorkerTest, BatchesStopAtMaxBatchPedestriansAndKeepOrder) {
  Worker w(options(), *registry_, sink_);
  for (uint64_t seq = 0; seq < 6; ++seq) submit(w, frame(9, seq, 0, 30));  // 30 peds each: 2 per batch
  int answered = 0;
  while (answered < 6) answered += w.step(100ms);
  EXPECT_EQ(w.stats().batches.load(), 3u);
  const auto got = sink_.got();
  ASSERT_EQ(got.size(), 6u);
  for (uint64_t seq = 0; seq < 6; ++seq) EXPECT_EQ(got[seq].frame_seq(), seq);
}

// An idle worker starts on a lone frame at once: no waiting for company.
TEST_F(WorkerTest, ALoneFrameRunsAtOnce) {
  Worker w(options(), *registry_, sink_);
  submit(w, frame(1, 0, 0, 1));
  EXPECT_EQ(w.step(100ms), 1);
  EXPECT_EQ(w.stats().batches.load(), 1u);
}

// The status's queue quantiles time an OK answer from its frame's take (receive_stamp_ns) to the
// start of its batch: a frame taken 20 ms before the step shows about 20 ms; an invalid one is
// not counted.
TEST_F(WorkerTest, QueueLatencyRunsFromTheTakeToTheBatchForOkAnswers) {
  Worker w(options(), *registry_, sink_);
  FrameSlot* s = w.acquire();
  ASSERT_NE(s, nullptr);
  translate_frame(frame(1, 0, 0, 1), *model_, realtime_ns() - 20'000'000, *s);
  w.submit(s);
  auto bad = frame(2, 0, 1, 1);
  bad.schema_hash(bad.schema_hash() ^ 1);
  submit(w, bad);
  EXPECT_EQ(w.step(100ms), 2);
  LatencyHistogram::Counts counts{};
  const double max_us = w.stats().queue_latency.add_to(counts);
  const LatencySummary q = summarize(counts, max_us);
  EXPECT_EQ(q.count, 1u);
  EXPECT_GE(q.max_us, 20'000.0f);
  EXPECT_LT(q.max_us, 20'000.0f + 5e6f);  // the step ran within seconds of the submit
}

// Frames queued before the worker is woken are one batch, however they arrived; a frame that
// does not fit max_batch opens the next one.
TEST_F(WorkerTest, FramesQueuedBeforeTheWakeUpAreOneBatch) {
  Worker w(options(), *registry_, sink_);
  for (uint64_t seq = 0; seq < 3; ++seq) {
    FrameSlot* s = w.acquire();
    ASSERT_NE(s, nullptr);
    translate_frame(frame(9, seq, 0, 30), *model_, realtime_ns(), *s);
    w.queue(s);
  }
  EXPECT_EQ(w.step(0us), 0);  // not woken yet: nothing to see
  w.wake();
  EXPECT_EQ(w.step(100ms), 2);  // 30 + 30 of 64; the third is carried
  EXPECT_EQ(w.step(100ms), 1);
  EXPECT_EQ(w.stats().batches.load(), 2u);
  const auto got = sink_.got();
  ASSERT_EQ(got.size(), 3u);
  for (uint64_t seq = 0; seq < 3; ++seq) {
    EXPECT_EQ(got[seq].frame_seq(), seq);
    EXPECT_EQ(got[seq].status(), msg::STATUS_OK) << got[seq].status_message().to_string();
  }
}

TEST_F(WorkerTest, InvalidFramesAreAnsweredInOrderWithoutDisturbingOthers) {
  Worker w(options(), *registry_, sink_);
  auto bad = frame(5, 1, 0, 2);
  bad.pedestrians()[1].positional()[0] = std::nanf("");
  submit(w, frame(5, 0, 0, 2));
  submit(w, bad);
  submit(w, frame(6, 0, 0, 2));
  EXPECT_EQ(w.step(100ms), 3);
  const auto got = sink_.got();
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].status(), msg::STATUS_OK);
  EXPECT_EQ(got[1].status(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(got[1].status_message().to_string(), "pedestrians[1].positional[0]: NaN");
  EXPECT_TRUE(got[1].pedestrians().empty());
  EXPECT_EQ(got[2].status(), msg::STATUS_OK);
  EXPECT_EQ(got[2].pedestrians().size(), 2u);
  EXPECT_EQ(w.stats().invalid.load(), 1u);
}

TEST_F(WorkerTest, FramesOlderThanTheDeadlineExpire) {
  Worker w(options(16, 50), *registry_, sink_);
  auto old = frame(1, 0, 0, 3);
  old.source_stamp_ns(realtime_ns() - 200'000'000ULL);  // 200 ms old, deadline 50 ms
  auto fresh = frame(1, 1, 0, 3);
  fresh.source_stamp_ns(realtime_ns());
  submit(w, old);
  submit(w, fresh);
  EXPECT_EQ(w.step(100ms), 2);
  const auto got = sink_.got();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].status(), msg::STATUS_EXPIRED);
  EXPECT_TRUE(got[0].pedestrians().empty());
  EXPECT_EQ(got[1].status(), msg::STATUS_OK);
  EXPECT_EQ(w.stats().expired.load(), 1u);
}

TEST_F(WorkerTest, UnderOverloadOlderFramesOfAVehicleAreShedNewestServed) {
  Worker w(options(8), *registry_, sink_);
  VehicleState v;
  // 8 frames of vehicle 4 fill the queue (overloaded: >= half); seq 7 is the newest.
  for (uint64_t seq = 0; seq < 8; ++seq) {
    submit(w, frame(4, seq, 0, 1), &v);
    v.newest_seq.store(seq);
  }
  int answered = 0;
  while (answered < 8) answered += w.step(100ms);
  const auto got = sink_.got();
  ASSERT_EQ(got.size(), 8u);
  for (uint64_t seq = 0; seq < 8; ++seq) EXPECT_EQ(got[seq].frame_seq(), seq);  // still in order
  EXPECT_EQ(got[7].status(), msg::STATUS_OK);
  EXPECT_EQ(got[0].status(), msg::STATUS_OVERLOADED);
  EXPECT_GE(w.stats().shed.load(), 1u);
  EXPECT_EQ(w.stats().shed.load() + w.stats().ok.load(), 8u);
}

TEST_F(WorkerTest, AReloadIsPickedUpBetweenBatches) {
  Worker w(options(), *registry_, sink_);
  submit(w, frame(1, 0, 0, 1));
  EXPECT_EQ(w.step(100ms), 1);
  ASSERT_TRUE(registry_->reload("").ok());
  EXPECT_EQ(registry_->generation(), 2u);
  submit(w, frame(1, 1, 0, 1));
  EXPECT_EQ(w.step(100ms), 1);
  const auto got = sink_.got();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1].status(), msg::STATUS_OK);
  EXPECT_EQ(got[0].pedestrians()[0].p_cal(), got[1].pedestrians()[0].p_cal());  // same bundle reloaded
}

TEST_F(WorkerTest, ABadBundleLeavesTheOldModelServing) {
  const Status s = registry_->reload(std::string(CURBSIDE_TEST_DATA_DIR) + "/model/corrupt_checksum");
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("corrupt_checksum"), std::string::npos) << s.message();
  EXPECT_EQ(registry_->generation(), 1u);
  EXPECT_EQ(registry_->current()->dir, testing::golden_bundle());
}

// The worker's thread runs only on the CPU it was given (the service gives each its own).
TEST_F(WorkerTest, AStartedWorkerIsPinnedToItsCpu) {
  const std::vector<int> cpus = allowed_cpus();
  ASSERT_FALSE(cpus.empty());
  WorkerOptions o = options();
  o.cpu = cpus.back();
  Worker pinned(o, *registry_, sink_);
  Worker free(options(), *registry_, sink_);
  pinned.start();
  free.start();
  submit(pinned, frame(1, 0, 0, 3));
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (pinned.stats().ok.load() < 1 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(1ms);
  EXPECT_EQ(pinned.stats().cpu.load(), cpus.back());
  EXPECT_EQ(free.stats().cpu.load(), -1);
  pinned.stop(std::chrono::steady_clock::now() + 1s);
  free.stop(std::chrono::steady_clock::now() + 1s);
  pinned.join();
  free.join();
  EXPECT_EQ(pinned.stats().ok.load(), 1u);
}

TEST_F(WorkerTest, ThreadedWorkerDrainsEverythingOnStop) {
  Worker w(options(32), *registry_, sink_);
  w.start();
  for (uint64_t seq = 0; seq < 20; ++seq) {
    FrameSlot* s = nullptr;
    while (!(s = w.acquire())) std::this_thread::sleep_for(100us);
    translate_frame(frame(2, seq, 0, 4), *model_, realtime_ns(), *s);
    w.submit(s);
  }
  w.stop(std::chrono::steady_clock::now() + 5s);
  w.join();
  const auto got = sink_.got();
  ASSERT_EQ(got.size(), 20u);
  for (uint64_t seq = 0; seq < 20; ++seq) {
    EXPECT_EQ(got[seq].frame_seq(), seq);
    EXPECT_EQ(got[seq].status(), msg::STATUS_OK);
  }
}

}  // namespace
}  // namespace curbside::service

namespace curbside::service {
namespace {

msg::ObservationFrame observation(uint32_t vehicle, uint64_t seq) {
  msg::ObservationFrame o;
  o.vehicle_id(vehicle);
  o.frame_seq(seq);
  o.source_stamp_ns(realtime_ns());
  o.frame_index(seq);
  msg::ObservedRoadUser u;
  u.track_id(3);
  u.object_class(msg::OBJECT_PEDESTRIAN);
  u.box().x1(600);
  u.box().y1(300);
  u.box().x2(640);
  u.box().y2(400);
  o.road_users().push_back(u);
  return o;
}

// The golden fixture bundle has no feature extractor: an observation is answered UNAVAILABLE
// saying so, a malformed one INVALID_ARGUMENT naming the field, and feature frames in the same
// batch are answered as ever.
TEST_F(WorkerTest, ObservationsWithoutAModelExtractorAreUnavailableAndBadOnesNamed) {
  ASSERT_EQ(model_->extractor, nullptr);
  Worker w(options(), *registry_, sink_);
  VehicleState v;
  auto submit_observation = [&](const msg::ObservationFrame& o) {
    FrameSlot* s = w.acquire();
    ASSERT_NE(s, nullptr);
    translate_observation_frame(o, *model_, realtime_ns(), *s);
    s->vehicle = &v;
    w.submit(s);
  };
  submit_observation(observation(9, 1));
  msg::ObservationFrame bad = observation(9, 2);
  bad.road_users()[0].object_class(static_cast<msg::ObjectClass>(99));
  submit_observation(bad);
  submit(w, frame(1, 0, 0, 3));
  EXPECT_EQ(w.step(100ms), 3);
  const auto got = sink_.got();
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].status(), msg::STATUS_UNAVAILABLE);
  EXPECT_NE(std::string(got[0].status_message()).find("no feature extractor"), std::string::npos)
      << got[0].status_message();
  EXPECT_EQ(got[1].status(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(std::string(got[1].status_message()), "observation.road_users[0].object_class: 99 is not an ObjectClass");
  EXPECT_EQ(got[2].status(), msg::STATUS_OK);
  EXPECT_EQ(got[2].pedestrians().size(), 3u);
  EXPECT_EQ(v.observed, nullptr);  // no track state without an extractor
}

}  // namespace
}  // namespace curbside::service

namespace curbside::service {
namespace {

// model/default carries a fitted feature extractor: a vehicle's observations are featurised on
// the worker, its pedestrian is ABSTAIN / REASON_INSUFFICIENT_HISTORY for its first 14 frames,
// then each answer equals a StreamingExtractor and the engine run directly on the same frames;
// a refused frame (time going backwards) changes nothing for the frames after it.
TEST(WorkerObservations, ShortHistoryThenTheSameAnswersAsTheExtractorAndTheEngine) {
  auto registry = ModelRegistry::create(std::string(CURBSIDE_SOURCE_DIR) + "/model/default");
  ASSERT_TRUE(registry.ok()) << registry.status().to_string();
  const auto model = (*registry)->current();
  ASSERT_NE(model->extractor, nullptr) << model->extractor_note;
  testing::MemorySink sink;
  WorkerOptions o;
  o.queue_capacity = 4;
  o.deadline_ms = 0;
  Worker w(o, **registry, sink);
  VehicleState v;

  auto reference = data::StreamingExtractor::create(*model->extractor, {});
  ASSERT_TRUE(reference.ok());
  data::StreamingBatch ref_out(model->extractor->schema());
  auto ws = Workspace::create(*model->model, 1);
  ASSERT_TRUE(ws.ok());
  auto record = std::make_unique<ObservationRecord>();
  ObservationViews views;

  const uint64_t t0 = realtime_ns();
  int answered = 0;
  for (int f = 0; f < 24; ++f) {
    msg::ObservationFrame ob = observation(4, static_cast<uint64_t>(f + 1));
    ob.frame_index(static_cast<uint64_t>(f));
    ob.source_stamp_ns(t0 + static_cast<uint64_t>(f) * 33'333'333);
    ob.road_users()[0].box().x1(500.0f + 3.0f * static_cast<float>(f));
    ob.road_users()[0].box().x2(540.0f + 3.0f * static_cast<float>(f));
    msg::ObservedRoadUser car;
    car.track_id(8);
    car.object_class(msg::OBJECT_CAR);
    car.box().x1(100);
    car.box().y1(350);
    car.box().x2(300);
    car.box().y2(480);
    ob.road_users().push_back(car);
    ob.has_ego_speed(true);
    ob.ego_speed_kmh(20.0f - 0.2f * static_cast<float>(f));
    if (f >= 5) {
      msg::PedestrianDescription d;
      d.track_id(3);
      d.describer_id(1);
      d.text("The pedestrian looks at the car and waits at the curb.");
      ob.descriptions().push_back(d);
    }
    const bool replay_backwards = f == 18;  // also send frame 17 again: time going backwards
    for (int k = 0; k < (replay_backwards ? 2 : 1); ++k) {
      msg::ObservationFrame sent = ob;
      if (k == 1) {
        sent.frame_seq(100 + static_cast<uint64_t>(f));
        sent.frame_index(static_cast<uint64_t>(f - 1));
      }
      FrameSlot* s = w.acquire();
      ASSERT_NE(s, nullptr);
      translate_observation_frame(sent, *model, realtime_ns(), *s);
      s->vehicle = &v;
      w.submit(s);
      ASSERT_EQ(w.step(100ms), 1);
      ++answered;
      const auto got = sink.got();
      ASSERT_EQ(static_cast<int>(got.size()), answered);
      const msg::IntentFrame& a = got.back();
      if (k == 1) {
        EXPECT_EQ(a.status(), msg::STATUS_INVALID_ARGUMENT);
        EXPECT_NE(std::string(a.status_message()).find("observation.frame_index: 17 does not follow"),
                  std::string::npos)
            << a.status_message();
        continue;
      }
      ASSERT_EQ(a.status(), msg::STATUS_OK) << "frame " << f << ": " << a.status_message();
      ASSERT_EQ(a.pedestrians().size(), 1u);  // the car is not a target
      const msg::PedestrianIntent& p = a.pedestrians()[0];
      EXPECT_EQ(p.track_id(), 3u);

      ASSERT_EQ(translate_observation(ob, *record).field, ObservationField::none);
      ASSERT_TRUE(reference->push(extractor_frame(*record, views), ref_out).ok());
      if (f < 14) {
        EXPECT_EQ(ref_out.size(), 0);
        EXPECT_EQ(p.reason(), msg::REASON_INSUFFICIENT_HISTORY) << "frame " << f;
        EXPECT_EQ(p.decision(), msg::DECISION_ABSTAIN);
        continue;
      }
      ASSERT_EQ(ref_out.size(), 1);
      const int dims[3] = {model->dims[0], model->dims[1], model->dims[2]};
      const RawSample sample{ref_out.attention(0),   dims[0], ref_out.positional(0), dims[1],
                             ref_out.situational(0), dims[2]};
      PedestrianOutput out;
      ASSERT_EQ(model->model->infer(&sample, 1, *ws, &out), ErrorCode::ok);
      ASSERT_EQ(out.status, ErrorCode::ok);
      EXPECT_NE(p.reason(), msg::REASON_INSUFFICIENT_HISTORY) << "frame " << f;
      EXPECT_NEAR(p.p_cal(), out.p_cal, 1e-6f) << "frame " << f;
      EXPECT_NEAR(p.d2_class(), out.d2_cc, 1e-4f * std::max(1.0f, out.d2_cc)) << "frame " << f;
    }
  }
  ASSERT_NE(v.observed, nullptr);
  EXPECT_EQ(v.observed->extractor.num_tracks(), 2);
}

}  // namespace
}  // namespace curbside::service

namespace curbside::service {
namespace {

// max_observed_vehicles bounds the track histories (0.9 MB each): a further vehicle's
// observations are answered UNAVAILABLE naming the cap until an observed vehicle leaves.
TEST(WorkerObservations, TrackHistoriesBeyondMaxObservedVehiclesAreRefusedUntilOneLeaves) {
  auto registry = ModelRegistry::create(std::string(CURBSIDE_SOURCE_DIR) + "/model/default");
  ASSERT_TRUE(registry.ok()) << registry.status().to_string();
  const auto model = (*registry)->current();
  testing::MemorySink sink;
  std::atomic<int> observed{0};
  WorkerOptions o;
  o.queue_capacity = 4;
  o.deadline_ms = 0;
  o.max_observed_vehicles = 1;
  o.observed_vehicles = &observed;
  Worker w(o, **registry, sink);
  VehicleState a, b;
  auto send = [&](VehicleState& v, uint32_t id, uint64_t seq) {
    FrameSlot* s = w.acquire();
    ASSERT_NE(s, nullptr);
    msg::ObservationFrame ob = observation(id, seq);
    translate_observation_frame(ob, *model, realtime_ns(), *s);
    s->vehicle = &v;
    w.submit(s);
    ASSERT_EQ(w.step(100ms), 1);
  };
  send(a, 1, 1);
  send(b, 2, 1);
  auto got = sink.got();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].status(), msg::STATUS_OK);
  EXPECT_EQ(got[1].status(), msg::STATUS_UNAVAILABLE);
  EXPECT_EQ(std::string(got[1].status_message()),
            "observations: max_observed_vehicles = 1 vehicles already have a track history");
  EXPECT_EQ(observed.load(), 1);
  // Vehicle 1 leaves the table (what VehicleTable's eviction and the service's on_evict do).
  a.observed.reset();
  observed.fetch_sub(1);
  send(b, 2, 2);
  got = sink.got();
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[2].status(), msg::STATUS_OK) << got[2].status_message();
  EXPECT_EQ(observed.load(), 1);
}

}  // namespace
}  // namespace curbside::service
