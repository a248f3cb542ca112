// ServiceHarness: what every curbsided integration test needs — the service as a child process
// on the test's own domain (loopback profile from the environment), a features writer, intent /
// ROS 2 mirror / status readers on threads of their own, and the golden fixture rows as frames.
//   ServiceHarness h;  ASSERT_TRUE(h.start({"--workers", "2"}));
//   h.write(h.frame(1, 0, 0, 4));  ASSERT_TRUE(h.wait_for_answers(1, 20s));
// Thread safety: one test thread drives it; the collected answers are guarded by a mutex.
#pragma once

#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "curbside/dds/poll_until.hpp"
#include "curbside/dds/reader.hpp"
#include "curbside/dds/writer.hpp"
#include "curbside/idl/curbsidePubSubTypes.h"
#include "curbside/idl/curbside_ros2PubSubTypes.h"
#include "curbside/model/model.hpp"
#include "curbside/model/sample_csv.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/test_participant.hpp"

namespace curbside::testing {

inline std::string fixture(const std::string& rel) { return std::string(CURBSIDE_TEST_DATA_DIR) + "/" + rel; }

// A FeatureFrame type with twice the serialized-size bound, so a test can send what a
// conforming writer refuses (more than MAX_PEDESTRIANS pedestrians). Same type name and CDR.
class OversizeFramePubSubType : public msg::FeatureFramePubSubType {
 public:
  OversizeFramePubSubType() { m_typeSize = m_typeSize * 2; }
};

class ServiceHarness {
 public:
  ServiceHarness() = default;
  ~ServiceHarness() {
    stop_readers();
    wait_until_unmatched_if_service_ended();
  }

  // Before start(): serve this bundle instead of the golden fixture.
  void use_model(const std::string& dir) { model_dir_ = dir; }
  // Before start(): also write observations (write_observation), and wait until the service's
  // observations reader has matched the writer.
  void enable_observations() { observations_enabled_ = true; }

  // Spawns curbsided with the golden bundle plus `extra` arguments and waits until it is READY
  // and matched both ways.
  // `features_profile` is the test features writer's QoS profile (deploy/profiles/qos.xml).
  ::testing::AssertionResult start(const std::vector<std::string>& extra, const std::string& instance = "svc-test",
                                   const std::string& features_profile = "curbside_features_test_writer") {
    auto m = Model::load(model_dir_);
    if (!m) return ::testing::AssertionFailure() << m.status().to_string();
    model_ = *m;
    auto t = read_sample_csv(fixture("model/golden/inputs.csv"), model_->schema());
    if (t) table_ = std::move(*t);  // the golden rows fit the golden bundle only
    good_rows_.clear();
    for (int r = 0; r < table_.rows(); ++r) {
      bool good = table_.errors[static_cast<size_t>(r)].empty();
      for (int s = 0; s < 3 && good; ++s) {
        for (int i = 0; i < table_.dims[s]; ++i) {
          const float x = table_.values[s][static_cast<size_t>(r * table_.dims[s] + i)];
          good = good && std::isfinite(x) &&
                 std::fabs(x) < 100.0f;  // the golden rows of extreme values are refused (engine input range)
        }
      }
      if (good) good_rows_.push_back(r);
    }

    std::vector<std::string> argv = {build_binary("curbsided"), "--model", model_dir_, "--instance-id", instance,
                                     "--status-period-ms",      "200"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    auto child = ChildProcess::spawn(argv);
    if (!child) return ::testing::AssertionFailure() << child.status().to_string();
    service_ = std::move(*child);

    participant_ = make_test_participant("service-test");
    if (!participant_) return ::testing::AssertionFailure() << "no participant";
    auto w = dds::Writer<OversizeFramePubSubType>::create(*participant_, "curbside/features", features_profile);
    if (!w) return ::testing::AssertionFailure() << w.status().to_string();
    features_ = std::move(*w);
    if (observations_enabled_) {
      auto o = dds::Writer<msg::ObservationFramePubSubType>::create(*participant_, "curbside/observations",
                                                                    "curbside_features_test_writer");
      if (!o) return ::testing::AssertionFailure() << o.status().to_string();
      observations_ = std::move(*o);
    }
    auto r = dds::Reader<msg::IntentFramePubSubType>::create(*participant_, "curbside/intent",
                                                             "curbside_intent_test_reader");
    if (!r) return ::testing::AssertionFailure() << r.status().to_string();
    intent_ = std::move(*r);
    auto m2 = dds::Reader<curbside_msgs::msg::dds_::IntentFrame_PubSubType>::create(*participant_, "rt/curbside/intent",
                                                                                    "curbside_intent_ros2_reader");
    if (!m2) return ::testing::AssertionFailure() << m2.status().to_string();
    mirror_ = std::move(*m2);
    auto s =
        dds::Reader<msg::ServiceStatusPubSubType>::create(*participant_, "curbside/status", "curbside_status_reader");
    if (!s) return ::testing::AssertionFailure() << s.status().to_string();
    status_ = std::move(*s);
    auto c = dds::Writer<msg::ControlRequestPubSubType>::create(*participant_, "curbside/control",
                                                                "curbside_control_writer");
    if (!c) return ::testing::AssertionFailure() << c.status().to_string();
    control_ = std::move(*c);

    running_ = true;
    intent_thread_ = std::thread([this] { intent_loop(); });
    status_thread_ = std::thread([this] { status_loop(); });
    using namespace std::chrono_literals;
    if (!features_->wait_for_matched(1, 30s) || !intent_->wait_for_matched(1, 30s) ||
        !status_->wait_for_matched(1, 30s) || !control_->wait_for_matched(1, 30s)) {
      return ::testing::AssertionFailure() << "curbsided never matched:\n" << service_->output();
    }
    if (!wait_for_state(msg::STATE_READY, 30s))
      return ::testing::AssertionFailure() << "never READY:\n" << service_->output();
    // Our writer seeing the service's reader is half of discovery; frames written before the
    // reader has matched our writer are lost (shared/dds/NOTES.md). The service's status says
    // when its reader has.
    if (!wait_for_status([](const msg::ServiceStatus& st) { return st.features_publishers() >= 1; }, 30s)) {
      return ::testing::AssertionFailure() << "the service's features reader never matched our writer:\n"
                                           << service_->output();
    }
    if (observations_enabled_ &&
        (!observations_->wait_for_matched(1, 30s) ||
         !wait_for_status([](const msg::ServiceStatus& st) { return st.observations_publishers() >= 1; }, 30s))) {
      return ::testing::AssertionFailure() << "the service's observations reader never matched our writer:\n"
                                           << service_->output();
    }
    if (observations_enabled_ && !warm_up_observations(30s)) {
      return ::testing::AssertionFailure() << "no warm-up observation was ever answered:\n" << service_->output();
    }
    return ::testing::AssertionSuccess();
  }

  msg::FeatureFrame frame(uint32_t vehicle, uint64_t seq, int first_row, int n) const {
    msg::FeatureFrame f;
    f.vehicle_id(vehicle);
    f.frame_seq(seq);
    f.schema_hash(model_->schema().hash());
    for (int k = 0; k < n; ++k) {
      const int r = row(first_row + k);
      msg::PedestrianFeatures p;
      p.track_id(static_cast<uint32_t>(1000 + k));
      std::vector<float>* dst[3] = {&p.attention(), &p.positional(), &p.situational()};
      for (int s = 0; s < 3; ++s) {
        const float* src = table_.values[s].data() + static_cast<size_t>(r) * static_cast<size_t>(table_.dims[s]);
        dst[s]->assign(src, src + table_.dims[s]);
      }
      f.pedestrians().push_back(p);
    }
    f.source_stamp_ns(static_cast<uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count()));
    return f;
  }

