#include "curbside/data/feature_extractor.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "curbside/data/feature_table.hpp"

namespace curbside::data {
namespace {

constexpr int kTrack = 5;

// One video, one 16-frame segment: the target moves 2 px/frame toward the midline from the
// right (centre 900 - 2t, height 100, bottom 480 + 0.5t); speed 30 - 0.1t km/h; two driving
// annotators (decrease / maintain); two descriptions.
PsiDataset hand_dataset(bool with_text, bool with_speed) {
  PsiDataset ds;
  PsiVideo v;
  v.name = "video_0001";
  v.split = Split::train;
  v.texts = {"", "The pedestrian hasn't noticed the car.", "He is looking at my car and steps back."};
  PedestrianSegment seg;
  seg.name = "track_5";
  seg.source_track = "track_5";
  seg.track_id = kTrack;
  AnnotatorLabels a1, a2;
  a1.annotator = "nlp_vid_1_uid_1";
  a2.annotator = "nlp_vid_1_uid_2";
  for (int t = 0; t < 16; ++t) {
    const int f = 10 + t;
    seg.frame_ids.push_back(f);
    const float cx = 900.0f - 2.0f * t, yb = 480.0f + 0.5f * t;
    seg.boxes.push_back(Box{cx - 20.0f, yb - 100.0f, cx + 20.0f, yb});
    a1.intent.push_back(Intent::cross);
    a2.intent.push_back(Intent::cross);
    a1.description.push_back(with_text ? 1 : kNoText);
    a2.description.push_back(with_text ? 2 : kNoText);
    a1.key_frame.push_back(t == 0);
    a2.key_frame.push_back(t == 0);
    seg.soft_label.push_back(1.0f);
    seg.label.push_back(1);
    seg.disagreement.push_back(0.0f);
  }
  seg.annotators = {a1, a2};
  v.frames.resize(30);
  for (int f = 0; f < 30; ++f) {
    VideoFrame& fr = v.frames[static_cast<size_t>(f)];
    fr.has_cv = true;
    if (with_speed) fr.speed_kmh = 30.0f - 0.1f * static_cast<float>(f - 10);
    fr.driving = {DrivingVote{SpeedDecision::decrease, DirectionDecision::straight, kNoText},
                  DrivingVote{SpeedDecision::maintain, DirectionDecision::right, kNoText}};
    fr.driving_label = DrivingLabel{};
    if (f >= 10 && f < 26)
      fr.objects.push_back(RoadUser{ObjectType::pedestrian, kTrack, seg.boxes[static_cast<size_t>(f - 10)]});
    // A car 60 px tall next to the target, and a pedestrian far away.
    fr.objects.push_back(RoadUser{ObjectType::car, 7, Box{700, 420, 780, 480}});
    fr.objects.push_back(RoadUser{ObjectType::pedestrian, 8, Box{100, 400, 120, 450}});
  }
  v.segments.push_back(seg);
  ds.videos.push_back(v);
  SampleWindow w;
  w.video = 0;
  w.segment = 0;
  w.start = 0;
  w.split = Split::train;
  w.label_frame = 25;
  w.label = 1;
  w.soft_label = 1.0f;
  ds.windows.push_back(w);
  return ds;
}

struct Features {
  std::vector<float> att, pos, sit;
};

Features run(const FeatureExtractor& fx, const PsiDataset& ds) {
  Features f;
  f.att.resize(static_cast<size_t>(fx.schema().dim(Stream::attention)));
  f.pos.resize(static_cast<size_t>(fx.schema().dim(Stream::positional)));
  f.sit.resize(static_cast<size_t>(fx.schema().dim(Stream::situational)));
  const auto cache = fx.prepare(ds.videos[0]);
  fx.extract(WindowView(ds, ds.windows[0]), cache, f.att.data(), f.pos.data(), f.sit.data());
  return f;
}

FeatureExtractor fitted() {
  FeatureExtractorOptions o;
  o.text.dims = 4;
  o.text.min_df = 1;
  auto fx =
      FeatureExtractor::fit_texts({"The pedestrian hasn't noticed the car.", "He is looking at my car and steps back.",
                                   "She is waiting at the crosswalk.", "He steps off the curb."},
                                  o);
  EXPECT_TRUE(fx.ok()) << fx.status().to_string();
  return std::move(*fx);
}

TEST(FeatureExtractor, PositionalFeaturesMatchHandComputedValues) {
  const auto f = run(fitted(), hand_dataset(true, true));
  EXPECT_NEAR(f.pos[kPosMidlineOffset], 900 - 28 - 640, 1e-4);  // 232 px
  EXPECT_NEAR(f.pos[kPosMidlineDistanceH], 2.32, 1e-5);
  EXPECT_NEAR(f.pos[kPosBottomY], 487.0, 1e-4);
  EXPECT_NEAR(f.pos[kPosHeight], 100.0, 1e-4);
  EXPECT_NEAR(f.pos[kPosLateralVelocity], -2.0, 1e-5);
  EXPECT_NEAR(f.pos[kPosVerticalVelocity], 0.5, 1e-5);
  EXPECT_NEAR(f.pos[kPosTowardPathVelocity], 2.0, 1e-5);
  EXPECT_NEAR(f.pos[kPosTowardPathVelocityH], 0.02, 1e-6);
  EXPECT_NEAR(f.pos[kPosTimeToMidline], 232.0 / 2.0 / 30.0, 1e-4);  // 3.8667 s
  EXPECT_NEAR(f.pos[kPosHeightGrowth], 0.0, 1e-7);
  EXPECT_NEAR(f.pos[kPosTrackAge], 14.0 / 30.0, 1e-6);  // frame 24 - first frame 10
  EXPECT_EQ(f.pos[kPosLaterSegment], 0.0f);
  EXPECT_NEAR(f.pos[kPosLateralJitterH], 0.0, 1e-6);  // a steady walk has no jitter
}

// Alternating +-3 px about the steady walk: offsets in body heights alternate +-0.03, every
// second difference is +-0.12, so the jitter is 0.12 / sqrt(6) body heights.
TEST(FeatureExtractor, LateralJitterIsTheRmsSecondDifferenceOverSqrt6) {
  PsiDataset ds = hand_dataset(true, true);
  auto& boxes = ds.videos[0].segments[0].boxes;
  for (size_t t = 0; t < boxes.size(); ++t) {
    const float d = t % 2 == 0 ? 3.0f : -3.0f;
    boxes[t].x1 += d;
    boxes[t].x2 += d;
  }
  EXPECT_NEAR(run(fitted(), ds).pos[kPosLateralJitterH], 0.12 / std::sqrt(6.0), 1e-5);
}

// A walk that stops at t = 8 bends once: one second difference of 2 px / 100 px among 13, so a
// change of pace barely counts as jitter.
TEST(FeatureExtractor, LateralJitterCountsAKinkOnce) {
  PsiDataset ds = hand_dataset(true, true);
  auto& boxes = ds.videos[0].segments[0].boxes;
  for (size_t t = 8; t < boxes.size(); ++t) {
    const float back = 2.0f * static_cast<float>(t - 8);  // undo the walk after t = 8
    boxes[t].x1 += back;
    boxes[t].x2 += back;
  }
  EXPECT_NEAR(run(fitted(), ds).pos[kPosLateralJitterH], 0.02 / std::sqrt(13.0 * 6.0), 1e-6);
}

TEST(FeatureExtractor, LaterSegmentIsFlaggedByName) {
  PsiDataset ds = hand_dataset(true, true);
  ds.videos[0].segments[0].name = "track_5-1";
  EXPECT_EQ(run(fitted(), ds).pos[kPosLaterSegment], 1.0f);
  ds.videos[0].segments[0].name = "track_5-0";
  EXPECT_EQ(run(fitted(), ds).pos[kPosLaterSegment], 0.0f);
}

TEST(FeatureExtractor, TimeToMidlineIsBoundedWhenMovingAway) {
  PsiDataset ds = hand_dataset(true, true);
  for (auto& b : ds.videos[0].segments[0].boxes) {
    b.x1 = 2000 - b.x1;  // mirror: now moving away from the midline on the right
    b.x2 = 2000 - b.x2;
    std::swap(b.x1, b.x2);
  }
  const auto f = run(fitted(), ds);
  EXPECT_LT(f.pos[kPosTowardPathVelocity], 0.0f);
  EXPECT_EQ(f.pos[kPosTimeToMidline], kTimeToMidlineCapS);
}

TEST(FeatureExtractor, AttentionCuesAreNegationAware) {
  const auto f = run(fitted(), hand_dataset(true, true));
  EXPECT_FLOAT_EQ(f.att[kAttNumDescriptions], 2.0f);
  EXPECT_FLOAT_EQ(f.att[kAttNumAnnotators], 2.0f);
  EXPECT_FLOAT_EQ(f.att[kAttLooking], 1.0f);     // "is looking at my car"
  EXPECT_FLOAT_EQ(f.att[kAttNotNoticed], 1.0f);  // "hasn't noticed the car"
  EXPECT_FLOAT_EQ(f.att[kAttSteppingBack], 1.0f);
  EXPECT_FLOAT_EQ(f.att[kAttCommitment], 0.0f);
  EXPECT_FLOAT_EQ(f.att[kAttNoDescription], 0.0f);
}

// Cues are counted per annotator: two annotators writing the same text are two pieces of
// evidence, and an annotator whose description changes inside the window contributes both.
TEST(FeatureExtractor, AttentionCountsEachAnnotatorsDescriptions) {
  PsiDataset ds = hand_dataset(true, true);
  auto& second = ds.videos[0].segments[0].annotators[1].description;
  for (auto& id : second) id = 1;  // the same text as the first annotator
  auto f = run(fitted(), ds);
  EXPECT_FLOAT_EQ(f.att[kAttNumDescriptions], 2.0f);
  EXPECT_FLOAT_EQ(f.att[kAttNotNoticed], 2.0f);
  EXPECT_FLOAT_EQ(f.att[kAttLooking], 0.0f);
  for (size_t t = 8; t < second.size(); ++t) second[t] = 2;  // a new description after a key frame
  f = run(fitted(), ds);
  EXPECT_FLOAT_EQ(f.att[kAttNumDescriptions], 3.0f);
  EXPECT_FLOAT_EQ(f.att[kAttNumAnnotators], 2.0f);
  EXPECT_FLOAT_EQ(f.att[kAttNotNoticed], 2.0f);
  EXPECT_FLOAT_EQ(f.att[kAttLooking], 1.0f);
}

TEST(FeatureExtractor, SituationalFeaturesMatchHandComputedValues) {
  const auto f = run(fitted(), hand_dataset(true, true));
  EXPECT_NEAR(f.sit[kSitEgoSpeed], 30.0 - 1.4, 1e-4);
  EXPECT_NEAR(f.sit[kSitEgoAccel], -0.1 * 30.0, 1e-3);  // -3 km/h per second
  EXPECT_EQ(f.sit[kSitSpeedMissing], 0.0f);
  EXPECT_FLOAT_EQ(f.sit[kSitDecisionDecrease], 0.5f);
  EXPECT_FLOAT_EQ(f.sit[kSitDecisionIncrease], 0.0f);
  EXPECT_FLOAT_EQ(f.sit[kSitDecisionTurn], 0.5f);
  EXPECT_FLOAT_EQ(f.sit[kSitNumPedestrians], 1.0f);  // the target itself is not counted
  EXPECT_FLOAT_EQ(f.sit[kSitNumVehicles], 1.0f);
  EXPECT_FLOAT_EQ(f.sit[kSitNearestVehicleHeight], 60.0f);
  EXPECT_FLOAT_EQ(f.sit[kSitNoVehicle], 0.0f);
  // At t = 14 the target centre is (872, 437): the car (740, 450) is within 2 heights
  // horizontally and 1 vertically; the far pedestrian (110, 425) is not.
  EXPECT_FLOAT_EQ(f.sit[kSitLocalDensity], 1.0f);
  EXPECT_FLOAT_EQ(f.sit[kSitTextMissing], 0.0f);
  double norm = 0;
  for (int k = 0; k < 4; ++k)
    norm += f.sit[static_cast<size_t>(kSitTextFirst + k)] * f.sit[static_cast<size_t>(kSitTextFirst + k)];
  EXPECT_GT(norm, 0.01);
}

TEST(FeatureExtractor, MissingModalitiesBecomeIndicatorsNeverNaN) {
  const auto f = run(fitted(), hand_dataset(false, false));
  EXPECT_EQ(f.att[kAttNoDescription], 1.0f);
  EXPECT_EQ(f.att[kAttNumDescriptions], 0.0f);
  EXPECT_EQ(f.sit[kSitTextMissing], 1.0f);
  EXPECT_EQ(f.sit[kSitSpeedMissing], 1.0f);
  EXPECT_EQ(f.sit[kSitEgoSpeed], 0.0f);
  EXPECT_EQ(f.sit[kSitEgoAccel], 0.0f);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(f.sit[static_cast<size_t>(kSitTextFirst + k)], 0.0f);
  for (const auto* v : {&f.att, &f.pos, &f.sit}) {
    for (float x : *v) EXPECT_TRUE(std::isfinite(x));
  }
}

TEST(FeatureExtractor, StateRoundTripGivesIdenticalFeatures) {
  const FeatureExtractor fx = fitted();
  auto back = FeatureExtractor::from_state(nlohmann::json::parse(fx.state().dump()));
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  EXPECT_EQ(back->schema().hash(), fx.schema().hash());
  const PsiDataset ds = hand_dataset(true, true);
  const auto a = run(fx, ds), b = run(*back, ds);
  EXPECT_EQ(a.att, b.att);
  EXPECT_EQ(a.pos, b.pos);
  EXPECT_EQ(a.sit, b.sit);
}

TEST(FeatureExtractor, RejectsAStateOfAnotherSchemaVersion) {
  auto state = fitted().state();
  state["schema_version"] = "curbside-features-0";
  auto bad = FeatureExtractor::from_state(state);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(bad.status().message().find("schema_version"), std::string::npos);
}

TEST(FeatureExtractor, FitUsesOnlyTheTrainingSplit) {
  PsiDataset ds = hand_dataset(true, true);
  ds.videos[0].split = Split::val;
  auto fx = FeatureExtractor::fit(ds, Split::train, {});
  ASSERT_FALSE(fx.ok());
  EXPECT_NE(fx.status().message().find("train"), std::string::npos);
}

}  // namespace
}  // namespace curbside::data
