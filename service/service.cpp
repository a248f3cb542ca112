#include "service/service.hpp"

#include <chrono>
#include <cstdio>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

namespace curbside::service {
namespace {

using eprosima::fastrtps::types::ReturnCode_t;

// Key affinity for a vehicle the table has no room for: always the same worker (splitmix
// finaliser, so ids with a common stride still spread).
int worker_of(uint32_t vehicle_id, int n_workers) noexcept {
  uint64_t x = vehicle_id + 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return static_cast<int>(x % static_cast<uint64_t>(n_workers));
}

void fill_quantiles(const LatencySummary& s, msg::LatencyQuantiles& q) {
  q.p50_us(s.p50_us);
  q.p90_us(s.p90_us);
  q.p99_us(s.p99_us);
  q.p999_us(s.p999_us);
  q.max_us(s.max_us);
}

}  // namespace

// Writes each answer on the keyed intent topic and, if enabled, its unkeyed ROS 2 mirror.
class Service::DdsIntentSink : public IntentSink {
 public:
  DdsIntentSink(eprosima::fastdds::dds::DataWriter* intent, eprosima::fastdds::dds::DataWriter* mirror)
      : intent_(intent), mirror_(mirror) {}
  bool publish(msg::IntentFrame& frame) noexcept override {
    bool ok = intent_->write(&frame);
    if (mirror_) {
      // One mirror sample per worker thread, reserved on its first use.
      thread_local curbside_msgs::msg::dds_::IntentFrame_ ros;
      thread_local bool prepared = false;
      if (!prepared) {
        prepare_intent(ros);
        prepared = true;
      }
      mirror_intent(frame, ros);
      ok = mirror_->write(&ros) && ok;
    }
    return ok;
  }

