// Worker: one inference thread with its own Workspace and its own pool of preallocated
// FrameSlots. The receive thread acquire()s a free slot, fills it and queue()s it, and wake()s
// the worker once the burst it is taking is queued; the worker takes the first frame and whatever
// else is queued, up to max_batch pedestrians, without waiting for more (an idle worker starts at
// once; batches form under load), then runs its engine rows (in one call, or two halves shared with
// a peer through the HelpBoard) and publishes one IntentFrame per frame, in queue order (so
// per-vehicle order holds: a vehicle always maps to the same worker). Both queues are single-producer / single-consumer
// lock-free rings (SpscRing) preallocated at start-up, and the worker waits for a first frame on
// moodycamel's LightweightSemaphore (Debian libconcurrentqueue-dev): one count per queued frame,
// signalled once per burst (wake()), and one per HelpBoard offer that wakes it, with no frame;
// the steady state allocates nothing and takes no lock of ours (Fast DDS's write takes the
// DataWriter's: service/README.md, "What is lock-free, exactly").
// Reserved path: when every slot is in use the producer takes a ShedNotice (a second, small
// preallocated pool, shed_capacity of them) and submits it into the same queue; the worker answers
// it OVERLOADED (or INVALID_ARGUMENT if its header was refused) in queue order, without inference.
//   Worker w(options, registry, sink);  w.start();
//   FrameSlot* s = w.acquire();  /* fill */  w.submit(s);
//   ShedNotice* n = w.acquire_notice();  /* fill */  w.submit(n);   // when acquire() said full
//   w.stop(drain_until);  w.join();
// Observations: before batching its rows, the worker pushes an observation into its vehicle's
// StreamingExtractor (VehicleState::observed, created here on the vehicle's first observation:
// key affinity, one thread per vehicle, no lock) and copies the windows it completes into the
// slot. Every observation taken is pushed, even one then shed or expired, so shedding leaves
// no gap in the tracks. With a perception-only companion, the frames answering_model() routes to
// it run in a second engine call of the same batch, on its own Workspace.
// With a HelpBoard (WorkerOptions::help_board), the back half of a large batch's engine rows may
// run on an idle peer, and between its own batches a worker runs a peer's offered rows; the
// worker that took a frame always publishes its answer.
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
#include "curbside/service/help_board.hpp"
#include "curbside/service/intent_sink.hpp"
#include "curbside/service/latency_histogram.hpp"
#include "curbside/service/model_registry.hpp"
#include "curbside/service/spsc_ring.hpp"

namespace curbside::service {

struct WorkerOptions {
  int index = 0;
  int max_batch = 64;       // pedestrians per engine call (>= MAX_PEDESTRIANS)
  int queue_capacity = 64;  // slots in this worker's pool
  int shed_capacity = 64;   // ShedNotices in its reserved pool (answers of frames shed at intake)
  int deadline_ms = 100;    // 0 = off
  // Observations: vehicles with a track history at once, counted in *observed_vehicles (shared by
  // every worker; the table's eviction decrements it). Null: no cap (tests).
  int max_observed_vehicles = 0;
  std::atomic<int>* observed_vehicles = nullptr;
  int cpu = -1;  // start() pins the worker's thread to this CPU; -1 = not pinned
  // Shared by the service's workers: a large batch's back half runs on an idle peer. Null: none.
  HelpBoard* help_board = nullptr;
};

struct WorkerStats {
  // Answers by disposition, each frame counted in exactly one (once its answer was published).
  // shed: OVERLOADED, both an older frame shed on dequeue and a frame shed at intake (ShedNotice).
  // internal: INTERNAL (the engine refused the batch or produced a non-finite output).
  std::atomic<uint64_t> ok{0}, invalid{0}, expired{0}, shed{0}, unavailable{0}, internal{0};
  std::atomic<uint64_t> frames{0}, batches{0}, busy_ns{0}, publish_failures{0};
  std::atomic<uint64_t> heartbeat{0};  // advances every loop iteration (idle or busy)
  std::atomic<int> cpu{-1};            // the CPU its thread is pinned to, once started; -1 = none
  // Engine rows of this worker's batches that a peer ran, and rows it ran for a peer (HelpBoard).
  std::atomic<uint64_t> rows_shared{0}, rows_helped{0};
  LatencyHistogram queue_latency, inference_latency, end_to_end_latency;
  uint64_t answered() const noexcept { return ok + invalid + expired + shed + unavailable + internal; }
};

class Worker {
 public:
  Worker(const WorkerOptions& options, const ModelRegistry& registry, IntentSink& sink);
  ~Worker();
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  // Producer side (one thread). acquire() returns nullptr when every slot is in use; the caller
  // then sheds the frame through acquire_notice(), which returns nullptr when the reserved pool
  // is exhausted too. Neither waits.
  FrameSlot* acquire() noexcept;
  void submit(FrameSlot* slot) noexcept;  // queue() then wake()
  // queue(): hands the slot over without waking the worker; wake() wakes it for everything
  // queued so far. The receive thread queues a burst's frames and wakes each worker once, so a
  // worker starts on the whole burst instead of on its first frame.
  void queue(FrameSlot* slot) noexcept;
  void wake() noexcept;
  int unwoken() const noexcept { return unwoken_; }
  ShedNotice* acquire_notice() noexcept;
  void submit(ShedNotice* notice) noexcept;

