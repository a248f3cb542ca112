#include "curbside/data/perception_only.hpp"

#include <gtest/gtest.h>

#include "curbside/data/feature_extractor.hpp"
#include "curbside/data/feature_table.hpp"

namespace curbside::data {
namespace {

// One video with one 16-frame segment of a pedestrian walking toward the midline, described by
// one annotator, and a driving decision on every frame.
PsiDataset annotated_dataset() {
  PsiDataset ds;
  PsiVideo v;
  v.name = "video_0001";
  v.split = Split::train;
  v.texts = {"", "She is looking at my car and steps off the curb."};
  PedestrianSegment seg;
  seg.name = "track_3";
  seg.source_track = "track_3";
  seg.track_id = 3;
  AnnotatorLabels a;
  a.annotator = "nlp_vid_1_uid_1";
  v.frames.resize(16);
  for (int t = 0; t < 16; ++t) {
    const float cx = 900.0f - 3.0f * static_cast<float>(t);
    seg.frame_ids.push_back(t);
    seg.boxes.push_back(Box{cx - 20.0f, 380.0f, cx + 20.0f, 480.0f});
    a.intent.push_back(Intent::cross);
    a.description.push_back(1);
    a.key_frame.push_back(t == 0);
    seg.soft_label.push_back(1.0f);
    seg.label.push_back(1);
    seg.disagreement.push_back(0.0f);
    VideoFrame& f = v.frames[static_cast<size_t>(t)];
    f.has_cv = true;
    f.speed_kmh = 20.0f;
    f.driving = {DrivingVote{SpeedDecision::decrease, DirectionDecision::straight, kNoText}};
    f.driving_label = DrivingLabel{SpeedDecision::decrease, DirectionDecision::straight};
    f.objects.push_back(RoadUser{ObjectType::pedestrian, 3, seg.boxes.back()});
  }
  seg.annotators = {a};
  v.segments.push_back(seg);
  ds.videos.push_back(v);
  SampleWindow w;
  w.split = Split::train;
  w.label_frame = 15;
  w.label = 1;
  w.soft_label = 1.0f;
  ds.windows.push_back(w);
  return ds;
}

struct Streams {
  std::vector<float> att, pos, sit;
};

Streams extract(const FeatureExtractor& fx, const PsiDataset& ds) {
  Streams s;
  s.att.resize(static_cast<size_t>(fx.schema().dim(Stream::attention)));
  s.pos.resize(static_cast<size_t>(fx.schema().dim(Stream::positional)));
  s.sit.resize(static_cast<size_t>(fx.schema().dim(Stream::situational)));
  fx.extract(WindowView(ds, ds.windows[0]), fx.prepare(ds.videos[0]), s.att.data(), s.pos.data(), s.sit.data());
  return s;
}

FeatureExtractor fitted_two_dims() {
  FeatureExtractorOptions o;
  o.text.dims = 2;
  o.text.min_df = 1;
  auto fx = FeatureExtractor::fit_texts(
      {"She is looking at my car and steps off the curb.", "He is waiting at the crosswalk.", "A man on the phone."},
      o);
  EXPECT_TRUE(fx.ok()) << fx.status().to_string();
  return std::move(*fx);
}

TEST(DropAnnotatorInputs, LeavesWhatAVehicleWithoutAnnotatorsSends) {
  const FeatureExtractor fx = fitted_two_dims();
  PsiDataset ds = annotated_dataset();
  const Streams before = extract(fx, ds);
  ASSERT_EQ(before.att[kAttNoDescription], 0.0f);  // the fixture is annotated
  ASSERT_EQ(before.sit[kSitDecisionMissing], 0.0f);

  drop_annotator_inputs(ds);
  const Streams after = extract(fx, ds);

  EXPECT_EQ(after.pos, before.pos);  // the boxes are what perception has
  EXPECT_EQ(after.att[kAttNoDescription], 1.0f);
  EXPECT_EQ(after.att[kAttNumDescriptions], 0.0f);
  EXPECT_EQ(after.sit[kSitTextMissing], 1.0f);
  EXPECT_EQ(after.sit[kSitDecisionMissing], 1.0f);
  EXPECT_EQ(after.sit[kSitDecisionDecrease], 0.0f);
  EXPECT_EQ(after.sit[kSitEgoSpeed], before.sit[kSitEgoSpeed]);  // the vehicle knows its own speed
}

TEST(DropAnnotatorInputs, KeepsTheLabelsAndTheWindows) {
  PsiDataset ds = annotated_dataset();
  drop_annotator_inputs(ds);
  ASSERT_EQ(ds.windows.size(), 1u);
  EXPECT_EQ(ds.windows[0].label, 1);
  const PedestrianSegment& seg = ds.videos[0].segments[0];
  EXPECT_EQ(seg.annotators[0].intent, std::vector<Intent>(16, Intent::cross));
  EXPECT_EQ(seg.annotators[0].description, std::vector<TextId>(16, kNoText));
  EXPECT_FALSE(ds.videos[0].frames[3].driving_label.has_value());
}

}  // namespace
}  // namespace curbside::data
