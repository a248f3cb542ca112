// Negation-aware cue detector for annotator descriptions (the attention stream): finds gaze,
// head turn, hesitation, stepping back, commitment, distraction, gesture and letting-pass
// phrases about the pedestrian, the ego vehicle slowing, and crosswalks, clause by clause, and
// marks a cue negated when a negator ("not", "hasn't", "never", ...) precedes it within its
// clause. "He hasn't noticed the car" is gaze negated, not gaze. A clause whose subject is the
// ego vehicle ("my car", "the driver", "we") speaks of the ego, never of the pedestrian: "my car
// almost stopped" is ego slowing, not hesitation, and "my car keeps its speed" is ego slowing
// negated.
//   CueFlags f = detect_cues("The pedestrian hasn't noticed the car; steps back.");
//   f.stated[kCueGaze] == 0, f.negated[kCueGaze] == 1, f.stated[kCueSteppingBack] == 1
// Thread safety: pure function; the phrase tables are immutable statics.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace curbside::data {

enum DescriptionCue : int {
  kCueGaze = 0,      // looking at / noticed / sees the car or driver
  kCueHeadTurn,      // turns the head, looks left and right, checks traffic
  kCueHesitation,    // waiting, hesitating, standing still, pausing, stopped
  kCueSteppingBack,  // steps back, backs up, returns to the curb or sidewalk
  kCueCommitment,    // stepping off the curb, walking toward the road, starting to cross
  kCueDistraction,   // phone, talking, looking elsewhere
  kCueGesture,       // raised hand, wave
  kCueLettingPass,   // letting the vehicle pass, holding back, yielding
  kCueEgoSlowing,    // the ego vehicle slows, brakes or stops (negated: keeps its speed)
  kCueCrosswalk,     // a crosswalk or zebra crossing
  kNumDescriptionCues
};

struct CueFlags {
  std::array<uint8_t, kNumDescriptionCues> stated{};   // 1 if an un-negated mention exists
  std::array<uint8_t, kNumDescriptionCues> negated{};  // 1 if a negated mention exists
};

CueFlags detect_cues(const std::string& text);

// Lower-case word tokens: letters, digits, hyphens and apostrophes ("hasn't" stays one token);
// the clause separators . ; , ! ? become the token "|". A negation's scope ends at "|" and at
// the words "and", "but", "then".
std::vector<std::string> cue_tokens(const std::string& text);

}  // namespace curbside::data