  // Answers to this vehicle are the warm-up's: they are not among answers().
  static constexpr uint32_t kWarmUpVehicle = 4000000000u;

  ::testing::AssertionResult write_observation(const msg::ObservationFrame& f) {
    Status s = observations_->write(f);
    if (!s.ok()) return ::testing::AssertionFailure() << s.to_string();
    return ::testing::AssertionSuccess();
  }

  ::testing::AssertionResult write(const msg::FeatureFrame& f) {
    Status s = features_->write(f);
    if (!s.ok()) return ::testing::AssertionFailure() << s.to_string();
    return ::testing::AssertionSuccess();
  }

  bool wait_for_answers(size_t n, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      if (answer_count() >= n) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return answer_count() >= n;
  }
  size_t answer_count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return answers_.size();
  }
  std::vector<msg::IntentFrame> answers() {
    std::lock_guard<std::mutex> lock(mutex_);
    return answers_;
  }
  size_t mirror_count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return mirror_count_;
  }
  std::vector<curbside_msgs::msg::dds_::IntentFrame_> mirror_answers() {
    std::lock_guard<std::mutex> lock(mutex_);
    return mirrored_;
  }
  std::vector<msg::ServiceStatus> statuses() {
    std::lock_guard<std::mutex> lock(mutex_);
    return statuses_;
  }
  bool wait_for_state(msg::ServiceState state, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const auto& s : statuses_) {
          if (s.state() == state) return true;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  // The latest status sample whose predicate holds, waiting up to `timeout`.
  template <typename Pred>
  bool wait_for_status(Pred pred, std::chrono::milliseconds timeout, msg::ServiceStatus* out = nullptr) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (auto it = statuses_.rbegin(); it != statuses_.rend(); ++it) {
          if (pred(*it)) {
            if (out) *out = *it;
            return true;
          }
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  // Golden input row used for pedestrian index i: only rows the engine accepts (the file also
  // holds deliberately bad rows), wrapping.
  int row(int i) const { return good_rows_[static_cast<size_t>(i) % good_rows_.size()]; }
  ChildProcess& service() { return *service_; }
  dds::Participant& participant() { return *participant_; }
  const Model& model() const { return *model_; }
  const SampleTable& table() const { return table_; }
  const std::string& model_dir() const { return model_dir_; }
  dds::Writer<msg::ControlRequestPubSubType>& control() { return *control_; }
  void stop_readers() {
    running_ = false;
    if (intent_thread_.joinable()) intent_thread_.join();
    if (status_thread_.joinable()) status_thread_.join();
  }
  // Resident set size of the service in KiB (/proc/<pid>/status VmRSS), 0 if unknown.
  long service_rss_kib() const;

 private:
  // Fast DDS 2.9 can deadlock when a local endpoint is deleted while discovery is removing the
  // remote endpoint it is matched with (delete_datawriter waits for the event thread, which waits
  // for the writer mutex held by the receive thread's unpairing; seen in service_overload_test,
  // eProsima/Fast-DDS#6193 describes the same cycle). After the service has exited, wait for
  // discovery to unpair everything before our entities are destroyed. The service ends with
  // SIGTERM in every test, so its dispose messages arrive at once (the overload test still takes
  // ~11 s); the bound covers a lost dispose (the peer's lease, 20 s by default).
  void wait_until_unmatched_if_service_ended() {
    if (!service_ || !service_->exited() || !participant_) return;
    auto matched = [this] {
      return (features_ ? features_->matched() : 0) + (observations_ ? observations_->matched() : 0) +
             (control_ ? control_->matched() : 0) + (intent_ ? intent_->matched() : 0) +
             (mirror_ ? mirror_->matched() : 0) + (status_ ? status_->matched() : 0);
    };
    (void)dds::poll_until([&] { return matched() == 0; }, std::chrono::seconds(25));
  }
  void intent_loop() {
    std::vector<msg::IntentFrame> got;
    std::vector<curbside_msgs::msg::dds_::IntentFrame_> mirrored;
    while (running_) {
      intent_->wait_for_data(std::chrono::milliseconds(20));
      got.clear();
      intent_->take(got);
      mirrored.clear();
      mirror_->take(mirrored);
      std::lock_guard<std::mutex> lock(mutex_);
      for (msg::IntentFrame& a : got) {
        if (a.vehicle_id() == kWarmUpVehicle) {
          warm_up_answered_ = true;
        } else {
          answers_.push_back(std::move(a));
        }
      }
      mirror_count_ += mirrored.size();
      if (mirrored_.size() < 10000) mirrored_.insert(mirrored_.end(), mirrored.begin(), mirrored.end());
    }
  }
  // Observations of an empty scene on kWarmUpVehicle until one is answered. Under
  // ThreadSanitizer the first samples on a newly matched link reached the service's reader
  // together, about 250 ms late, so its KEEP_LAST history kept only the newest and the first
  // frames of the stream were lost before the service could see them; a test that counts every
  // frame starts after that.
  bool warm_up_observations(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    msg::ObservationFrame f;
    f.vehicle_id(kWarmUpVehicle);
    for (uint64_t seq = 1; std::chrono::steady_clock::now() < until; ++seq) {
      f.frame_seq(seq);
      f.frame_index(seq);
      f.source_stamp_ns(static_cast<uint64_t>(
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
              .count()));
      if (!observations_->write(f).ok()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      std::lock_guard<std::mutex> lock(mutex_);
      if (warm_up_answered_) return true;
    }
    return false;
  }
  void status_loop() {
    std::vector<msg::ServiceStatus> got;
    while (running_) {
      status_->wait_for_data(std::chrono::milliseconds(20));
      got.clear();
      status_->take(got);
      std::lock_guard<std::mutex> lock(mutex_);
      statuses_.insert(statuses_.end(), got.begin(), got.end());
    }
  }

  std::string model_dir_ = fixture("model/golden/bundle");
  std::shared_ptr<const Model> model_;
  SampleTable table_;
  std::vector<int> good_rows_;
  std::unique_ptr<ChildProcess> service_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<OversizeFramePubSubType>> features_;
  bool observations_enabled_ = false;
  std::unique_ptr<dds::Writer<msg::ObservationFramePubSubType>> observations_;
  std::unique_ptr<dds::Reader<msg::IntentFramePubSubType>> intent_;
  std::unique_ptr<dds::Reader<curbside_msgs::msg::dds_::IntentFrame_PubSubType>> mirror_;
  std::unique_ptr<dds::Reader<msg::ServiceStatusPubSubType>> status_;
  std::unique_ptr<dds::Writer<msg::ControlRequestPubSubType>> control_;
  std::atomic<bool> running_{false};
  std::thread intent_thread_, status_thread_;
  std::mutex mutex_;
  std::vector<msg::IntentFrame> answers_;
  bool warm_up_answered_ = false;
  std::vector<curbside_msgs::msg::dds_::IntentFrame_> mirrored_;
  size_t mirror_count_ = 0;
  std::vector<msg::ServiceStatus> statuses_;
};

inline long ServiceHarness::service_rss_kib() const {
  FILE* f = std::fopen(("/proc/" + std::to_string(service_->pid()) + "/status").c_str(), "r");
  if (!f) return 0;
  char line[256];
  long kib = 0;
  while (std::fgets(line, sizeof(line), f)) {
    if (std::sscanf(line, "VmRSS: %ld kB", &kib) == 1) break;
  }
  std::fclose(f);
  return kib;
}

}  // namespace curbside::testing
