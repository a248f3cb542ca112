#include "curbside/service/service.hpp"

#include <chrono>
#include <cstdio>
#include <random>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "curbside/base/cpu_affinity.hpp"
#include "curbside/base/thread_name.hpp"
#include "curbside/dds/instance_round_robin.hpp"
#include "curbside/service/intake_checks.hpp"

namespace curbside::service {
namespace {

using eprosima::fastrtps::types::ReturnCode_t;

constexpr int64_t kHousekeepingPeriodNs = 100'000'000;
constexpr int64_t kRefusalLogPeriodNs = 1'000'000'000;  // at most one refusal line a second

const char* refusal_name(VehicleRefusal r) noexcept {
  switch (r) {
    case VehicleRefusal::none:
      return "none";
    case VehicleRefusal::table_full:
      return "max_vehicles reached";
    case VehicleRefusal::writer_quota:
      return "its writer holds max_vehicles_per_writer vehicles";
    case VehicleRefusal::writers_full:
      return "too many writers hold vehicles";
  }
  return "?";
}

// "dropped 12 undecodable features samples (340 in all); the latest: <why>", then `logged` = total.
void log_undecodable(const char* topic, uint64_t total, uint64_t& logged, const dds::CdrVerdict& latest) {
  char why[160];
  dds::describe_cdr_verdict(latest, why, sizeof why);
  std::fprintf(stderr, "curbsided: dropped %llu undecodable %s samples (%llu in all); the latest: %s\n",
               static_cast<unsigned long long>(total - logged), topic, static_cast<unsigned long long>(total), why);
  logged = total;
}

WriterKey writer_key(const eprosima::fastrtps::rtps::InstanceHandle_t& h) noexcept {
  WriterKey k;
  for (int i = 0; i < 16; ++i) k.bytes[i] = h.value[i];
  return k;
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
  // The receive thread swaps in a new intent writer (writer rotation); a worker reads the
  // pointer once per answer.
  void set_intent(eprosima::fastdds::dds::DataWriter* w) noexcept { intent_.store(w); }
  bool publish(msg::IntentFrame& frame) noexcept override {
    bool ok = intent_.load()->write(&frame);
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
  std::atomic<eprosima::fastdds::dds::DataWriter*> intent_;
  eprosima::fastdds::dds::DataWriter* mirror_;
};

// Hears the features reader's unmatch notices on a Fast DDS thread and keeps the departed
// writers for the receive thread, which evicts their vehicles. Never blocks for longer than a
// copy of 16 bytes; past its capacity it drops notices (those vehicles then go by idle time).
class Service::FeaturesListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    if (status.current_count_change >= 0) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (n_ < kCapacity) departed_[n_++] = writer_key(status.last_publication_handle);
  }
  // Receive thread: calls f(key) for each writer that left since the last call.
  template <typename F>
  void drain(F f) {
    WriterKey keys[kCapacity];
    int n = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      n = n_;
      for (int i = 0; i < n; ++i) keys[i] = departed_[i];
      n_ = 0;
    }
    for (int i = 0; i < n; ++i) f(keys[i]);
  }

 private:
  static constexpr int kCapacity = 64;
  std::mutex mutex_;
  WriterKey departed_[kCapacity];
  int n_ = 0;
};

