#include "curbside/data/description_cues.hpp"

#include <string>
#include <utility>

#include <gtest/gtest.h>

namespace curbside::data {
namespace {

TEST(DetectCues, NegatedGazeIsNotGaze) {
  const CueFlags f = detect_cues("The pedestrian hasn't noticed the car.");
  EXPECT_EQ(f.stated[kCueGaze], 0);
  EXPECT_EQ(f.negated[kCueGaze], 1);
  const CueFlags g = detect_cues("He doesn't see the car. The road has a crosswalk.");
  EXPECT_EQ(g.stated[kCueGaze], 0);
  EXPECT_EQ(g.negated[kCueGaze], 1);
  const CueFlags h = detect_cues("The target is not looking at my car");
  EXPECT_EQ(h.stated[kCueGaze], 0);
  EXPECT_EQ(h.negated[kCueGaze], 1);
}

TEST(DetectCues, StatedCuesInSeveralClauses) {
  const CueFlags f = detect_cues("She is looking at my car and steps back; my car is slowing.");
  EXPECT_EQ(f.stated[kCueGaze], 1);
  EXPECT_EQ(f.stated[kCueSteppingBack], 1);
  EXPECT_EQ(f.stated[kCueCommitment], 0);
  EXPECT_EQ(f.negated[kCueGaze], 0);
}

TEST(DetectCues, NegationScopeEndsAtTheClause) {
  // "didn't" negates "stop" in its own sentence only.
  const CueFlags f = detect_cues("The car didn't stop. The pedestrian is looking at my car.");
  EXPECT_EQ(f.stated[kCueGaze], 1);
  EXPECT_EQ(f.negated[kCueGaze], 0);
  // "but" ends the scope too; a negator more than three words before the cue does not count.
  EXPECT_EQ(detect_cues("He is not happy but sees the car").stated[kCueGaze], 1);
  EXPECT_EQ(detect_cues("He is not in a hurry, he sees the car").stated[kCueGaze], 1);
}

TEST(DetectCues, CommitmentHesitationAndTheirNegations) {
  const CueFlags f = detect_cues("He is not walking toward the road; he is waiting.");
  EXPECT_EQ(f.negated[kCueCommitment], 1);
  EXPECT_EQ(f.stated[kCueCommitment], 0);
  EXPECT_EQ(f.stated[kCueHesitation], 1);
  const CueFlags g = detect_cues("the pedestrian doesn't hesitate and is stepping off the curb");
  EXPECT_EQ(g.stated[kCueHesitation], 0);
  EXPECT_EQ(g.negated[kCueHesitation], 1);
  EXPECT_EQ(g.stated[kCueCommitment], 1);
}

// (stated, negated) as the detector flags `cue` in `text`.
std::pair<int, int> flags(const std::string& text, DescriptionCue cue) {
  const CueFlags f = detect_cues(text);
  return {f.stated[static_cast<size_t>(cue)], f.negated[static_cast<size_t>(cue)]};
}
const std::pair<int, int> kStated{1, 0}, kNegated{0, 1}, kAbsent{0, 0};

// A clause about the ego vehicle is the ego's cue, never the pedestrian's.
TEST(DetectCues, EgoClausesSpeakOfTheEgo) {
  EXPECT_EQ(flags("my car almost stopped", kCueEgoSlowing), kStated);
  EXPECT_EQ(flags("my car almost stopped", kCueHesitation), kAbsent);
  EXPECT_EQ(flags("My car almost stopped. The pedestrian is waiting.", kCueHesitation), kStated);
  EXPECT_EQ(flags("The driver reduces speed", kCueEgoSlowing), kStated);
  EXPECT_EQ(flags("the pedestrian slowed down and stopped", kCueEgoSlowing), kAbsent);
  EXPECT_EQ(flags("the pedestrian slowed down and stopped", kCueHesitation), kStated);
  EXPECT_EQ(flags("my car keeps its speed", kCueEgoSlowing), kNegated);
  EXPECT_EQ(flags("He looks left and right; my car is not slowing down", kCueEgoSlowing), kNegated);
  EXPECT_EQ(flags("He looks left and right; my car is not slowing down", kCueHeadTurn), kStated);
  // A subject after "and" opens a new clause: the pedestrian's waiting is still hers.
  EXPECT_EQ(flags("my car slows down and she is waiting", kCueEgoSlowing), kStated);
  EXPECT_EQ(flags("my car slows down and she is waiting", kCueHesitation), kStated);
}

TEST(DetectCues, Crosswalk) {
  EXPECT_EQ(flags("Crosswalk.", kCueCrosswalk), kStated);
  EXPECT_EQ(flags("zebra crossing ahead", kCueCrosswalk), kStated);
  EXPECT_EQ(flags("There is no crosswalk here", kCueCrosswalk), kNegated);
  EXPECT_EQ(flags("She is crossing the road", kCueCrosswalk), kAbsent);
}

TEST(DetectCues, OtherCues) {
  EXPECT_EQ(detect_cues("He looks left and right.").stated[kCueHeadTurn], 1);
  EXPECT_EQ(detect_cues("She is on the phone").stated[kCueDistraction], 1);
  EXPECT_EQ(detect_cues("They waved thank you to the driver").stated[kCueGesture], 1);
  EXPECT_EQ(detect_cues("He is letting the vehicle pass").stated[kCueLettingPass], 1);
  EXPECT_EQ(detect_cues("The target retreats to the curb").stated[kCueSteppingBack], 1);
  const CueFlags none = detect_cues("Someone is walking normally. Turning lane, stop sign at the corner.");
  for (int c = 0; c < kNumDescriptionCues; ++c) {
    EXPECT_EQ(none.stated[static_cast<size_t>(c)], 0) << c;
    EXPECT_EQ(none.negated[static_cast<size_t>(c)], 0) << c;
  }
}

TEST(CueTokens, KeepsContractionsAndMarksClauseEnds) {
  const auto t = cue_tokens("He hasn't; OK.");
  ASSERT_EQ(t.size(), 5u);
  EXPECT_EQ(t[1], "hasn't");
  EXPECT_EQ(t[2], "|");
  EXPECT_EQ(t[3], "ok");
}

}  // namespace
}  // namespace curbside::data
