#include "curbside/service/worker.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

#include "curbside/base/cpu_affinity.hpp"
#include "curbside/base/thread_name.hpp"
#include "curbside/service/perception_routing.hpp"

namespace curbside::service {

uint64_t realtime_ns() noexcept {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

int64_t steady_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

Worker::Worker(const WorkerOptions& options, const ModelRegistry& registry, IntentSink& sink)
    : options_(options),
      registry_(registry),
      sink_(sink),
      slots_(std::make_unique<FrameSlot[]>(static_cast<size_t>(options.queue_capacity))),
      notices_(std::make_unique<ShedNotice[]>(static_cast<size_t>(options.shed_capacity))),
      work_(static_cast<size_t>(options.queue_capacity + options.shed_capacity)),
      free_(static_cast<size_t>(options.queue_capacity)),
      free_notices_(static_cast<size_t>(std::max(1, options.shed_capacity))) {
  for (int i = 0; i < options.queue_capacity; ++i) {
    // Touch every slot once so its pages are resident before the first frame (no page faults
    // counted as latency later).
    std::fill(std::begin(slots_[i].values), std::end(slots_[i].values), 0.0f);
    (void)free_.push(&slots_[i]);  // capacity >= queue_capacity: cannot fail
  }
  for (int i = 0; i < options.shed_capacity; ++i) (void)free_notices_.push(&notices_[i]);
  const auto items = static_cast<size_t>(options.queue_capacity + options.shed_capacity);
  batch_.resize(items);
  row_of_.resize(items);
  disposition_.resize(items);
  answering_.resize(items);
  samples_.resize(static_cast<size_t>(options.max_batch));
  outputs_.resize(static_cast<size_t>(options.max_batch));
  prepare_intent(intent_);
  registry_.refresh(model_);
  make_workspaces();
  if (options_.help_board) options_.help_board->attach(options_.index, &ready_);
}

void Worker::make_workspaces() {
  // create() only fails for max_batch < 1.
  auto ws = Workspace::create(*model_->model, options_.max_batch);
  if (ws) workspace_.emplace(std::move(*ws));
  perception_workspace_.reset();
  if (model_->perception) {
    auto pws = Workspace::create(*model_->perception->model, options_.max_batch);
    if (pws) perception_workspace_.emplace(std::move(*pws));
  }
}

Worker::~Worker() {
  if (thread_.joinable()) {
    stop(std::chrono::steady_clock::now());
    join();
  }
}

FrameSlot* Worker::acquire() noexcept {
  FrameSlot* s = nullptr;
  if (!free_.pop(s)) return nullptr;
  in_use_.fetch_add(1, std::memory_order_relaxed);
  return s;
}

void Worker::submit(FrameSlot* slot) noexcept {
  queue(slot);
  wake();
}

void Worker::queue(FrameSlot* slot) noexcept {
  // Cannot fail: at most queue_capacity slots and shed_capacity notices exist and the ring has
  // room for all of them.
  (void)work_.push(WorkItem{slot, nullptr});
  ++unwoken_;
}

void Worker::wake() noexcept {
  if (unwoken_ == 0) return;
  ready_.signal(unwoken_);
  unwoken_ = 0;
}

ShedNotice* Worker::acquire_notice() noexcept {
  ShedNotice* n = nullptr;
  if (!free_notices_.pop(n)) return nullptr;
  notices_in_use_.fetch_add(1, std::memory_order_relaxed);
  return n;
}

void Worker::submit(ShedNotice* notice) noexcept {
  (void)work_.push(WorkItem{nullptr, notice});  // cannot fail, as above
  ++unwoken_;
  wake();
}

bool Worker::next_frame(WorkItem& out, int64_t wait_us) noexcept {
  const bool counted = wait_us < 0 ? ready_.tryWait() : ready_.wait(wait_us);
  // A frame's count is signalled after its push; an offer's (HelpBoard) has no frame behind it,
  // so a count never promises a frame, but every woken frame in work_ has one.
  return counted && work_.pop(out);
}

void Worker::release(FrameSlot* slot) noexcept {
  // The vehicle may be evicted (and its state reused) once nothing of it is in flight.
  if (slot->vehicle) slot->vehicle->in_flight.fetch_sub(1, std::memory_order_release);
  slot->vehicle = nullptr;
  if (slot->writer_slots) slot->writer_slots->fetch_sub(1, std::memory_order_release);
  slot->writer_slots = nullptr;
  (void)free_.push(slot);  // capacity >= queue_capacity: cannot fail
  in_use_.fetch_sub(1, std::memory_order_relaxed);
}

void Worker::release(ShedNotice* notice) noexcept {
  if (notice->vehicle) notice->vehicle->in_flight.fetch_sub(1, std::memory_order_release);
  notice->vehicle = nullptr;
  (void)free_notices_.push(notice);  // capacity >= shed_capacity: cannot fail
  notices_in_use_.fetch_sub(1, std::memory_order_relaxed);
}

void Worker::featurise(FrameSlot& s) {
  const data::FeatureExtractor* fx = model_->extractor.get();
  if (!fx || !s.vehicle) {
    s.error = FrameError{};
    s.error.field = FrameField::no_extractor;
    s.message.clear();
    s.message.append(fx ? "observation: no vehicle state (internal)" : model_->extractor_note.c_str());
    s.n_pedestrians = 0;
    return;
  }
  if (stream_batch_fx_ != fx) {  // a new model: allocates once per reload
    stream_batch_.emplace(fx->schema());
    stream_batch_fx_ = fx;
  }
  std::unique_ptr<ObservedVehicle>& ov = s.vehicle->observed;
  const bool counted = !ov && options_.observed_vehicles;  // a new track history takes one of the cap
  if (counted &&
      options_.observed_vehicles->fetch_add(1, std::memory_order_relaxed) >= options_.max_observed_vehicles) {
    options_.observed_vehicles->fetch_sub(1, std::memory_order_relaxed);
    s.error = FrameError{};
    s.error.field = FrameField::no_extractor;
    s.message.clear();
    s.message.append("observations: max_observed_vehicles = ");
    s.message.append_int(options_.max_observed_vehicles).append(" vehicles already have a track history");
    s.n_pedestrians = 0;
    return;
  }
  if (!ov || ov->generation.get() != model_.get()) {
    // The vehicle's first observation, or a reload (the history restarts with the new
    // extractor): allocates once per vehicle, never in its steady state.
    auto sx = data::StreamingExtractor::create(*fx, {});
    if (!sx) {  // only for bad options
      if (counted) options_.observed_vehicles->fetch_sub(1, std::memory_order_relaxed);
      s.error.field = FrameField::no_extractor;
      s.message.clear();
      s.message.append(sx.status().message().c_str());
      s.n_pedestrians = 0;
      return;
    }
    ov = std::make_unique<ObservedVehicle>(ObservedVehicle{model_, std::move(*sx)});
  }
  // Featurised by the model serving this batch, whatever the model at intake was.
  s.schema_hash = model_->schema_hash;
  for (int st = 0; st < 3; ++st) s.dims[st] = model_->dims[st];
  data::StreamingBatch& out = *stream_batch_;
  const Status pushed = ov->extractor.push(extractor_frame(s.observation, views_), out);
  if (!pushed.ok()) {
    s.error = FrameError{};
    s.error.field = FrameField::observation_rejected;
    s.message.clear();
    s.message.append(pushed.message().c_str());
    s.n_pedestrians = 0;
    return;
  }
  // Pedestrians in road-user order; the rows of those with a window, in the same order.
  int n = 0, rows = 0;
  for (int i = 0; i < s.observation.n_road_users; ++i) {
    const data::RoadUser& u = s.observation.road_users[static_cast<size_t>(i)];
    if (u.type != data::ObjectType::pedestrian) continue;
    const int p = n++;
    s.track_id[p] = static_cast<uint32_t>(u.track_id);
    s.has_window[p] = false;
    for (int w = 0; w < out.size(); ++w) {
      if (out.window(w).track_id != u.track_id) continue;
      const float* src[3] = {out.attention(w), out.positional(w), out.situational(w)};
      for (int st = 0; st < 3; ++st) std::copy(src[st], src[st] + s.dims[st], s.stream(rows, st));
      s.has_window[p] = true;
      ++rows;
      break;
    }
  }
  s.n_pedestrians = n;
  s.n_rows = rows;
}

void Worker::start() {
  thread_ = std::thread([this] { run(); });
}

void Worker::stop(std::chrono::steady_clock::time_point drain_until) {
  drain_until_ns_.store(std::chrono::duration_cast<std::chrono::nanoseconds>(drain_until.time_since_epoch()).count());
  stopping_.store(true, std::memory_order_release);
}

void Worker::join() {
  if (thread_.joinable()) thread_.join();
}

void Worker::run() {
  (void)name_this_thread("curbside-w" + std::to_string(options_.index));
  if (options_.cpu >= 0) {
    const Status pinned = pin_this_thread(options_.cpu);
    if (pinned.ok()) {
      stats_.cpu.store(options_.cpu, std::memory_order_relaxed);
    } else {  // it still serves, where the scheduler puts it
      std::fprintf(stderr, "curbsided: worker %d not pinned: %s\n", options_.index, pinned.message().c_str());
    }
  }
  while (true) {
    stats_.heartbeat.fetch_add(1, std::memory_order_relaxed);
    const int n = gather(std::chrono::milliseconds(20));
    if (n > 0) {
      process(n);
      continue;
    }
    if (stopping_.load(std::memory_order_acquire) && queued() == 0) break;
  }
}

int Worker::step(std::chrono::microseconds wait) {
  const int n = gather(wait);
  if (n > 0) process(n);
  return n;
}

int Worker::gather(std::chrono::microseconds first_wait) {
  int n = 0;
  int peds = 0;
  WorkItem item = carry_;
  carry_ = WorkItem{};
  if (!item.slot && !item.notice && !next_frame(item, -1)) {
    // Nothing queued: a peer's offered rows first, else sleep. An offer wakes a sleeping worker
    // (one count of its semaphore with no frame behind it: next_frame() then finds none), and a
    // peer waiting for its rows goes before this worker's own next frame.
    if (help_peer()) return 0;
    HelpBoard* board = options_.help_board;
    if (board) board->set_idle(options_.index, true);
    const bool got = next_frame(item, first_wait.count());
    if (board) board->set_idle(options_.index, false);
    help_peer();
    if (!got) return 0;
  }
  batch_[static_cast<size_t>(n++)] = item;
  // A notice has no rows; an observation's count is an upper bound.
  if (item.slot && item.slot->error.field == FrameField::none) peds += item.slot->n_pedestrians;
  // No waiting for company: an idle worker starts at once on what is queued. Batches form under
  // load, from the frames that arrive while it computes, and from a burst, which the receive
  // thread queues whole before it wakes the worker (queue(), wake()).
  take_queued(n, peds);
  return n;
}

bool Worker::help_peer() {
  if (!options_.help_board) return false;
  if (registry_.refresh(model_)) make_workspaces();  // between batches, as in process()
  if (!workspace_) return false;
  const int64_t t0 = steady_ns();
  const int rows = options_.help_board->help(options_.index, *model_->model, *workspace_);
  if (rows == 0) return false;
  stats_.rows_helped.fetch_add(static_cast<uint64_t>(rows), std::memory_order_relaxed);
  stats_.busy_ns.fetch_add(static_cast<uint64_t>(steady_ns() - t0), std::memory_order_relaxed);
  return true;
}

bool Worker::infer_rows(int rows) {
  if (!workspace_) return false;
  const Model& model = *model_->model;
  HelpBoard* board = options_.help_board;
  if (!board || !board->worth_offering(options_.index, rows)) {
    return model.infer(samples_.data(), rows, *workspace_, outputs_.data()) == ErrorCode::ok;
  }
  // Rows are independent, so the back half may run anywhere; the answers wait for both halves.
  const int front = rows / 2;
  board->offer(options_.index, model, samples_.data() + front, rows - front, outputs_.data() + front);
  const bool front_ok = model.infer(samples_.data(), front, *workspace_, outputs_.data()) == ErrorCode::ok;
  const HelpBoard::Finished back = board->finish(options_.index, *workspace_);
  if (back.by_peer) stats_.rows_shared.fetch_add(static_cast<uint64_t>(rows - front), std::memory_order_relaxed);
  return front_ok && back.code == ErrorCode::ok;
}

// One tryWait per frame (inside next_frame), not one tryWaitMany: a frame that does not fit
// stays as carry_, and counts taken for frames left in work_ would leave a woken frame without its
// count, so an idle worker could sleep on it.
void Worker::take_queued(int& n, int& peds) noexcept {
  const int max_items = options_.queue_capacity + options_.shed_capacity;
  while (peds < options_.max_batch && n < max_items) {
    WorkItem next;
    if (!next_frame(next, -1)) return;  // queue empty
    const int p = next.slot && next.slot->error.field == FrameField::none ? next.slot->n_pedestrians : 0;
    if (peds + p > options_.max_batch) {
      carry_ = next;  // runs first in the next batch: per-vehicle order holds
      return;
    }
    batch_[static_cast<size_t>(n++)] = next;
    peds += p;
  }
}

Worker::Disposition Worker::decide(const FrameSlot& s, uint64_t now_ns, bool past_drain, bool overloaded,
                                   bool draining) const noexcept {
  if (s.error.field == FrameField::no_extractor) return Disposition::no_extractor;
  if (s.error.field != FrameField::none) return Disposition::invalid;
  if (past_drain) return Disposition::drain_timeout;
  const uint64_t deadline_ns = static_cast<uint64_t>(options_.deadline_ms) * 1000000ULL;
  if (deadline_ns > 0 && now_ns > s.source_stamp_ns && now_ns - s.source_stamp_ns > deadline_ns) {
    return Disposition::expired;
  }
  if (overloaded && !draining && s.vehicle && s.frame_seq < s.vehicle->newest_seq.load(std::memory_order_relaxed)) {
    return Disposition::shed;  // a newer frame of this vehicle is queued
  }
  return Disposition::infer;
}

void Worker::answer_notice(ShedNotice& n) {
  fill_intent_header(n, *model_, intent_);
  std::atomic<uint64_t>* counter = &stats_.shed;
  if (n.error.field != FrameField::none) {
    describe_frame_error(n.error, text_);
    fill_intent_failure(msg::STATUS_INVALID_ARGUMENT, text_.c_str(), intent_);
    counter = &stats_.invalid;
  } else {
    fill_intent_failure(msg::STATUS_OVERLOADED, "shed at intake: every frame slot of its worker was in use", intent_);
  }
  intent_.publish_stamp_ns(realtime_ns());
  if (sink_.publish(intent_)) {
    counter->fetch_add(1, std::memory_order_relaxed);
  } else {
    stats_.publish_failures.fetch_add(1, std::memory_order_relaxed);
  }
}

void Worker::process(int n_frames) {
  const int64_t t_start = steady_ns();
  // Between batches only: pick up a reloaded model. Frames of this batch were validated against
  // the old one; a changed schema hash is caught below. Building the new Workspace allocates
  // (once per reload, never in the steady state).
  if (registry_.refresh(model_)) make_workspaces();
  const uint64_t now = realtime_ns();
  const bool draining = stopping_.load(std::memory_order_acquire);
  const bool past_drain = draining && steady_ns() > drain_until_ns_.load(std::memory_order_relaxed);
  const bool overloaded = in_use_.load(std::memory_order_relaxed) >= std::max(2, options_.queue_capacity / 2);

  // Each frame's disposition is decided here, once; the answer loop below only carries it out.
  int rows = 0;                              // the served bundle's rows: [0, rows)
  int perception_from = options_.max_batch;  // the companion's rows: [perception_from, max_batch)
  for (int f = 0; f < n_frames; ++f) {
    const WorkItem& item = batch_[static_cast<size_t>(f)];
    row_of_[static_cast<size_t>(f)] = -1;
    answering_[static_cast<size_t>(f)] = model_.get();
    if (item.notice) {
      disposition_[static_cast<size_t>(f)] = Disposition::notice;
      continue;
    }
    FrameSlot* s = item.slot;
    // Before any shedding: every observation taken extends its vehicle's tracks.
    if (s->is_observation && s->error.field == FrameField::none) featurise(*s);
    if (s->error.field == FrameField::none && !past_drain && s->schema_hash != model_->schema_hash) {
      // The model changed since intake.
      s->error = FrameError{FrameField::schema_hash, -1, 0, -1, s->schema_hash, model_->schema_hash, 0.0f};
    }
    const Disposition d = decide(*s, now, past_drain, overloaded, draining);
    disposition_[static_cast<size_t>(f)] = d;
    if (d != Disposition::infer) continue;
    const ModelGeneration& answering = answering_model(*model_, *s);
    answering_[static_cast<size_t>(f)] = &answering;
    int first = rows;
    if (&answering != model_.get()) {
      perception_from -= s->n_rows;
      first = perception_from;
    } else {
      rows += s->n_rows;
    }
    row_of_[static_cast<size_t>(f)] = first;
    for (int p = 0; p < s->n_rows; ++p) {
      samples_[static_cast<size_t>(first + p)] =
          RawSample{s->stream(p, 0), s->dims[0], s->stream(p, 1), s->dims[1], s->stream(p, 2), s->dims[2]};
    }
  }
  bool infer_ok = true, perception_ok = true;
  double infer_us = 0.0;
  const int64_t t0 = steady_ns();
  if (rows > 0) infer_ok = infer_rows(rows);
  if (perception_from < options_.max_batch) {
    const int n = options_.max_batch - perception_from;
    perception_ok = perception_workspace_ &&
                    model_->perception->model->infer(samples_.data() + perception_from, n, *perception_workspace_,
                                                     outputs_.data() + perception_from) == ErrorCode::ok;
  }
  if (rows > 0 || perception_from < options_.max_batch) infer_us = static_cast<double>(steady_ns() - t0) / 1e3;
  const uint64_t infer_stamp = realtime_ns();

  for (int f = 0; f < n_frames; ++f) {
    const WorkItem& item = batch_[static_cast<size_t>(f)];
    if (item.notice) {
      answer_notice(*item.notice);
      release(item.notice);
      continue;
    }
    FrameSlot* s = item.slot;
    const ModelGeneration& answering = *answering_[static_cast<size_t>(f)];
    fill_intent_header(*s, answering, intent_);
    // Each frame's answer and the counter it adds to; the counter moves only once the answer
    // is published (a refused write is a publish failure, never an answer).
    std::atomic<uint64_t>* counter = &stats_.shed;
    switch (disposition_[static_cast<size_t>(f)]) {
      case Disposition::infer: {
        const PedestrianOutput* out = outputs_.data() + row_of_[static_cast<size_t>(f)];
        const bool engine_ok = &answering == model_.get() ? infer_ok : perception_ok;
        int bad = -1;
        for (int p = 0; p < s->n_rows && bad < 0 && engine_ok; ++p) bad = out[p].status == ErrorCode::ok ? -1 : p;
        if (!engine_ok) {
          fill_intent_failure(msg::STATUS_INTERNAL, "engine refused the batch", intent_);
          counter = &stats_.internal;
        } else if (bad < 0) {
          intent_.infer_stamp_ns(infer_stamp);
          fill_intent_pedestrians(*s, out, intent_);
          counter = &stats_.ok;
        } else {
          intent_.infer_stamp_ns(infer_stamp);
          const FrameError e = frame_error_from(out[bad], bad);
          describe_frame_error(e, text_);
          const bool internal = e.field == FrameField::non_finite_output;
          fill_intent_failure(internal ? msg::STATUS_INTERNAL : msg::STATUS_INVALID_ARGUMENT, text_.c_str(), intent_);
          counter = internal ? &stats_.internal : &stats_.invalid;
        }
        break;
      }
      case Disposition::no_extractor:
        describe_slot_error(*s, text_);
        fill_intent_failure(msg::STATUS_UNAVAILABLE, text_.c_str(), intent_);
        counter = &stats_.unavailable;
        break;
      case Disposition::invalid:
        describe_slot_error(*s, text_);
        fill_intent_failure(msg::STATUS_INVALID_ARGUMENT, text_.c_str(), intent_);
        counter = &stats_.invalid;
        break;
      case Disposition::drain_timeout:
        fill_intent_failure(msg::STATUS_UNAVAILABLE, "service stopping: drain timeout reached", intent_);
        counter = &stats_.unavailable;
        break;
      case Disposition::expired:
        fill_intent_failure(msg::STATUS_EXPIRED, "older than deadline_ms at dequeue", intent_);
        counter = &stats_.expired;
        break;
      case Disposition::shed:
      case Disposition::notice:  // handled above
        fill_intent_failure(msg::STATUS_OVERLOADED, "shed: a newer frame of this vehicle was queued", intent_);
        counter = &stats_.shed;
        break;
    }
    const uint64_t publish_stamp = realtime_ns();
    intent_.publish_stamp_ns(publish_stamp);
    if (sink_.publish(intent_)) {
      counter->fetch_add(1, std::memory_order_relaxed);
      if (counter == &stats_.ok) {
        // Latency quantiles describe answers a planner can use: OK ones only. Queue: taken from
        // the reader (receive_stamp_ns) to the start of this batch.
        stats_.queue_latency.record_us(now > s->receive_stamp_ns ? static_cast<double>(now - s->receive_stamp_ns) / 1e3
                                                                 : 0.0);
        stats_.inference_latency.record_us(infer_us);
        if (publish_stamp >= s->source_stamp_ns) {
          stats_.end_to_end_latency.record_us(static_cast<double>(publish_stamp - s->source_stamp_ns) / 1e3);
        }
      }
    } else {
      stats_.publish_failures.fetch_add(1, std::memory_order_relaxed);
    }
    release(s);
  }
  stats_.frames.fetch_add(static_cast<uint64_t>(n_frames), std::memory_order_relaxed);
  stats_.batches.fetch_add(1, std::memory_order_relaxed);
  stats_.busy_ns.fetch_add(static_cast<uint64_t>(steady_ns() - t_start), std::memory_order_relaxed);
}

}  // namespace curbside::service
