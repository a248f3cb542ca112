// Golden tests of the PSI reader on the hand-made trees in tests/fixtures/psi/ (content described
// in tests/fixtures/psi/README.md). Expected values are derived by hand in the comments.
#include "curbside/data/psi_reader.hpp"

#include <gtest/gtest.h>

#include "curbside/data/psi_eval.hpp"

namespace curbside::data {
namespace {

const std::string kGood = std::string(CURBSIDE_TEST_DATA_DIR) + "/psi/good";
const std::string kBad = std::string(CURBSIDE_TEST_DATA_DIR) + "/psi/bad";
const std::string kKey = "PSI2.0_TrainVal/annotations/cognitive_annotation_key_frame/";
const std::string kCv = "PSI2.0_TrainVal/annotations/cv_annotation/";

class GoodTree : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto r = read_psi_tree(kGood);
    ASSERT_TRUE(r.ok()) << r.status().to_string();
    ds_ = new PsiDataset(std::move(*r));
  }
  static void TearDownTestSuite() { delete ds_; }
  static const PsiVideo& video(const std::string& name) {
    for (const PsiVideo& v : ds_->videos) {
      if (v.name == name) return v;
    }
    throw std::runtime_error("no video " + name);
  }
  static const PedestrianSegment* segment(const PsiVideo& v, const std::string& name) {
    for (const PedestrianSegment& s : v.segments) {
      if (s.name == name) return &s;
    }
    return nullptr;
  }
  std::string text(const PsiVideo& v, TextId id) { return v.text(id); }
  static PsiDataset* ds_;
};
PsiDataset* GoodTree::ds_ = nullptr;

TEST_F(GoodTree, ReadsEverySplitVideoWithItsSplit) {
  ASSERT_EQ(ds_->videos.size(), 3u);
  EXPECT_TRUE(ds_->skipped.empty());
  EXPECT_EQ(video("video_0001").split, Split::train);
  EXPECT_EQ(video("video_0002").split, Split::train);
  EXPECT_EQ(video("video_0003").split, Split::val);
}

// video_0001 track_1 observes frames 0-19, 22-41, 50-60 (51 positions).
// Runs: [0..19] (20 frames); after the gap 22 is dropped -> [23..41] (19); after the next gap
// 50 is dropped -> [51..60] (10, not > 16, dropped). Two survivors -> track_1-0, track_1-1.
TEST_F(GoodTree, GapsDropTheFirstFrameAndNameSurvivingRuns) {
  const PsiVideo& v = video("video_0001");
  const PedestrianSegment* s0 = segment(v, "track_1-0");
  const PedestrianSegment* s1 = segment(v, "track_1-1");
  ASSERT_NE(s0, nullptr);
  ASSERT_NE(s1, nullptr);
  EXPECT_EQ(segment(v, "track_1"), nullptr);
  EXPECT_EQ(segment(v, "track_1-2"), nullptr);
  EXPECT_EQ(s0->frame_ids.front(), 0);
  EXPECT_EQ(s0->frame_ids.back(), 19);
  EXPECT_EQ(s1->frame_ids.front(), 23);  // 22 dropped
  EXPECT_EQ(s1->frame_ids.back(), 41);
  EXPECT_EQ(s1->frame_ids.size(), 19u);
  EXPECT_EQ(s1->source_track, "track_1");
  EXPECT_EQ(s1->track_id, 1);
  // Box of frame 23 = position 21 of the file: x1 = 100 + 2*21 = 142.
  EXPECT_FLOAT_EQ(s1->boxes.front().x1, 142.0f);
}

// track_2: 17 frames, no gap (> 16: kept, 2 windows; its one annotation is not_cross, so the
// already-crossed rule cannot cut it). track_3: 16 frames (dropped).
// track_4: 0-16 (17 kept) and 20-36 -> 21-36 after the dropped frame (16, dropped):
// one survivor keeps the unsplit name.
TEST_F(GoodTree, RunsMustBeLongerThanSixteenFrames) {
  const PsiVideo& v = video("video_0001");
  const PedestrianSegment* t2 = segment(v, "track_2");
  ASSERT_NE(t2, nullptr);
  EXPECT_EQ(t2->frame_ids.size(), 17u);
  EXPECT_EQ(segment(v, "track_3"), nullptr);
  const PedestrianSegment* t4 = segment(v, "track_4");
  ASSERT_NE(t4, nullptr);
  EXPECT_EQ(t4->frame_ids.back(), 16);
  EXPECT_EQ(segment(v, "track_4-0"), nullptr);
  EXPECT_EQ(v.segments.size(), 4u);  // track_1-0, track_1-1, track_2, track_4
}