Result<std::unique_ptr<Service>> Service::create(const ServiceConfig& config) {
  CURBSIDE_RETURN_IF_ERROR(validate(config));
  std::unique_ptr<Service> s(new Service(config));
  auto registry = ModelRegistry::create(config.model, config.perception_model);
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

  auto status = dds::Writer<msg::ServiceStatusPubSubType>::create(*s->participant_, config.status_topic,
                                                                  "curbside_status_writer");
  if (!status) return status.status();
  s->status_ = std::move(*status);
  auto intent = s->create_intent_writer();
  if (!intent) return intent.status();
  s->intent_ = std::move(*intent);
  if (config.ros2_mirror) {
    auto mirror = dds::Writer<curbside_msgs::msg::dds_::IntentFrame_PubSubType>::create(
        *s->participant_, config.ros2_intent_topic, "curbside_intent_ros2_writer");
    if (!mirror) return mirror.status();
    s->mirror_ = std::move(*mirror);
  }
  auto control_type = std::make_unique<dds::GuardedControlRequestType>();
  s->control_type_ = control_type.get();
  auto control = dds::Reader<dds::GuardedControlRequestType>::create(
      *s->participant_, config.control_topic, "curbside_control_reader", {}, std::move(control_type));
  if (!control) return control.status();
  s->control_ = std::move(*control);
  s->sink_ = std::make_unique<DdsIntentSink>(s->intent_->get(), s->mirror_ ? s->mirror_->get() : nullptr);

  WorkerOptions wo;
  wo.max_batch = config.max_batch;
  wo.queue_capacity = config.queue_capacity;
  wo.shed_capacity = config.queue_capacity * kShedNoticesPerSlot;
  wo.deadline_ms = config.deadline_ms;
  wo.max_observed_vehicles = config.max_observed_vehicles;
  wo.observed_vehicles = &s->observed_vehicles_;
  // One CPU per worker, in the order of the process's affinity mask (taskset / a cpuset choose
  // which): base/cpu_affinity.hpp says why. A lone worker, or a mask of one CPU, has no other
  // worker to keep apart from, and stays where the scheduler puts it.
  const std::vector<int> cpus = config.pin_workers && config.workers >= 2 ? allowed_cpus() : std::vector<int>{};
  const bool pin = cpus.size() >= 2;
  std::string pinned = pin                  ? "on CPUs "
                       : config.pin_workers ? "not pinned (one worker or one CPU)"
                                            : "not pinned (pin_workers off)";
  s->help_board_ = std::make_unique<HelpBoard>(config.workers);
  wo.help_board = s->help_board_.get();
  for (int i = 0; i < config.workers; ++i) {
    wo.index = i;
    wo.cpu = pin ? cpus[static_cast<size_t>(i) % cpus.size()] : -1;
    if (pin) pinned += (i ? "," : "") + std::to_string(wo.cpu);
    s->workers_.push_back(std::make_unique<Worker>(wo, *s->registry_, *s->sink_));
  }
  s->heartbeat_at_swap_.assign(static_cast<size_t>(config.workers), 0);
  DispatcherOptions dispatch;
  dispatch.table = VehicleTableOptions{
      config.max_vehicles,
      config.max_vehicles_per_writer > 0 ? config.max_vehicles_per_writer : std::max(1, config.max_vehicles / 2),
      config.max_vehicles};
  dispatch.max_seq_jump = static_cast<uint64_t>(config.max_seq_jump);
  dispatch.max_stamp_age_ms = static_cast<uint64_t>(config.max_stamp_age_ms);
  dispatch.max_stamp_skew_ms = static_cast<uint64_t>(config.max_stamp_skew_ms);
  dispatch.max_slots_per_writer = std::max(1, config.queue_capacity / 2);
  std::vector<Worker*> pool;
  for (auto& w : s->workers_) pool.push_back(w.get());
  s->dispatcher_ = std::make_unique<Dispatcher>(dispatch, std::move(pool));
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

  // The features reader is created last: no sample can arrive before the workers exist. Its
  // instances (dds/instance_slots.hpp) are max_vehicles slots, one per live vehicle, plus the
  // rest of its profile's max_instances as newcomer buckets, hashed with a seed of this
  // process's own so no peer can aim its ids at one bucket.
  eprosima::fastdds::dds::DataReaderQos features_qos;
  if (s->participant_->subscriber()->get_datareader_qos_from_profile(config.features_reader_profile, features_qos) !=
      ReturnCode_t::RETCODE_OK) {
    return invalid_argument("features_reader_profile: no DataReader QoS profile '" + config.features_reader_profile +
                            "'");
  }
  const int32_t instances = features_qos.resource_limits().max_instances;
  const int32_t buckets = instances - config.max_vehicles;
  if (buckets < 1 || instances > (1 << 21)) {
    return invalid_argument("features_reader_profile '" + config.features_reader_profile + "': max_instances " +
                            std::to_string(instances) + " must exceed max_vehicles (" +
                            std::to_string(config.max_vehicles) +
                            "): one instance per vehicle, the rest shared by vehicles not yet admitted");
  }
  std::random_device entropy;
  auto features_type = std::make_unique<dds::GuardedFeatureFrameType>(
      static_cast<uint32_t>(config.max_vehicles), static_cast<uint32_t>(buckets),
      static_cast<int64_t>(config.vehicle_idle_ms) * 1000000, (uint64_t{entropy()} << 32) | entropy());
  s->features_type_ = features_type.get();
  auto features = dds::Reader<dds::GuardedFeatureFrameType>::create(
      *s->participant_, config.features_topic, config.features_reader_profile, {}, std::move(features_type));
  if (!features) return features.status();
  s->features_ = std::move(*features);
  s->features_listener_ = std::make_unique<FeaturesListener>();
  s->features_->get()->set_listener(s->features_listener_.get(),
                                    eprosima::fastdds::dds::StatusMask::subscription_matched());
  // Observations: the same profile (its payloads are preallocated at the ObservationFrame's own
  // largest size), the same vehicle slots, a seed of their own.
  auto observations_type = std::make_unique<dds::GuardedObservationFrameType>(
      static_cast<uint32_t>(config.max_vehicles), static_cast<uint32_t>(buckets),
      static_cast<int64_t>(config.vehicle_idle_ms) * 1000000, (uint64_t{entropy()} << 32) | entropy());
  s->observations_type_ = observations_type.get();
  auto observations = dds::Reader<dds::GuardedObservationFrameType>::create(
      *s->participant_, config.observations_topic, config.features_reader_profile, {}, std::move(observations_type));
  if (!observations) return observations.status();
  s->observations_ = std::move(*observations);
  s->observations_->get()->set_listener(s->features_listener_.get(),
                                        eprosima::fastdds::dds::StatusMask::subscription_matched());
  s->features_->wake_also_for(*s->observations_);

  const auto g = s->registry_->current();
  const size_t slot_bytes =
      sizeof(FrameSlot) * static_cast<size_t>(config.queue_capacity) * static_cast<size_t>(config.workers);
  std::fprintf(
      stderr,
      "curbsided: instance %s, model %s (sha256 %.12s..., %zu weight bytes), %d workers, max_batch %d, "
      "queue %d frames/worker (%zu KiB of frame slots), workers %s, domain %d, intent ownership "
      "%s\n",
      config.instance_id.c_str(), g->name.c_str(), g->weights_sha256.c_str(), g->model->weight_bytes(), config.workers,
      config.max_batch, config.queue_capacity, slot_bytes / 1024, pinned.c_str(), config.domain,
      config.ownership_strength < 0 ? "SHARED"
                                    : ("EXCLUSIVE strength " + std::to_string(config.ownership_strength)).c_str());
  if (g->perception) {
    std::fprintf(stderr,
                 "curbsided: observation frames without descriptions or driving decisions: model %s (sha256 "
                 "%.12s...)\n",
                 g->perception->name.c_str(), g->perception->weights_sha256.c_str());
  }
  return s;
}

