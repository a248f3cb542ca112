// Helpers for the deploy tests: curbsided as a child process, a client participant (optionally
// in DDS partitions) with a features writer and an intent reader, frames sampled from the golden
// bundle's training distribution, and the answers collected on a thread of their own.
//   FleetClient c;  ASSERT_TRUE(c.open("shard-a-client", {"shard-a"}));
//   c.write(frames.make(vehicle, seq));  c.wait_for_answers(n, 20s);
// Thread safety: one test thread drives a FleetClient; its answers are guarded by a mutex.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "curbside/clients/feature_sampler.hpp"
#include "curbside/dds/dds_environment.hpp"
#include "curbside/dds/reader.hpp"
#include "curbside/dds/writer.hpp"
#include "curbside/idl/curbsidePubSubTypes.h"
#include "curbside/model/bundle.hpp"
#include "curbside/model/model.hpp"
#include "tests/support/child_process.hpp"

namespace curbside::testing {

inline const std::string kProfilesDir = std::string(CURBSIDE_SOURCE_DIR) + "/deploy/profiles";
inline const std::string kGoldenBundle = std::string(CURBSIDE_TEST_DATA_DIR) + "/model/golden/bundle";

// Points every participant this process (and the children it spawns from now on) creates at
// `file` / `participant_profile`, with the shared qos.xml. The domain and the loopback policy
// stay those of the CTest environment.
inline void use_profile(const std::string& file, const std::string& participant_profile) {
  ::setenv("CURBSIDE_DDS_PROFILE", (kProfilesDir + "/" + file).c_str(), 1);
  ::setenv("CURBSIDE_DDS_QOS", (kProfilesDir + "/qos.xml").c_str(), 1);
  ::setenv("CURBSIDE_DDS_PARTICIPANT_PROFILE", participant_profile.c_str(), 1);
}

inline std::unique_ptr<ChildProcess> spawn_service(const std::string& instance, const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {build_binary("curbsided"),
                                   "--model",
                                   kGoldenBundle,
                                   "--instance-id",
                                   instance,
                                   "--workers",
                                   "1",
                                   "--deadline-ms",
                                   "0",
                                   "--status-period-ms",
                                   "200"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  auto child = ChildProcess::spawn(argv);
  EXPECT_TRUE(child.ok()) << child.status().to_string();
  return child.ok() ? std::move(*child) : nullptr;
}

// Frames of 2 pedestrians each, features drawn from the golden bundle's training distribution.
class FrameSource {
 public:
  ::testing::AssertionResult open() {
    auto bundle = load_bundle(kGoldenBundle);
    if (!bundle) return ::testing::AssertionFailure() << bundle.status().to_string();
    auto model = Model::from_bundle(*bundle);
    if (!model) return ::testing::AssertionFailure() << model.status().to_string();
    schema_hash_ = (*model)->schema().hash();
    auto sampler = client::FeatureSampler::from_bundle(*bundle, 7);
    if (!sampler) return ::testing::AssertionFailure() << sampler.status().to_string();
    sampler_ = std::make_unique<client::FeatureSampler>(std::move(*sampler));
    return ::testing::AssertionSuccess();
  }
  msg::FeatureFrame make(uint32_t vehicle, uint64_t seq) {
    msg::FeatureFrame f;
    f.vehicle_id(vehicle);
    f.frame_seq(seq);
    f.schema_hash(schema_hash_);
    for (uint32_t k = 0; k < 2; ++k) {
      msg::PedestrianFeatures p;
      p.track_id(1000 + k);
      sampler_->fill(p);
      f.pedestrians().push_back(p);
    }
    f.source_stamp_ns(static_cast<uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count()));
    return f;
  }

 private:
  uint64_t schema_hash_ = 0;
  std::unique_ptr<client::FeatureSampler> sampler_;
};

class FleetClient {
 public:
  ~FleetClient() { close(); }