// Annotators of track_1 (file order uid_2, uid_1, uid_3); positions are list indices:
//   uid_2: cross at 5, not_cross at 30 -> not_sure 0-4, cross 5-29, not_cross 30-50
//   uid_1: not_sure at 0, cross at 18  -> not_sure 0-17, cross 18-50
//   uid_3: not_cross at 35             -> not_sure 0-34, not_cross 35-50
// Last intents: not_cross, cross, not_cross -> mode not_cross: no already-crossed cut.
TEST_F(GoodTree, NotSureCountsHalfAndLeadsWithFullDisagreement) {
  const PsiVideo& v = video("video_0001");
  const PedestrianSegment* s0 = segment(v, "track_1-0");
  ASSERT_NE(s0, nullptr);
  ASSERT_EQ(s0->annotators.size(), 3u);
  EXPECT_EQ(s0->annotators[0].annotator, "nlp_vid_1_uid_1");  // sorted by key
  // Position 0: all not_sure -> 0.5, label 1, every 0.5 disagrees with 1.
  EXPECT_FLOAT_EQ(s0->soft_label[0], 0.5f);
  EXPECT_EQ(s0->label[0], 1);
  EXPECT_FLOAT_EQ(s0->disagreement[0], 1.0f);
  // Position 10: (1 + 0.5 + 0.5) / 3 = 2/3; the two 0.5 disagree -> 2/3.
  EXPECT_FLOAT_EQ(s0->soft_label[10], 2.0f / 3.0f);
  EXPECT_FLOAT_EQ(s0->disagreement[10], 2.0f / 3.0f);
  // Position 18: (1 + 1 + 0.5) / 3 = 5/6; only the 0.5 disagrees -> 1/3.
  EXPECT_FLOAT_EQ(s0->soft_label[18], 5.0f / 6.0f);
  EXPECT_FLOAT_EQ(s0->disagreement[18], 1.0f / 3.0f);
  // No cut: all 51 positions were kept, so the last run reaches frame 60 (then dropped as
  // too short) and track_1-1 still ends at 41.
  EXPECT_EQ(segment(v, "track_1-1")->frame_ids.back(), 41);
}

TEST_F(GoodTree, WindowsLabelTheSixteenthFrame) {
  // track_1-0 (frames 0-19): 20 - 15 = 5 windows labelled at frames 15..19.
  // track_1-1 (frames 23-41): 4 windows labelled at 38..41 = f_first + 15 … f_last.
  // Frame 38 is position 36 (frames 22-41 are positions 20-39):
  //   votes uid_1 cross 1, uid_2 not_cross 0, uid_3 not_cross 0 -> 1/3, label 0, 1 of 3 disagree.
  IntentTable gt;
  for (const SampleWindow& w : ds_->windows) {
    const PsiVideo& v = ds_->videos[w.video];
    gt[v.name][v.segments[w.segment].name][std::to_string(w.label_frame)] =
        IntentRecord{double(w.label), w.soft_label, w.disagreement};
  }
  const auto& t10 = gt.at("video_0001").at("track_1-0");
  ASSERT_EQ(t10.size(), 5u);
  EXPECT_TRUE(t10.count("15") && t10.count("19"));
  const auto& t11 = gt.at("video_0001").at("track_1-1");
  ASSERT_EQ(t11.size(), 4u);
  for (const char* f : {"38", "39", "40", "41"}) {
    ASSERT_TRUE(t11.count(f)) << f;
    EXPECT_EQ(t11.at(f).intent, 0);
    EXPECT_DOUBLE_EQ(*t11.at(f).intent_prob, double(1.0f / 3.0f));
    EXPECT_DOUBLE_EQ(*t11.at(f).disagreement, double(1.0f / 3.0f));
  }
  // Frame 15 = position 15: 2/3 (see above); frame 18: 5/6.
  EXPECT_DOUBLE_EQ(*t10.at("15").intent_prob, double(2.0f / 3.0f));
  EXPECT_DOUBLE_EQ(*t10.at("18").intent_prob, double(5.0f / 6.0f));
  // track_2 (frames 100-116): windows labelled 115, 116. track_4 (0-16): labelled 15, 16.
  EXPECT_EQ(gt.at("video_0001").at("track_2").size(), 2u);
  EXPECT_TRUE(gt.at("video_0001").at("track_4").count("16"));
  // Total: video_0001 5+4+2+2 = 13; video_0002 4 (track_5) + 8 (track_6); video_0003 6.
  EXPECT_EQ(ds_->windows.size(), 13u + 12u + 6u);
}

