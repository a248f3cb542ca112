// foreign_observations_test: a producer that is not Curbside (issue 24). curbside-foreign-producer
// (producer/: Cyclone DDS, idlc types, no Curbside library) publishes the raw observations of a
// synthetic PSI video on curbside/observations at 30 Hz and reads the answers on curbside/intent;
// every p_cal it read equals the offline pipeline's (FeatureExtractor on the tree's windows, then
// the engine: what `curbside-infer` computes from the extracted features) within 1e-5, pedestrians
// with fewer than 15 frames are ABSTAIN / REASON_INSUFFICIENT_HISTORY, and two bad observations
// sent in the middle (a NaN box, a frame_index going backwards) are answered INVALID_ARGUMENT by
// name while the vehicle's later frames stay exact. README.md, "The foreign producer".
#include <signal.h>
#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "curbside/clients/client_test_tree.hpp"
#include "curbside/data/psi_observation_stream.hpp"
#include "tests/foreign/observation_script.hpp"
#include "tests/service/service_harness.hpp"
#include "tests/streaming/offline_pipeline.hpp"

namespace curbside::testing {
namespace {

using namespace std::chrono_literals;

constexpr uint32_t kVehicle = 5;
constexpr int kPeriodUs = 33333;  // the camera's 30 Hz, in every build flavour
constexpr int kBadFrom = 20;      // the bad observations go before the first frame from here with a road user

// One row of the producer's CSV (producer/answers.c).
struct AnswerRow {
  uint32_t vehicle = 0;
  uint64_t frame_seq = 0;
  std::string status;
  bool has_pedestrian = false;  // false: an answer without pedestrians (refused, or an empty scene)
  uint32_t track_id = 0;
  float p_cal = 0;
  std::string decision, reason, message;
};

// The CSV's rows; a row that does not parse fails the test.
std::vector<AnswerRow> read_answers(const std::string& path) {
  std::vector<AnswerRow> rows;
  std::ifstream in(path);
  std::string line;
  EXPECT_TRUE(std::getline(in, line)) << path << " is empty";
  EXPECT_EQ(line, "vehicle,frame_seq,status,track_id,p_cal,decision,reason,message");
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    size_t at = 0;
    for (int k = 0; k < 7; ++k) {  // seven plain fields, then the quoted message
      const size_t comma = line.find(',', at);
      if (comma == std::string::npos) break;
      f.push_back(line.substr(at, comma - at));
      at = comma + 1;
    }
    const std::string quoted = line.substr(std::min(at, line.size()));
    if (f.size() != 7 || quoted.size() < 2 || quoted.front() != '"' || quoted.back() != '"') {
      ADD_FAILURE() << "malformed CSV row: " << line;
      continue;
    }
    AnswerRow r;
    r.vehicle = static_cast<uint32_t>(std::stoul(f[0]));
    r.frame_seq = std::stoull(f[1]);
    r.status = f[2];
    r.has_pedestrian = !f[3].empty();
    if (r.has_pedestrian) {
      r.track_id = static_cast<uint32_t>(std::stoul(f[3]));
      r.p_cal = std::stof(f[4]);
      r.decision = f[5];
      r.reason = f[6];
    }
    for (size_t i = 1; i + 1 < quoted.size(); ++i) {
      r.message += quoted[i];
      if (quoted[i] == '"') ++i;  // "" is one quote
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string tail(const std::string& text, size_t n = 6000) {
  return text.size() <= n ? text : text.substr(text.size() - n);
}

class ForeignObservations : public ::testing::Test {
 protected:
  void SetUp() override {
    const data::PsiDataset& ds = client::testing::tiny_dataset();
    ASSERT_FALSE(ds.videos.empty());
    auto fx = data::FeatureExtractor::fit(ds, data::Split::train, {});
    ASSERT_TRUE(fx.ok()) << fx.status().to_string();
    fx_ = std::make_unique<data::FeatureExtractor>(std::move(*fx));
    bundle_ = observations_bundle(*fx_, "foreign_observations");
    work_ = std::string(CURBSIDE_BINARY_DIR) + "/test-tmp/foreign_observations." + std::to_string(::getpid());
    std::filesystem::create_directories(work_);
    h_.use_model(bundle_);
    // Deadline off: a loaded machine must not turn answers EXPIRED (parity is what is tested).
    // No Fast DDS observations writer: the Cyclone producer is the only one, and warms up itself.
    ASSERT_TRUE(h_.start({"--workers", "2", "--deadline-ms", "0"}));
  }
  void TearDown() override {
    EXPECT_TRUE(h_.service().send_signal(SIGTERM));
    EXPECT_EQ(h_.service().wait_for_exit(30s), 0) << tail(h_.service().output());
    h_.stop_readers();
    std::error_code ec;
    std::filesystem::remove_all(bundle_, ec);
    if (!HasFailure()) std::filesystem::remove_all(work_, ec);  // kept for a look after a failure
  }

  // Runs the producer on `script`; its exit code, with its output printed.
  int run_producer(const std::string& script, size_t n_frames) {
    const std::string script_path = work_ + "/video.obs";
    std::ofstream(script_path) << script;
    EXPECT_EQ(setenv("CYCLONEDDS_URI", "file://" CURBSIDE_FOREIGN_CYCLONE_CONFIG, 1), 0);
    auto spawned = ChildProcess::spawn({build_binary("curbside-foreign-producer"), "--script", script_path, "--csv",
                                        csv_path(), "--period-us", std::to_string(kPeriodUs)});
    EXPECT_TRUE(spawned.ok()) << spawned.status().to_string();
    if (!spawned.ok()) return -1;
    // The producer bounds itself: 30 s to match, 30 s to warm up, the frames, 30 s for the answers.
    const auto bound = std::chrono::seconds(100) + std::chrono::microseconds(kPeriodUs) * n_frames;
    const int rc = (*spawned)->wait_for_exit(std::chrono::duration_cast<std::chrono::milliseconds>(bound));
    std::printf("--- curbside-foreign-producer (exit %d):\n%s", rc, tail((*spawned)->output()).c_str());
    return rc;
  }
  std::string csv_path() const { return work_ + "/answers.csv"; }

  ServiceHarness h_;
  std::unique_ptr<data::FeatureExtractor> fx_;
  std::string bundle_, work_;
};

TEST_F(ForeignObservations, EveryPCalACycloneProducerReadsEqualsTheOfflinePipelines) {
  const data::PsiDataset& ds = client::testing::tiny_dataset();
  const int video = busiest_video(ds);
  const auto offline = offline_p_cal(ds, *fx_, h_.model(), video);
  ASSERT_FALSE(offline.empty());

  // Arrange: the video as vehicle 5's observations, one per frame; before the first frame from
  // kBadFrom on that has a road user, two bad ones of the same frame (refused whole: no state
  // taken, so the good frame that follows them continues every track).
  data::PsiObservationStream stream(ds.videos[static_cast<size_t>(video)]);
  std::string script = observation_script_header();
  std::map<uint64_t, int64_t> frame_of;         // frame_seq -> frame_index, of every frame sent
  std::map<uint64_t, std::string> refused_for;  // frame_seq of a bad observation -> what its refusal names
  uint64_t seq = 0;
  int bad_frame = -1;
  for (int f = 0; f < stream.num_frames(); ++f) {
    const data::ObservationFrame& good = stream.frame(f);
    if (refused_for.empty() && f >= kBadFrom && good.n_road_users > 0) {
      std::vector<data::RoadUser> users(good.road_users, good.road_users + good.n_road_users);
      users[0].box.x1 = std::nanf("");
      data::ObservationFrame nan_box = good;
      nan_box.road_users = users.data();
      append_observation(script, kVehicle, ++seq, nan_box);
      frame_of[seq] = f;
      refused_for[seq] = "observation.road_users[0].box: x1 is not finite";
      bad_frame = f;
      data::ObservationFrame backwards = good;
      backwards.frame_index = f - 5;
      append_observation(script, kVehicle, ++seq, backwards);
      frame_of[seq] = f - 5;
      refused_for[seq] = "observation.frame_index: " + std::to_string(f - 5) + " does not follow the last frame " +
                         std::to_string(f - 1);
    }
    append_observation(script, kVehicle, ++seq, good);
    frame_of[seq] = f;
  }
  ASSERT_EQ(refused_for.size(), 2u) << "no frame from " << kBadFrom << " on has a road user";

  // Act.
  const int rc = run_producer(script, frame_of.size());
  ASSERT_EQ(rc, 0) << "curbside-foreign-producer failed (1 set-up or script, 2 never matched or never warmed up, 3 "
                      "a malformed answer, 4 frames unanswered; -1 still running at the test's bound)\n--- curbsided:\n"
                   << tail(h_.service().output());

  // Assert: every frame answered once, the bad ones by name, every other one OK and exact.
  const std::vector<AnswerRow> rows = read_answers(csv_path());
  std::set<uint64_t> answered;
  size_t matched = 0, short_history = 0, refused = 0;
  std::map<std::pair<uint64_t, uint32_t>, float> cyclone_p_cal;  // (frame_seq, track) -> p_cal
  for (const AnswerRow& r : rows) {
    ASSERT_EQ(r.vehicle, kVehicle);
    ASSERT_TRUE(frame_of.count(r.frame_seq)) << "an answer to frame_seq " << r.frame_seq << ", never sent";
    answered.insert(r.frame_seq);
    if (refused_for.count(r.frame_seq)) {
      EXPECT_EQ(r.status, "INVALID_ARGUMENT") << "frame_seq " << r.frame_seq;
      EXPECT_NE(r.message.find(refused_for[r.frame_seq]), std::string::npos)
          << r.message << " should name " << refused_for[r.frame_seq];
      ++refused;
      continue;
    }
    ASSERT_EQ(r.status, "OK") << "frame_seq " << r.frame_seq << ": " << r.message;
    if (!r.has_pedestrian) continue;
    cyclone_p_cal[{r.frame_seq, r.track_id}] = r.p_cal;
    const int f = static_cast<int>(frame_of[r.frame_seq]);
    if (r.reason == "INSUFFICIENT_HISTORY") {
      EXPECT_EQ(r.decision, "ABSTAIN");
      EXPECT_EQ(r.p_cal, 0.5f);
      ++short_history;
      continue;
    }
    EXPECT_GE(f, 14) << "a window needs 15 frames";
    const auto it = offline.find({static_cast<int>(r.track_id), f});
    if (it == offline.end()) continue;  // a streaming-only window (no label frame offline)
    EXPECT_NEAR(r.p_cal, it->second, 1e-5) << "track " << r.track_id << " frame " << f;
    ++matched;
  }
  EXPECT_EQ(answered.size(), frame_of.size()) << "every frame sent is answered";
  EXPECT_EQ(refused, refused_for.size());
  EXPECT_EQ(matched, offline.size()) << "every offline window of the video is answered";
  EXPECT_GT(short_history, 0u);

  // Our own Fast DDS reader saw the same answers: the two implementations decode them alike.
  ASSERT_TRUE(h_.wait_for_answers(frame_of.size(), 10s)) << h_.answer_count() << " of " << frame_of.size();
  size_t compared = 0;
  for (const msg::IntentFrame& a : h_.answers()) {
    if (a.vehicle_id() != kVehicle || a.status() != msg::STATUS_OK) continue;
    for (const msg::PedestrianIntent& p : a.pedestrians()) {
      const auto it = cyclone_p_cal.find({a.frame_seq(), p.track_id()});
      ASSERT_NE(it, cyclone_p_cal.end()) << "frame_seq " << a.frame_seq() << " track " << p.track_id();
      EXPECT_EQ(it->second, p.p_cal());
      ++compared;
    }
  }
  EXPECT_EQ(compared, cyclone_p_cal.size());
  std::printf(
      "video %d: %zu frames sent by Cyclone, %zu answered, %zu offline windows matched, %zu short-history rows, "
      "%zu refused by name (before frame %d)\n",
      video, frame_of.size(), answered.size(), matched, short_history, refused, bad_frame);
}

}  // namespace
}  // namespace curbside::testing
