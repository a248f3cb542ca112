// Golden: curbside-data on the fixture trees and on a saved feature dataset.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "curbside/data/feature_dataset.hpp"
#include "curbside/data/prediction_json.hpp"
#include "tests/support/run_command.hpp"

namespace curbside::data {
namespace {

namespace fs = std::filesystem;

using curbside::testing::run_command;

const std::string kDataTool = std::string(CURBSIDE_BINARY_DIR) + "/bin/curbside-data";
const std::string kFixtures = std::string(CURBSIDE_TEST_DATA_DIR) + "/psi/";

TEST(CurbsideDataScan, ReportsTheFixtureTreeAndWritesOfficialGt) {
  const fs::path out = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" / "scan_gt";
  fs::remove_all(out);
  fs::create_directories(out);
  int rc = -1;
  const std::string text = run_command(kDataTool + " scan " + kFixtures + "good --gt-out " + out.string(), &rc);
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
  // The exported GT is a valid competition file: scored against itself it is perfect.
  const std::string eval = std::string(CURBSIDE_BINARY_DIR) + "/bin/curbside-eval-psi";
  const std::string gt_file = (out / "train_intent_gt.json").string();
  const std::string score = run_command(eval + " --gt " + gt_file + " --pred " + gt_file, &rc);
  EXPECT_EQ(rc, 0) << score;
  EXPECT_NE(score.find("samples 25\nAcc 1.000000\nmacro_F1 1.000000\nmAcc 1.000000\n"), std::string::npos) << score;
  fs::remove_all(out);
}

TEST(CurbsideDataScan, SkipBadListsDamagedVideosAndExitsZero) {
  int rc = -1;
  const std::string text = run_command(kDataTool + " scan " + kFixtures + "bad --skip-bad", &rc);
  EXPECT_EQ(rc, 0);
  EXPECT_NE(text.find("skipped: 8 video(s)"), std::string::npos) << text;
  EXPECT_NE(text.find("video_0104: invalid_argument: "), std::string::npos) << text;
}

TEST(CurbsideDataScan, DamagedTreeWithoutSkipBadExitsOne) {
  int rc = -1;
  const std::string text = run_command(kDataTool + " scan " + kFixtures + "bad", &rc);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(text.find("video_0101/pedestrian_intent.json: cannot open file"), std::string::npos) << text;
}

TEST(CurbsideDataExtract, FixtureTreeGivesOneRowPerWindowWithItsKeyAndLabel) {
  const fs::path out = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" / "extract_fixture";
  fs::remove_all(out);
  int rc = -1;
  const std::string text =
      run_command(kDataTool + " extract " + kFixtures + "good --out " + out.string() + " --threads 2", &rc);
  ASSERT_EQ(rc, 0) << text;
  EXPECT_NE(text.find("wrote train: 25 samples\n"), std::string::npos) << text;  // no sidecar: no posterior
  auto ds = load_feature_dataset(out.string());
  ASSERT_TRUE(ds.ok()) << ds.status().to_string();
  const FeatureSplit& val = ds->split("val");
  ASSERT_EQ(val.n, 6);  // video_0003 track_2, frames 75..80
  EXPECT_TRUE(val.bayes_posterior.empty());
  EXPECT_TRUE(val.shifted.empty());
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(val.keys[i].video, "video_0003");
    EXPECT_EQ(val.keys[i].track, "track_2");
    EXPECT_EQ(val.keys[i].frame, 75 + i);
    EXPECT_EQ(val.label[i], 1.0f);
    // 75, 76: one of two annotators still not_cross -> 0.5 / 0.5; 77..80: 1 / 0.
    EXPECT_EQ(val.soft_label[i], i < 2 ? 0.5f : 1.0f);
    EXPECT_EQ(val.disagreement[i], i < 2 ? 0.5f : 0.0f);
  }
  const FeatureSplit& train = ds->split("train");
  ASSERT_EQ(train.n, 25);
  for (float v : train.situational) ASSERT_TRUE(std::isfinite(v));
  EXPECT_FALSE(ds->extractor_state.is_null());
  // inspect reads what extract wrote.
  const std::string report = run_command(kDataTool + " inspect " + out.string(), &rc);
  EXPECT_EQ(rc, 0) << report;
  EXPECT_NE(report.find("split val: 6 samples, 6 cross (100.0 %)"), std::string::npos) << report;
  fs::remove_all(out);
}

TEST(CurbsideDataExtract, SyntheticTreeCarriesTheBayesPosterior) {
  const fs::path root = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" / "extract_synth_tree";
  const fs::path out = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" / "extract_synth_features";
  fs::remove_all(root);
  fs::remove_all(out);
  int rc = -1;
  const std::string synth = std::string(CURBSIDE_BINARY_DIR) + "/bin/curbside-synth";
  const std::string made = run_command(synth + " --out " + root.string() + " --preset tiny --seed 3", &rc);
  ASSERT_EQ(rc, 0) << made;
  const std::string text = run_command(kDataTool + " extract " + root.string() + " --out " + out.string(), &rc);
  ASSERT_EQ(rc, 0) << text;
  auto ds = load_feature_dataset(out.string());
  ASSERT_TRUE(ds.ok()) << ds.status().to_string();
  int64_t total = 0, shifted = 0;
  for (const FeatureSplit& s : ds->splits) {
    ASSERT_EQ(s.bayes_posterior.size(), static_cast<size_t>(s.n)) << s.name;
    ASSERT_EQ(s.shifted.size(), static_cast<size_t>(s.n)) << s.name;
    for (float p : s.bayes_posterior) ASSERT_TRUE(p >= 0 && p <= 1);
    for (uint8_t f : s.shifted) shifted += f;
    total += s.n;
  }
  EXPECT_GT(total, 0);
  EXPECT_GT(shifted, 0);  // the tiny preset's last test video is of the shifted family
  EXPECT_EQ(ds->split("train").n > 0 && ds->split("val").n > 0 && ds->split("test").n > 0, true);
  fs::remove_all(root);
  fs::remove_all(out);
}

// --state: a second tree featurised with the first tree's extractor state carries that state,
// not one fitted on its own train split; the tree itself with its own state gives its features.
TEST(CurbsideDataExtract, StateReusesAnotherDatasetsExtractor) {
  const fs::path tmp = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp";
  const fs::path tree_a = tmp / "state_tree_a", tree_b = tmp / "state_tree_b";
  const fs::path feat_a = tmp / "state_features_a", feat_b = tmp / "state_features_b", again = tmp / "state_again";
  for (const auto& p : {tree_a, tree_b, feat_a, feat_b, again}) fs::remove_all(p);
  int rc = -1;
  const std::string synth = std::string(CURBSIDE_BINARY_DIR) + "/bin/curbside-synth";
  ASSERT_EQ((run_command(synth + " --out " + tree_a.string() + " --preset tiny --seed 3", &rc), rc), 0);
  ASSERT_EQ((run_command(synth + " --out " + tree_b.string() + " --preset tiny --seed 4", &rc), rc), 0);
  std::string text =
      run_command(kDataTool + " extract " + tree_a.string() + " --out " + feat_a.string() + " --threads 1", &rc);
  ASSERT_EQ(rc, 0) << text;
  text = run_command(kDataTool + " extract " + tree_b.string() + " --out " + feat_b.string() + " --threads 1 --state " +
                         feat_a.string(),
                     &rc);
  ASSERT_EQ(rc, 0) << text;
  text = run_command(kDataTool + " extract " + tree_a.string() + " --out " + again.string() + " --threads 1 --state " +
                         feat_a.string(),
                     &rc);
  ASSERT_EQ(rc, 0) << text;
  auto a = load_feature_dataset(feat_a.string());
  auto b = load_feature_dataset(feat_b.string());
  auto a2 = load_feature_dataset(again.string());
  ASSERT_TRUE(a.ok() && b.ok() && a2.ok());
  EXPECT_EQ(b->extractor_state, a->extractor_state);
  EXPECT_EQ(a2->split("train").situational, a->split("train").situational);
  EXPECT_EQ(a2->split("test").situational, a->split("test").situational);
  // A directory without an extractor state is refused, naming the file.
  text = run_command(kDataTool + " extract " + tree_b.string() + " --out " + (tmp / "never").string() + " --state " +
                         (tmp / "state_nothing_here").string(),
                     &rc);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(text.find("state_nothing_here/model.json"), std::string::npos) << text;
  for (const auto& p : {tree_a, tree_b, feat_a, feat_b, again}) fs::remove_all(p);
}

TEST(CurbsideDataExtract, MissingOutIsAUsageError) {
  int rc = -1;
  EXPECT_NE(run_command(kDataTool + " extract " + kFixtures + "good", &rc)
                .find("curbside-data: --out is required (see --help)\n"),
            std::string::npos);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(
      run_command(kDataTool + " extract " + kFixtures + "good --out x --splits val", &rc).find("needs the train split"),
      std::string::npos);
  EXPECT_EQ(rc, 2);
}

TEST(CurbsideDataScan, FromKeyFramesIgnoresExtendedFiles) {
  // video_0003 ships only an extended pedestrian_intent.json: forcing the key-frame files makes
  // it a missing file (named), which --skip-bad reports.
  int rc = -1;
  const std::string text = run_command(kDataTool + " scan " + kFixtures + "good --from-key-frames --skip-bad", &rc);
  EXPECT_EQ(rc, 0) << text;
  EXPECT_NE(text.find("video_0003: not_found: PSI2.0_TrainVal/annotations/cognitive_annotation_key_frame/video_0003/"
                      "pedestrian_intent.json: cannot open file"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("train: 2 videos, 6 segments, 25 samples"), std::string::npos) << text;
}

TEST(CurbsideDataScan, SplitsOptionReadsOnlyThoseLists) {
  int rc = -1;
  const std::string text = run_command(kDataTool + " scan " + kFixtures + "good --splits val", &rc);
  EXPECT_EQ(rc, 0) << text;
  EXPECT_EQ(text.find("train:"), std::string::npos) << text;
  EXPECT_NE(text.find("val: 1 videos"), std::string::npos) << text;
  EXPECT_NE(run_command(kDataTool + " scan " + kFixtures + "good --splits val,dev", &rc).find("unknown split 'dev'"),
            std::string::npos);
  EXPECT_EQ(rc, 2);
}

TEST(CurbsideDataCli, BadArgumentsExitTwo) {
  int rc = -1;
  EXPECT_NE(run_command(kDataTool, &rc).find("missing command"), std::string::npos);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(run_command(kDataTool + " scan", &rc).find("curbside-data: ROOT is required (see --help)\n"),
            std::string::npos);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(run_command(kDataTool + " scan x --threads 0", &rc)
                .find("curbside-data: --threads: Value 0 not in range 1 to 64 (see --help)\n"),
            std::string::npos);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(run_command(kDataTool + " frobnicate", &rc).find("unknown command 'frobnicate'"), std::string::npos);
  EXPECT_EQ(rc, 2);
  run_command(kDataTool + " --help", &rc);
  EXPECT_EQ(rc, 0);
}

TEST(CurbsideDataInspect, PrintsCountsAndFeatureStats) {
  auto schema = FeatureSchema::create("t",
                                      {{"looking", Stream::attention, "1", ""},
                                       {"height", Stream::positional, "px", ""},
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
  std::string text = run_command(kDataTool + " inspect " + dir.string(), &rc);
  EXPECT_EQ(rc, 0) << text;
  EXPECT_NE(text.find("split val: 2 samples, 1 cross (50.0 %)"), std::string::npos) << text;
  EXPECT_NE(text.find("height"), std::string::npos) << text;  // mean 75 of 100 and 50
  EXPECT_NE(text.find("75"), std::string::npos) << text;
  fs::resize_file(dir / "val.situational.f32", 4);
  text = run_command(kDataTool + " inspect " + dir.string(), &rc);
  EXPECT_EQ(rc, 1);
  EXPECT_NE(text.find("val.situational.f32: 4 bytes"), std::string::npos) << text;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace curbside::data
