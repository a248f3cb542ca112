#include "curbside/data/feature_dataset.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "curbside/data/json_file.hpp"

namespace curbside::data {
namespace {

namespace fs = std::filesystem;

FeatureSchema schema() {
  auto s = FeatureSchema::create("test-1",
                                 {{"looking", Stream::attention, "1", "gaze cue"},
                                  {"height", Stream::positional, "px", "box height"},
                                  {"speed", Stream::situational, "km/h", "ego speed"},
                                  {"hesitation", Stream::attention, "1", "hesitation cue"}},
                                 {{Stream::attention, 0, Stream::positional, 0}});
  EXPECT_TRUE(s.ok()) << s.status().to_string();
  return *s;
}

// dims: attention 2, positional 1, situational 1.
FeatureDataset dataset() {
  FeatureDataset ds;
  ds.schema = schema();
  ds.extractor_state = {{"tfidf", {{"vocabulary", {"car", "curb"}}}}};
  FeatureSplit train;
  train.name = "train";
  train.n = 3;
  train.attention = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f};
  train.positional = {10, 20, 30};
  train.situational = {-1.5f, 0, 1e30f};
  train.label = {1, 0, 1};
  train.soft_label = {0.75f, 0.25f, 0.5f};
  train.disagreement = {0.25f, 0.25f, 1};
  train.bayes_posterior = {0.9f, 0.1f, 0.6f};
  train.shifted = {0, 1, 0};
  train.bystander = {1, 0, 0};
  train.keys = {{"video_0001", "track_1-0", 15}, {"video_0001", "track_1-0", 16}, {"video_0002", "track_5", 215}};
  FeatureSplit val;  // real-PSI style: no posterior, no shifted or bystander flag
  val.name = "val";
  val.n = 1;
  val.attention = {1, 2};
  val.positional = {3};
  val.situational = {4};
  val.label = {0};
  val.soft_label = {0};
  val.disagreement = {0};
  val.keys = {{"video_0112", "track_13", 83}};
  ds.splits = {train, val};
  return ds;
}

class FeatureDatasetFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    ASSERT_TRUE(save_feature_dataset(dataset(), dir_.string()).ok());
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(FeatureDatasetFiles, RoundTripKeepsEveryArrayAndKey) {
  auto ds = load_feature_dataset(dir_.string());
  ASSERT_TRUE(ds.ok()) << ds.status().to_string();
  const FeatureDataset want = dataset();
  EXPECT_EQ(ds->schema.hash(), want.schema.hash());
  EXPECT_EQ(ds->extractor_state, want.extractor_state);
  const FeatureSplit& t = ds->split("train");
  EXPECT_EQ(t.n, 3);
  EXPECT_EQ(t.attention, want.splits[0].attention);
  EXPECT_EQ(t.situational, want.splits[0].situational);
  EXPECT_EQ(t.stream(Stream::positional), want.splits[0].positional);
  EXPECT_EQ(t.soft_label, want.splits[0].soft_label);
  EXPECT_EQ(t.bayes_posterior, want.splits[0].bayes_posterior);
  EXPECT_EQ(t.shifted, want.splits[0].shifted);
  EXPECT_EQ(t.bystander, want.splits[0].bystander);
  ASSERT_EQ(t.keys.size(), 3u);
  EXPECT_EQ(t.keys[2].video, "video_0002");
  EXPECT_EQ(t.keys[2].track, "track_5");
  EXPECT_EQ(t.keys[2].frame, 215);
  const FeatureSplit& v = ds->split("val");
  EXPECT_TRUE(v.bayes_posterior.empty());
  EXPECT_TRUE(v.shifted.empty());
  EXPECT_TRUE(v.bystander.empty());
  EXPECT_EQ(v.keys[0].frame, 83);
  EXPECT_EQ(ds->split("test").n, 0);
  EXPECT_EQ(ds->split("test").name, "test");
}

TEST_F(FeatureDatasetFiles, ArraysAreRawLittleEndianFloat32) {
  // train.positional.f32 holds 10, 20, 30 as 12 bytes: a trainer can memory-map it as is.
  std::ifstream in(dir_ / "train.positional.f32", std::ios::binary);
  float v[3] = {};
  in.read(reinterpret_cast<char*>(v), sizeof v);
  EXPECT_EQ(in.gcount(), 12);
  EXPECT_EQ(v[2], 30.0f);
  EXPECT_EQ(fs::file_size(dir_ / "train.attention.f32"), 3u * 2u * 4u);  // n × dim × 4
}

TEST_F(FeatureDatasetFiles, TruncatedArrayNamesTheFile) {
  fs::resize_file(dir_ / "train.attention.f32", 20);
  auto ds = load_feature_dataset(dir_.string());
  ASSERT_FALSE(ds.ok());
  EXPECT_EQ(ds.status().code(), ErrorCode::invalid_argument);
  EXPECT_EQ(ds.status().message(), (dir_ / "train.attention.f32").string() +
                                       ": 20 bytes, manifest.json splits.train.files.attention.bytes says 24");
}

TEST_F(FeatureDatasetFiles, FlippedByteFailsTheChecksum) {
  {
    std::fstream f(dir_ / "val.situational.f32", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(1);
    f.put('\x7f');
  }
  auto ds = load_feature_dataset(dir_.string());
  ASSERT_FALSE(ds.ok());
  EXPECT_EQ(ds.status().message(), (dir_ / "val.situational.f32").string() +
                                       ": checksum mismatch with manifest.json splits.val.files.situational.fnv1a64");
}

TEST_F(FeatureDatasetFiles, WrongSchemaHashIsRejected) {
  auto m = read_json_file((dir_ / "manifest.json").string());
  ASSERT_TRUE(m.ok());
  (*m)["schema_hash"] = "0000000000000001";
  ASSERT_TRUE(write_json_file(*m, (dir_ / "manifest.json").string()).ok());
  auto ds = load_feature_dataset(dir_.string());
  ASSERT_FALSE(ds.ok());
  EXPECT_EQ(ds.status().message().rfind((dir_ / "manifest.json").string() + ": schema_hash: does not match", 0), 0u)
      << ds.status().message();
}

TEST_F(FeatureDatasetFiles, DimsDisagreeingWithTheSchemaAreRejected) {
  auto m = read_json_file((dir_ / "manifest.json").string());
  ASSERT_TRUE(m.ok());
  (*m)["splits"][0]["dims"]["attention"] = 3;
  ASSERT_TRUE(write_json_file(*m, (dir_ / "manifest.json").string()).ok());
  auto ds = load_feature_dataset(dir_.string());
  ASSERT_FALSE(ds.ok());
  EXPECT_EQ(ds.status().message(),
            (dir_ / "manifest.json").string() + ": splits[0].dims.attention: does not match the schema's dimension 2");
}

TEST_F(FeatureDatasetFiles, MissingKeysFileIsNotFound) {
  fs::remove(dir_ / "val.keys.tsv");
  auto ds = load_feature_dataset(dir_.string());
  ASSERT_FALSE(ds.ok());
  EXPECT_EQ(ds.status().code(), ErrorCode::not_found);
  EXPECT_EQ(ds.status().message(),
            (dir_ / "val.keys.tsv").string() + ": cannot open file (listed in manifest.json splits.val.files.keys)");
}

TEST_F(FeatureDatasetFiles, MissingManifestIsNotFound) {
  fs::remove(dir_ / "manifest.json");
  auto ds = load_feature_dataset(dir_.string());
  ASSERT_FALSE(ds.ok());
  EXPECT_EQ(ds.status().code(), ErrorCode::not_found);
  EXPECT_EQ(ds.status().message(), (dir_ / "manifest.json").string() + ": cannot open file");
}

TEST(FeatureDatasetSave, InconsistentSizesAreRejectedBeforeWriting) {
  FeatureDataset ds = dataset();
  ds.splits[0].positional.pop_back();
  const fs::path dir = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" / "inconsistent";
  fs::remove_all(dir);
  const Status s = save_feature_dataset(ds, dir.string());
  EXPECT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_EQ(s.message(), "feature dataset: split train: positional has 2 values, expected n × dim = 3");
  EXPECT_FALSE(fs::exists(dir / "manifest.json"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace curbside::data
