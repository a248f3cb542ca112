// The dispatcher without DDS: vehicle affinity (fewest vehicles first, then fixed), sequence
// gaps counted once, header refusals naming the field, and back-pressure: a full worker sheds
// its vehicle's frame at intake (answered OVERLOADED in the vehicle's order through the reserved
// notice pool) while another vehicle's frame goes straight into its own worker's queue.
// Workers are real but not started: the test thread plays the receive thread and runs their
// steps itself, so every interleaving below is deterministic.
#include "curbside/service/dispatcher.hpp"

#include <chrono>
#include <string>

#include <gtest/gtest.h>

#include "curbside/service/frame_translation.hpp"
#include "curbside/service/service_test_util.hpp"

namespace curbside::service {
namespace {

using namespace std::chrono_literals;

enum class Offer { queued, shed, dropped, refused };

class DispatcherTest : public testing::GoldenServiceTest {
 protected:
  // n workers of `slots` frame slots and `notices` shed notices each, and a dispatcher over them.
  void make(int n_workers, int slots, int notices, int max_vehicles = 64, int max_slots_per_writer = 0) {
    WorkerOptions o;
    o.max_batch = 64;
    o.queue_capacity = slots;
    o.shed_capacity = notices;
    o.deadline_ms = 0;
    std::vector<Worker*> pool;
    for (int i = 0; i < n_workers; ++i) {
      o.index = i;
      workers_.push_back(std::make_unique<Worker>(o, *registry_, sink_));
      pool.push_back(workers_.back().get());
    }
    DispatcherOptions d;
    d.table = VehicleTableOptions{max_vehicles, max_vehicles, max_vehicles};
    d.max_seq_jump = 1000;
    d.max_slots_per_writer = max_slots_per_writer;
    dispatcher_ = std::make_unique<Dispatcher>(d, pool);
  }
  // What the service's receive thread does with one sample: admit, translate, submit or shed.
  Offer offer(uint32_t vehicle, uint64_t seq, uint64_t stamp_ns = 0, int* worker = nullptr, bool wake = true) {
    if (stamp_ns == 0) stamp_ns = realtime_ns();
    msg::FeatureFrame f = testing::frame_from_table(table_, model_->schema_hash, vehicle, seq, 0, 2);
    f.source_stamp_ns(stamp_ns);
    const Dispatcher::Ticket t = dispatcher_->admit(vehicle, writer_, steady_ns());
    if (worker) *worker = t.worker;
    if (!t.vehicle) return Offer::refused;
    if (!t.slot) return dispatcher_->shed(t, seq, stamp_ns, realtime_ns()) ? Offer::shed : Offer::dropped;
    translate_frame(f, *model_, realtime_ns(), *t.slot);
    dispatcher_->submit(t, seq, stamp_ns);
    if (wake) dispatcher_->wake_workers();  // as the receive thread does once nothing more is waiting
    return Offer::queued;
  }
  // Runs worker w until its queue is empty; returns the frames answered.
  int drain(int w) {
    int n = 0;
    while (workers_[static_cast<size_t>(w)]->queued() > 0) n += workers_[static_cast<size_t>(w)]->step(0us);
    return n;
  }

