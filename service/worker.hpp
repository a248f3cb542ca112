// Worker: one inference thread with its own Workspace and its own pool of preallocated
// FrameSlots. The receive thread acquire()s a free slot, fills it and submit()s it; the worker
// takes the first frame and whatever else is queued, and if the batch still has room sleeps ONCE
// until max_delay_us after the first frame and takes what arrived meanwhile (dynamic batching,
// up to max_batch pedestrians, without a wake-up per arriving frame); then it runs ONE engine
// call and publishes one IntentFrame per frame, in queue order (so per-vehicle order holds: a
// vehicle always maps to the same worker). Both queues are single-producer / single-consumer
// lock-free rings (SpscRing) preallocated at start-up, and the worker waits for a first frame on
// moodycamel's LightweightSemaphore (Debian libconcurrentqueue-dev), one count per queued frame;
// the steady state allocates nothing and takes no lock.
//   Worker w(options, registry, sink);  w.start();
//   FrameSlot* s = w.acquire();  /* fill */  w.submit(s);
//   w.stop(drain_until);  w.join();
// Observations: before batching its rows, the worker pushes an observation into its vehicle's
// StreamingExtractor (VehicleState::observed, created here on the vehicle's first observation:
// key affinity, one thread per vehicle, no lock) and copies the windows it completes into the
// slot. Every observation taken is pushed, even one then shed or expired, so shedding leaves
// no gap in the tracks.
// Thread safety: acquire()/submit() from ONE producer thread; stats readable from any thread.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "curbside/service/lightweight_semaphore.hpp"

#include "curbside/data/streaming_extractor.hpp"
#include "curbside/idl/curbside.h"
#include "curbside/model/workspace.hpp"
#include "curbside/service/frame_slot.hpp"
#include "curbside/service/frame_translation.hpp"
#include "curbside/service/intent_sink.hpp"
#include "curbside/service/latency_histogram.hpp"
#include "curbside/service/model_registry.hpp"
#include "curbside/service/spsc_ring.hpp"

namespace curbside::service {

struct WorkerOptions {
  int index = 0;
  int max_batch = 64;  // pedestrians per engine call (>= MAX_PEDESTRIANS)
  int max_delay_us = 200;
  int queue_capacity = 64;  // slots in this worker's pool
  int deadline_ms = 100;    // 0 = off
  // Observations: vehicles with a track history at once, counted in *observed_vehicles (shared by
  // every worker; the table's eviction decrements it). Null: no cap (tests).
  int max_observed_vehicles = 0;
  std::atomic<int>* observed_vehicles = nullptr;
};

struct WorkerStats {
  std::atomic<uint64_t> ok{0}, invalid{0}, expired{0}, shed{0}, unavailable{0};
  std::atomic<uint64_t> frames{0}, batches{0}, busy_ns{0}, publish_failures{0};
  std::atomic<uint64_t> heartbeat{0};  // advances every loop iteration (idle or busy)
  LatencyHistogram queue_latency, inference_latency, end_to_end_latency;
  uint64_t answered() const noexcept { return ok + invalid + expired + shed + unavailable; }
};

class Worker {
 public:
  Worker(const WorkerOptions& options, const ModelRegistry& registry, IntentSink& sink);
  ~Worker();
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  // Producer side (one thread). acquire() returns nullptr when every slot is in use (the caller
  // backs off: the DDS reader's KEEP_LAST history then sheds the oldest frames per vehicle).
  FrameSlot* acquire() noexcept;
  void submit(FrameSlot* slot) noexcept;

  void start();
  // Stop after answering everything queued; frames still queued after `drain_until` are answered
  // UNAVAILABLE without inference.
  void stop(std::chrono::steady_clock::time_point drain_until);
  void join();

  // Runs one gather + process step on the calling thread (tests; do not mix with start()).
  // Returns the number of frames answered.
  int step(std::chrono::microseconds wait);

  int queued() const noexcept { return in_use_.load(std::memory_order_relaxed); }
  const WorkerStats& stats() const noexcept { return stats_; }
  int index() const noexcept { return options_.index; }

 private:
  void run();
  int gather(std::chrono::microseconds first_wait);
  void process(int n_frames);
  void release(FrameSlot* slot) noexcept;
  // Runs the vehicle's StreamingExtractor on an observation slot and fills its rows (or its error).
  void featurise(FrameSlot& slot);
  bool next_frame(FrameSlot*& out, int64_t wait_us) noexcept;  // wait_us < 0: do not wait
  // Adds queued frames to batch_ without waiting; true while the batch still has room (no carry_).
  bool take_queued(int& n, int& peds) noexcept;

  WorkerOptions options_;
  const ModelRegistry& registry_;
  IntentSink& sink_;

  std::unique_ptr<FrameSlot[]> slots_;
  SpscRing<FrameSlot*> work_;               // receive thread -> worker
  SpscRing<FrameSlot*> free_;               // worker -> receive thread
  moodycamel::LightweightSemaphore ready_;  // one count per frame in work_
  std::atomic<int> in_use_{0};

  // Worker-thread state, sized at construction.
  std::shared_ptr<const ModelGeneration> model_;
  std::optional<Workspace> workspace_;
  std::vector<FrameSlot*> batch_;
  std::vector<int> row_of_;  // first engine row of each frame in batch_, -1 = not inferred
  std::vector<RawSample> samples_;
  std::vector<PedestrianOutput> outputs_;
  FrameSlot* carry_ = nullptr;  // dequeued but did not fit the previous batch
  msg::IntentFrame intent_;
  ErrorText text_;
  // Observations: the extractor's output and views, sized for the current model's extractor.
  std::optional<data::StreamingBatch> stream_batch_;
  const data::FeatureExtractor* stream_batch_fx_ = nullptr;
  ObservationViews views_;

  std::atomic<bool> stopping_{false};
  std::atomic<int64_t> drain_until_ns_{0};  // steady clock
  WorkerStats stats_;
  std::thread thread_;
};

uint64_t realtime_ns() noexcept;
int64_t steady_ns() noexcept;

}  // namespace curbside::service
