// curbsided on curbside/observations over real DDS (loopback): a synthetic video's raw
// per-frame observations are featurised by the service (the vehicle's StreamingExtractor on its
// worker) and every p_cal it answers equals the offline pipeline's — FeatureExtractor on the PSI
// tree's windows, then the engine — within 1e-5; pedestrians with fewer than 15 frames are
// answered ABSTAIN / REASON_INSUFFICIENT_HISTORY; bad observations are answered
// INVALID_ARGUMENT naming the field while the vehicle's tracks and another vehicle carry on.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "curbside/clients/client_test_tree.hpp"
#include "curbside/clients/observation_publisher.hpp"
#include "curbside/data/feature_extractor.hpp"
#include "curbside/data/psi_reader.hpp"
#include "tests/service/service_harness.hpp"
#include "tests/streaming/offline_pipeline.hpp"
#include "tests/streaming/psi_video_stream.hpp"

namespace curbside::testing {
namespace {

using namespace std::chrono_literals;

// One vehicle's observations are paced so that the service's KEEP_LAST 4 reader loses none: 3 ms
// apart in Release; at the vehicles' own 30 Hz under a sanitizer, where featurising a frame takes
// many times longer (at 3 ms, ThreadSanitizer's service answered 363 of 434 and 10 of 82).
#ifdef CURBSIDE_SANITIZED  // set by the build in sanitizer trees (cmake/CurbsideTesting.cmake)
constexpr auto kObservationPace = 33ms;
#else
constexpr auto kObservationPace = 3ms;
#endif

// The frame_seqs of `vehicle` in [1, last] that no answer carries, for a failure message:
// where in the stream a loss sits (start, middle, tail) tells discovery from intake.
std::string unanswered(const std::vector<msg::IntentFrame>& answers, uint32_t vehicle, uint64_t last) {
  std::set<uint64_t> seen;
  for (const auto& a : answers)
    if (a.vehicle_id() == vehicle) seen.insert(a.frame_seq());
  std::string out;
  for (uint64_t s = 1; s <= last; ++s)
    if (!seen.count(s)) out += (out.empty() ? "" : " ") + std::to_string(s);
  return "unanswered frame_seqs of vehicle " + std::to_string(vehicle) + ": " + (out.empty() ? "none" : out);
}

// The service's own counts, from its latest status: a loss the service saw is `skipped`.
std::string service_counts(const std::vector<msg::ServiceStatus>& statuses) {
  if (statuses.empty()) return "no status received";
  const msg::ServiceStatus& st = statuses.back();
  return "service: received " + std::to_string(st.received()) + ", answered " + std::to_string(st.answered()) +
         ", skipped " + std::to_string(st.skipped()) + ", shed " + std::to_string(st.shed()) + ", middleware_dropped " +
         std::to_string(st.middleware_dropped());
}

// The clients' synthetic tiny tree (written once under the build tree, shared by processes).
const data::PsiDataset& tiny_dataset() { return client::testing::tiny_dataset(); }

uint64_t now_ns() {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

// What a vehicle publishes for one extractor frame, stamped now (the service's stamp window).
msg::ObservationFrame to_idl(const data::ObservationFrame& f, uint32_t vehicle, uint64_t seq, uint64_t stamp_ns) {
  data::ObservationFrame stamped = f;
  stamped.stamp_ns = static_cast<int64_t>(stamp_ns);
  msg::ObservationFrame o;
  const Status s = client::ObservationPublisher::to_sample(vehicle, seq, stamped, o);
  EXPECT_TRUE(s.ok()) << s.to_string();
  return o;
}

class ServiceObservations : public ::testing::Test {
 protected:
  void SetUp() override {
    const data::PsiDataset& ds = tiny_dataset();
    ASSERT_FALSE(ds.videos.empty());
    auto fx = data::FeatureExtractor::fit(ds, data::Split::train, {});
    ASSERT_TRUE(fx.ok()) << fx.status().to_string();
    fx_ = std::make_unique<data::FeatureExtractor>(std::move(*fx));
    bundle_ = observations_bundle(*fx_, "service_observations");
    h_.use_model(bundle_);
    h_.enable_observations();
    // deadline off: a loaded machine must not turn answers EXPIRED (parity is what is tested).
    ASSERT_TRUE(h_.start({"--workers", "2", "--deadline-ms", "0"}));
  }
  void TearDown() override {
    EXPECT_TRUE(h_.service().send_signal(SIGTERM));
    EXPECT_EQ(h_.service().wait_for_exit(30s), 0) << h_.service().output();
    h_.stop_readers();
    std::error_code ec;
    std::filesystem::remove_all(bundle_, ec);
  }

  ServiceHarness h_;
  std::unique_ptr<data::FeatureExtractor> fx_;
  std::string bundle_;
};

TEST_F(ServiceObservations, EveryPCalOfASyntheticVideoEqualsTheOfflinePipelines) {
  const data::PsiDataset& ds = tiny_dataset();
  const int video = busiest_video(ds);
  const auto offline = offline_p_cal(ds, *fx_, h_.model(), video);
  ASSERT_FALSE(offline.empty());

  PsiVideoStream stream(ds.videos[static_cast<size_t>(video)]);
  const int n_frames = stream.num_frames();
  uint64_t stamp = 0;
  for (int f = 0; f < n_frames; ++f) {
    stamp = std::max(stamp + 1, now_ns());
    ASSERT_TRUE(h_.write_observation(to_idl(stream.frame(f), 5, static_cast<uint64_t>(f + 1), stamp)));
    std::this_thread::sleep_for(kObservationPace);
  }
  ASSERT_TRUE(h_.wait_for_answers(static_cast<size_t>(n_frames), 60s))
      << h_.answer_count() << " of " << n_frames << " answered; "
      << unanswered(h_.answers(), 5, static_cast<uint64_t>(n_frames)) << "; " << service_counts(h_.statuses()) << "\n"
      << h_.service().output();

  size_t matched = 0, short_history = 0;
  for (const msg::IntentFrame& a : h_.answers()) {
    ASSERT_EQ(a.status(), msg::STATUS_OK) << a.status_message();
    const int f = static_cast<int>(a.frame_seq()) - 1;
    for (const msg::PedestrianIntent& p : a.pedestrians()) {
      if (p.reason() == msg::REASON_INSUFFICIENT_HISTORY) {
        EXPECT_EQ(p.decision(), msg::DECISION_ABSTAIN);
        EXPECT_EQ(p.p_cal(), 0.5f);
        ++short_history;
        continue;
      }
      EXPECT_GE(f, 14) << "a window needs 15 frames";
      const auto it = offline.find({static_cast<int>(p.track_id()), f});
      if (it == offline.end()) continue;  // streaming-only window (no label frame offline)
      EXPECT_NEAR(p.p_cal(), it->second, 1e-5) << "track " << p.track_id() << " frame " << f;
      ++matched;
    }
  }
  EXPECT_EQ(matched, offline.size()) << "every offline window of the video is answered";
  EXPECT_GT(short_history, 0u);
  std::printf("video %d: %d frames, %zu offline windows matched, %zu short-history rows\n", video, n_frames, matched,
              short_history);
}

TEST_F(ServiceObservations, BadObservationsAreRefusedByNameAndHarmNeitherTheVehicleNorAnother) {
  const data::PsiDataset& ds = tiny_dataset();
  const int video = busiest_video(ds);
  PsiVideoStream stream(ds.videos[static_cast<size_t>(video)]);
  const int n_frames = std::min(stream.num_frames(), 40);
  std::map<uint64_t, std::string> expected;  // frame_seq of vehicle 6 -> the message of a refusal
  uint64_t stamp = 0, seq6 = 0;
  size_t sent = 0;
  for (int f = 0; f < n_frames; ++f) {
    stamp = std::max(stamp + 1, now_ns());
    const msg::ObservationFrame good = to_idl(stream.frame(f), 6, ++seq6, stamp);
    if (f == 20 && !good.road_users().empty()) {
      // Between two good frames: each bad kind once, each answered by name.
      msg::ObservationFrame nan_box = good;
      nan_box.frame_seq(++seq6);
      nan_box.road_users()[0].box().x1(std::nanf(""));
      expected[seq6] = "observation.road_users[0].box: x1 is not finite";
      msg::ObservationFrame backwards = good;
      backwards.frame_seq(++seq6);
      backwards.frame_index(static_cast<uint64_t>(f - 5));
      expected[seq6] = "frame_index";
      msg::ObservationFrame bad_class = good;
      bad_class.frame_seq(++seq6);
      bad_class.road_users()[0].object_class(static_cast<msg::ObjectClass>(40));
      expected[seq6] = "observation.road_users[0].object_class: 40 is not an ObjectClass";
      msg::ObservationFrame other_class = good;  // a live track id reused by another class
      other_class.frame_seq(++seq6);
      const bool was_pedestrian = good.road_users()[0].object_class() == msg::OBJECT_PEDESTRIAN;
      other_class.road_users()[0].object_class(was_pedestrian ? msg::OBJECT_CAR : msg::OBJECT_PEDESTRIAN);
      expected[seq6] = "observation.road_users[0].type: track ";
      for (msg::ObservationFrame* b : {&nan_box, &backwards, &bad_class, &other_class}) {
        stamp = std::max(stamp + 1, now_ns());
        b->source_stamp_ns(stamp);
        ASSERT_TRUE(h_.write_observation(*b));
        ++sent;
        std::this_thread::sleep_for(kObservationPace);
      }
      continue;  // frame f itself is not sent: the refused ones took no state, so this is a gap
    }
    ASSERT_TRUE(h_.write_observation(good));
    // Another vehicle, same frames, all good.
    ASSERT_TRUE(h_.write_observation(to_idl(stream.frame(f), 7, static_cast<uint64_t>(f + 1), stamp)));
    sent += 2;
    std::this_thread::sleep_for(kObservationPace);
  }
  ASSERT_TRUE(h_.wait_for_answers(sent, 60s))
      << h_.answer_count() << " of " << sent << " answered; " << unanswered(h_.answers(), 6, seq6) << "; "
      << unanswered(h_.answers(), 7, static_cast<uint64_t>(n_frames)) << "; " << service_counts(h_.statuses()) << "\n"
      << h_.service().output();
  size_t refused = 0;
  for (const msg::IntentFrame& a : h_.answers()) {
    const auto it = a.vehicle_id() == 6 ? expected.find(a.frame_seq()) : expected.end();
    if (it != expected.end()) {
      EXPECT_EQ(a.status(), msg::STATUS_INVALID_ARGUMENT);
      EXPECT_NE(std::string(a.status_message()).find(it->second), std::string::npos)
          << a.status_message() << " should name " << it->second;
      ++refused;
    } else {
      EXPECT_EQ(a.status(), msg::STATUS_OK)
          << "vehicle " << a.vehicle_id() << " seq " << a.frame_seq() << ": " << a.status_message();
    }
  }
  EXPECT_EQ(refused, expected.size());
}

}  // namespace
}  // namespace curbside::testing
