#include "curbside/data/synthetic_truth.hpp"

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "curbside/data/json_file.hpp"

namespace curbside::data {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class Sidecar : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" /
           (std::string("truth_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const json& j) { ASSERT_TRUE(write_json_file(j, (dir_ / "synthetic_truth.json").string()).ok()); }
  fs::path dir_;
};

json sample() {
  return {{"format", "curbside-synthetic-truth-1"},
          {"videos",
           {{"video_0007",
             {{"split", "test"},
              {"shifted", true},
              {"samples", {{"track_2-1", {{"40", {{"p_label", 0.25}, {"label", 0}}}}}}}}}}}};
}

TEST_F(Sidecar, AbsentFileIsNotAnError) {
  auto t = read_synthetic_truth(dir_.string());
  ASSERT_TRUE(t.ok());
  EXPECT_FALSE(t->has_value());
}

TEST_F(Sidecar, LooksUpPosteriorAndShiftedFlag) {
  write(sample());
  auto t = read_synthetic_truth(dir_.string());
  ASSERT_TRUE(t.ok()) << t.status().to_string();
  ASSERT_TRUE(t->has_value());
  auto p = (*t)->p_label("video_0007", "track_2-1", 40);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(*p, 0.25);
  EXPECT_TRUE(*(*t)->shifted("video_0007"));
  auto missing = (*t)->p_label("video_0007", "track_2-1", 41);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().message(), "synthetic_truth.json: video_0007.track_2-1.41: no such sample");
}

TEST_F(Sidecar, BadProbabilityIsNamed) {
  json j = sample();
  j["videos"]["video_0007"]["samples"]["track_2-1"]["40"]["p_label"] = 1.5;
  write(j);
  auto t = read_synthetic_truth(dir_.string());
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().message(),
            "synthetic_truth.json: videos.video_0007.samples.track_2-1.40.p_label: not a probability");
}

TEST_F(Sidecar, RolesAreKnownOnlyWhenEveryVideoListsThem) {
  json j = sample();
  j["videos"]["video_0007"]["samples"]["track_3"] = {{"40", {{"p_label", 0.5}, {"label", 1}}}};
  write(j);  // written before roles: no bystander_segments
  auto old = read_synthetic_truth(dir_.string());
  ASSERT_TRUE(old.ok()) << old.status().to_string();
  EXPECT_FALSE((*old)->has_roles());
  auto unknown = (*old)->bystander("video_0007", "track_3");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().message(),
            "synthetic_truth.json: videos.video_0007.bystander_segments: missing (regenerate the tree to get roles)");

  j["videos"]["video_0007"]["bystander_segments"] = {"track_3"};
  write(j);
  auto t = read_synthetic_truth(dir_.string());
  ASSERT_TRUE(t.ok()) << t.status().to_string();
  EXPECT_TRUE((*t)->has_roles());
  EXPECT_TRUE(*(*t)->bystander("video_0007", "track_3"));
  EXPECT_FALSE(*(*t)->bystander("video_0007", "track_2-1"));
  auto missing = (*t)->bystander("video_0007", "track_9");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().message(), "synthetic_truth.json: video_0007.track_9: no such segment");
}

TEST_F(Sidecar, BystanderListNamingNoSegmentIsNamed) {
  json j = sample();
  j["videos"]["video_0007"]["bystander_segments"] = {"track_4"};
  write(j);
  auto t = read_synthetic_truth(dir_.string());
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().message(),
            "synthetic_truth.json: videos.video_0007.bystander_segments: 'track_4' is not a segment of "
            "videos.video_0007.samples");
  j["videos"]["video_0007"]["bystander_segments"] = "track_2-1";
  write(j);
  t = read_synthetic_truth(dir_.string());
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().message(),
            "synthetic_truth.json: videos.video_0007.bystander_segments: expected an array of segment names");
}

}  // namespace
}  // namespace curbside::data