 private:
  eprosima::fastdds::dds::DataWriter* intent_;
  eprosima::fastdds::dds::DataWriter* mirror_;
};

Result<std::unique_ptr<Service>> Service::create(const ServiceConfig& config) {
  CURBSIDE_RETURN_IF_ERROR(validate(config));
  std::unique_ptr<Service> s(new Service(config));
  auto registry = ModelRegistry::create(config.model);
  if (!registry) return registry.status();
  s->registry_ = std::move(*registry);

  dds::ParticipantOptions po;
  po.domain_id = config.domain;
  po.profile_files = {config.profile, config.qos};
  po.participant_profile = config.participant_profile;
  po.name = config.instance_id;
  po.require_loopback = config.require_loopback;
  po.partitions = config.partitions;
  auto participant = dds::Participant::create(po);
  if (!participant) return participant.status();
  s->participant_ = std::move(*participant);

  auto status = dds::Writer<msg::ServiceStatusPubSubType>::create(*s->participant_, config.status_topic, "curbside_status_writer");
  if (!status) return status.status();
  s->status_ = std::move(*status);
  // OWNERSHIP is per writer (each replica of a shard has its own strength), so it is set here on
  // top of the profile; without ownership_strength the profile's SHARED default is kept.
  dds::Writer<msg::IntentFramePubSubType>::QosOverride ownership;
  if (config.ownership_strength >= 0) {
    ownership = [strength = static_cast<uint32_t>(config.ownership_strength)](eprosima::fastdds::dds::DataWriterQos& q) {
      q.ownership().kind = eprosima::fastdds::dds::EXCLUSIVE_OWNERSHIP_QOS;
      q.ownership_strength().value = strength;
    };
  }
  auto intent = dds::Writer<msg::IntentFramePubSubType>::create(*s->participant_, config.intent_topic,
                                                               "curbside_intent_writer", ownership);
  if (!intent) return intent.status();
  s->intent_ = std::move(*intent);
  if (config.ros2_mirror) {
    auto mirror = dds::Writer<curbside_msgs::msg::dds_::IntentFrame_PubSubType>::create(
        *s->participant_, config.ros2_intent_topic, "curbside_intent_ros2_writer");
    if (!mirror) return mirror.status();
    s->mirror_ = std::move(*mirror);
  }
  auto control = dds::Reader<msg::ControlRequestPubSubType>::create(*s->participant_, config.control_topic, "curbside_control_reader");
  if (!control) return control.status();
  s->control_ = std::move(*control);
  s->sink_ = std::make_unique<DdsIntentSink>(s->intent_->get(), s->mirror_ ? s->mirror_->get() : nullptr);

  WorkerOptions wo;
  wo.max_batch = config.max_batch;
  wo.max_delay_us = config.max_delay_us;
  wo.queue_capacity = config.queue_capacity;
  wo.deadline_ms = config.deadline_ms;
  for (int i = 0; i < config.workers; ++i) {
    wo.index = i;
    s->workers_.push_back(std::make_unique<Worker>(wo, *s->registry_, *s->sink_));
    s->vehicles_per_worker_.push_back(0);
  }
  s->vehicles_ = VehicleTable(config.max_vehicles);
  s->last_busy_ns_.assign(static_cast<size_t>(config.workers), 0);
  s->last_heartbeat_.assign(static_cast<size_t>(config.workers), 0);
  s->status_sample_.workers().reserve(msg::MAX_WORKERS);
  s->status_sample_.instance_id() = config.instance_id.c_str();

  if (!config.metrics_listen.empty()) {
    auto metrics = MetricsEndpoint::start(config.metrics_listen, config.require_loopback);
    if (!metrics) return metrics.status();
    s->metrics_ = std::move(*metrics);
    std::fprintf(stderr, "curbsided: metrics on http://%s:%d/metrics and /healthz\n", s->metrics_->host().c_str(),
                 s->metrics_->port());
  }

  // The features reader is created last: no sample can arrive before the workers exist.
  auto features = dds::Reader<msg::FeatureFramePubSubType>::create(*s->participant_, config.features_topic, config.features_reader_profile);
  if (!features) return features.status();
  s->features_ = std::move(*features);

  const auto g = s->registry_->current();
  const size_t slot_bytes = sizeof(FrameSlot) * static_cast<size_t>(config.queue_capacity) * static_cast<size_t>(config.workers);
  std::fprintf(stderr,
               "curbsided: instance %s, model %s (sha256 %.12s..., %zu weight bytes), %d workers, max_batch %d, "
               "queue %d frames/worker (%zu KiB of frame slots), domain %d, intent ownership %s\n",
               config.instance_id.c_str(), g->name.c_str(), g->weights_sha256.c_str(), g->model->weight_bytes(),
               config.workers, config.max_batch, config.queue_capacity, slot_bytes / 1024, config.domain,
               config.ownership_strength < 0 ? "SHARED" : ("EXCLUSIVE strength " + std::to_string(config.ownership_strength)).c_str());
  return s;
}

Service::Service(const ServiceConfig& config) : config_(config) {}

Service::~Service() { shutdown(); }

void Service::start() {
  state_.store(msg::STATE_STARTING);
  publish_status(msg::STATE_STARTING);
  for (auto& w : workers_) w->start();
  receive_thread_ = std::thread([this] { receive_loop(); });
  state_.store(msg::STATE_READY);
  publish_status(msg::STATE_READY);
  status_thread_ = std::thread([this] { status_loop(); });
}

void Service::receive_loop() {
  msg::FeatureFrame sample;
  sample.pedestrians().reserve(msg::MAX_PEDESTRIANS);
  eprosima::fastdds::dds::SampleInfo info;
  auto* reader = features_->get();
  while (intake_open_.load(std::memory_order_acquire)) {
    if (!features_->wait_for_data(std::chrono::milliseconds(50))) continue;
    while (intake_open_.load(std::memory_order_acquire) && reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) intake(sample);
    }
  }
}

