#include "curbside/data/psi_extension.hpp"

#include <gtest/gtest.h>

namespace curbside::data {
namespace {

RawPedestrian pedestrian(int n, float cx) {
  RawPedestrian p;
  p.track = "track_1";
  for (int i = 0; i < n; ++i) {
    p.observed_frames.push_back(10 + i);
    p.bboxes.push_back(Box{cx - 10, 0, cx + 10, 50});
    p.center_x.push_back(cx);
  }
  return p;
}

RawAnnotator annotator(const std::string& id, int n) {
  RawAnnotator a;
  a.id = id;
  a.intent.assign(n, std::nullopt);
  a.description.assign(n, kNoText);
  a.key_frame.assign(n, 0);
  return a;
}

TEST(ExtendIntent, ForwardFillStartsNotSureAndBackwardFillStartsAtTheLastElement) {
  RawPedestrian p = pedestrian(6, 100);
  RawAnnotator a = annotator("a", 6);
  a.intent[2] = Intent::not_cross;
  a.description[2] = 7;
  a.intent[4] = Intent::not_cross;
  a.description[5] = 9;  // the last element itself is annotated (description only)
  p.annotators = {a};
  ASSERT_TRUE(extend_intent_key_frames(p, "x").ok());
  const RawAnnotator& e = p.annotators[0];
  // intent: ns ns nc nc nc nc (position 5 has no intent of its own: carries not_cross)
  EXPECT_EQ(e.intent[0], Intent::not_sure);
  EXPECT_EQ(e.intent[1], Intent::not_sure);
  EXPECT_EQ(e.intent[2], Intent::not_cross);
  EXPECT_EQ(e.intent[5], Intent::not_cross);
  // description backward from the last element 9: 5->9, 4->9, 3->9, 2->7, 1->7, 0->7.
  EXPECT_EQ(e.description, (std::vector<TextId>{7, 7, 7, 9, 9, 9}));
  EXPECT_EQ(p.observed_frames.size(), 6u);  // mode not_cross: no cut
}

TEST(ExtendIntent, DescriptionsAfterTheLastAnnotationStayEmpty) {
  RawPedestrian p = pedestrian(4, 100);
  RawAnnotator a = annotator("a", 4);
  a.description[1] = 3;
  a.intent[1] = Intent::not_cross;
  p.annotators = {a};
  ASSERT_TRUE(extend_intent_key_frames(p, "x").ok());
  EXPECT_EQ(p.annotators[0].description, (std::vector<TextId>{3, 3, kNoText, kNoText}));
}

TEST(ModeFirstWins, TieGoesToTheEarliestValue) {
  EXPECT_EQ(mode_first_wins({Intent::not_cross, Intent::cross, Intent::cross, Intent::not_cross}), Intent::not_cross);
  EXPECT_EQ(mode_first_wins({Intent::cross, Intent::not_cross, Intent::not_cross}), Intent::not_cross);
  EXPECT_EQ(mode_first_wins({Intent::not_sure, Intent::cross}), Intent::not_sure);
}

TEST(ExtendIntent, CrossModeWithoutKeyFramesIsAnError) {
  // The official script crashes on max([]) here; we report it.
  RawPedestrian p = pedestrian(3, 100);
  RawAnnotator a = annotator("a", 3);
  a.intent[0] = Intent::cross;  // intent set but key_frame stays 0
  p.annotators = {a};
  const Status s = extend_intent_key_frames(p, "f.json: pedestrians.track_1");
  EXPECT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_EQ(s.message(),
            "f.json: pedestrians.track_1: already-crossed rule: the last intents' mode is cross "
            "but no annotator has a key_frame != 0");
}

TEST(ExtendIntent, CutAtKeyFrameOnTheFinalSideOfTheMidline) {
  // All on the left (cx = 100): cut = K = 2, keep 3 of 6 positions.
  RawPedestrian p = pedestrian(6, 100);
  RawAnnotator a = annotator("a", 6);
  a.intent[2] = Intent::cross;
  a.key_frame[2] = 1;
  p.annotators = {a};
  ASSERT_TRUE(extend_intent_key_frames(p, "x").ok());
  EXPECT_EQ(p.observed_frames, (std::vector<int>{10, 11, 12}));
  EXPECT_EQ(p.annotators[0].key_frame.size(), 3u);
  EXPECT_EQ(p.center_x.size(), 3u);
}

TEST(ExtendIntent, ScanToTheFirstPositionOnTheFinalSide) {
  // cx = 700, 690, 650, 645, 600, 580: K = 1 (right), E on the left -> first i >= 1 with
  // (cx - 640)(580 - 640) >= 0 is i = 4 (600): keep 0..4.
  RawPedestrian p = pedestrian(6, 0);
  const double cx[] = {700, 690, 650, 645, 600, 580};
  for (int i = 0; i < 6; ++i) p.center_x[i] = cx[i];
  RawAnnotator a = annotator("a", 6);
  a.intent[1] = Intent::cross;
  a.key_frame[1] = 1;
  p.annotators = {a};
  ASSERT_TRUE(extend_intent_key_frames(p, "x").ok());
  EXPECT_EQ(p.observed_frames.size(), 5u);
}

TEST(ExtendIntent, LengthMismatchNamesTheAnnotator) {
  RawPedestrian p = pedestrian(3, 100);
  RawAnnotator a = annotator("nlp_1", 3);
  a.key_frame.pop_back();
  p.annotators = {a};
  const Status s = extend_intent_key_frames(p, "f.json: pedestrians.track_1");
  EXPECT_EQ(s.message(),
            "f.json: pedestrians.track_1.cognitive_annotations.nlp_1: intent/description/key_frame "
            "lengths 3/3/2 != observed_frames length 3");
}

TEST(ExtendDriving, LexicographicForwardFill) {
  RawDriving d;
  d.annotators = {"u"};
  // Frames 0, 2, 10, 100 in file order; lexicographic: frame_0, frame_10, frame_100, frame_2.
  for (int f : {0, 2, 10, 100}) {
    d.frame_keys.push_back("frame_" + std::to_string(f));
    d.frame_ids.push_back(f);
    d.votes.push_back({RawDrivingVote{}});
  }
  d.votes[2][0].speed = SpeedDecision::decrease;  // frame_10
  d.votes[2][0].explanation = 4;
  ASSERT_TRUE(extend_driving_key_frames(d, "x").ok());
  EXPECT_EQ(d.votes[0][0].speed, SpeedDecision::maintain);  // frame_0 precedes frame_10
  EXPECT_EQ(d.votes[3][0].speed, SpeedDecision::decrease);  // frame_100 follows frame_10
  EXPECT_EQ(d.votes[1][0].speed, SpeedDecision::decrease);  // frame_2 follows frame_100
  EXPECT_EQ(d.votes[1][0].direction, DirectionDecision::straight);
  // Explanation: reverse lex from frame_2 (""): frame_2 "", frame_100 "", frame_10 4, frame_0 4.
  EXPECT_EQ(d.votes[0][0].explanation, 4u);
  EXPECT_EQ(d.votes[3][0].explanation, kNoText);
}

}  // namespace
}  // namespace curbside::data
