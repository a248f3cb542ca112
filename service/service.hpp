// Service: curbsided's DDS shell around the worker pool. It owns the participant, the features
// reader, the intent / ROS 2 mirror / status writers and the control reader (QoS from named XML
// profiles), one receive thread that takes samples through a WaitSet, translates them into
// FrameSlots and hands them to the Dispatcher (vehicle affinity, header checks, back-pressure:
// no DDS in it), and a status thread (~1 Hz).
//   auto s = Service::create(config);      // Result<unique_ptr<Service>>; loads + self-tests the model
//   (*s)->start();  ...  (*s)->request_reload("");  ...  (*s)->shutdown();   // drains, STOPPED
// Thread safety: start()/shutdown()/request_reload()/poll_control() from one control thread.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "curbside/base/status.hpp"
#include "curbside/dds/guarded_types.hpp"
#include "curbside/dds/participant.hpp"
#include "curbside/dds/reader.hpp"
#include "curbside/dds/writer.hpp"
#include "curbside/idl/curbsidePubSubTypes.h"
#include "curbside/idl/curbside_ros2PubSubTypes.h"
#include "curbside/service/dispatcher.hpp"
#include "curbside/service/help_board.hpp"
#include "curbside/service/intent_sink.hpp"
#include "curbside/service/metrics_endpoint.hpp"
#include "curbside/service/model_registry.hpp"
#include "curbside/service/service_config.hpp"
#include "curbside/service/vehicle_table.hpp"
#include "curbside/service/worker.hpp"

namespace curbside::service {

class Service {
 public:
  [[nodiscard]] static Result<std::unique_ptr<Service>> create(const ServiceConfig& config);
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  void start();
  // Stop intake, answer every accepted frame (bounded by drain_timeout_ms), publish the final
  // STOPPED status and wait (bounded) until readers acknowledged it.
  void shutdown();
  // Loads dir (empty: the configured model), self-tests, swaps; the outcome goes on status.
  Status request_reload(const std::string& dir);
  // Takes pending control requests (non-blocking) and executes them.
  void poll_control();

  const ServiceConfig& config() const noexcept { return config_; }

 private:
  class DdsIntentSink;
  class FeaturesListener;
  using IntentWriter = dds::Writer<dds::ConcurrentIntentFrameType>;
  [[nodiscard]] Result<std::unique_ptr<IntentWriter>> create_intent_writer();
  // Receive thread: creates, swaps in and deletes intent writers (see create_intent_writer).
  void rotate_intent_writer(int64_t now_ns);
  explicit Service(const ServiceConfig& config);
  void receive_loop();
  void intake(const msg::FeatureFrame& frame, const eprosima::fastdds::dds::SampleInfo& info);
  void intake(const msg::ObservationFrame& frame, const eprosima::fastdds::dds::SampleInfo& info);
  // Hands the frame's vehicle to the dispatcher, and tells the topic's reader instances (`slots`)
  // whether it was admitted; false when it needs no slot filled (refused, or shed at intake by
  // back-pressure: answered OVERLOADED by its worker).
  [[nodiscard]] bool admit(uint32_t vehicle_id, uint64_t frame_seq, uint64_t source_stamp_ns,
                           const eprosima::fastdds::dds::SampleInfo& info, dds::InstanceSlots& slots,
                           Dispatcher::Ticket& ticket);
  // Every ~100 ms on the receive thread: departed writers, vehicle eviction, the refusal log.
  void housekeeping(int64_t now_ns);
  void status_loop();
  void publish_status(msg::ServiceState state);
  bool workers_alive();

  ServiceConfig config_;
  std::unique_ptr<ModelRegistry> registry_;
  // DDS entities in creation order (destroyed in reverse).
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Reader<dds::GuardedFeatureFrameType>> features_;
  dds::GuardedFeatureFrameType* features_type_ = nullptr;  // owned by the participant's type registry
  std::unique_ptr<FeaturesListener> features_listener_;    // also hears the observations reader
  // Observations: the same vehicles, table and workers; its reader wakes the features reader's wait.
  std::unique_ptr<dds::Reader<dds::GuardedObservationFrameType>> observations_;
  dds::GuardedObservationFrameType* observations_type_ = nullptr;
  std::unique_ptr<IntentWriter> intent_;           // guarded by intent_mutex_ against the status thread
  std::unique_ptr<IntentWriter> next_intent_;      // receive thread: matching, not yet written to
  std::unique_ptr<IntentWriter> retiring_intent_;  // guarded by intent_mutex_: replaced, deleted when idle
  std::mutex intent_mutex_;
  std::unique_ptr<dds::Writer<curbside_msgs::msg::dds_::IntentFrame_PubSubType>> mirror_;
  std::unique_ptr<dds::Writer<msg::ServiceStatusPubSubType>> status_;
  std::unique_ptr<dds::Reader<dds::GuardedControlRequestType>> control_;
  dds::GuardedControlRequestType* control_type_ = nullptr;
  std::unique_ptr<DdsIntentSink> sink_;
  std::unique_ptr<MetricsEndpoint> metrics_;  // optional /metrics + /healthz (status thread feeds it)
  std::unique_ptr<HelpBoard> help_board_;     // shared by workers_, so declared before them (outlives them)
  std::vector<std::unique_ptr<Worker>> workers_;
  std::unique_ptr<Dispatcher> dispatcher_;   // receive thread only (its stats: any thread)
  int intent_instances_ = 0;                 // receive thread only: vehicles admitted on the current writer
  int intent_capacity_ = 0;                  // the intent writer profile's max_instances
  int64_t next_intent_since_ns_ = 0;         // receive thread only
  std::vector<uint64_t> heartbeat_at_swap_;  // receive thread only
  int64_t last_refusal_log_ns_ = 0;          // receive thread only
  uint64_t logged_undecodable_ = 0, logged_refused_ = 0, logged_observations_undecodable_ = 0;
  uint64_t logged_dropped_ = 0;
  uint64_t logged_control_undecodable_ = 0;                 // control thread only
  std::chrono::steady_clock::time_point last_control_log_;  // control thread only

  std::thread receive_thread_;
  std::thread status_thread_;
  std::atomic<bool> intake_open_{true};
  std::atomic<bool> status_running_{true};
  std::atomic<int> state_{0};  // msg::ServiceState
  std::atomic<uint64_t> reloads_{0}, reload_failures_{0};
  std::atomic<int> observed_vehicles_{0};  // vehicles with a track history (workers add, eviction subtracts)
  std::atomic<uint64_t> intent_rotations_{0};

  std::mutex status_mutex_;  // publish_status() from the status thread and shutdown()
  msg::ServiceStatus status_sample_;
  std::string last_event_;  // guarded by status_mutex_
  std::vector<uint64_t> last_busy_ns_;
  int64_t last_status_ns_ = 0;
  std::vector<uint64_t> last_heartbeat_;
};

}  // namespace curbside::service
