// Golden: the official val prediction scored against the official val GT (FORMAT.md §9.1 [DATA]).
#include <algorithm>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "curbside/data/prediction_json.hpp"
#include "curbside/data/psi_eval.hpp"
#include "tests/support/run_command.hpp"

namespace curbside::data {
namespace {

const std::string kData = std::string(CURBSIDE_SHARED_DIR) + "/psi/data/";

TEST(OfficialValFiles, IntentScoresMatchTheOfficialScript) {
  auto gt = read_intent_json(kData + "val_intent_gt.json");
  ASSERT_TRUE(gt.ok()) << gt.status().to_string();
  auto pred = read_intent_json(kData + "val_intent_prediction.json");
  ASSERT_TRUE(pred.ok()) << pred.status().to_string();
  auto s = evaluate_intent(*gt, *pred);
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  EXPECT_EQ(s->confusion.counts, (std::vector<std::vector<int64_t>>{{2629, 1053}, {5744, 5496}}));
  EXPECT_EQ(s->confusion.n, 14922);
  EXPECT_EQ(format_intent_score(*s),
            "samples 14922\nAcc 0.544498\nmacro_F1 0.527039\nmAcc 0.601491\n"
            "confusion [[2629,1053],[5744,5496]] (rows = GT 0,1; columns = predicted)\n");
  EXPECT_EQ(gt->size(), 35u);
  size_t segments = 0;
  for (const auto& [video, tracks] : *gt) segments += tracks.size();
  EXPECT_EQ(segments, 101u);
}

TEST(OfficialValFiles, DrivingPredictionIdenticalToGtScoresOne) {
  auto gt = read_driving_json(kData + "val_driving_gt.json");
  ASSERT_TRUE(gt.ok()) << gt.status().to_string();
  auto pred = read_driving_json(kData + "val_driving_prediction.json");
  ASSERT_TRUE(pred.ok()) << pred.status().to_string();
  auto s = evaluate_driving(*gt, *pred);
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  EXPECT_EQ(s->speed.n, 12358);
  // GT counts per FORMAT.md §9.2: speed 0: 4255, 1: 6578, 2: 1525 (a perfect prediction's diagonal).
  EXPECT_EQ(s->speed.counts[0][0], 4255);
  EXPECT_EQ(s->speed.counts[1][1], 6578);
  EXPECT_EQ(s->speed.counts[2][2], 1525);
  EXPECT_DOUBLE_EQ(s->score, 1.0);
}

// What the sample builder must reproduce (FORMAT.md §6.1 / §9.1): every GT segment is one
// contiguous run of label frames f_first+15 … f_last, named track_N or track_N-k, labelled by the
// mean rule intent = (intent_prob >= 0.5). The fixture test GoodTree.WindowsLabelTheSixteenthFrame
// checks that our builder emits exactly such keys.
TEST(OfficialValFiles, GtSegmentsAreContiguousRunsLabelledByTheMeanRule) {
  auto gt = read_intent_json(kData + "val_intent_gt.json");
  ASSERT_TRUE(gt.ok()) << gt.status().to_string();
  size_t half = 0, ones = 0;
  for (const auto& [video, tracks] : *gt) {
    for (const auto& [track, frames] : tracks) {
      ASSERT_EQ(track.rfind("track_", 0), 0u) << video << "." << track;
      std::vector<int> ids;
      for (const auto& [frame, r] : frames) {
        ids.push_back(std::stoi(frame));
        ASSERT_TRUE(r.intent_prob.has_value());
        EXPECT_EQ(r.intent, *r.intent_prob >= 0.5 ? 1.0 : 0.0) << video << "." << track << "." << frame;
        half += *r.intent_prob == 0.5 && r.disagreement == 1.0 ? 1 : 0;
        ones += r.intent == 1 ? 1 : 0;
      }
      std::sort(ids.begin(), ids.end());
      EXPECT_EQ(ids.back() - ids.front() + 1, static_cast<int>(ids.size())) << video << "." << track;
      EXPECT_GE(ids.front(), 15) << video << "." << track;  // f_first + 15 with f_first >= 0
    }
  }
  EXPECT_EQ(ones, 11240u);  // FORMAT.md §9.1
  EXPECT_EQ(half, 1522u);   // FORMAT.md §6.1: 1,522 samples with prob 0.5 and disagreement 1
}

using curbside::testing::run_command;

const std::string kEvalPsiTool = std::string(CURBSIDE_BINARY_DIR) + "/bin/curbside-eval-psi";

TEST(EvalPsiCli, PrintsTheOfficialNumbers) {
  int rc = -1;
  const std::string out = run_command(
      kEvalPsiTool + " --gt " + kData + "val_intent_gt.json --pred " + kData + "val_intent_prediction.json", &rc);
  EXPECT_EQ(rc, 0);
  EXPECT_NE(out.find("macro_F1 0.527039\n"), std::string::npos) << out;
  EXPECT_NE(out.find("Acc 0.544498\n"), std::string::npos) << out;
  EXPECT_NE(out.find("mAcc 0.601491\n"), std::string::npos) << out;
  EXPECT_NE(out.find("confusion [[2629,1053],[5744,5496]]"), std::string::npos) << out;
}

TEST(EvalPsiCli, MissingArgumentExitsTwo) {
  int rc = -1;
  const std::string out = run_command(kEvalPsiTool + " --gt x.json", &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("curbside-eval-psi: --pred is required (see --help)\n"), std::string::npos) << out;
}

TEST(EvalPsiCli, MissingFileExitsOneNamingIt) {
  int rc = -1;
  const std::string out = run_command(kEvalPsiTool + " --gt /nonexistent/gt.json --pred x.json", &rc);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(out.find("/nonexistent/gt.json: cannot open file"), std::string::npos) << out;
}

}  // namespace
}  // namespace curbside::data
