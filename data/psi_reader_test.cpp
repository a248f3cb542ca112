// Reader edge cases on tiny trees written by the test itself (the hand-made fixtures are in
// psi_reader_golden_test.cpp).
#include "curbside/data/psi_reader.hpp"

#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "curbside/data/json_file.hpp"

namespace curbside::data {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class TinyTree : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" /
            (std::string("reader_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    ann_ = root_ / "annotations";
    fs::create_directories(ann_ / "cv_annotation" / "video_0001");
    fs::create_directories(ann_ / "cognitive_annotation_key_frame" / "video_0001");
    fs::create_directories(root_ / "splits");
    ASSERT_TRUE(write_json_file(json{{"train", {"video_0001"}}}, (root_ / "splits" / "PSI2_split.json").string()).ok());
  }
  void TearDown() override { fs::remove_all(root_); }
  void write_cv(const json& j) {
    ASSERT_TRUE(write_json_file(j, (ann_ / "cv_annotation/video_0001/cv_annotation.json").string()).ok());
  }
  void write_intent(const json& j) {
    ASSERT_TRUE(
        write_json_file(j, (ann_ / "cognitive_annotation_key_frame/video_0001/pedestrian_intent.json").string()).ok());
  }
  // A not_cross pedestrian track_4 over frames 0..n-1 with the given boxes.
  static json pedestrians(int n, const json& boxes) {
    json intent = json::array(), desc = json::array(), key = json::array(), frames = json::array();
    for (int i = 0; i < n; ++i) {
      frames.push_back(i);
      intent.push_back(i == 0 ? "not_cross" : "");
      desc.push_back("");
      key.push_back(i == 0 ? 1 : 0);
    }
    return {
        {"pedestrians",
         {{"track_4",
           {{"observed_frames", frames},
            {"cv_annotations", {{"bboxes", boxes}}},
            {"cognitive_annotations", {{"u1", {{"intent", intent}, {"description", desc}, {"key_frame", key}}}}}}}}}};
  }
  fs::path root_, ann_;
};

TEST_F(TinyTree, HugeFrameIdIsRejectedNotAllocated) {
  write_cv(json{{"frames", {{"frame_99999999", {{"cv_annotation", json::object()}}}}}});
  write_intent(pedestrians(0, json::array()));
  auto r = read_psi_tree(root_.string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(),
            "annotations/cv_annotation/video_0001/cv_annotation.json: frames.frame_99999999: "
            "not a frame_<N> key with N <= 200000");
}

TEST_F(TinyTree, EmptyBoxIsTakenFromCvAnnotation) {
  json frames = json::object();
  for (int f = 0; f < 17; ++f) {
    frames["frame_" + std::to_string(f)] = {
        {"cv_annotation",
         {{"pedestrian_track_4",
           {{"object_type", "pedestrian"}, {"track_id", "track_4"}, {"bbox", {f, 1, f + 10, 2}}}}}}};
  }
  write_cv(json{{"frames", frames}});
  json boxes = json::array();
  for (int f = 0; f < 17; ++f) boxes.push_back(f == 3 ? json::array() : json{100, 1, 110, 2});
  write_intent(pedestrians(17, boxes));
  auto r = read_psi_tree(root_.string());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  ASSERT_EQ(r->videos[0].segments.size(), 1u);
  EXPECT_FLOAT_EQ(r->videos[0].segments[0].boxes[3].x1, 3.0f);    // from cv frame_3
  EXPECT_FLOAT_EQ(r->videos[0].segments[0].boxes[4].x1, 100.0f);  // from pedestrian_intent.json
}

TEST_F(TinyTree, EmptyBoxWithoutCvBoxIsAnError) {
  write_cv(json{{"frames", {{"frame_0", {{"cv_annotation", json::object()}}}}}});
  write_intent(pedestrians(2, json{json{1, 1, 2, 2}, json::array()}));
  auto r = read_psi_tree(root_.string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(),
            "annotations/cognitive_annotation_key_frame/video_0001/pedestrian_intent.json: "
            "pedestrians.track_4.cv_annotations.bboxes[1]: empty box and no cv_annotation box "
            "for pedestrian_track_4 at frame 1");
}

TEST_F(TinyTree, NullFramesAndMissingCvAnnotationAreAccepted) {
  write_cv(json{{"frames", {{"frame_0", nullptr}, {"frame_1", {{"speed(km/hr)", 12}}}}}});
  write_intent(pedestrians(2, json{json{1, 1, 2, 2}, json{1, 1, 2, 2}}));
  auto r = read_psi_tree(root_.string());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_FALSE(r->videos[0].frames[0].has_cv);
  EXPECT_TRUE(r->videos[0].frames[1].has_cv);
  EXPECT_EQ(r->videos[0].frames[1].speed_kmh, 12.0f);
  EXPECT_TRUE(r->videos[0].segments.empty());  // 2 frames: too short
}

TEST_F(TinyTree, SplitFileWithAVideoInTwoSplitsIsRejected) {
  ASSERT_TRUE(write_json_file(json{{"train", {"video_0001"}}, {"val", {"video_0001"}}},
                              (root_ / "splits" / "PSI2_split.json").string())
                  .ok());
  auto r = read_psi_tree(root_.string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "splits/PSI2_split.json: val[0]: video_0001 is already in split train");
}

TEST_F(TinyTree, ExplicitSplitFileIsUsed) {
  write_cv(json{{"frames", {{"frame_0", nullptr}}}});
  write_intent(pedestrians(0, json::array()));
  const std::string other = (root_ / "other_split.json").string();
  ASSERT_TRUE(write_json_file(json{{"val", {"video_0001"}}}, other).ok());
  ReaderOptions opt;
  opt.split_file = other;
  auto r = read_psi_tree(root_.string(), opt);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->videos[0].split, Split::val);
}

}  // namespace
}  // namespace curbside::data
