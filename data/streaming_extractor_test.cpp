#include "curbside/data/streaming_extractor.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "curbside/data/feature_table.hpp"
#include "curbside/data/psi_segments.hpp"
#include "tests/streaming/psi_video_stream.hpp"

namespace curbside::data {
namespace {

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

// A frame under construction: owns what the ObservationFrame points at.
struct Tick {
  int64_t frame = 0;
  std::optional<float> speed_kmh = 30.0f;
  std::vector<ObservedDecision> decisions{{SpeedDecision::decrease, DirectionDecision::straight}};
  std::vector<RoadUser> users;
  std::vector<ObservedDescription> descriptions;
  ObservationFrame view;

  Tick& pedestrian(int32_t id, float cx = 900, float h = 100) {
    users.push_back(RoadUser{ObjectType::pedestrian, id, Box{cx - 20, 450 - h, cx + 20, 450}});
    return *this;
  }
  Tick& car(int32_t id) {
    users.push_back(RoadUser{ObjectType::car, id, Box{700, 420, 780, 480}});
    return *this;
  }
  Tick& describe(int32_t id, uint32_t who, std::string_view text) {
    ObservedDescription d;
    d.track_id = id;
    d.describer_id = who;
    d.text = text;
    descriptions.push_back(d);
    return *this;
  }
  const ObservationFrame& get() {
    view = ObservationFrame{};
    view.stamp_ns = frame * 33'333'333 + 5;
    view.frame_index = frame;
    view.ego_speed_kmh = speed_kmh;
    view.decisions = decisions.data();
    view.n_decisions = static_cast<int>(decisions.size());
    view.road_users = users.data();
    view.n_road_users = static_cast<int>(users.size());
    view.descriptions = descriptions.data();
    view.n_descriptions = static_cast<int>(descriptions.size());
    return view;
  }
};

// One pedestrian (track 5) walking toward the midline and a parked car, at frame f.
Tick walking(int64_t f) {
  Tick t;
  t.frame = f;
  t.speed_kmh = 30.0f - 0.1f * static_cast<float>(f);
  t.pedestrian(5, 900.0f - 2.0f * static_cast<float>(f)).car(7);
  t.describe(5, 1, "He is looking at my car and steps back.");
  return t;
}

struct Rows {
  std::vector<StreamingWindow> windows;
  std::vector<std::vector<float>> values;  // att ++ pos ++ sit per row
};

Rows rows(const FeatureExtractor& fx, const StreamingBatch& b) {
  Rows r;
  const int na = fx.schema().dim(Stream::attention), np = fx.schema().dim(Stream::positional),
            ns = fx.schema().dim(Stream::situational);
  for (int i = 0; i < b.size(); ++i) {
    r.windows.push_back(b.window(i));
    std::vector<float> v(b.attention(i), b.attention(i) + na);
    v.insert(v.end(), b.positional(i), b.positional(i) + np);
    v.insert(v.end(), b.situational(i), b.situational(i) + ns);
    r.values.push_back(std::move(v));
  }
  return r;
}

StreamingExtractor make(const FeatureExtractor& fx, int evict_after_frames = 90) {
  StreamingExtractorOptions o;
  o.evict_after_frames = evict_after_frames;
  auto sx = StreamingExtractor::create(fx, o);
  EXPECT_TRUE(sx.ok()) << sx.status().to_string();
  return std::move(*sx);
}

TEST(StreamingExtractor, APedestrianGetsNothingUntilItsSegmentHolds15Frames) {
  const FeatureExtractor fx = fitted();
  StreamingExtractor sx = make(fx);
  StreamingBatch out(fx.schema());
  for (int f = 0; f < 14; ++f) {
    Tick t = walking(f);
    ASSERT_TRUE(sx.push(t.get(), out).ok());
    EXPECT_EQ(out.size(), 0) << "frame " << f;
  }
  Tick t = walking(14);
  ASSERT_TRUE(sx.push(t.get(), out).ok());
  ASSERT_EQ(out.size(), 1);
  EXPECT_EQ(out.window(0).track_id, 5);
  EXPECT_EQ(out.window(0).frame_index, 14);
  EXPECT_EQ(out.window(0).segment_first_frame, 0);
  EXPECT_FALSE(out.window(0).later_segment);
  EXPECT_EQ(sx.num_tracks(), 2);  // the car is tracked too, for the class rule
}

TEST(StreamingExtractor, MatchesTheOfflineExtractorOnAHandBuiltVideo) {
  // The same scene as a PSI video: one 20-frame segment of track 5 with two annotators, one
  // of whom changes description at frame 8, and a car and a second pedestrian in every frame.
  PsiDataset ds;
  PsiVideo v;
  v.name = "video_0001";
  v.texts = {"", "The pedestrian hasn't noticed the car.", "He is looking at my car and steps back.",
             "She is waiting at the crosswalk."};
  PedestrianSegment seg;
  seg.name = "track_5";
  seg.track_id = 5;
  AnnotatorLabels a1, a2;
  for (int f = 0; f < 20; ++f) {
    seg.frame_ids.push_back(f);
    const float cx = 900.0f - 2.0f * f, yb = 480.0f + 0.5f * f;
    seg.boxes.push_back(Box{cx - 20.0f, yb - 100.0f + 0.3f * f, cx + 20.0f, yb});
    for (AnnotatorLabels* a : {&a1, &a2}) {
      a->intent.push_back(Intent::cross);
      a->key_frame.push_back(f == 0);
    }
    a1.description.push_back(f < 8 ? 1 : 3);
    a2.description.push_back(2);
    seg.soft_label.push_back(1.0f);
    seg.label.push_back(1);
    seg.disagreement.push_back(0.0f);
  }
  seg.annotators = {a1, a2};
  v.frames.resize(20);
  for (int f = 0; f < 20; ++f) {
    VideoFrame& fr = v.frames[static_cast<size_t>(f)];
    fr.has_cv = true;
    if (f % 3 != 0) fr.speed_kmh = 30.0f - 0.37f * static_cast<float>(f);
    fr.driving = {
        DrivingVote{SpeedDecision::decrease, DirectionDecision::straight, kNoText},
        DrivingVote{f < 10 ? SpeedDecision::maintain : SpeedDecision::increase, DirectionDecision::right, kNoText}};
    fr.objects.push_back(RoadUser{ObjectType::car, 7, Box{700, 420, 780, 480.0f + f}});
    fr.objects.push_back(RoadUser{ObjectType::pedestrian, 5, seg.boxes[static_cast<size_t>(f)]});
    fr.objects.push_back(RoadUser{ObjectType::pedestrian, 8, Box{860, 380, 880, 450}});
  }
  v.segments.push_back(seg);
  ds.videos.push_back(v);
  ds.windows = build_windows(ds.videos[0], 0);
  ASSERT_EQ(ds.windows.size(), 5u);

  const FeatureExtractor fx = fitted();
  const auto cache = fx.prepare(ds.videos[0]);
  StreamingExtractor sx = make(fx);
  StreamingBatch out(fx.schema());
  testing::PsiVideoStream stream(ds.videos[0]);
  std::vector<float> att(fx.schema().dim(Stream::attention)), pos(fx.schema().dim(Stream::positional)),
      sit(fx.schema().dim(Stream::situational));
  size_t w = 0;
  for (int f = 0; f < stream.num_frames(); ++f) {
    ASSERT_TRUE(sx.push(stream.frame(f), out).ok());
    for (int i = 0; i < out.size(); ++i) {
      if (out.window(i).track_id != 5 || w == ds.windows.size()) continue;
      const SampleWindow& sw = ds.windows[w];
      ASSERT_EQ(out.window(i).frame_index, sw.label_frame - 1);
      fx.extract(WindowView(ds, sw), cache, att.data(), pos.data(), sit.data());
      for (size_t k = 0; k < att.size(); ++k) EXPECT_EQ(out.attention(i)[k], att[k]) << "frame " << f << " att " << k;
      for (size_t k = 0; k < pos.size(); ++k) EXPECT_EQ(out.positional(i)[k], pos[k]) << "frame " << f << " pos " << k;
      for (size_t k = 0; k < sit.size(); ++k) EXPECT_EQ(out.situational(i)[k], sit[k]) << "frame " << f << " sit " << k;
      ++w;
    }
  }
  EXPECT_EQ(w, ds.windows.size());
}

TEST(StreamingExtractor, AGapDropsTheNextFrameAndALongEarlierRunMakesALaterSegment) {
  const FeatureExtractor fx = fitted();
  StreamingExtractor sx = make(fx);
  StreamingBatch out(fx.schema());
  auto push = [&](int64_t f) {
    Tick t = walking(f);
    ASSERT_TRUE(sx.push(t.get(), out).ok());
  };
  // Run 1: frames 0..16 (17 frames > 16: an offline segment). Gap at 17..18: the vehicle
  // still sends those frames (a skipped frame_index would be resampled), without the pedestrian.
  for (int f = 0; f <= 16; ++f) push(f);
  ASSERT_EQ(out.size(), 1);
  EXPECT_EQ(out.window(0).segment_first_frame, 0);
  EXPECT_FLOAT_EQ(out.positional(0)[kPosTrackAge], 16.0f / 30.0f);
  for (int f = 17; f <= 18; ++f) {
    Tick t;
    t.frame = f;
    t.car(7);
    ASSERT_TRUE(sx.push(t.get(), out).ok());
  }
  // Frame 19 follows the gap and is dropped, so run 2 starts at 20: its first window is at 34.
  for (int f = 19; f <= 33; ++f) {
    push(f);
    EXPECT_EQ(out.size(), 0) << "frame " << f;
  }
  push(34);
  ASSERT_EQ(out.size(), 1);
  EXPECT_EQ(out.window(0).segment_first_frame, 20);
  EXPECT_TRUE(out.window(0).later_segment);
  EXPECT_EQ(out.positional(0)[kPosLaterSegment], 1.0f);
  EXPECT_EQ(out.positional(0)[kPosTrackAge], std::min(kTrackAgeCapS, 14.0f / 30.0f));
}

TEST(StreamingExtractor, AShortEarlierRunIsNoSegmentSoTheNextOneIsNotLater) {
  const FeatureExtractor fx = fitted();
  StreamingExtractor sx = make(fx);
  StreamingBatch out(fx.schema());
  // Run 1: frames 0..15 (16 frames: not > 16, no offline segment). Gap at 16 (the car only).
  for (int f = 0; f <= 15; ++f) {
    Tick t = walking(f);
    ASSERT_TRUE(sx.push(t.get(), out).ok());
  }
  {
    Tick t;
    t.frame = 16;
    t.car(7);
    ASSERT_TRUE(sx.push(t.get(), out).ok());
  }
  for (int f = 17; f <= 32; ++f) {
    Tick t = walking(f);
    ASSERT_TRUE(sx.push(t.get(), out).ok());
  }
  ASSERT_EQ(out.size(), 1);
  EXPECT_EQ(out.window(0).segment_first_frame, 18);
  EXPECT_FALSE(out.window(0).later_segment);
  EXPECT_EQ(out.positional(0)[kPosLaterSegment], 0.0f);
}

TEST(StreamingExtractor, TrackAgeIsBoundedAt10Seconds) {
  const FeatureExtractor fx = fitted();
  StreamingExtractor sx = make(fx);
  StreamingBatch out(fx.schema());
  for (int f = 0; f <= 400; ++f) {
    Tick t = walking(f);
    t.users[0].box = Box{880, 350, 920, 450};  // standing
    ASSERT_TRUE(sx.push(t.get(), out).ok());
  }
  ASSERT_EQ(out.size(), 1);
  EXPECT_EQ(out.positional(0)[kPosTrackAge], kTrackAgeCapS);
}

TEST(StreamingExtractor, ATrackUnseenForMoreThanEvictAfterFramesIsForgotten) {
  const FeatureExtractor fx = fitted();
  StreamingExtractor sx = make(fx, /*evict_after_frames=*/10);
  StreamingBatch out(fx.schema());
  for (int f = 0; f < 20; ++f) {
    Tick t = walking(f);
    ASSERT_TRUE(sx.push(t.get(), out).ok());
  }
  EXPECT_EQ(sx.num_tracks(), 2);
  // Only the car from frame 20 on; at frame 30 the pedestrian was last seen 11 frames ago.
  for (int f = 20; f <= 29; ++f) {
    Tick t;
    t.frame = f;
    t.car(7);
    ASSERT_TRUE(sx.push(t.get(), out).ok());
  }
  EXPECT_EQ(sx.num_tracks(), 2);
  {
    Tick t;
    t.frame = 30;
    t.car(7);
    ASSERT_TRUE(sx.push(t.get(), out).ok());
  }
  EXPECT_EQ(sx.num_tracks(), 1);
  // Its id is now free for another class, and a pedestrian 5 afterwards is a new track (its
  // first segment, not a later one).
  Tick t;
  t.frame = 31;
  t.car(7);
  t.users.push_back(RoadUser{ObjectType::bicycle, 5, Box{100, 400, 140, 450}});
  ASSERT_TRUE(sx.push(t.get(), out).ok());
}

TEST(StreamingExtractor, TheSameTextFromTwoDescribersCountsTwiceAndStructuredCuesReplaceDetection) {
  const FeatureExtractor fx = fitted();
  StreamingExtractor sx = make(fx);
  StreamingBatch out(fx.schema());
  CueFlags gesture{};
  gesture.stated[kCueGesture] = 1;
  for (int f = 0; f < 15; ++f) {
    Tick t = walking(f);
    t.describe(5, 2, "He is looking at my car and steps back.");
    ObservedDescription cues_only;
    cues_only.track_id = 5;
    cues_only.describer_id = 3;
    cues_only.cues = gesture;
    t.descriptions.push_back(cues_only);
    ASSERT_TRUE(sx.push(t.get(), out).ok());
  }
  ASSERT_EQ(out.size(), 1);
  EXPECT_EQ(out.attention(0)[kAttLooking], 2.0f);
  EXPECT_EQ(out.attention(0)[kAttSteppingBack], 2.0f);
  EXPECT_EQ(out.attention(0)[kAttGesture], 1.0f);
  EXPECT_EQ(out.attention(0)[kAttNumDescriptions], 3.0f);
  EXPECT_EQ(out.attention(0)[kAttNumAnnotators], 3.0f);
  EXPECT_EQ(out.situational(0)[kSitTextMissing], 0.0f);
  // One distinct text (the cues-only description adds no term): the embedding of that text.
  std::vector<float> e(static_cast<size_t>(fx.text_embedding().dims()));
  fx.text_embedding().embed("He is looking at my car and steps back.", e.data());
  for (size_t k = 0; k < e.size(); ++k) EXPECT_EQ(out.situational(0)[kSitTextFirst + k], e[k]) << k;
}

// ---- Lower rates: frame_index steps of 2 .. kMaxResampledStepFrames are resampled onto the grid.

// walking(f) observed only at the frames `keep` accepts, with stamps moved by jitter_ns(f).
template <typename Keep, typename Jitter>
std::vector<Rows> stream_walking(const FeatureExtractor& fx, int64_t n_frames, Keep keep, Jitter jitter_ns) {
  StreamingExtractor sx = make(fx);
  StreamingBatch out(fx.schema());
  std::vector<Rows> per_frame(static_cast<size_t>(n_frames));
  for (int64_t f = 0; f < n_frames; ++f) {
    if (!keep(f)) continue;
    Tick t = walking(f);
    ObservationFrame v = t.get();
    v.stamp_ns += jitter_ns(f);
    const Status s = sx.push(v, out);
    EXPECT_TRUE(s.ok()) << "frame " << f << ": " << s.to_string();
    per_frame[static_cast<size_t>(f)] = rows(fx, out);
  }
  return per_frame;
}

int64_t no_jitter(int64_t) { return 0; }

TEST(StreamingExtractor, A10HzStreamIsResampledAndGetsItsFirstWindowAtFrame15) {
  const FeatureExtractor fx = fitted();
  const auto at_10hz = stream_walking(
      fx, 60, [](int64_t f) { return f % 3 == 0; }, no_jitter);
  for (int64_t f = 0; f < 15; f += 3) EXPECT_TRUE(at_10hz[static_cast<size_t>(f)].windows.empty()) << "frame " << f;
  for (int64_t f = 15; f < 60; f += 3) {
    const Rows& r = at_10hz[static_cast<size_t>(f)];
    ASSERT_EQ(r.windows.size(), 1u) << "frame " << f;
    EXPECT_EQ(r.windows[0].track_id, 5);
    EXPECT_EQ(r.windows[0].frame_index, f);
    EXPECT_EQ(r.windows[0].segment_first_frame, 0);  // the filled frames belong to the segment
    EXPECT_FALSE(r.windows[0].later_segment);
  }
}

TEST(StreamingExtractor, ALinearScene10HzMatchesItsOwn30HzWindowsUpToRounding) {
  // walking(): box and ego speed linear in the frame, votes and description constant, so the
  // interpolated frames are the frames a 30 Hz stream would have sent.
  const FeatureExtractor fx = fitted();
  const auto at_30hz = stream_walking(
      fx, 60, [](int64_t) { return true; }, no_jitter);
  const auto at_10hz = stream_walking(
      fx, 60, [](int64_t f) { return f % 3 == 0; }, no_jitter);
  for (int64_t f = 15; f < 60; f += 3) {
    const Rows &a = at_30hz[static_cast<size_t>(f)], &b = at_10hz[static_cast<size_t>(f)];
    ASSERT_EQ(a.values.size(), 1u);
    ASSERT_EQ(b.values.size(), 1u);
    for (size_t k = 0; k < a.values[0].size(); ++k)
      EXPECT_NEAR(b.values[0][k], a.values[0][k], 1e-3 * (1.0 + std::fabs(a.values[0][k])))
          << "frame " << f << " value " << k;
  }
}

TEST(StreamingExtractor, At15And20HzEveryObservedFrameAfterTheFirst15GridFramesHasAWindow) {
  const FeatureExtractor fx = fitted();
  // 20 Hz: frame_index = round(capture time x 30) = 0, 2, 3, 5, 6, 8, ... (steps 2 and 1).
  auto at_20hz = [](int64_t f) { return f % 3 != 1; };
  auto at_15hz = [](int64_t f) { return f % 2 == 0; };
  const auto r20 = stream_walking(fx, 60, at_20hz, no_jitter);
  const auto r15 = stream_walking(fx, 60, at_15hz, no_jitter);
  for (int64_t f = 14; f < 60; ++f) {
    EXPECT_EQ(r20[static_cast<size_t>(f)].windows.size(), at_20hz(f) ? 1u : 0u) << "frame " << f;
    EXPECT_EQ(r15[static_cast<size_t>(f)].windows.size(), at_15hz(f) ? 1u : 0u) << "frame " << f;
  }
}

TEST(StreamingExtractor, JitteredStampsChangeNothingTheGridIsFrameIndex) {
  const FeatureExtractor fx = fitted();
  auto every_3rd = [](int64_t f) { return f % 3 == 0; };
  const auto plain = stream_walking(fx, 60, every_3rd, no_jitter);
  // Up to +-15 ms either way (stamps still increasing), as a capture clock with jitter stamps them.
  const auto jittered =
      stream_walking(fx, 60, every_3rd, [](int64_t f) { return ((f * 7919) % 31 - 15) * int64_t{1'000'000}; });
  for (size_t f = 0; f < plain.size(); ++f) {
    EXPECT_EQ(jittered[f].values, plain[f].values) << "frame " << f;
    ASSERT_EQ(jittered[f].windows.size(), plain[f].windows.size());
  }
}

TEST(StreamingExtractor, AStepOfFourIsResampledAndAStepOfFiveIsAGap) {
  const FeatureExtractor fx = fitted();
  const auto step4 = stream_walking(
      fx, 80, [](int64_t f) { return f % 4 == 0; }, no_jitter);
  EXPECT_EQ(step4[16].windows.size(), 1u);
  EXPECT_EQ(step4[76].windows.size(), 1u);
  // 6 Hz: every step is a gap, so no track ever holds 15 frames (a stream too slow for the model
  // is answered REASON_INSUFFICIENT_HISTORY, as before).
  const auto step5 = stream_walking(
      fx, 80, [](int64_t f) { return f % 5 == 0; }, no_jitter);
  for (size_t f = 0; f < step5.size(); ++f) EXPECT_TRUE(step5[f].windows.empty()) << "frame " << f;
}

TEST(StreamingExtractor, AResampledStepFillsOnlyTracksSeenAtBothEndsAndHoldsDescriptionsAndVotes) {
  const FeatureExtractor fx = fitted();
  StreamingExtractor sx = make(fx);
  StreamingBatch out(fx.schema());
  // Track 5 at 10 Hz from frame 0; track 9 first seen at frame 3, absent at 6, seen again from 9
  // (a gap of its own: frame 9 is dropped, its segment starts at 10, filled from 9 to 12).
  for (int64_t f = 0; f <= 27; f += 3) {
    Tick t = walking(f);
    if (f != 0 && f != 6) t.pedestrian(9, 400);
    ASSERT_TRUE(sx.push(t.get(), out).ok()) << "frame " << f;
    if (f == 24) {
      ASSERT_EQ(out.size(), 2);  // track 5 (from 0) and track 9 (10 .. 24: 15 frames)
      EXPECT_EQ(out.window(1).track_id, 9);
      EXPECT_EQ(out.window(1).segment_first_frame, 10);
      // One describer, one text: the held description is the same distinct description.
      EXPECT_EQ(out.attention(0)[kAttNumDescriptions], 1.0f);
      EXPECT_EQ(out.attention(0)[kAttNoDescription], 0.0f);
      EXPECT_EQ(out.attention(1)[kAttNoDescription], 1.0f);
      EXPECT_EQ(out.situational(0)[kSitDecisionMissing], 0.0f);
    }
  }
}

TEST(StreamingExtractor, TwoObservationsOnOneGridFrameAreRefusedByFrameIndex) {
  // A 10 Hz producer that numbers its own frames 0, 1, 2 at 100 ms is not refused (frame_index
  // counts grid frames; the stamp is not read for placement), but one that sends the same grid
  // frame twice is.
  const FeatureExtractor fx = fitted();
  StreamingExtractor sx = make(fx);
  StreamingBatch out(fx.schema());
  for (int64_t f = 0; f <= 9; f += 3) {
    Tick t = walking(f);
    ASSERT_TRUE(sx.push(t.get(), out).ok());
  }
  Tick again = walking(9);
  ObservationFrame v = again.get();
  v.stamp_ns += 20'000'000;  // later in time, the same grid frame
  const Status s = sx.push(v, out);
  EXPECT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_NE(s.message().find("observation.frame_index: 9 does not follow the last frame 9"), std::string::npos)
      << s.message();
  Tick next = walking(12);
  EXPECT_TRUE(sx.push(next.get(), out).ok());
}

// ---- Bad input: each frame is rejected with invalid_argument naming the field, and the
// extractor goes on exactly as one that never saw it.

void expect_rejected_without_harm(Tick bad, const std::string& field) {
  const FeatureExtractor fx = fitted();
  StreamingExtractor a = make(fx), b = make(fx);
  StreamingBatch out_a(fx.schema()), out_b(fx.schema());
  for (int f = 0; f < 10; ++f) {
    Tick ta = walking(f), tb = walking(f);
    ASSERT_TRUE(a.push(ta.get(), out_a).ok());
    ASSERT_TRUE(b.push(tb.get(), out_b).ok());
  }
  const Status s = a.push(bad.get(), out_a);
  EXPECT_EQ(s.code(), ErrorCode::invalid_argument) << s.to_string();
  EXPECT_NE(s.message().find(field), std::string::npos) << s.message();
  EXPECT_EQ(out_a.size(), 0);
  EXPECT_EQ(a.num_tracks(), b.num_tracks());
  for (int f = 10; f < 30; ++f) {
    Tick ta = walking(f), tb = walking(f);
    ASSERT_TRUE(a.push(ta.get(), out_a).ok()) << "frame " << f;
    ASSERT_TRUE(b.push(tb.get(), out_b).ok());
    const Rows ra = rows(fx, out_a), rb = rows(fx, out_b);
    ASSERT_EQ(ra.values, rb.values) << "frame " << f;
    ASSERT_EQ(ra.windows.size(), rb.windows.size());
    for (size_t i = 0; i < ra.windows.size(); ++i)
      EXPECT_EQ(ra.windows[i].segment_first_frame, rb.windows[i].segment_first_frame);
  }
  EXPECT_EQ(a.num_tracks(), b.num_tracks());
}

TEST(StreamingExtractor, RejectsANaNBox) {
  Tick t = walking(10);
  t.users[0].box.x2 = std::numeric_limits<float>::quiet_NaN();
  expect_rejected_without_harm(t, "observation.road_users[0].box: x2 is not finite");
}

TEST(StreamingExtractor, RejectsABoxOfNegativeSize) {
  Tick t = walking(10);
  t.users[1].box = Box{780, 420, 700, 480};
  expect_rejected_without_harm(t, "observation.road_users[1].box: x2 < x1");
}

TEST(StreamingExtractor, RejectsABoxFarOffTheImage) {
  Tick t = walking(10);
  t.users[1].box = Box{2000, 420, 2600, 480};
  expect_rejected_without_harm(t, "observation.road_users[1].box: more than one image size off");
  Tick far = walking(10);
  far.users[0].box = Box{-5000, 300, 100, 400};
  expect_rejected_without_harm(far, "observation.road_users[0].box: more than one image size off");
}

TEST(StreamingExtractor, AcceptsABoxJustBesideTheImage) {
  const FeatureExtractor fx = fitted();
  StreamingExtractor sx = make(fx);
  StreamingBatch out(fx.schema());
  for (int f = 0; f < 15; ++f) {
    Tick t = walking(f);
    t.users.push_back(RoadUser{ObjectType::pedestrian, 9, Box{-38, 370, -0.5f, 460}});  // leaving on the left
    ASSERT_TRUE(sx.push(t.get(), out).ok());
  }
  ASSERT_EQ(out.size(), 2);
  EXPECT_EQ(out.situational(0)[kSitNumPedestrians], 1.0f);
}

TEST(StreamingExtractor, RejectsTimeGoingBackwards) {
  expect_rejected_without_harm(walking(9), "observation.frame_index: 9 does not follow the last frame 9");
  expect_rejected_without_harm(walking(3), "observation.frame_index: 3");
  const FeatureExtractor fx = fitted();
  StreamingExtractor a = make(fx);
  StreamingBatch out(fx.schema());
  for (int f = 0; f < 10; ++f) {
    Tick ta = walking(f);
    ASSERT_TRUE(a.push(ta.get(), out).ok());
  }
  Tick t = walking(10);
  const ObservationFrame& good = t.get();
  ObservationFrame bad = good;
  bad.stamp_ns = 1;  // frame 10 stamped before frame 9
  const Status s = a.push(bad, out);
  EXPECT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_NE(s.message().find("observation.stamp_ns"), std::string::npos) << s.message();
  EXPECT_TRUE(a.push(good, out).ok());  // the same frame, stamped right, is still accepted
}

TEST(StreamingExtractor, RejectsATrackIdReusedByAnotherClass) {
  Tick t = walking(10);
  t.users[1].type = ObjectType::bus;  // track 7 was a car
  expect_rejected_without_harm(t, "observation.road_users[1].type: track 7 is a car, not a bus");
}

TEST(StreamingExtractor, RejectsADuplicateTrackIdInOneFrame) {
  Tick t = walking(10);
  t.car(7);
  expect_rejected_without_harm(t, "observation.road_users: track id 7 appears twice");
}

TEST(StreamingExtractor, RejectsOversizeText) {
  const std::string text(kMaxDescriptionBytes + 1, 'a');
  Tick t = walking(10);
  t.describe(5, 2, text);
  expect_rejected_without_harm(t, "observation.descriptions[1].text: 1025 bytes");
}

TEST(StreamingExtractor, RejectsADescriptionOfNoPedestrianInTheFrame) {
  Tick t = walking(10);
  t.describe(7, 2, "a car");
  expect_rejected_without_harm(t, "observation.descriptions[1].track_id: no pedestrian with track id 7");
}

TEST(StreamingExtractor, RejectsTwoDescriptionsByOneDescriber) {
  Tick t = walking(10);
  t.describe(5, 1, "again");
  expect_rejected_without_harm(t, "describer 1 describes track 5 twice");
}

TEST(StreamingExtractor, RejectsNonFiniteSpeedAndBadEnums) {
  Tick t = walking(10);
  t.speed_kmh = std::numeric_limits<float>::infinity();
  expect_rejected_without_harm(t, "observation.ego_speed_kmh: not finite");
  Tick d = walking(10);
  d.decisions[0].speed = static_cast<SpeedDecision>(7);
  expect_rejected_without_harm(d, "observation.decisions[0].speed");
  Tick u = walking(10);
  u.users[1].type = static_cast<ObjectType>(-3);
  expect_rejected_without_harm(u, "observation.road_users[1].type: not an ObjectType");
  Tick c = walking(10);
  CueFlags two{};
  two.stated[0] = 2;
  c.descriptions[0].cues = two;
  expect_rejected_without_harm(c, "observation.descriptions[0].cues");
}

TEST(StreamingExtractor, RejectsMoreRoadUsersOrPedestriansThanAFrameHolds) {
  Tick t = walking(10);
  for (int i = 0; i < kMaxRoadUsersPerFrame; ++i) t.car(100 + i);
  expect_rejected_without_harm(t, "observation.n_road_users: 130 outside 0..128");
  Tick p = walking(10);
  for (int i = 0; i < kMaxPedestriansPerFrame; ++i) p.pedestrian(100 + i, 100.0f + 10.0f * i);
  expect_rejected_without_harm(p, "observation.road_users[65]: more than 64 pedestrians");
}

TEST(StreamingExtractor, RejectsMoreLiveTracksThanAVehicleHolds) {
  const FeatureExtractor fx = fitted();
  StreamingExtractor sx = make(fx);
  StreamingBatch out(fx.schema());
  // 2 tracks of walking() + 2 x 127 cars in two frames = 256 live tracks.
  for (int f = 0; f < 2; ++f) {
    Tick t = walking(f);
    for (int i = 0; i < kMaxRoadUsersPerFrame - 2; ++i) t.car(1000 * (f + 1) + i);
    ASSERT_TRUE(sx.push(t.get(), out).ok());
  }
  {
    Tick t = walking(2);
    t.car(2000 + kMaxRoadUsersPerFrame);
    t.car(3000);
    ASSERT_TRUE(sx.push(t.get(), out).ok());
  }
  ASSERT_EQ(sx.num_tracks(), kMaxTracksPerVehicle);
  Tick t = walking(3);
  t.car(4000);
  const Status s = sx.push(t.get(), out);
  EXPECT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_NE(s.message().find("observation.road_users[2].track_id: track 4000 would be one more than the 256 live"),
            std::string::npos)
      << s.message();
  EXPECT_EQ(sx.num_tracks(), kMaxTracksPerVehicle);
  Tick ok = walking(3);
  EXPECT_TRUE(sx.push(ok.get(), out).ok());
  // 90 frames after frame 2 the cars are evicted and new tracks fit again.
  Tick later = walking(93);
  later.car(4000);
  EXPECT_TRUE(sx.push(later.get(), out).ok());
  EXPECT_EQ(sx.num_tracks(), 3);
}

TEST(StreamingExtractor, RejectsMoreDescribersThanATrackHolds) {
  Tick t = walking(10);
  std::vector<std::string> texts(kMaxDescribersPerTrack);
  for (int i = 0; i < kMaxDescribersPerTrack; ++i) texts[static_cast<size_t>(i)] = "text " + std::to_string(i);
  for (int i = 0; i < kMaxDescribersPerTrack; ++i)
    t.describe(5, 100 + static_cast<uint32_t>(i), texts[static_cast<size_t>(i)]);
  expect_rejected_without_harm(t, "track 5 would have more than 24 describers");
}

TEST(StreamingExtractor, RejectsAnOptionOutOfRangeAndABatchOfAnotherSchema) {
  const FeatureExtractor fx = fitted();
  StreamingExtractorOptions o;
  o.evict_after_frames = 0;
  EXPECT_EQ(StreamingExtractor::create(fx, o).status().code(), ErrorCode::invalid_argument);
  StreamingExtractor sx = make(fx);
  auto other = build_feature_schema(8);
  ASSERT_TRUE(other.ok());
  StreamingBatch wrong(*other);
  Tick t = walking(0);
  EXPECT_EQ(sx.push(t.get(), wrong).code(), ErrorCode::invalid_argument);
}

}  // namespace
}  // namespace curbside::data