Service::Service(const ServiceConfig& config) : config_(config) {}

Result<std::unique_ptr<Service::IntentWriter>> Service::create_intent_writer() {
  // OWNERSHIP is per writer (each replica of a shard has its own strength), so it is set here on
  // top of the profile; without ownership_strength the profile's SHARED default is kept.
  IntentWriter::QosOverride ownership;
  if (config_.ownership_strength >= 0) {
    ownership = [strength =
                     static_cast<uint32_t>(config_.ownership_strength)](eprosima::fastdds::dds::DataWriterQos& q) {
      q.ownership().kind = eprosima::fastdds::dds::EXCLUSIVE_OWNERSHIP_QOS;
      q.ownership_strength().value = strength;
    };
  }
  auto w = IntentWriter::create(*participant_, config_.intent_topic, "curbside_intent_writer", ownership);
  if (!w) return w.status();
  // Instances: Fast DDS 2.9 never frees a writer's instance unless it is unregistered, and an
  // unregister (an empty-payload DATA) wedges every Fast DDS 2.9 reader that receives it across
  // processes (fixed upstream in eProsima/Fast-DDS#6217, not in Debian's 2.9.1). So the writer
  // is replaced by a fresh one before its max_instances run out (rotate_intent_writer); readers
  // see the old writer leave and free its instances themselves.
  const int32_t instances = (*w)->get()->get_qos().resource_limits().max_instances;
  if (instances < 2 * config_.max_vehicles) {
    return invalid_argument("curbside_intent_writer: max_instances " + std::to_string(instances) +
                            " must be at least 2 x max_vehicles (" + std::to_string(2 * config_.max_vehicles) + ")");
  }
  intent_capacity_ = instances;
  return w;
}

