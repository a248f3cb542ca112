// Sharding by DDS partition on loopback: two curbsided instances, shard-a and shard-b (config
// key "partitions"), and 40 vehicles in two groups of 20, each group's client publishing in its
// shard's partition. Every frame is answered exactly once across both instances, each instance
// answers only its own vehicles, and the load splits 20/20 (also in each instance's status).
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <utility>

#include <gtest/gtest.h>

#include "curbside/dds/probe_frames.hpp"
#include "tests/deploy/deploy_fleet.hpp"

namespace curbside::testing {
namespace {

using namespace std::chrono_literals;

struct Shard {
  std::string name;            // instance id and partition
  uint32_t first_vehicle = 0;  // vehicles [first_vehicle, first_vehicle + kVehiclesPerShard)
};
constexpr uint32_t kVehiclesPerShard = 20;
constexpr uint64_t kFrames = 15;  // frames per vehicle

std::string write_config(const std::string& dir, const std::string& partition) {
  const std::string path = dir + "/" + partition + ".json";
  std::ofstream(path) << "{ \"partitions\": [\"" << partition << "\"] }\n";
  return path;
}

TEST(Sharding, TwoInstancesSplitFortyVehiclesByPartitionAndAnswerEachFrameOnce) {
  use_profile("loopback.xml", "curbside_loopback");
  FrameSource frames;
  ASSERT_TRUE(frames.open());
  const std::string dir = ::testing::TempDir() + "curbside-sharding-" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);

  const std::vector<Shard> shards = {{"shard-a", 0}, {"shard-b", kVehiclesPerShard}};
  std::vector<std::unique_ptr<ChildProcess>> services;
  std::vector<std::unique_ptr<FleetClient>> clients;
  for (const auto& s : shards) {
    services.push_back(spawn_service(s.name, {"--config", write_config(dir, s.name)}));
    ASSERT_TRUE(services.back());
  }
  for (const auto& s : shards) {
    clients.push_back(std::make_unique<FleetClient>());
    ASSERT_TRUE(clients.back()->open(s.name + "-vehicles", {s.name}));
  }
  for (size_t i = 0; i < shards.size(); ++i) {
    ASSERT_GE(clients[i]->wait_for_match(1, 30s), 0) << shards[i].name << " never matched\n" << services[i]->output();
  }
  // Partition isolation at the discovery level: each group's writer and reader see only their
  // own instance (after the other instance has had time to be discovered, were it visible).
  std::this_thread::sleep_for(1s);
  for (size_t i = 0; i < shards.size(); ++i) {
    EXPECT_EQ(clients[i]->features_matched(), 1) << shards[i].name;
    EXPECT_EQ(clients[i]->intent_matched(), 1) << shards[i].name;
  }

  // A warm-up vehicle per shard (ids 900+, outside both groups, kept out of the answers checked
  // below) until its instance answers: both directions of the match are then established.
  for (size_t i = 0; i < shards.size(); ++i) {
    ASSERT_TRUE(clients[i]->warm_up(frames, 900 + static_cast<uint32_t>(i), 20s)) << services[i]->output();
  }

  const auto t0 = std::chrono::steady_clock::now();  // answered-by time includes the 1.5 s of sending
  for (uint64_t seq = 0; seq < kFrames; ++seq) {
    for (size_t i = 0; i < shards.size(); ++i) {
      for (uint32_t k = 0; k < kVehiclesPerShard; ++k) {
        ASSERT_TRUE(clients[i]->write(frames.make(shards[i].first_vehicle + k, seq)));
      }
    }
    // 10 Hz per vehicle (a camera-rate vehicle), 400 frames/s in all: well inside what one
    // worker answers even under a sanitizer, so the service's KEEP_LAST 4 features history never
    // replaces a frame and "exactly once" is about sharding, not shedding.
    std::this_thread::sleep_for(100ms);
  }
  const size_t per_shard = kVehiclesPerShard * kFrames;
  for (size_t i = 0; i < shards.size(); ++i) {
    EXPECT_TRUE(clients[i]->wait_for_answers(per_shard, 20s))
        << shards[i].name << ": " << clients[i]->answers().size() << " answers\n"
        << services[i]->output();
  }
  std::this_thread::sleep_for(300ms);  // anything answered twice would arrive by now
  const long ms = static_cast<long>(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0).count());