  testing::MemorySink sink_;
  std::vector<std::unique_ptr<Worker>> workers_;
  std::unique_ptr<Dispatcher> dispatcher_;
  WriterKey writer_;
};

TEST_F(DispatcherTest, NewVehiclesGoToTheWorkerWithFewestAndStayThere) {
  make(2, 8, 8);
  int w[5] = {};
  EXPECT_EQ(offer(10, 1, 0, &w[0]), Offer::queued);
  EXPECT_EQ(offer(11, 1, 0, &w[1]), Offer::queued);
  EXPECT_EQ(offer(12, 1, 0, &w[2]), Offer::queued);
  EXPECT_EQ(offer(13, 1, 0, &w[3]), Offer::queued);
  EXPECT_EQ(offer(10, 2, 0, &w[4]), Offer::queued);
  EXPECT_EQ(w[0], 0);
  EXPECT_EQ(w[1], 1);
  EXPECT_EQ(w[2], 0);
  EXPECT_EQ(w[3], 1);
  EXPECT_EQ(w[4], w[0]);  // affinity: the same worker answers vehicle 10 again
  EXPECT_EQ(dispatcher_->vehicles_of_worker(0), 2);
  EXPECT_EQ(dispatcher_->vehicles_of_worker(1), 2);
  EXPECT_EQ(workers_[0]->queued(), 3);
  EXPECT_EQ(workers_[1]->queued(), 2);
  EXPECT_EQ(dispatcher_->stats().received.load(), 5u);
}

// A burst's frames reach their worker together: nothing is seen before wake_workers(), then one
// batch holds them all; a flood wakes a worker every kMaxUnwokenFrames frames on its own.
TEST_F(DispatcherTest, QueuedFramesWaitForOneWakeUpAndAFloodWakesTheWorkerItself) {
  make(1, 32, 8);
  for (uint32_t v = 1; v <= 3; ++v) ASSERT_EQ(offer(v, 1, 0, nullptr, false), Offer::queued);
  EXPECT_EQ(workers_[0]->step(0us), 0);  // queued, not woken
  dispatcher_->wake_workers();
  EXPECT_EQ(workers_[0]->step(0us), 3);  // one batch
  for (uint32_t v = 1; v <= static_cast<uint32_t>(kMaxUnwokenFrames); ++v) {
    ASSERT_EQ(offer(v, 2, 0, nullptr, false), Offer::queued);
  }
  EXPECT_EQ(workers_[0]->unwoken(), 0);
  EXPECT_EQ(workers_[0]->step(0us), kMaxUnwokenFrames);
  dispatcher_->wake_workers();  // nothing left to wake: harmless
  EXPECT_EQ(workers_[0]->step(0us), 0);
}

TEST_F(DispatcherTest, SequenceGapsAreCountedOnceAndLateFramesAreAnswered) {
  make(1, 16, 8);  // 4 queued of 16: below half, so the worker sheds nothing on dequeue
  EXPECT_EQ(offer(7, 1), Offer::queued);
  EXPECT_EQ(offer(7, 2), Offer::queued);
  EXPECT_EQ(offer(7, 5), Offer::queued);  // 3 and 4 never arrived
  EXPECT_EQ(offer(7, 4), Offer::queued);  // late: answered, no new gap
  EXPECT_EQ(dispatcher_->stats().skipped.load(), 2u);
  EXPECT_EQ(drain(0), 4);
  const auto got = sink_.got();
  ASSERT_EQ(got.size(), 4u);
  for (const auto& a : got) EXPECT_EQ(a.status(), msg::STATUS_OK) << a.status_message().to_string();
  EXPECT_EQ(got[3].frame_seq(), 4u);
}

TEST_F(DispatcherTest, AFrameBeyondTheSequenceWindowIsRefusedNamingFrameSeq) {
  make(1, 8, 8);
  EXPECT_EQ(offer(7, 1), Offer::queued);
  EXPECT_EQ(offer(7, 1 + 1001), Offer::queued);  // answered INVALID_ARGUMENT, baseline kept
  EXPECT_EQ(offer(7, 2), Offer::queued);
  EXPECT_EQ(dispatcher_->stats().skipped.load(), 0u);
  EXPECT_EQ(drain(0), 3);
  const auto got = sink_.got();
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[1].status(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(got[1].status_message().to_string().find("frame_seq"), std::string::npos)
      << got[1].status_message().to_string();
  EXPECT_EQ(got[2].status(), msg::STATUS_OK);
}

TEST_F(DispatcherTest, AFullWorkerShedsItsOwnVehicleAtIntakeAndNoOtherVehicleWaits) {
  make(2, 2, 4);
  EXPECT_EQ(offer(1, 1), Offer::queued);  // vehicle 1 -> worker 0
  EXPECT_EQ(offer(2, 1), Offer::queued);  // vehicle 2 -> worker 1
  EXPECT_EQ(offer(1, 2), Offer::queued);  // worker 0 now has every slot in use
  EXPECT_EQ(offer(1, 3), Offer::shed);    // no wait: answered through a notice
  EXPECT_EQ(offer(2, 2), Offer::queued);  // vehicle 2's worker has room: not held up
  EXPECT_EQ(dispatcher_->stats().shed_at_intake.load(), 1u);
  EXPECT_EQ(dispatcher_->stats().received.load(), 5u);
  EXPECT_EQ(dispatcher_->stats().skipped.load(), 0u);  // a shed frame is no gap
  EXPECT_EQ(workers_[0]->queued(), 3);                 // two slots + one notice

  EXPECT_EQ(drain(0), 3);
  const auto got = sink_.got();
  ASSERT_EQ(got.size(), 3u);
  // Vehicle 1's answers in its order. Frame 2 is the newest frame QUEUED for inference, so it is
  // served; frame 1 is shed on dequeue (older, worker half full), frame 3 was shed at intake.
  EXPECT_EQ(got[0].frame_seq(), 1u);
  EXPECT_EQ(got[0].status(), msg::STATUS_OVERLOADED);
  EXPECT_EQ(got[1].frame_seq(), 2u);
  EXPECT_EQ(got[1].status(), msg::STATUS_OK);
  EXPECT_EQ(got[2].frame_seq(), 3u);
  EXPECT_EQ(got[2].status(), msg::STATUS_OVERLOADED);
  EXPECT_NE(got[2].status_message().to_string().find("shed at intake"), std::string::npos);
  EXPECT_TRUE(got[2].pedestrians().empty());
  EXPECT_EQ(workers_[0]->stats().shed.load(), 2u);  // each shed frame counted once
  EXPECT_EQ(workers_[0]->stats().ok.load(), 1u);
  EXPECT_EQ(workers_[0]->stats().answered(), 3u);

  // Once worker 0 has answered, vehicle 1 is queued again.
  EXPECT_EQ(offer(1, 4), Offer::queued);
}

TEST_F(DispatcherTest, AFloodingWriterHoldsAtMostItsShareOfAWorkersSlots) {
  make(1, 4, 8, 64, /*max_slots_per_writer=*/2);
  WriterKey flooder;
  flooder.bytes[0] = 1;
  const WriterKey other = writer_;
  writer_ = flooder;
  EXPECT_EQ(offer(100, 1), Offer::queued);
  EXPECT_EQ(offer(101, 1), Offer::queued);
  EXPECT_EQ(offer(102, 1), Offer::shed);  // the flooder's share (2 of 4 slots) is used
  EXPECT_EQ(offer(103, 1), Offer::shed);
  writer_ = other;
  EXPECT_EQ(offer(7, 1), Offer::queued);  // another writer's vehicle still finds a slot
  EXPECT_EQ(offer(7, 2), Offer::queued);
  EXPECT_EQ(workers_[0]->queued(), 6);  // 4 slots + 2 notices
  EXPECT_EQ(drain(0), 6);
  int ok_7 = 0;
  for (const auto& a : sink_.got()) ok_7 += a.vehicle_id() == 7 && a.status() == msg::STATUS_OK;
  EXPECT_GE(ok_7, 1);
  // Its slots released, the flooder is queued again.
  writer_ = flooder;
  EXPECT_EQ(offer(104, 1), Offer::queued);
}

TEST_F(DispatcherTest, WithTheReservedPoolExhaustedTooAFrameIsDroppedAndCountedAsAGap) {
  make(1, 2, 1);
  EXPECT_EQ(offer(1, 1), Offer::queued);
  EXPECT_EQ(offer(1, 2), Offer::queued);
  EXPECT_EQ(offer(1, 3), Offer::shed);
  EXPECT_EQ(offer(1, 4), Offer::dropped);  // never accepted, never answered
  EXPECT_EQ(dispatcher_->stats().dropped.load(), 1u);
  EXPECT_EQ(dispatcher_->stats().received.load(), 3u);
  EXPECT_EQ(drain(0), 3);
  EXPECT_EQ(offer(1, 5), Offer::queued);
  EXPECT_EQ(dispatcher_->stats().skipped.load(), 1u);  // frame 4, seen as a gap at frame 5
  EXPECT_EQ(drain(0), 1);
  const auto got = sink_.got();
  ASSERT_EQ(got.size(), 4u);
  for (const auto& a : got) EXPECT_NE(a.frame_seq(), 4u);
  EXPECT_EQ(got[3].status(), msg::STATUS_OK);
}

TEST_F(DispatcherTest, AShedFrameWithAnImpossibleStampIsAnsweredInvalidNamingTheField) {
  make(1, 1, 2);
  EXPECT_EQ(offer(1, 1), Offer::queued);
  EXPECT_EQ(offer(1, 2, 1), Offer::shed);  // source_stamp_ns = 1 ns after the epoch
  EXPECT_EQ(dispatcher_->stats().shed_at_intake.load(), 0u);
  EXPECT_EQ(drain(0), 2);
  const auto got = sink_.got();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1].status(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(got[1].status_message().to_string().find("source_stamp"), std::string::npos)
      << got[1].status_message().to_string();
  EXPECT_EQ(workers_[0]->stats().invalid.load(), 1u);
  EXPECT_EQ(workers_[0]->stats().shed.load(), 0u);
}

TEST_F(DispatcherTest, AVehicleBeyondTheTableIsRefusedAndEvictionFreesItsWorkerShare) {
  make(2, 4, 4, /*max_vehicles=*/2);
  EXPECT_EQ(offer(1, 1), Offer::queued);
  EXPECT_EQ(offer(2, 1), Offer::queued);
  EXPECT_EQ(offer(3, 1), Offer::refused);
  EXPECT_EQ(dispatcher_->last_refusal(), VehicleRefusal::table_full);
  EXPECT_EQ(dispatcher_->last_refused_vehicle(), 3u);
  EXPECT_EQ(dispatcher_->stats().refused_vehicles.load(), 1u);
  // Nothing is evicted while a frame of it is in flight.
  EXPECT_EQ(dispatcher_->evict(steady_ns() + 1'000'000'000, 1, [](const VehicleState&) {}), 0);
  drain(0);
  drain(1);
  int seen = 0;
  EXPECT_EQ(dispatcher_->evict(steady_ns() + 1'000'000'000, 1, [&](const VehicleState&) { ++seen; }), 2);
  EXPECT_EQ(seen, 2);
  EXPECT_EQ(dispatcher_->vehicles(), 0);
  EXPECT_EQ(dispatcher_->vehicles_of_worker(0), 0);
  EXPECT_EQ(dispatcher_->vehicles_of_worker(1), 0);
  EXPECT_EQ(dispatcher_->stats().evicted_vehicles.load(), 2u);
  EXPECT_EQ(offer(3, 1), Offer::queued);
}

}  // namespace
}  // namespace curbside::service
