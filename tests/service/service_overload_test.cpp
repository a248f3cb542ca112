// curbsided under overload: one worker, 10 vehicles x 64 pedestrians written as fast as one
// thread can for 6 s (the test measures the offered/served ratio and requires >= 5x). Asserts:
// shedding is counted, every accepted frame is still answered, fresh frames are still served
// OK until the end, and the resident set stops growing (memory bounded by the preallocated
// slots and the QoS resource limits).
#include <signal.h>

#include <algorithm>

#include <gtest/gtest.h>

#include "tests/service/service_harness.hpp"

namespace curbside {
namespace {

using namespace std::chrono_literals;
using testing::ServiceHarness;

#ifdef CURBSIDE_SANITIZED  // set by the build in sanitizer trees (cmake/CurbsideTesting.cmake)
// ASan's quarantine keeps freed memory resident and TSan's shadow memory and history grow with
// every access: the RSS plateau is asserted in uninstrumented builds only.
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

TEST(ServiceOverload, FiveTimesCapacityShedsOldFramesKeepsAnsweringAndBoundsMemory) {
  ServiceHarness h;
  // The features reader's bound decides the memory: the production profile allows 8192 frames
  // (2048 vehicles x 4), more than 6 s here can fill; the small profile has the same policy with
  // 64, so the plateau is reached and checked within the run. The writer keeps a vehicle's shallow
  // history (curbside_features_writer): a deep one left thousands of unacknowledged samples at
  // teardown, which hung Fast DDS 2.9 (docs/clients.md).
  ASSERT_TRUE(h.start({"--workers", "1", "--queue-capacity", "32", "--deadline-ms", "0", "--features-reader-profile",
                       "curbside_features_reader_small", "--max-vehicles", "12"},
                      "svc-test", "curbside_features_writer"));
  constexpr int kVehicles = 10;
  constexpr auto kDuration = 6s;
  std::vector<msg::FeatureFrame> frames;
  for (int v = 0; v < kVehicles; ++v) frames.push_back(h.frame(static_cast<uint32_t>(v), 0, v, 64));

  long written = 0;
  std::vector<long> rss;
  const auto t0 = std::chrono::steady_clock::now();
  auto next_sample = t0 + 500ms;
  for (uint64_t seq = 0; std::chrono::steady_clock::now() - t0 < kDuration; ++seq) {
    for (auto& f : frames) {
      f.frame_seq(seq);
      f.source_stamp_ns(static_cast<uint64_t>(
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
              .count()));
      ASSERT_TRUE(h.write(f));
      ++written;
    }
    if (std::chrono::steady_clock::now() >= next_sample) {
      rss.push_back(h.service_rss_kib());
      next_sample += 500ms;
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const size_t answered_during_load = h.answer_count();
  ASSERT_TRUE(h.service().send_signal(SIGTERM));
  ASSERT_EQ(h.service().wait_for_exit(30s), 0) << h.service().output();
  msg::ServiceStatus st;
  ASSERT_TRUE(h.wait_for_status([](const msg::ServiceStatus& s) { return s.state() == msg::STATE_STOPPED; }, 10s, &st));
  std::this_thread::sleep_for(300ms);
  const auto answers = h.answers();

  size_t ok = 0, shed = 0, shed_at_intake = 0;
  for (const auto& a : answers) {
    ok += a.status() == msg::STATUS_OK ? 1 : 0;
    shed += a.status() == msg::STATUS_OVERLOADED ? 1 : 0;
    shed_at_intake += a.status_message().to_string().rfind("shed at intake", 0) == 0 ? 1 : 0;
  }
  const double offered_hz = static_cast<double>(written) / seconds;
  const double served_hz = static_cast<double>(ok) / seconds;
  std::printf(
      "offered %.0f frames/s, served OK %.0f frames/s (x%.1f), received %llu, shed %llu, skipped %llu, "
      "answered during load %zu\n",
      offered_hz, served_hz, offered_hz / std::max(served_hz, 1.0), static_cast<unsigned long long>(st.received()),
      static_cast<unsigned long long>(st.shed()), static_cast<unsigned long long>(st.skipped()), answered_during_load);
  EXPECT_GE(offered_hz, 5.0 * served_hz) << "the load did not reach 5x the service's capacity";
  // Overload was handled by shedding, and counted.
  EXPECT_GT(st.shed() + st.skipped(), 0u);
  // The test process is itself overloaded (it writes as fast as it can), and the intent writer
  // keeps 16 answers per vehicle so that a slow reader never blocks a worker: this reader may
  // miss answers, never see more than were written.
  EXPECT_GE(st.shed(), shed);
  // The receive thread never waits for the full worker: frames it cannot queue are answered
  // OVERLOADED at intake (issue 27), and this reader saw some of those answers.
  EXPECT_GT(shed_at_intake, 0u) << "no frame was shed at intake";
  std::printf("answers seen: OK %zu, OVERLOADED %zu (shed at intake %zu)\n", ok, shed, shed_at_intake);
  EXPECT_EQ(st.internal(), 0u);
  // Every accepted frame was answered; frames never taken in are the skipped ones.
  EXPECT_EQ(st.answered(), st.received());
  EXPECT_LE(answers.size(), st.answered());
  EXPECT_LE(st.received(), static_cast<uint64_t>(written));
  // Still answering with predictions to the end: the newest frame of most vehicles came back OK.
  std::map<uint32_t, uint64_t> newest_ok;
  for (const auto& a : answers) {
    if (a.status() == msg::STATUS_OK) newest_ok[a.vehicle_id()] = std::max(newest_ok[a.vehicle_id()], a.frame_seq());
  }
  EXPECT_GT(ok, 0u);
  EXPECT_GE(newest_ok.size(), static_cast<size_t>(kVehicles / 2));
  // Memory: the resident set reaches a plateau — the peak of the last third of the run is
  // within 8 MiB of the peak of the middle third.
  ASSERT_GE(rss.size(), 9u);
  const size_t third = rss.size() / 3;
  const long middle =
      *std::max_element(rss.begin() + static_cast<long>(third), rss.begin() + static_cast<long>(2 * third));
  const long last = *std::max_element(rss.begin() + static_cast<long>(2 * third), rss.end());
  std::string trace;
  for (long r : rss) trace += " " + std::to_string(r / 1024);
  std::printf("service RSS (MiB, every 0.5 s):%s\n", trace.c_str());
  if (!kSanitized) {
    EXPECT_LT(last - middle, 8 * 1024) << "RSS kept growing under overload:" << trace;
  }
}

}  // namespace
}  // namespace curbside