Service::~Service() {
  shutdown();
  if (features_) features_->get()->set_listener(nullptr);
  if (observations_) {
    observations_->get()->set_listener(nullptr);
    if (features_) features_->stop_waking_for(*observations_);
  }
}

void Service::start() {
  state_.store(msg::STATE_STARTING);
  publish_status(msg::STATE_STARTING);
  for (auto& w : workers_) w->start();
  receive_thread_ = std::thread([this] {
    (void)name_this_thread("curbside-recv");
    receive_loop();
  });
  state_.store(msg::STATE_READY);
  publish_status(msg::STATE_READY);
  status_thread_ = std::thread([this] {
    (void)name_this_thread("curbside-status");
    status_loop();
  });
}

void Service::receive_loop() {
  // Vehicles in turn (dds/instance_round_robin.hpp): take_next_sample() would serve the vehicles
  // of low instances first and let the others' histories overflow while the thread is behind.
  dds::InstanceRoundRobin<msg::FeatureFramePubSubType> frames(features_->get());
  frames.sample().pedestrians().reserve(msg::MAX_PEDESTRIANS);
  dds::InstanceRoundRobin<msg::ObservationFramePubSubType> observations(observations_->get());
  observations.sample().decisions().reserve(msg::MAX_DECISION_VOTES);
  observations.sample().road_users().reserve(msg::MAX_ROAD_USERS);
  observations.sample().descriptions().reserve(msg::MAX_DESCRIPTIONS);
  int64_t next_housekeeping = steady_ns() + kHousekeepingPeriodNs;
  bool more = false;  // samples left behind for housekeeping: take them without waiting
  while (intake_open_.load(std::memory_order_acquire)) {
    // data_available fires on arrival only: after a break below, the samples left in the
    // history raise nothing, so the next round takes before it waits.
    // Both topics wake the one wait (the features reader's WaitSet holds both conditions).
    if (more || features_->wait_for_data(std::chrono::milliseconds(50))) {
      // One sample of each topic in turn, so neither starves the other.
      bool got = true;
      while (got && intake_open_.load(std::memory_order_acquire)) {
        got = false;
        if (frames.take()) {
          got = true;
          // Invalid-data samples are instance state changes (a writer left): nothing to answer.
          if (frames.info().valid_data) intake(frames.sample(), frames.info());
        }
        if (observations.take()) {
          got = true;
          if (observations.info().valid_data) intake(observations.sample(), observations.info());
        }
        if (got && steady_ns() >= next_housekeeping) break;  // a flood must not starve housekeeping
      }
      // The burst taken: each worker starts on all of its frames at once.
      dispatcher_->wake_workers();
      more = got;
    }
    const int64_t now = steady_ns();
    if (now >= next_housekeeping) {
      housekeeping(now);
      next_housekeeping = now + kHousekeepingPeriodNs;
    }
  }
}

