// Service: curbsided's DDS shell around the worker pool. It owns the participant, the features
// reader, the intent / ROS 2 mirror / status writers and the control reader (QoS from named XML
// profiles), one receive thread that takes samples through a WaitSet, translates them into
// FrameSlots and hands them to the worker of their vehicle, and a status thread (~1 Hz).
//   auto s = Service::create(config);      // Result<unique_ptr<Service>>; loads + self-tests the model
//   (*s)->start();  ...  (*s)->request_reload("");  ...  (*s)->shutdown();   // drains, STOPPED
// Thread safety: start()/shutdown()/request_reload()/poll_control() from one control thread.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "dds/participant.hpp"
#include "dds/reader.hpp"
#include "dds/writer.hpp"
#include "idl/curbsidePubSubTypes.h"
#include "idl/curbside_ros2PubSubTypes.h"
#include "model/status.hpp"
#include "service/intent_sink.hpp"
#include "service/metrics_endpoint.hpp"
#include "service/model_registry.hpp"
#include "service/service_config.hpp"
#include "service/vehicle_table.hpp"
#include "service/worker.hpp"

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
  explicit Service(const ServiceConfig& config);
  void receive_loop();
  void intake(const msg::FeatureFrame& frame);
  // The worker of a vehicle (receive thread only): fixed at first sight, fewest vehicles first.
  int assign_worker(VehicleState* v, uint32_t vehicle_id) noexcept;
  void status_loop();
  void publish_status(msg::ServiceState state);
  bool workers_alive();

  ServiceConfig config_;
  std::unique_ptr<ModelRegistry> registry_;
  // DDS entities in creation order (destroyed in reverse).
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Reader<msg::FeatureFramePubSubType>> features_;
  std::unique_ptr<dds::Writer<msg::IntentFramePubSubType>> intent_;
  std::unique_ptr<dds::Writer<curbside_msgs::msg::dds_::IntentFrame_PubSubType>> mirror_;
  std::unique_ptr<dds::Writer<msg::ServiceStatusPubSubType>> status_;
  std::unique_ptr<dds::Reader<msg::ControlRequestPubSubType>> control_;
  std::unique_ptr<DdsIntentSink> sink_;
  std::unique_ptr<MetricsEndpoint> metrics_;  // optional /metrics + /healthz (status thread feeds it)
  std::vector<std::unique_ptr<Worker>> workers_;
  VehicleTable vehicles_{1};
  std::vector<int> vehicles_per_worker_;  // receive thread only (assign_worker)

  std::thread receive_thread_;
  std::thread status_thread_;
  std::atomic<bool> intake_open_{true};
  std::atomic<bool> status_running_{true};
  std::atomic<int> state_{0};  // msg::ServiceState
  std::atomic<uint64_t> received_{0}, skipped_{0}, reloads_{0}, reload_failures_{0};

  std::mutex status_mutex_;  // publish_status() from the status thread and shutdown()
  msg::ServiceStatus status_sample_;
  std::string last_event_;   // guarded by status_mutex_
  std::vector<uint64_t> last_busy_ns_;
  int64_t last_status_ns_ = 0;
  std::vector<uint64_t> last_heartbeat_;
  int64_t last_progress_ns_ = 0;
};

}  // namespace curbside::service