void Service::intake(const msg::FeatureFrame& frame) {
  VehicleState* v = vehicles_.find_or_insert(frame.vehicle_id());
  Worker& w = *workers_[static_cast<size_t>(assign_worker(v, frame.vehicle_id()))];
  FrameSlot* slot = w.acquire();
  while (!slot) {
    // Every slot of this worker is queued: back off. Meanwhile the reader's KEEP_LAST history
    // replaces the oldest frames of each vehicle (counted as `skipped` from the sequence gaps).
    std::this_thread::sleep_for(std::chrono::microseconds(50));
    slot = w.acquire();
  }
  // The model may have been swapped: validate against the newest one.
  thread_local std::shared_ptr<const ModelGeneration> model;
  registry_->refresh(model);
  translate_frame(frame, *model, realtime_ns(), *slot);
  if (v) {
    if (v->seen && frame.frame_seq() > v->last_seq + 1) skipped_.fetch_add(frame.frame_seq() - v->last_seq - 1, std::memory_order_relaxed);
    if (!v->seen || frame.frame_seq() > v->last_seq) v->last_seq = frame.frame_seq();
    v->seen = true;
    if (frame.frame_seq() > v->newest_seq.load(std::memory_order_relaxed)) v->newest_seq.store(frame.frame_seq(), std::memory_order_relaxed);
  }
  slot->vehicle = v;
  received_.fetch_add(1, std::memory_order_relaxed);
  w.submit(slot);
}

int Service::assign_worker(VehicleState* v, uint32_t vehicle_id) noexcept {
  const int n = static_cast<int>(workers_.size());
  if (!v) return worker_of(vehicle_id, n);
  if (v->worker < 0) {
    // Key affinity: a vehicle stays on the worker it first lands on, so its answers keep their
    // order. New vehicles go to the worker with the fewest, so V vehicles split V/n exactly
    // (a hash put 6 of vehicles 0..9 on one of 2 workers, which then saturated first).
    int best = 0;
    for (int i = 1; i < n; ++i) {
      if (vehicles_per_worker_[static_cast<size_t>(i)] < vehicles_per_worker_[static_cast<size_t>(best)]) best = i;
    }
    v->worker = best;
    ++vehicles_per_worker_[static_cast<size_t>(best)];
  }
  return v->worker;
}

bool Service::workers_alive() {
  // A worker loops at least every 20 ms even when idle; one whose heartbeat did not move since
  // the previous check (>= 250 ms ago) is stuck.
  bool alive = true;
  for (size_t i = 0; i < workers_.size(); ++i) {
    const uint64_t hb = workers_[i]->stats().heartbeat.load(std::memory_order_relaxed);
    if (hb == last_heartbeat_[i]) alive = false;
    last_heartbeat_[i] = hb;
  }
  return alive;
}

void Service::status_loop() {
  const auto period = std::chrono::milliseconds(config_.status_period_ms);
  auto next_status = std::chrono::steady_clock::now() + period;
  auto next_liveliness = std::chrono::steady_clock::now();
  while (status_running_.load(std::memory_order_acquire)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_liveliness) {
      // MANUAL_BY_TOPIC liveliness: asserted only while every worker makes progress, so a
      // planner's reader sees the service as not alive when it is hung, not only when it died.
      if (workers_alive()) intent_->get()->assert_liveliness();
      next_liveliness = now + std::chrono::milliseconds(250);
    }
    if (now >= next_status) {
      publish_status(static_cast<msg::ServiceState>(state_.load()));
      next_status = now + period;
    }
  }
}

