// Dispatcher: the service's intake decisions without DDS. It owns the vehicle table, gives each
// vehicle a worker (affinity: fixed while the vehicle is in the table, fewest vehicles first),
// checks each frame's header (sequence window and gaps, stamp window) and hands the frame to its
// worker; when that worker has no free FrameSlot it sheds the frame at once through the worker's
// reserved ShedNotice pool (answered OVERLOADED in the vehicle's order) instead of waiting, so
// no vehicle waits behind another vehicle's full worker, and no writer may hold more than
// max_slots_per_writer of a worker's slots (a flooding writer cannot starve another's vehicles).
//   Dispatcher d(options, {&w0, &w1});
//   Dispatcher::Ticket t = d.admit(vehicle_id, writer, steady_now_ns);
//   if (t.slot) { translate_frame(sample, model, now, *t.slot); d.submit(t, frame_seq, source_stamp_ns); }
//   else if (t.vehicle) d.shed(t, frame_seq, source_stamp_ns, receive_stamp_ns);   // back-pressure
//   // t.vehicle == nullptr: refused (t.refusal says why; not answered)
// Thread safety: every member function from ONE thread (the receive thread); stats() is readable
// from any thread (atomics).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "curbside/service/frame_slot.hpp"
#include "curbside/service/vehicle_table.hpp"
#include "curbside/service/worker.hpp"

namespace curbside::service {

// Frames queued to one worker before it is woken even though the receive thread has more to
// take (Dispatcher::submit; wake_workers() wakes the rest).
inline constexpr int kMaxUnwokenFrames = 8;

struct DispatcherOptions {
  VehicleTableOptions table;
  uint64_t max_seq_jump = 1000;  // a frame_seq further from the vehicle's last accepted one is refused
  uint64_t max_stamp_age_ms = 10000;
  uint64_t max_stamp_skew_ms = 1000;
  // Frame slots of one worker that the vehicles of one features writer may hold at once (0: no
  // cap). Beyond it that writer's frames are shed at intake, so a writer flooding a worker
  // cannot take every slot from another writer's vehicles on it. The service sets half of
  // queue_capacity, as max_vehicles_per_writer defaults to half of the table.
  int max_slots_per_writer = 0;
};

struct DispatcherStats {
  std::atomic<uint64_t> received{0};          // frames accepted: queued in a slot or shed through a notice
  std::atomic<uint64_t> shed_at_intake{0};    // of those, shed through a notice (answered by the worker)
  std::atomic<uint64_t> skipped{0};           // frame_seq gaps within max_seq_jump
  std::atomic<uint64_t> dropped{0};           // no slot and no notice left: never accepted, never answered
  std::atomic<uint64_t> refused_vehicles{0};  // frames of vehicles the table refused
  std::atomic<uint64_t> evicted_vehicles{0};
  std::atomic<int> active_vehicles{0};
};

class Dispatcher {
 public:
  // Workers are borrowed and must outlive the dispatcher; this thread is their only producer.
  Dispatcher(const DispatcherOptions& options, std::vector<Worker*> workers);
  Dispatcher(const Dispatcher&) = delete;
  Dispatcher& operator=(const Dispatcher&) = delete;

  struct Ticket {
    VehicleState* vehicle = nullptr;  // nullptr: refused
    FrameSlot* slot = nullptr;        // nullptr with a vehicle: its worker is full, shed()
    VehicleRefusal refusal = VehicleRefusal::none;
    bool is_new = false;  // the vehicle entered the table with this frame
    int worker = -1;
  };
  // Admits the frame's vehicle and takes a free slot of its worker, never waiting.
  [[nodiscard]] Ticket admit(uint32_t vehicle_id, const WriterKey& writer, int64_t now_ns) noexcept;
  // The slot is filled (translated, receive_stamp_ns set): header checks, then the hand-off.
  void submit(const Ticket& t, uint64_t frame_seq, uint64_t source_stamp_ns) noexcept;
  // Back-pressure: answers the frame OVERLOADED through a notice of its worker (INVALID_ARGUMENT
  // if its header is refused). False when the reserved pool is exhausted too: the frame is
  // dropped unaccepted (stats().dropped) and leaves the vehicle's sequence state as it was, so
  // its frame_seq is a gap (`skipped`) when the next frame is accepted.
  bool shed(const Ticket& t, uint64_t frame_seq, uint64_t source_stamp_ns, uint64_t receive_stamp_ns) noexcept;

  // Header checks no schema makes (stamp window, sequence window); updates the vehicle's
  // sequence state and the gap count. `queued`: the frame will be inferred (it becomes the
  // vehicle's newest queued frame, which lets its worker shed older ones).
  [[nodiscard]] FrameError check_header(VehicleState& v, uint64_t frame_seq, uint64_t source_stamp_ns,
                                        uint64_t receive_stamp_ns, bool queued) noexcept;

  void writer_left(const WriterKey& writer) noexcept { table_.writer_left(writer); }
  // Wakes every worker for the frames submit() queued since the last call: the receive thread
  // calls it once nothing more is waiting to be taken.
  void wake_workers() noexcept {
    for (Worker* w : workers_) w->wake();
  }
  // Evicts vehicles silent longer than idle_ns (or whose writer left) with nothing in flight;
  // on_evict(v) runs before each goes. Returns how many.
  template <typename OnEvict>
  int evict(int64_t now_ns, int64_t idle_ns, OnEvict on_evict) noexcept {
    const int n = table_.evict([&](const VehicleState& v) { return now_ns - v.last_frame_ns > idle_ns; },
                               [&](const VehicleState& v) {
                                 if (v.worker >= 0) --vehicles_per_worker_[static_cast<size_t>(v.worker)];
                                 on_evict(v);
                               });
    if (n > 0) {
      stats_.evicted_vehicles.fetch_add(static_cast<uint64_t>(n), std::memory_order_relaxed);
      stats_.active_vehicles.store(table_.size(), std::memory_order_relaxed);
    }
    return n;
  }

  int vehicles() const noexcept { return table_.size(); }
  int vehicles_of_worker(int worker) const noexcept { return vehicles_per_worker_[static_cast<size_t>(worker)]; }
  const DispatcherStats& stats() const noexcept { return stats_; }
  // The latest refusal, for the service's rate-limited log line.
  VehicleRefusal last_refusal() const noexcept { return last_refusal_; }
  uint32_t last_refused_vehicle() const noexcept { return last_refused_vehicle_; }

 private:
  int assign_worker(VehicleState& v) noexcept;

  DispatcherOptions options_;
  std::vector<Worker*> workers_;
  VehicleTable table_;
  std::vector<int> vehicles_per_worker_;
  // [writer index × workers + worker]: slots held; the receive thread adds, the worker subtracts.
  std::unique_ptr<std::atomic<int>[]> writer_slots_;
  VehicleRefusal last_refusal_ = VehicleRefusal::none;
  uint32_t last_refused_vehicle_ = 0;
  DispatcherStats stats_;
};

}  // namespace curbside::service