TEST_F(GoodTree, DescriptionsAreBackwardFilledPerAnnotator) {
  // Backward fill: each frame holds the annotator's next description at or after it.
  // Window track_1-0 start 0: t=0 uid_1 "walking normally", uid_2 "looking at my car",
  // uid_3 "waiting for the car to pass"; t=1 uid_1 moves on to "stepping off the curb";
  // t=6 uid_2 moves on to "stepped back".
  const PsiVideo& v = video("video_0001");
  const SampleWindow* w0 = nullptr;
  for (const SampleWindow& w : ds_->windows) {
    if (ds_->videos[w.video].name == "video_0001" && v.segments[w.segment].name == "track_1-0" && w.start == 0) w0 = &w;
  }
  ASSERT_NE(w0, nullptr);
  const WindowView view(*ds_, *w0);
  std::vector<TextId> d;
  view.descriptions(d);
  std::vector<std::string> got;
  for (TextId id : d) got.push_back(v.text(id));
  EXPECT_EQ(got, (std::vector<std::string>{"walking normally", "looking at my car", "waiting for the car to pass",
                                           "stepping off the curb", "stepped back"}));
  // uid_2 (index 1 after sorting) at position 31+ would be "" (after its last annotation).
  const PedestrianSegment* s1 = segment(v, "track_1-1");
  EXPECT_EQ(s1->annotators[1].description.back(), kNoText);
}

TEST_F(GoodTree, MissingOrUnparseableSpeedIsAbsentNeverNaN) {
  const PsiVideo& v = video("video_0001");
  EXPECT_EQ(v.frames[0].speed_kmh, 20.0f);           // "20" (string)
  EXPECT_FALSE(v.frames[10].speed_kmh.has_value());  // key absent
  EXPECT_FALSE(v.frames[13].speed_kmh.has_value());  // ""
  EXPECT_FALSE(v.frames[14].speed_kmh.has_value());  // "NaN": float() parses it, we refuse NaN
  EXPECT_EQ(v.frames[15].speed_kmh, 18.5f);          // 18.5 (number)
}

TEST_F(GoodTree, OtherRoadUsersComeFromCvAnnotation) {
  const PsiVideo& v = video("video_0001");
  ASSERT_EQ(v.frames[3].objects.size(), 3u);
  const SampleWindow& w = ds_->windows[0];  // video_0001, first segment, start 0
  const WindowView view(*ds_, w);
  std::vector<const RoadUser*> others;
  view.other_road_users(3, others);  // frame 3: the car and the traffic light, not track_1
  ASSERT_EQ(others.size(), 2u);
  bool car = false, light = false;
  for (const RoadUser* u : others) {
    car |= u->type == ObjectType::car && u->track_id == 7 && u->box.x2 == 900.0f;
    light |= u->type == ObjectType::traffic_light && u->track_id == 9;
  }
  EXPECT_TRUE(car && light);
  EXPECT_TRUE(v.driving_annotators.empty());  // video_0001 has no driving_decision.json
  EXPECT_TRUE(v.frames[3].driving.empty());
}

// video_0002 track_5 (frames 200-239, cx(i) = 1000 - 20 i, i.e. right of 640 before i = 18).
// Annotators in file order: uid_9 cross@5,11; uid_1 not_cross@8; uid_5 cross@3; uid_4 not_cross@15.
// Last intents cross, not_cross, cross, not_cross: a 2-2 tie; the first in file order (cross)
// wins (key-sorted order would give not_cross and no cut). K = max(11, 8, 3, 15) = 15;
// cx(15) = 700, cx(E=39) = 220: (700-640)(220-640) < 0, so scan: cx(16)=680, cx(17)=660,
// cx(18)=640 -> product 0 counts -> cut = 18: positions 0..18 = frames 200..218 are kept.
TEST_F(GoodTree, AlreadyCrossedCutWithTieRuleAndMidlineScan) {
  const PsiVideo& v = video("video_0002");
  const PedestrianSegment* s = segment(v, "track_5");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->frame_ids.front(), 200);
  EXPECT_EQ(s->frame_ids.back(), 218);
  // Positions 15-18, sorted uid_1 0, uid_4 0, uid_5 1, uid_9 1 -> 0.5, label 1, 2 of 4 disagree.
  EXPECT_FLOAT_EQ(s->soft_label[18], 0.5f);
  EXPECT_EQ(s->label[18], 1);
  EXPECT_FLOAT_EQ(s->disagreement[18], 0.5f);
  // Position 14: uid_4 still not_sure -> (0 + 0.5 + 1 + 1) / 4 = 0.625.
  EXPECT_FLOAT_EQ(s->soft_label[14], 0.625f);
}