void Service::publish_status(msg::ServiceState state) {
  std::lock_guard<std::mutex> lock(status_mutex_);
  msg::ServiceStatus& s = status_sample_;
  const auto g = registry_->current();
  const int64_t now = steady_ns();
  const double period_ns = last_status_ns_ > 0 ? static_cast<double>(now - last_status_ns_) : 0.0;
  uint64_t ok = 0, invalid = 0, expired = 0, shed = 0, unavailable = 0, queued = 0;
  LatencyHistogram::Counts qc{}, ic{}, ec{};
  double qmax = 0, imax = 0, emax = 0;
  s.workers().resize(workers_.size());
  for (size_t i = 0; i < workers_.size(); ++i) {
    const WorkerStats& w = workers_[i]->stats();
    ok += w.ok;
    invalid += w.invalid;
    expired += w.expired;
    shed += w.shed;
    unavailable += w.unavailable;
    queued += static_cast<uint64_t>(std::max(0, workers_[i]->queued()));
    qmax = std::max(qmax, w.queue_latency.add_to(qc));
    imax = std::max(imax, w.inference_latency.add_to(ic));
    emax = std::max(emax, w.end_to_end_latency.add_to(ec));
    const uint64_t busy = w.busy_ns.load();
    auto& ws = s.workers()[i];
    ws.utilisation(period_ns > 0 ? static_cast<float>(std::min(1.0, static_cast<double>(busy - last_busy_ns_[i]) / period_ns)) : 0.0f);
    ws.frames(w.frames.load());
    ws.batches(w.batches.load());
    last_busy_ns_[i] = busy;
  }
  last_status_ns_ = now;
  const uint64_t prev_shed = s.shed(), prev_expired = s.expired(), prev_skipped = s.skipped();
  s.state(state);
  s.stamp_ns(realtime_ns());
  s.model().name() = g->name.c_str();
  s.model().weights_sha256() = g->weights_sha256.c_str();
  s.schema_hash(g->schema_hash);
  s.received(received_.load());
  s.answered(ok + invalid + expired + shed + unavailable);
  s.invalid(invalid);
  s.expired(expired);
  s.shed(shed);
  s.skipped(skipped_.load());
  s.reloads(reloads_.load());
  s.reload_failures(reload_failures_.load());
  s.queue_depth(static_cast<uint32_t>(queued));
  s.features_publishers(features_ ? static_cast<uint32_t>(std::max(0, features_->matched())) : 0u);
  fill_quantiles(summarize(qc, qmax), s.queue_latency());
  fill_quantiles(summarize(ic, imax), s.inference_latency());
  fill_quantiles(summarize(ec, emax), s.end_to_end_latency());
  // READY turns DEGRADED while frames are being shed, skipped or expire.
  if (state == msg::STATE_READY && (s.shed() > prev_shed || s.expired() > prev_expired || s.skipped() > prev_skipped)) {
    s.state(msg::STATE_DEGRADED);
  }
  s.message() = last_event_.substr(0, msg::MAX_MESSAGE_CHARS).c_str();
  if (!status_->get()->write(&s)) std::fprintf(stderr, "curbsided: status write refused\n");
  if (metrics_) metrics_->update(s);
}

Status Service::request_reload(const std::string& dir) {
  const std::string target = dir.empty() ? config_.model : dir;
  Status st = registry_->reload(target);
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    if (st.ok()) {
      reloads_.fetch_add(1);
      const auto g = registry_->current();
      last_event_ = "reloaded " + g->name + " from " + target;
    } else {
      reload_failures_.fetch_add(1);
      last_event_ = "reload rejected, previous model kept: " + st.message();
    }
    std::fprintf(stderr, "curbsided: %s\n", last_event_.c_str());
  }
  publish_status(static_cast<msg::ServiceState>(state_.load()));
  return st;
}

void Service::poll_control() {
  if (!control_) return;
  msg::ControlRequest req;
  eprosima::fastdds::dds::SampleInfo info;
  while (control_->get()->take_next_sample(&req, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    const std::string target = req.instance_id().to_string();
    if (!target.empty() && target != config_.instance_id) continue;
    if (req.command() == msg::CONTROL_RELOAD) (void)request_reload(req.model_path().to_string());
  }
}

void Service::shutdown() {
  if (state_.load() == msg::STATE_STOPPED || workers_.empty()) return;
  state_.store(msg::STATE_DRAINING);
  publish_status(msg::STATE_DRAINING);
  intake_open_.store(false, std::memory_order_release);
  if (receive_thread_.joinable()) receive_thread_.join();
  const auto drain_until = std::chrono::steady_clock::now() + std::chrono::milliseconds(config_.drain_timeout_ms);
  for (auto& w : workers_) w->stop(drain_until);
  for (auto& w : workers_) w->join();
  status_running_.store(false, std::memory_order_release);
  if (status_thread_.joinable()) status_thread_.join();
  state_.store(msg::STATE_STOPPED);
  publish_status(msg::STATE_STOPPED);
  (void)intent_->wait_for_acknowledgments(std::chrono::milliseconds(1000));
  if (mirror_) (void)mirror_->wait_for_acknowledgments(std::chrono::milliseconds(200));
  (void)status_->wait_for_acknowledgments(std::chrono::milliseconds(1000));
}

}  // namespace curbside::service
