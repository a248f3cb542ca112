#include "curbside/research/label_statistics.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "curbside/base/safetensors.hpp"  // write_file_bytes

namespace curbside::data::synth {
namespace {

TEST(LabelStatistics, CountsSegmentsChangesAndSoftLabels) {
  LabelTable t;
  t["v1"]["track_1"] = {{15, {1, 0.5}}, {16, {1, 0.5}}, {17, {0, 0.3}}, {18, {1, 0.9}}};  // 2 changes
  t["v1"]["track_2"] = {{20, {1, 1.0}}, {21, {1, 1.0}}};
  t["v2"]["track_0"] = {{30, {0, 0.0}}};
  const LabelStatistics s = compute_label_statistics(t);
  EXPECT_EQ(s.videos, 2);
  EXPECT_EQ(s.segments, 3);
  EXPECT_EQ(s.samples, 7);
  EXPECT_EQ(s.positives, 5);
  EXPECT_EQ(s.max_segments_per_video, 2);
  EXPECT_DOUBLE_EQ(s.mean_samples_per_segment, 7.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.median_samples_per_segment, 2.0);
  EXPECT_EQ(s.label_changes, 2);
  EXPECT_EQ(s.segments_with_change, 1);
  EXPECT_EQ(s.soft_label_half, 2);
  EXPECT_EQ(s.soft_histogram[5], 2);
  EXPECT_EQ(s.soft_histogram[3], 1);
  EXPECT_EQ(s.soft_histogram[10], 2);
}

TEST(LabelStatistics, RealValGtMatchesFormatMd) {
  auto s = statistics_of_gt_file(std::string(CURBSIDE_SHARED_DIR) + "/psi/data/val_intent_gt.json");
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  // FORMAT.md §9.1: 14,922 samples in 35 videos and 101 segments; 11,240 positives.
  EXPECT_EQ(s->samples, 14922);
  EXPECT_EQ(s->videos, 35);
  EXPECT_EQ(s->segments, 101);
  EXPECT_EQ(s->positives, 11240);
}

TEST(LabelStatistics, SidecarStatisticsLeaveOutOtherSplitsAndShiftedVideos) {
  const std::string path = ::testing::TempDir() + "label_statistics_sidecar.json";
  ASSERT_TRUE(write_file_bytes(path, R"({"videos": {
    "video_0001": {"split": "val", "shifted": false, "samples": {"track_1": {
      "15": {"label": 1, "soft_label": 0.7}, "16": {"label": 0, "soft_label": 0.2}}}},
    "video_0002": {"split": "val", "shifted": true, "samples": {"track_4": {
      "15": {"label": 1, "soft_label": 1.0}}}},
    "video_0003": {"split": "test", "shifted": false, "samples": {"track_2": {
      "15": {"label": 1, "soft_label": 1.0}}}}}})")
                  .ok());
  auto s = statistics_of_sidecar(path, "val");
  std::remove(path.c_str());
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  EXPECT_EQ(s->videos, 1);
  EXPECT_EQ(s->samples, 2);
  EXPECT_EQ(s->positives, 1);
  EXPECT_EQ(s->label_changes, 1);
}

TEST(LabelStatistics, MissingFileIsNotFound) {
  auto s = statistics_of_gt_file("/nonexistent/gt.json");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), ErrorCode::not_found);
  EXPECT_NE(s.status().message().find("/nonexistent/gt.json"), std::string::npos);
}

}  // namespace
}  // namespace curbside::data::synth