// track_6 (frames 300-339, cx = 700 + 5 i, always right of 640): last intents cross, cross,
// not_cross -> cross; K = max(20, 22, 2) = 22; cx(22) and cx(39) on the same side -> cut = K:
// frames 300..322 kept, 23 - 15 = 8 windows.
TEST_F(GoodTree, AlreadyCrossedCutAtTheLastKeyFrameWhenAlreadyOnTheFinalSide) {
  const PsiVideo& v = video("video_0002");
  const PedestrianSegment* s = segment(v, "track_6");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->frame_ids.back(), 322);
  // Position 15: uid_10 0.5, uid_11 0.5, uid_12 0 -> 1/3, label 0; both 0.5 disagree -> 2/3.
  EXPECT_FLOAT_EQ(s->soft_label[15], 1.0f / 3.0f);
  EXPECT_EQ(s->label[15], 0);
  EXPECT_FLOAT_EQ(s->disagreement[15], 2.0f / 3.0f);
  // Position 22: 1, 1, 0 -> 2/3, label 1, 1/3.
  EXPECT_EQ(s->label[22], 1);
  EXPECT_FLOAT_EQ(s->disagreement[22], 1.0f / 3.0f);
}

// video_0003 driving_decision.json (key-frame, frames 0-119 in numeric file order).
// uid_1: frame_10 decrease "slowing for the pedestrian", frame_30 increase "the pedestrian
// stepped back", frame_115 maintain (direction "") "turning at the light"; uid_2: frame_50
// decrease/turnRight "someone is about to cross". Fill order is lexicographic:
//   frame_0, frame_1, frame_10, frame_100..frame_109, frame_11, frame_110..frame_119, frame_12, ...
// uid_1 speed: maintain until frame_10; decrease for frame_100-114 (they follow frame_10) and
//   frame_11; maintain from frame_115 through frame_116-119, frame_12-29 (numerically these would
//   be increase/decrease); increase from frame_30 on (frame_31-39, frame_4, frame_40...frame_99).
// uid_2: maintain/straight until frame_5 (frame_100 sorts before frame_50); decrease/right from
//   frame_50 (frame_51-59, frame_6, ..., frame_99).
TEST_F(GoodTree, DrivingDecisionsFillInLexicographicFrameOrder) {
  const PsiVideo& v = video("video_0003");
  ASSERT_EQ(v.driving_annotators, (std::vector<std::string>{"nlp_vid_3_uid_1", "nlp_vid_3_uid_2"}));
  ASSERT_GE(v.frames.size(), 120u);
  const auto& f100 = v.frames[100].driving;
  ASSERT_EQ(f100.size(), 2u);
  EXPECT_EQ(f100[0].speed, SpeedDecision::decrease);  // inherited from frame_10, numeric: increase
  EXPECT_EQ(f100[1].speed, SpeedDecision::maintain);  // before frame_50 lexicographically
  EXPECT_EQ(f100[1].direction, DirectionDecision::straight);
  EXPECT_EQ(v.frames[12].driving[0].speed, SpeedDecision::maintain);  // after frame_115; numeric: decrease
  EXPECT_EQ(v.frames[20].driving[0].speed, SpeedDecision::maintain);
  EXPECT_EQ(v.frames[4].driving[0].speed, SpeedDecision::increase);  // frame_4 sorts after frame_30
  EXPECT_EQ(v.frames[60].driving[1].speed, SpeedDecision::decrease);
  EXPECT_EQ(v.frames[60].driving[1].direction, DirectionDecision::right);
  EXPECT_EQ(v.frames[6].driving[1].direction, DirectionDecision::right);       // frame_6 after frame_50
  EXPECT_EQ(v.frames[116].driving[0].direction, DirectionDecision::straight);  // "" keeps goStraight
  // Labels: mode over [uid_1, uid_2], ties to uid_1. Frame 100: decrease vs maintain -> decrease.
  ASSERT_TRUE(v.frames[100].driving_label.has_value());
  EXPECT_EQ(v.frames[100].driving_label->speed, SpeedDecision::decrease);
  // Frame 60: increase vs decrease -> increase; direction straight vs right -> straight.
  EXPECT_EQ(v.frames[60].driving_label->speed, SpeedDecision::increase);
  EXPECT_EQ(v.frames[60].driving_label->direction, DirectionDecision::straight);
}

