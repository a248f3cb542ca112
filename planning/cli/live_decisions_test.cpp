#include "curbside/planning/cli/live_decisions.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace curbside::planning {
namespace {

struct TextFile {
  std::string path;
  TextFile(const std::string& name, const std::string& body) {
    path = (std::filesystem::temp_directory_path() / ("live_decisions_test_" + name + "_" + std::to_string(::getpid())))
               .string();
    std::ofstream(path) << body;
  }
  ~TextFile() { std::remove(path.c_str()); }
};

// video_a: track_1 (label frames 16..19) and track_2-0 (16, 17); video_b: track_3 (16).
data::FeatureSplit split() {
  data::FeatureSplit sp;
  sp.name = "test";
  sp.keys = {{"video_a", "track_1", 16}, {"video_a", "track_1", 17},   {"video_a", "track_1", 18},
             {"video_a", "track_1", 19}, {"video_a", "track_2-0", 16}, {"video_a", "track_2-0", 17},
             {"video_b", "track_3", 16}};
  sp.n = static_cast<int64_t>(sp.keys.size());
  return sp;
}

const char* kManifest =
    "vehicle,frame_seq,video,frame_index\n"
    "0,1,video_a,15\n"
    "0,2,video_a,16\n"
    "0,3,video_a,17\n"
    "0,4,video_a,18\n"
    "1,1,video_c,15\n";  // another split's video

std::string ped(int track, const char* policy, const char* rule, double p_cal) {
  return "{\"track\":" + std::to_string(track) + ",\"policy\":\"" + policy + "\",\"rule\":\"" + rule +
         "\",\"action\":\"" + policy + "\",\"p_cal\":" + std::to_string(p_cal) + "}";
}
std::string decision(int seq, const char* status, const char* rule, double latency_us, const std::string& peds) {
  return "{\"type\":\"decision\",\"vehicle\":0,\"frame_seq\":" + std::to_string(seq) + ",\"status\":\"" + status +
         "\",\"latency_us\":" + std::to_string(latency_us) + ",\"rule\":\"" + rule + "\",\"pedestrians\":[" + peds +
         "]}\n";
}

Result<LiveDecisions> read(const std::string& log_body, const char* manifest = kManifest) {
  TextFile log("log", log_body), man("manifest", manifest);
  auto m = read_replay_manifest(man.path);
  if (!m) return m.status();
  return read_live_decisions(log.path, *m, split(), client::PolicyThresholds{});
}

TEST(LiveDecisions, AnsweredWindowsCarryThePlannersPolicyActionAndPCal) {
  auto live =
      read(decision(1, "OK", "crossing", 1000, ped(1, "GO", "clear", 0.1) + "," + ped(2, "YIELD", "crossing", 0.9)));
  ASSERT_TRUE(live.ok()) << live.status().to_string();
  EXPECT_EQ(live->windows[0].outcome, LiveOutcome::answered);
  EXPECT_EQ(live->windows[0].decision.action, PlanAction::go);
  EXPECT_EQ(live->windows[0].decision.rule, static_cast<int>(client::Rule::clear));
  EXPECT_FLOAT_EQ(live->windows[0].p_cal, 0.1f);
  EXPECT_EQ(live->windows[4].outcome, LiveOutcome::answered);  // track_2-0 is track id 2
  EXPECT_EQ(live->windows[4].decision.rule, static_cast<int>(client::Rule::crossing));
}

TEST(LiveDecisions, FramesWithoutALineAreCountedAsNoAnswerAndYielded) {
  auto live = read(decision(1, "OK", "clear", 1000, ped(1, "GO", "clear", 0.1) + "," + ped(2, "GO", "clear", 0.1)));
  ASSERT_TRUE(live.ok());
  EXPECT_EQ(live->frames_sent, 4);  // video_c is not in the split
  EXPECT_EQ(live->frames_answered, 1);
  EXPECT_EQ(live->windows[1].outcome, LiveOutcome::no_answer);
  EXPECT_EQ(live->windows[1].decision.action, PlanAction::yield);
  EXPECT_EQ(live->windows[1].decision.rule, kNoAnswerRule);
  EXPECT_EQ(live->outcomes[static_cast<size_t>(LiveOutcome::answered)], 2);
  EXPECT_EQ(live->outcomes[static_cast<size_t>(LiveOutcome::no_answer)], 4);  // frames 17-19 of track 1, 17 of track 2
  EXPECT_EQ(live->outcomes[static_cast<size_t>(LiveOutcome::not_sent)], 1);   // video_b was never replayed
}

// Frame 16 (seq 2) has no line: the windows that observed it (label frames 18 and 19 end at
// frames 17 and 18) may have been built over a gap; the one before it was not.
TEST(LiveDecisions, WindowsThatObservedAFrameWithoutALineAreMarked) {
  const std::string peds = ped(1, "GO", "clear", 0.1) + "," + ped(2, "GO", "clear", 0.1);
  auto live = read(decision(1, "OK", "clear", 1000, peds) + decision(3, "OK", "clear", 1000, peds) +
                   decision(4, "OK", "clear", 1000, ped(1, "GO", "clear", 0.1)));
  ASSERT_TRUE(live.ok()) << live.status().to_string();
  EXPECT_EQ(live->windows[0].outcome, LiveOutcome::answered);  // label 16: frames up to 15
  EXPECT_TRUE(live->windows[0].history_answered);
  EXPECT_EQ(live->windows[2].outcome, LiveOutcome::answered);  // label 18: frames up to 17
  EXPECT_FALSE(live->windows[2].history_answered);
  EXPECT_EQ(live->windows[3].outcome, LiveOutcome::answered);  // label 19: frames up to 18
  EXPECT_FALSE(live->windows[3].history_answered);
  EXPECT_EQ(live->windows[4].outcome, LiveOutcome::answered);  // track 2, label 16
  EXPECT_TRUE(live->windows[4].history_answered);
}

TEST(LiveDecisions, NonOkStatusesAreExpiredShedOrInvalidUnderFrameStatus) {
  auto live = read(
      decision(1, "EXPIRED", "frame_status", 1000, "") + decision(2, "OVERLOADED", "frame_status", 1000, "") +
      decision(3, "INVALID_ARGUMENT", "frame_status", 1000, "") + decision(4, "INTERNAL", "frame_status", 1000, ""));
  ASSERT_TRUE(live.ok());
  EXPECT_EQ(live->windows[0].outcome, LiveOutcome::expired);
  EXPECT_EQ(live->windows[4].outcome, LiveOutcome::expired);
  EXPECT_EQ(live->windows[1].outcome, LiveOutcome::shed);
  EXPECT_EQ(live->windows[2].outcome, LiveOutcome::invalid);
  EXPECT_EQ(live->windows[3].outcome, LiveOutcome::other_status);
  EXPECT_EQ(live->windows[2].decision.action, PlanAction::yield);
  EXPECT_EQ(live->windows[2].decision.rule, static_cast<int>(client::Rule::frame_status));
}

TEST(LiveDecisions, LateAnswersAreStaleAndFallbacksInForceAreCounted) {
  auto live = read(decision(1, "OK", "clear", 400'000, ped(1, "GO", "clear", 0.1)) +  // 400 ms > stale_ms 300
                   decision(2, "OK", "service_down", 1000, ped(1, "GO", "clear", 0.1)) +
                   decision(3, "OK", "service_state", 1000, ped(1, "GO", "clear", 0.1)) +
                   "{\"type\":\"fallback\",\"vehicle\":0,\"rule\":\"stale\"}\n");
  ASSERT_TRUE(live.ok());
  EXPECT_EQ(live->windows[0].outcome, LiveOutcome::stale);
  EXPECT_EQ(live->windows[0].decision.rule, static_cast<int>(client::Rule::stale));
  EXPECT_EQ(live->windows[1].outcome, LiveOutcome::service_down);
  EXPECT_EQ(live->windows[2].outcome, LiveOutcome::service_state);
  EXPECT_EQ(live->windows[2].decision.action, PlanAction::yield);
  EXPECT_EQ(live->windows[4].outcome, LiveOutcome::no_answer);  // track 2 missing from an OK frame
  EXPECT_EQ(live->fallback_lines.at("stale"), 1);
}

TEST(LiveDecisions, PedestriansWithNoWindowAreCountedApart) {
  auto live = read(decision(1, "OK", "clear", 1000, ped(1, "GO", "clear", 0.1) + "," + ped(9, "GO", "clear", 0.1)));
  ASSERT_TRUE(live.ok());
  EXPECT_EQ(live->unmatched_pedestrians, 1);
}

TEST(LiveDecisions, UnknownRuleIsRejectedNamingIt) {
  auto live = read(decision(1, "OK", "clear", 1000, ped(1, "GO", "sometimes", 0.1)));
  ASSERT_FALSE(live.ok());
  EXPECT_EQ(live.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(live.status().message().find("'sometimes'"), std::string::npos);
}

TEST(LiveDecisions, RepeatedManifestRowIsRejected) {
  auto live = read("", "vehicle,frame_seq,video,frame_index\n0,1,video_a,15\n0,1,video_a,16\n");
  ASSERT_FALSE(live.ok());
  EXPECT_EQ(live.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(live.status().message().find("appears twice"), std::string::npos);
}

TEST(ReplayManifest, BadHeaderAndCellsAreNamedByLine) {
  TextFile bad_header("h", "vehicle,seq\n"), bad_cell("c", "vehicle,frame_seq,video,frame_index\n0,x,video_a,1\n");
  auto h = read_replay_manifest(bad_header.path);
  ASSERT_FALSE(h.ok());
  EXPECT_NE(h.status().message().find("line 1"), std::string::npos);
  auto c = read_replay_manifest(bad_cell.path);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("line 2"), std::string::npos);
  EXPECT_EQ(read_replay_manifest("/nonexistent/manifest.csv").status().code(), ErrorCode::not_found);
}

}  // namespace
}  // namespace curbside::planning
