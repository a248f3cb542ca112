// Golden: curbside-data on the fixture trees and on a saved feature dataset.
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "data/feature_dataset.hpp"
#include "data/prediction_json.hpp"

namespace curbside::data {
namespace {

namespace fs = std::filesystem;

std::string run(const std::string& command, int* exit_code) {
  std::string out;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr) return out;
  std::array<char, 512> buf{};
  while (fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
  const int rc = pclose(p);
  *exit_code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return out;
}

const std::string kTool = std::string(CURBSIDE_BINARY_DIR) + "/bin/curbside-data";
const std::string kFixtures = std::string(CURBSIDE_TEST_DATA_DIR) + "/psi/";

TEST(CurbsideDataScan, ReportsTheFixtureTreeAndWritesOfficialGt) {
  const fs::path out = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" / "scan_gt";
  fs::remove_all(out);
  fs::create_directories(out);
  int rc = -1;
  const std::string text = run(kTool + " scan " + kFixtures + "good --gt-out " + out.string(), &rc);
  EXPECT_EQ(rc, 0) << text;
  // train: video_0001 (4 segments, 13 samples) + video_0002 (2 segments, 12 samples).
  EXPECT_NE(text.find("train: 2 videos, 6 segments, 25 samples"), std::string::npos) << text;
  EXPECT_NE(text.find("val: 1 videos, 1 segments, 6 samples, 6 cross (100.0 %)"), std::string::npos) << text;
  auto gt = read_intent_json((out / "val_intent_gt.json").string());
  ASSERT_TRUE(gt.ok()) << gt.status().to_string();
  // video_0003 track_2 frames 60-80: GT keys 75 … 80 (f_first + 15 … f_last).
  const auto& frames = gt->at("video_0003").at("track_2");
  ASSERT_EQ(frames.size(), 6u);
  EXPECT_EQ(frames.begin()->first, "75");
  EXPECT_EQ(frames.rbegin()->first, "80");
  EXPECT_EQ(*frames.at("75").intent_prob, 0.5);
  EXPECT_EQ(*frames.at("75").disagreement, 0.5);
  fs::remove_all(out);
}

TEST(CurbsideDataScan, SkipBadListsDamagedVideosAndExitsZero) {
  int rc = -1;
  const std::string text = run(kTool + " scan " + kFixtures + "bad --skip-bad", &rc);
  EXPECT_EQ(rc, 0);
  EXPECT_NE(text.find("skipped: 8 video(s)"), std::string::npos) << text;
  EXPECT_NE(text.find("video_0104: invalid_argument: "), std::string::npos) << text;
}

TEST(CurbsideDataScan, DamagedTreeWithoutSkipBadExitsOne) {
  int rc = -1;
  const std::string text = run(kTool + " scan " + kFixtures + "bad", &rc);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(text.find("video_0101/pedestrian_intent.json: cannot open file"), std::string::npos) << text;
}

TEST(CurbsideDataCli, BadArgumentsExitTwo) {
  int rc = -1;
  EXPECT_NE(run(kTool, &rc).find("missing command"), std::string::npos);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(run(kTool + " scan", &rc).find("missing ROOT"), std::string::npos);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(run(kTool + " scan x --threads 0", &rc).find("--threads needs a number"), std::string::npos);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(run(kTool + " frobnicate", &rc).find("unknown command 'frobnicate'"), std::string::npos);
  EXPECT_EQ(rc, 2);
  run(kTool + " --help", &rc);
  EXPECT_EQ(rc, 0);
}

TEST(CurbsideDataInspect, PrintsCountsAndFeatureStats) {
  auto schema = FeatureSchema::create("t", {{"looking", Stream::attention, "1", ""}, {"height", Stream::positional, "px", ""},
                                            {"speed", Stream::situational, "km/h", ""}},
                                      {{Stream::attention, 0, Stream::positional, 0}});
  ASSERT_TRUE(schema.ok());
  FeatureDataset ds;
  ds.schema = *schema;
  FeatureSplit s;
  s.name = "val";
  s.n = 2;
  s.attention = {1, 0};
  s.positional = {100, 50};
  s.situational = {30, 10};
  s.label = {1, 0};
  s.soft_label = {0.8f, 0.2f};
  s.disagreement = {0.2f, 0.2f};
  s.keys = {{"video_0112", "track_1", 20}, {"video_0112", "track_1", 21}};
  ds.splits = {s};
  const fs::path dir = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" / "inspect_ds";
  fs::remove_all(dir);
  ASSERT_TRUE(save_feature_dataset(ds, dir.string()).ok());
  int rc = -1;
  std::string text = run(kTool + " inspect " + dir.string(), &rc);
  EXPECT_EQ(rc, 0) << text;
  EXPECT_NE(text.find("split val: 2 samples, 1 cross (50.0 %)"), std::string::npos) << text;
  EXPECT_NE(text.find("height"), std::string::npos) << text;  // mean 75 of 100 and 50
  EXPECT_NE(text.find("75"), std::string::npos) << text;
  fs::resize_file(dir / "val.situational.f32", 4);
  text = run(kTool + " inspect " + dir.string(), &rc);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(text.find("val.situational.f32: 4 bytes"), std::string::npos) << text;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace curbside::data