  // A participant from the environment (the profile chosen by use_profile, the test's domain,
  // the loopback policy enforced) in `partitions`, with a features writer and an intent reader.
  ::testing::AssertionResult open(const std::string& name, const std::vector<std::string>& partitions) {
    auto env = dds::DdsEnvironment::from_env();
    if (!env) return ::testing::AssertionFailure() << env.status().to_string();
    if (!env->require_loopback) return ::testing::AssertionFailure() << "CURBSIDE_REQUIRE_LOOPBACK=1 is not set";
    auto options = env->participant_options(name);
    options.partitions = partitions;
    auto p = dds::Participant::create(options);
    if (!p) return ::testing::AssertionFailure() << p.status().to_string();
    participant_ = std::move(*p);
    auto w = dds::Writer<msg::FeatureFramePubSubType>::create(*participant_, "curbside/features",
                                                              "curbside_features_test_writer");
    if (!w) return ::testing::AssertionFailure() << w.status().to_string();
    features_ = std::move(*w);
    auto r = dds::Reader<msg::IntentFramePubSubType>::create(*participant_, "curbside/intent",
                                                             "curbside_intent_test_reader");
    if (!r) return ::testing::AssertionFailure() << r.status().to_string();
    intent_ = std::move(*r);
    running_ = true;
    thread_ = std::thread([this] { loop(); });
    return ::testing::AssertionSuccess();
  }
  void close() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
    intent_.reset();
    features_.reset();
    participant_.reset();
  }

  dds::Participant& participant() { return *participant_; }
  int features_matched() const { return features_->matched(); }
  int intent_matched() const { return intent_->matched(); }
  // Milliseconds until the features writer and the intent reader each match `n` peers, -1 if not
  // within `timeout`.
  long wait_for_match(int n, std::chrono::milliseconds timeout) const {
    const auto t0 = std::chrono::steady_clock::now();
    if (!features_->wait_for_matched(n, timeout) || !intent_->wait_for_matched(n, timeout)) return -1;
    return static_cast<long>(
        std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0).count());
  }
  ::testing::AssertionResult write(const msg::FeatureFrame& f) {
    Status s = features_->write(f);
    if (!s.ok()) return ::testing::AssertionFailure() << s.to_string();
    return ::testing::AssertionSuccess();
  }
  // Writes frames of `vehicle` (one every 200 ms) until curbsided answers one. That proves its
  // features reader has matched this writer: a match seen on the writer's side alone does not,
  // and a VOLATILE frame written then can be lost (shared/dds/NOTES.md; seen under TSan: 29 of 40
  // answered). Answers for the warm-up vehicle are kept out of answers().
  ::testing::AssertionResult warm_up(FrameSource& frames, uint32_t vehicle, std::chrono::milliseconds timeout) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      warmup_vehicle_ = vehicle;
      warmup_answered_ = false;
    }
    const auto until = std::chrono::steady_clock::now() + timeout;
    for (uint64_t seq = 0; std::chrono::steady_clock::now() < until; ++seq) {
      if (features_->write(frames.make(vehicle, seq)).ok()) ++warmup_written_;
      for (int i = 0; i < 20; ++i) {
        {
          std::lock_guard<std::mutex> lock(mutex_);
          if (warmup_answered_) return ::testing::AssertionSuccess();
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
    return ::testing::AssertionFailure() << "no answer to " << warmup_written_ << " warm-up frames of vehicle "
                                         << vehicle;
  }
  // Warm-up frames written (the service counts them as received and answered).
  uint64_t warmup_written() const { return warmup_written_; }

  bool wait_for_answers(size_t n, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until && answers().size() < n) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return answers().size() >= n;
  }
  std::vector<msg::IntentFrame> answers() {
    std::lock_guard<std::mutex> lock(mutex_);
    return answers_;
  }

 private:
  void loop() {
    std::vector<msg::IntentFrame> got;
    while (running_) {
      intent_->wait_for_data(std::chrono::milliseconds(20));
      got.clear();
      intent_->take(got);
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& a : got) {
        if (a.vehicle_id() == warmup_vehicle_) {
          warmup_answered_ = true;
        } else {
          answers_.push_back(a);
        }
      }
    }
  }

  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<msg::FeatureFramePubSubType>> features_;
  std::unique_ptr<dds::Reader<msg::IntentFramePubSubType>> intent_;
  std::atomic<bool> running_{false};
  std::thread thread_;
  std::mutex mutex_;
  std::vector<msg::IntentFrame> answers_;
  uint32_t warmup_vehicle_ = UINT32_MAX;  // none
  bool warmup_answered_ = false;
  uint64_t warmup_written_ = 0;  // written by the test thread only
};

}  // namespace curbside::testing
