#include "curbside/service/dispatcher.hpp"

#include <algorithm>
#include <utility>

#include "curbside/service/intake_checks.hpp"

namespace curbside::service {

Dispatcher::Dispatcher(const DispatcherOptions& options, std::vector<Worker*> workers)
    : options_(options),
      workers_(std::move(workers)),
      table_(options.table),
      vehicles_per_worker_(workers_.size(), 0),
      writer_slots_(std::make_unique<std::atomic<int>[]>(static_cast<size_t>(std::max(1, options.table.max_writers)) *
                                                         std::max<size_t>(1, workers_.size()))) {}

int Dispatcher::assign_worker(VehicleState& v) noexcept {
  if (v.worker < 0) {
    // Key affinity: a vehicle stays on the worker it first lands on, so its answers keep their
    // order. New vehicles go to the worker with the fewest, so V vehicles split V/n exactly
    // (a hash put 6 of vehicles 0..9 on one of 2 workers, which then saturated first).
    int best = 0;
    for (int i = 1; i < static_cast<int>(workers_.size()); ++i) {
      if (vehicles_per_worker_[static_cast<size_t>(i)] < vehicles_per_worker_[static_cast<size_t>(best)]) best = i;
    }
    v.worker = best;
    ++vehicles_per_worker_[static_cast<size_t>(best)];
  }
  return v.worker;
}

Dispatcher::Ticket Dispatcher::admit(uint32_t vehicle_id, const WriterKey& writer, int64_t now_ns) noexcept {
  Ticket t;
  const auto admission = table_.admit(vehicle_id, writer, now_ns);
  if (!admission.vehicle) {
    // Not answered: an answer would take an intent instance for a vehicle the service refused.
    stats_.refused_vehicles.fetch_add(1, std::memory_order_relaxed);
    last_refusal_ = admission.refusal;
    last_refused_vehicle_ = vehicle_id;
    t.refusal = admission.refusal;
    return t;
  }
  t.vehicle = admission.vehicle;
  t.is_new = admission.is_new;
  if (admission.is_new) stats_.active_vehicles.store(table_.size(), std::memory_order_relaxed);
  t.worker = assign_worker(*t.vehicle);
  std::atomic<int>* held = nullptr;
  if (options_.max_slots_per_writer > 0 && t.vehicle->writer >= 0) {
    held = &writer_slots_[static_cast<size_t>(t.vehicle->writer) * workers_.size() + static_cast<size_t>(t.worker)];
    if (held->load(std::memory_order_acquire) >= options_.max_slots_per_writer) return t;  // over its share: shed
  }
  t.slot = workers_[static_cast<size_t>(t.worker)]->acquire();  // nullptr: full, the caller sheds
  if (t.slot && held) {
    held->fetch_add(1, std::memory_order_relaxed);
    t.slot->writer_slots = held;
  }
  return t;
}

FrameError Dispatcher::check_header(VehicleState& v, uint64_t frame_seq, uint64_t source_stamp_ns,
                                    uint64_t receive_stamp_ns, bool queued) noexcept {
  const uint64_t ms = 1000000;
  const StampVerdict stamp =
      check_stamp(source_stamp_ns, receive_stamp_ns, options_.max_stamp_age_ms * ms, options_.max_stamp_skew_ms * ms);
  if (stamp != StampVerdict::ok) {
    // A stamp we cannot believe says nothing about the vehicle's sequence either: state untouched.
    const bool old = stamp == StampVerdict::too_old;
    return FrameError{FrameField::source_stamp,
                      -1,
                      old ? 0 : 1,
                      static_cast<int>(old ? options_.max_stamp_age_ms : options_.max_stamp_skew_ms),
                      source_stamp_ns,
                      receive_stamp_ns,
                      0.0f,
                      0.0f};
  }
  const uint64_t last = v.last_seq;
  const SequenceCheck seq = check_sequence(v, frame_seq, options_.max_seq_jump);
  switch (seq.verdict) {
    case SequenceVerdict::next:
      if (seq.missing > 0) stats_.skipped.fetch_add(seq.missing, std::memory_order_relaxed);
      [[fallthrough]];
    case SequenceVerdict::first:
    case SequenceVerdict::rebased:
      if (queued) v.newest_seq.store(frame_seq, std::memory_order_relaxed);
      break;
    case SequenceVerdict::late:
      break;
    case SequenceVerdict::jump:
      return FrameError{
          FrameField::frame_seq, -1, 0, static_cast<int>(options_.max_seq_jump), frame_seq, last, 0.0f, 0.0f};
  }
  return FrameError{};
}

void Dispatcher::submit(const Ticket& t, uint64_t frame_seq, uint64_t source_stamp_ns) noexcept {
  FrameSlot& slot = *t.slot;
  const FrameError e = check_header(*t.vehicle, frame_seq, source_stamp_ns, slot.receive_stamp_ns, true);
  if (e.field != FrameField::none) {
    slot.error = e;
    slot.n_pedestrians = 0;
  }
  t.vehicle->in_flight.fetch_add(1, std::memory_order_relaxed);
  slot.vehicle = t.vehicle;
  stats_.received.fetch_add(1, std::memory_order_relaxed);
  Worker& w = *workers_[static_cast<size_t>(t.worker)];
  w.queue(&slot);
  // A flood must not hold a worker idle: past this many frames it starts on what it has.
  if (w.unwoken() >= kMaxUnwokenFrames) w.wake();
}

bool Dispatcher::shed(const Ticket& t, uint64_t frame_seq, uint64_t source_stamp_ns,
                      uint64_t receive_stamp_ns) noexcept {
  Worker& w = *workers_[static_cast<size_t>(t.worker)];
  ShedNotice* n = w.acquire_notice();
  if (!n) {
    stats_.dropped.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  n->vehicle_id = t.vehicle->vehicle_id;
  n->frame_seq = frame_seq;
  n->source_stamp_ns = source_stamp_ns;
  n->receive_stamp_ns = receive_stamp_ns;
  // Not queued for inference: the vehicle's newest queued frame stays the one its worker serves.
  n->error = check_header(*t.vehicle, frame_seq, source_stamp_ns, receive_stamp_ns, false);
  t.vehicle->in_flight.fetch_add(1, std::memory_order_relaxed);
  n->vehicle = t.vehicle;
  stats_.received.fetch_add(1, std::memory_order_relaxed);
  if (n->error.field == FrameField::none) stats_.shed_at_intake.fetch_add(1, std::memory_order_relaxed);
  w.submit(n);
  return true;
}

}  // namespace curbside::service