// Explanations: backward fill in reverse lexicographic order, starting at frame_99's "".
// Keys after frame_30 (frame_31-39, frame_4 … frame_99) stay ""; frame_116-119, frame_12-29,
// frame_3 take "the pedestrian stepped back"; frame_100-114 and frame_11 take "turning at the
// light"; frame_0, frame_1 take "slowing for the pedestrian".
TEST_F(GoodTree, DrivingExplanationsBackwardFillInReverseLexicographicOrder) {
  const PsiVideo& v = video("video_0003");
  EXPECT_EQ(v.text(v.frames[100].driving[0].explanation), "turning at the light");
  EXPECT_EQ(v.text(v.frames[11].driving[0].explanation), "turning at the light");
  EXPECT_EQ(v.text(v.frames[12].driving[0].explanation), "the pedestrian stepped back");
  EXPECT_EQ(v.text(v.frames[3].driving[0].explanation), "the pedestrian stepped back");
  EXPECT_EQ(v.text(v.frames[1].driving[0].explanation), "slowing for the pedestrian");
  EXPECT_EQ(v.frames[40].driving[0].explanation, kNoText);
  EXPECT_EQ(v.frames[99].driving[0].explanation, kNoText);
}

// video_0003's pedestrian file is an extended one: read as is, no extension and no cut.
// uid_1 cross everywhere; uid_2 not_cross at positions 0-16, cross 17-20.
// Windows labelled 75..80 (positions 15..20): 75, 76 -> (1 + 0)/2 = 0.5, label 1, 1 of 2
// disagrees; 77..80 -> 1, label 1, 0.
TEST_F(GoodTree, ExtendedFilesAreReadAsIs) {
  const PsiVideo& v = video("video_0003");
  const PedestrianSegment* s = segment(v, "track_2");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->frame_ids.size(), 21u);  // the cut rule would have cut at the key frame 17
  EXPECT_FLOAT_EQ(s->soft_label[15], 0.5f);
  EXPECT_FLOAT_EQ(s->disagreement[15], 0.5f);
  EXPECT_FLOAT_EQ(s->soft_label[17], 1.0f);
  EXPECT_FLOAT_EQ(s->disagreement[17], 0.0f);
  // The window view sees the driving decisions of its frames: position 0 = frame 60.
  for (const SampleWindow& w : ds_->windows) {
    if (ds_->videos[w.video].name != "video_0003" || w.start != 0) continue;
    const WindowView view(*ds_, w);
    EXPECT_EQ(view.frame_id(0), 60);
    ASSERT_TRUE(view.driving_label(0).has_value());
    EXPECT_EQ(view.driving_label(0)->speed, SpeedDecision::increase);
    EXPECT_FLOAT_EQ(*view.speed_kmh(0), 25.0f);  // "40 - 60 * 0.25" = "25.0"
  }
}

TEST(ReaderSplits, OnlyTheRequestedSplitsAreRead) {
  ReaderOptions opt;
  opt.splits = {Split::val};
  auto r = read_psi_tree(kGood, opt);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  ASSERT_EQ(r->videos.size(), 1u);
  EXPECT_EQ(r->videos[0].name, "video_0003");
  EXPECT_EQ(r->windows.size(), 6u);
}

TEST(ReaderThreads, TwoThreadsGiveTheSameWindows) {
  ReaderOptions opt;
  opt.threads = 2;
  size_t calls = 0;
  opt.progress = [&](size_t done, size_t total, const std::string&) {
    ++calls;
    EXPECT_LE(done, total);
  };
  auto r = read_psi_tree(kGood, opt);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(calls, 3u);
  EXPECT_EQ(r->windows.size(), 31u);
}