bool Service::admit(uint32_t vehicle_id, uint64_t frame_seq, uint64_t source_stamp_ns,
                    const eprosima::fastdds::dds::SampleInfo& info, dds::InstanceSlots& slots, Dispatcher::Ticket& t) {
  const int64_t now = steady_ns();
  t = dispatcher_->admit(vehicle_id, writer_key(info.publication_handle), now);
  // The reader's instances follow the admission, so ids the service refuses cannot hold every
  // slot and keep an admitted vehicle's frames in a shared bucket (dds/instance_slots.hpp).
  if (!t.vehicle) {
    slots.release(vehicle_id);
    return false;  // refused: not answered
  }
  slots.claim(vehicle_id, now);
  if (t.is_new) ++intent_instances_;  // an upper bound: the writer registers it with its first answer
  if (t.slot) return true;
  // Back-pressure: the worker has no free slot. Shed now (its worker answers OVERLOADED through
  // the reserved notice pool) instead of waiting, so the next vehicle's frame is not held up.
  (void)dispatcher_->shed(t, frame_seq, source_stamp_ns, realtime_ns());
  return false;
}

void Service::intake(const msg::FeatureFrame& frame, const eprosima::fastdds::dds::SampleInfo& info) {
  Dispatcher::Ticket t;
  if (!admit(frame.vehicle_id(), frame.frame_seq(), frame.source_stamp_ns(), info, features_type_->instance_slots(),
             t)) {
    return;
  }
  // The model may have been swapped: validate against the newest one.
  thread_local std::shared_ptr<const ModelGeneration> model;
  registry_->refresh(model);
  translate_frame(frame, *model, realtime_ns(), *t.slot);
  const dds::CdrVerdict& refusal = features_type_->last_refusal();
  if (refusal.problem != dds::CdrProblem::none) set_decode_error(refusal, *t.slot);
  dispatcher_->submit(t, frame.frame_seq(), frame.source_stamp_ns());
}

void Service::intake(const msg::ObservationFrame& frame, const eprosima::fastdds::dds::SampleInfo& info) {
  Dispatcher::Ticket t;
  if (!admit(frame.vehicle_id(), frame.frame_seq(), frame.source_stamp_ns(), info, observations_type_->instance_slots(),
             t)) {
    return;
  }
  thread_local std::shared_ptr<const ModelGeneration> model;
  registry_->refresh(model);
  translate_observation_frame(frame, *model, realtime_ns(), *t.slot);
  const dds::CdrVerdict& refusal = observations_type_->last_refusal();
  if (refusal.problem != dds::CdrProblem::none) set_decode_error(refusal, *t.slot);
  dispatcher_->submit(t, frame.frame_seq(), frame.source_stamp_ns());
}

void Service::housekeeping(int64_t now_ns) {
  features_listener_->drain([&](const WriterKey& k) { dispatcher_->writer_left(k); });
  rotate_intent_writer(now_ns);
  const int64_t idle_ns = static_cast<int64_t>(config_.vehicle_idle_ms) * 1000000;
  (void)dispatcher_->evict(now_ns, idle_ns, [&](const VehicleState& v) {
    if (v.observed) observed_vehicles_.fetch_sub(1, std::memory_order_relaxed);
  });
  // What peers sent that the service would not take, at most once a second, naming the field.
  if (now_ns - last_refusal_log_ns_ < kRefusalLogPeriodNs) return;
  const uint64_t undecodable = features_type_->undecodable();
  const uint64_t refused = dispatcher_->stats().refused_vehicles.load(std::memory_order_relaxed);
  const uint64_t dropped = dispatcher_->stats().dropped.load(std::memory_order_relaxed);
  if (undecodable != logged_undecodable_) {
    log_undecodable("features", undecodable, logged_undecodable_, features_type_->last_undecodable());
  }
  const uint64_t observations_undecodable = observations_type_->undecodable();
  if (observations_undecodable != logged_observations_undecodable_) {
    log_undecodable("observations", observations_undecodable, logged_observations_undecodable_,
                    observations_type_->last_undecodable());
  }
  if (refused != logged_refused_) {
    std::fprintf(stderr,
                 "curbsided: refused %llu frames of unadmitted vehicles (%llu in all); the latest: vehicle %u, %s\n",
                 static_cast<unsigned long long>(refused - logged_refused_), static_cast<unsigned long long>(refused),
                 dispatcher_->last_refused_vehicle(), refusal_name(dispatcher_->last_refusal()));
    logged_refused_ = refused;
  }
  if (dropped != logged_dropped_) {
    std::fprintf(stderr,
                 "curbsided: dropped %llu frames unanswered (%llu in all): their worker had no free frame slot and "
                 "no shed notice left (counted as skipped at the vehicle's next frame)\n",
                 static_cast<unsigned long long>(dropped - logged_dropped_), static_cast<unsigned long long>(dropped));
    logged_dropped_ = dropped;
  }
  last_refusal_log_ns_ = now_ns;
}