  void start();
  // Stop after answering everything queued; frames still queued after `drain_until` are answered
  // UNAVAILABLE without inference.
  void stop(std::chrono::steady_clock::time_point drain_until);
  void join();

  // Runs one gather + process step on the calling thread (tests; do not mix with start()).
  // Returns the number of frames answered.
  int step(std::chrono::microseconds wait);

  // Frames queued or being answered: slots and notices.
  int queued() const noexcept {
    return in_use_.load(std::memory_order_relaxed) + notices_in_use_.load(std::memory_order_relaxed);
  }
  const WorkerStats& stats() const noexcept { return stats_; }
  int index() const noexcept { return options_.index; }

 private:
  void run();
  int gather(std::chrono::microseconds first_wait);
  void process(int n_frames);
  void release(FrameSlot* slot) noexcept;
  void release(ShedNotice* notice) noexcept;
  // Answers a notice (OVERLOADED, or INVALID_ARGUMENT for a refused header) and counts it.
  void answer_notice(ShedNotice& notice);
  // Runs the vehicle's StreamingExtractor on an observation slot and fills its rows (or its error).
  void featurise(FrameSlot& slot);
  bool next_frame(WorkItem& out, int64_t wait_us) noexcept;  // wait_us < 0: do not wait
  // Runs a peer's offered rows (HelpBoard), between this worker's batches. True if it ran any.
  bool help_peer();
  // The served bundle's engine call over rows [0, rows) of samples_, the back half on a peer
  // when the board says it is worth it.
  bool infer_rows(int rows);
  // Adds queued frames to batch_ without waiting, until the queue is empty or the batch is full
  // (a frame that does not fit becomes carry_).
  void take_queued(int& n, int& peds) noexcept;

  WorkerOptions options_;
  const ModelRegistry& registry_;
  IntentSink& sink_;

  std::unique_ptr<FrameSlot[]> slots_;
  std::unique_ptr<ShedNotice[]> notices_;
  SpscRing<WorkItem> work_;                 // receive thread -> worker (slots and notices, in order)
  SpscRing<FrameSlot*> free_;               // worker -> receive thread
  SpscRing<ShedNotice*> free_notices_;      // worker -> receive thread
  moodycamel::LightweightSemaphore ready_;  // a count per woken item in work_, and per HelpBoard offer
  int unwoken_ = 0;                         // producer side: queued, not yet counted in ready_
  std::atomic<int> in_use_{0};              // slots
  std::atomic<int> notices_in_use_{0};

  // Worker-thread state, sized at construction.
  std::shared_ptr<const ModelGeneration> model_;
  std::optional<Workspace> workspace_;
  std::optional<Workspace> perception_workspace_;  // for model_->perception, when it has one
  void make_workspaces();
  // How each frame of a batch is answered, decided once before inference (Worker::process).
  enum class Disposition : uint8_t {
    infer,          // its rows go to the engine: OK, or INVALID_ARGUMENT / INTERNAL from the engine's verdict
    invalid,        // refused at intake or by its extractor: INVALID_ARGUMENT
    no_extractor,   // an observation the model cannot featurise: UNAVAILABLE
    drain_timeout,  // still queued past drain_timeout_ms: UNAVAILABLE
    expired,        // older than deadline_ms at dequeue: EXPIRED
    shed,           // a newer frame of its vehicle is queued: OVERLOADED
    notice,         // a ShedNotice (shed at intake): OVERLOADED or INVALID_ARGUMENT
  };
  Disposition decide(const FrameSlot& s, uint64_t now_ns, bool past_drain, bool overloaded,
                     bool draining) const noexcept;
  std::vector<WorkItem> batch_;
  std::vector<int> row_of_;  // first engine row of each frame in batch_, -1 = not inferred
  std::vector<Disposition> disposition_;
  std::vector<const ModelGeneration*> answering_;  // the bundle answering each frame of batch_
  // Engine rows: the served bundle's from the front, the perception companion's from the back
  // (a batch has at most max_batch rows in all, so the two never meet).
  std::vector<RawSample> samples_;
  std::vector<PedestrianOutput> outputs_;
  WorkItem carry_;  // dequeued but did not fit the previous batch (slot null: none)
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