// ---- malformed input ------------------------------------------------------------------------

Status read_bad_video(const std::string& name) {
  auto r = read_psi_video(kBad + "/PSI2.0_TrainVal/annotations", name, "PSI2.0_TrainVal/annotations/");
  return r.ok() ? Status::ok_status() : r.status();
}

TEST(MalformedPsi, MissingFileIsNotFoundAndNamed) {
  const Status s = read_bad_video("video_0101");
  EXPECT_EQ(s.code(), ErrorCode::not_found);
  EXPECT_EQ(s.message(), kKey + "video_0101/pedestrian_intent.json: cannot open file");
}

TEST(MalformedPsi, BrokenJsonNamesTheFile) {
  const Status s = read_bad_video("video_0102");
  EXPECT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_EQ(s.message().rfind(kCv + "video_0102/cv_annotation.json: malformed JSON: ", 0), 0u) << s.message();
}

TEST(MalformedPsi, WrongTypeNamesTheJsonPath) {
  const Status s = read_bad_video("video_0103");
  EXPECT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_EQ(s.message(), kKey +
                             "video_0103/pedestrian_intent.json: pedestrians.track_1.observed_frames[2]: "
                             "expected a frame id, got string");
}

TEST(MalformedPsi, UnknownIntentNamesTheListElement) {
  const Status s = read_bad_video("video_0104");
  EXPECT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_EQ(s.message(), kKey +
                             "video_0104/pedestrian_intent.json: "
                             "pedestrians.track_1.cognitive_annotations.nlp_vid_1_uid_2.intent[4]: "
                             "unknown intent 'crosss'");
}

TEST(MalformedPsi, ListLengthMismatchNamesTheList) {
  const Status s = read_bad_video("video_0105");
  EXPECT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_EQ(s.message(), kKey +
                             "video_0105/pedestrian_intent.json: "
                             "pedestrians.track_1.cognitive_annotations.nlp_vid_1_uid_2.description: "
                             "length 4 != observed_frames length 5");
}

TEST(MalformedPsi, ShortBoxNamesTheCvPath) {
  const Status s = read_bad_video("video_0106");
  EXPECT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_EQ(s.message(), kCv +
                             "video_0106/cv_annotation.json: frames.frame_2.cv_annotation.pedestrian_track_1.bbox: "
                             "expected [x1, y1, x2, y2], got array of length 3");
}

TEST(MalformedPsi, UnknownDrivingDecisionNamesTheField) {
  const Status s = read_bad_video("video_0107");
  EXPECT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_EQ(s.message(), kKey +
                             "video_0107/driving_decision.json: "
                             "frames.frame_1.cognitive_annotation.nlp_vid_7_uid_1.driving_decision_speed: "
                             "unknown speed decision 'slowDown'");
}

TEST(MalformedPsi, WithoutSkipBadTheFirstBadVideoFailsTheRead) {
  auto r = read_psi_tree(kBad);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), kKey + "video_0101/pedestrian_intent.json: cannot open file");
}

TEST(MalformedPsi, SkipBadListsEveryDamagedVideoWithItsReason) {
  ReaderOptions opt;
  opt.skip_bad = true;
  auto r = read_psi_tree(kBad, opt);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  ASSERT_EQ(r->videos.size(), 1u);
  EXPECT_EQ(r->videos[0].name, "video_0100");
  ASSERT_EQ(r->skipped.size(), 8u);  // 0101-0107 damaged, 0108 listed in the split but absent
  EXPECT_EQ(r->skipped[0].video, "video_0101");
  EXPECT_EQ(r->skipped[0].reason, "not_found: " + kKey + "video_0101/pedestrian_intent.json: cannot open file");
  EXPECT_EQ(r->skipped[3].video, "video_0104");
  EXPECT_NE(r->skipped[3].reason.find("intent[4]: unknown intent 'crosss'"), std::string::npos);
  EXPECT_EQ(r->skipped[7].video, "video_0108");
  EXPECT_NE(r->skipped[7].reason.find("video_0108 (PSI2.0_TrainVal/splits/PSI2_split.json): no annotation folder"),
            std::string::npos)
      << r->skipped[7].reason;
}

TEST(MalformedPsi, MissingRootIsNotFound) {
  auto r = read_psi_tree(kBad + "/nonexistent");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::not_found);
}

}  // namespace
}  // namespace curbside::data