void Service::rotate_intent_writer(int64_t now_ns) {
  const int threshold = intent_capacity_ - config_.max_vehicles;
  if (retiring_intent_) {
    // Delete the old writer once every worker has started a new loop since the swap: none can
    // still be inside a write() on it.
    for (size_t i = 0; i < workers_.size(); ++i) {
      if (workers_[i]->stats().heartbeat.load(std::memory_order_acquire) <= heartbeat_at_swap_[i]) return;
    }
    std::lock_guard<std::mutex> lock(intent_mutex_);
    retiring_intent_.reset();
    return;
  }
  if (next_intent_) {
    // Swap when the new writer has matched every reader the old one has (nothing written to it
    // is lost to a reader still discovering it), or after 2 s whatever it has matched.
    if (next_intent_->matched() < intent_->matched() && now_ns - next_intent_since_ns_ < 2'000'000'000) return;
    for (size_t i = 0; i < workers_.size(); ++i) {
      heartbeat_at_swap_[i] = workers_[i]->stats().heartbeat.load(std::memory_order_acquire);
    }
    sink_->set_intent(next_intent_->get());
    {
      std::lock_guard<std::mutex> lock(intent_mutex_);
      retiring_intent_ = std::move(intent_);
      intent_ = std::move(next_intent_);
    }
    intent_instances_ = dispatcher_->vehicles();  // the active vehicles re-register on the new writer
    intent_rotations_.fetch_add(1, std::memory_order_relaxed);
    std::fprintf(stderr,
                 "curbsided: intent writer replaced (its instances were running out); %d vehicles carried over\n",
                 dispatcher_->vehicles());
    return;
  }
  if (intent_instances_ < threshold) return;
  auto w = create_intent_writer();
  if (!w) {
    std::fprintf(stderr, "curbsided: could not create a new intent writer: %s\n", w.status().message().c_str());
    intent_instances_ = 0;  // try again after as many new vehicles
    return;
  }
  next_intent_ = std::move(*w);
  next_intent_since_ns_ = now_ns;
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
      if (workers_alive()) {
        std::lock_guard<std::mutex> lock(intent_mutex_);  // the receive thread may be replacing it
        intent_->get()->assert_liveliness();
        if (retiring_intent_) retiring_intent_->get()->assert_liveliness();
      }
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
  uint64_t ok = 0, invalid = 0, expired = 0, shed = 0, unavailable = 0, internal = 0, queued = 0, publish_failures = 0;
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
    internal += w.internal;
    publish_failures += w.publish_failures;
    queued += static_cast<uint64_t>(std::max(0, workers_[i]->queued()));
    qmax = std::max(qmax, w.queue_latency.add_to(qc));
    imax = std::max(imax, w.inference_latency.add_to(ic));
    emax = std::max(emax, w.end_to_end_latency.add_to(ec));
    const uint64_t busy = w.busy_ns.load();
    auto& ws = s.workers()[i];
    ws.utilisation(period_ns > 0
                       ? static_cast<float>(std::min(1.0, static_cast<double>(busy - last_busy_ns_[i]) / period_ns))
                       : 0.0f);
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
  const DispatcherStats& d = dispatcher_->stats();
  s.received(d.received.load());
  s.answered(ok + invalid + expired + shed + unavailable + internal);
  s.invalid(invalid);
  s.expired(expired);
  s.shed(shed);
  s.skipped(d.skipped.load());
  s.undecodable((features_type_ ? features_type_->undecodable() : 0) +
                (observations_type_ ? observations_type_->undecodable() : 0) +
                (control_type_ ? control_type_->undecodable() : 0));
  s.refused_vehicles(d.refused_vehicles.load());
  s.evicted_vehicles(d.evicted_vehicles.load());
  s.publish_failures(publish_failures);
  if (features_) {
    eprosima::fastdds::dds::SampleLostStatus lost;
    eprosima::fastdds::dds::SampleRejectedStatus rejected;
    features_->get()->get_sample_lost_status(lost);
    features_->get()->get_sample_rejected_status(rejected);
    uint64_t dropped = static_cast<uint64_t>(lost.total_count) + static_cast<uint64_t>(rejected.total_count);
    if (observations_) {
      observations_->get()->get_sample_lost_status(lost);
      observations_->get()->get_sample_rejected_status(rejected);
      dropped += static_cast<uint64_t>(lost.total_count) + static_cast<uint64_t>(rejected.total_count);
    }
    s.middleware_dropped(dropped);
  }
  s.active_vehicles(static_cast<uint32_t>(std::max(0, d.active_vehicles.load())));
  s.intent_writer_rotations(static_cast<uint32_t>(intent_rotations_.load()));
  s.reloads(reloads_.load());
  s.reload_failures(reload_failures_.load());
  s.internal(internal);
  s.queue_depth(static_cast<uint32_t>(queued));
  s.features_publishers(features_ ? static_cast<uint32_t>(std::max(0, features_->matched())) : 0u);
  s.observations_publishers(observations_ ? static_cast<uint32_t>(std::max(0, observations_->matched())) : 0u);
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
    if (req.command() == msg::CONTROL_RELOAD) {
      (void)request_reload(req.model_path().to_string());
    } else {
      std::fprintf(stderr, "curbsided: control request ignored: command %d is not a ControlCommand\n",
                   static_cast<int>(req.command()));
    }
  }
  // Refused requests (the type support drops them), at most one line a second.
  const uint64_t undecodable = control_type_->undecodable();
  const auto now = std::chrono::steady_clock::now();
  if (undecodable != logged_control_undecodable_ && now - last_control_log_ >= std::chrono::seconds(1)) {
    log_undecodable("control", undecodable, logged_control_undecodable_, control_type_->last_undecodable());
    last_control_log_ = now;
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
  for (auto& w : workers_) {
    const WorkerStats& st = w->stats();
    std::fprintf(
        stderr,
        "curbsided: worker %d answered %llu frames in %llu batches; engine rows run by a peer %llu, for a "
        "peer %llu\n",
        w->index(), static_cast<unsigned long long>(st.answered()), static_cast<unsigned long long>(st.batches.load()),
        static_cast<unsigned long long>(st.rows_shared.load()), static_cast<unsigned long long>(st.rows_helped.load()));
  }
  status_running_.store(false, std::memory_order_release);
  if (status_thread_.joinable()) status_thread_.join();
  state_.store(msg::STATE_STOPPED);
  publish_status(msg::STATE_STOPPED);
  (void)intent_->wait_for_acknowledgments(std::chrono::milliseconds(1000));
  if (mirror_) (void)mirror_->wait_for_acknowledgments(std::chrono::milliseconds(200));
  (void)status_->wait_for_acknowledgments(std::chrono::milliseconds(1000));
}

}  // namespace curbside::service
