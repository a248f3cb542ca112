#include "data/synthetic_truth.hpp"

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "data/json_file.hpp"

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

}  // namespace
}  // namespace curbside::data