  // Every frame of every vehicle answered exactly once across both instances; each instance
  // (seen through its own partition) answered only its own group.
  std::map<std::pair<uint32_t, uint64_t>, int> answered;
  for (size_t i = 0; i < shards.size(); ++i) {
    std::set<uint32_t> vehicles;
    size_t ok = 0, overloaded = 0;
    for (const auto& a : clients[i]->answers()) {
      ++answered[{a.vehicle_id(), a.frame_seq()}];
      vehicles.insert(a.vehicle_id());
      // OVERLOADED (shed: a newer frame of the vehicle was queued) is an answer too; seen only
      // under ThreadSanitizer's slowdown. Anything else is a failure.
      if (a.status() == msg::STATUS_OK) ++ok;
      if (a.status() == msg::STATUS_OVERLOADED) ++overloaded;
      EXPECT_GE(a.vehicle_id(), shards[i].first_vehicle) << shards[i].name << " answered a vehicle of another shard";
      EXPECT_LT(a.vehicle_id(), shards[i].first_vehicle + kVehiclesPerShard)
          << shards[i].name << " answered a vehicle of another shard";
    }
    EXPECT_EQ(vehicles.size(), kVehiclesPerShard) << shards[i].name;
    EXPECT_EQ(clients[i]->answers().size(), per_shard) << shards[i].name;
    EXPECT_EQ(ok + overloaded, per_shard) << shards[i].name << ": answers neither OK nor OVERLOADED";
    std::printf("[sharding] %s: %zu answers for %zu vehicles (%zu OK, %zu OVERLOADED)\n", shards[i].name.c_str(),
                clients[i]->answers().size(), vehicles.size(), ok, overloaded);
  }
  EXPECT_EQ(answered.size(), 2 * per_shard);
  for (uint32_t v = 0; v < 2 * kVehiclesPerShard; ++v) {
    for (uint64_t seq = 0; seq < kFrames; ++seq) {
      EXPECT_EQ((answered[{v, seq}]), 1) << "vehicle " << v << " frame " << seq;
    }
  }
  std::printf("[sharding] 2 instances, %u vehicles x %llu frames: all answered once in %ld ms\n", 2 * kVehiclesPerShard,
              static_cast<unsigned long long>(kFrames), ms);

  // Each instance's own count (its status sample, in its partition only): it received and
  // answered exactly its group's frames, not the other group's. A status stamped from now on
  // counts every measured frame, since each was answered already.
  const uint64_t all_answered_ns = dds::now_ns();  // CLOCK_REALTIME, as the service's stamp_ns
  for (size_t i = 0; i < shards.size(); ++i) {
    auto reader = dds::Reader<msg::ServiceStatusPubSubType>::create(clients[i]->participant(), "curbside/status",
                                                                    "curbside_status_reader");
    ASSERT_TRUE(reader.ok()) << reader.status().to_string();
    std::vector<msg::ServiceStatus> got;
    msg::ServiceStatus last;
    bool seen_final = false;
    const auto until = std::chrono::steady_clock::now() + 10s;
    while (!seen_final && std::chrono::steady_clock::now() < until) {
      (*reader)->wait_for_data(100ms);
      got.clear();
      (*reader)->take(got);
      for (const auto& s : got) {
        EXPECT_EQ(s.instance_id().to_string(), shards[i].name)
            << "a status of another shard is visible in " << shards[i].name;
        last = s;
        if (s.stamp_ns() >= all_answered_ns && s.answered() == s.received()) seen_final = true;
      }
    }
    ASSERT_TRUE(seen_final) << shards[i].name << ": no later status with answered == received; last received "
                            << last.received() << ", answered " << last.answered();
    // Its group's frames plus some of its own warm-up frames (at least the one answered; a warm-up
    // written before the service's reader matched is lost, by design: seen under TSan, 304 of
    // 305), and none of the other group's.
    EXPECT_GE(last.received(), per_shard + 1) << shards[i].name;
    EXPECT_LE(last.received(), per_shard + clients[i]->warmup_written()) << shards[i].name;
    std::printf("[sharding] %s status: received=%llu answered=%llu (%zu frames; %llu warm-up frames written)\n",
                shards[i].name.c_str(), static_cast<unsigned long long>(last.received()),
                static_cast<unsigned long long>(last.answered()), per_shard,
                static_cast<unsigned long long>(clients[i]->warmup_written()));
  }

  for (auto& s : services) {
    s->send_signal(SIGTERM);
    EXPECT_EQ(s->wait_for_exit(10s), 0) << s->output();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace curbside::testing
