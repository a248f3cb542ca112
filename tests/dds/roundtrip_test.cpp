// Two real DomainParticipants in separate processes exchange keyed FeatureFrame samples over the
// loopback profile: content and completeness (every frame once) under a RELIABLE burst. Per-vehicle
// order is reported, not asserted: Fast DDS 2.9.1 reorders a repaired sample (docs/idl.md).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "curbside/dds/probe_frames.hpp"
#include "curbside/dds/reader.hpp"
#include "curbside/dds/writer.hpp"
#include "curbside/idl/curbsidePubSubTypes.h"
#include "tests/support/child_process.hpp"
#include "tests/support/test_participant.hpp"

namespace curbside {
namespace {

using FramePubSub = msg::FeatureFramePubSubType;
using testing::build_binary;
using testing::ChildProcess;
using namespace std::chrono_literals;

constexpr int kVehicles = 20;
constexpr int kFramesPerVehicle = 500;
constexpr int kTotal = kVehicles * kFramesPerVehicle;  // 10,000
constexpr int kPedestrians = 4;

TEST(DdsRoundTrip, BurstOfTenThousandKeyedSamplesComesBackCompleteOnceEachAndIntact) {
  auto echo = ChildProcess::spawn({build_binary("curbside-dds-probe"), "--pedestrians", "4", "echo", "--count",
                                   std::to_string(kTotal), "--duration-s", "150"});
  ASSERT_TRUE(echo.ok()) << echo.status().to_string();

  auto participant = testing::make_test_participant("roundtrip-parent");
  ASSERT_TRUE(participant);
  auto writer =
      dds::Writer<FramePubSub>::create(*participant, dds::kProbeFramesTopic, "curbside_probe_reliable_writer");
  ASSERT_TRUE(writer.ok()) << writer.status().to_string();
  auto reader = dds::Reader<FramePubSub>::create(*participant, dds::kProbeEchoTopic, "curbside_probe_reliable_reader");
  ASSERT_TRUE(reader.ok()) << reader.status().to_string();
  ASSERT_TRUE((*writer)->wait_for_matched(1, 20s)) << "echo process never matched: " << (*echo)->output();
  ASSERT_TRUE((*reader)->wait_for_matched(1, 20s)) << "echo writer never matched: " << (*echo)->output();

  // Receive on a thread of our own while the main thread bursts.
  std::vector<msg::FeatureFrame> received;
  received.reserve(kTotal);
  std::atomic<bool> stop{false};
  std::thread rx([&] {
    const auto until = std::chrono::steady_clock::now() + 90s;
    while (!stop && static_cast<int>(received.size()) < kTotal && std::chrono::steady_clock::now() < until) {
      if ((*reader)->wait_for_data(50ms)) (*reader)->take(received);
    }
  });
  for (int seq = 0; seq < kFramesPerVehicle; ++seq) {
    for (int v = 0; v < kVehicles; ++v) {
      Status s =
          (*writer)->write(dds::make_probe_frame(static_cast<uint32_t>(v), static_cast<uint64_t>(seq), kPedestrians));
      ASSERT_TRUE(s.ok()) << "write " << seq << "/" << v << ": " << s.to_string();
    }
  }
  rx.join();
  stop = true;

  ASSERT_EQ(static_cast<int>(received.size()), kTotal) << "here: " << (*reader)->loss_report() << "\necho output:\n"
                                                       << (*echo)->output();
  dds::FrameLedger ledger;
  int intact = 0;
  for (const auto& f : received) {
    Status s = ledger.observe(f.vehicle_id(), f.frame_seq());
    ASSERT_TRUE(s.ok()) << s.to_string();
    intact += dds::probe_frame_is_intact(f, kPedestrians) ? 1 : 0;
  }
  EXPECT_EQ(ledger.missing(kVehicles, kFramesPerVehicle), 0);
  EXPECT_EQ(intact, kTotal);
  RecordProperty("reordered", static_cast<int>(ledger.reordered()));
  if (ledger.reordered() > 0)
    std::printf("note: %ld frames arrived after a newer frame of their vehicle\n", ledger.reordered());
  EXPECT_EQ(ledger.vehicles(), static_cast<size_t>(kVehicles));
  EXPECT_EQ((*echo)->wait_for_exit(30s), 0) << (*echo)->output();
}

// The pair of programs: both exit 0 only if nothing was lost, repeated or corrupted.
TEST(DdsRoundTrip, ProbePingAndEchoProcessesAgree) {
  auto echo = ChildProcess::spawn({build_binary("curbside-dds-probe"), "echo", "--count", "120", "--duration-s", "60"});
  ASSERT_TRUE(echo.ok()) << echo.status().to_string();
  auto ping = ChildProcess::spawn(
      {build_binary("curbside-dds-probe"), "ping", "--vehicles", "2", "--rate-hz", "60", "--duration-s", "1"});
  ASSERT_TRUE(ping.ok()) << ping.status().to_string();
  EXPECT_EQ((*ping)->wait_for_exit(60s), 0) << (*ping)->output();
  EXPECT_EQ((*echo)->wait_for_exit(30s), 0) << (*echo)->output();
  EXPECT_NE((*ping)->output().find("received=120 lost=0 corrupt_or_repeated=0"), std::string::npos)
      << (*ping)->output();
}

}  // namespace
}  // namespace curbside
