#include "curbside/synth/description_text.hpp"

#include <array>
#include <cctype>

namespace curbside::data::synth {
namespace {

using Phrases = std::vector<std::string>;
// [cue][value-1]: stated, negated. Predicates follow a subject ("The pedestrian ...") unless
// they start with '#', which marks a stand-alone clause or fragment.
const std::array<std::array<Phrases, 2>, kNumCues>& common_phrases() {
  static const std::array<std::array<Phrases, 2>, kNumCues> p{{
      /*gaze*/ {
          {{"is looking at my car", "sees the car", "is watching the vehicle", "made eye contact with the driver",
            "is looking at the car"},
           {"hasn't noticed the car", "doesn't see the car", "is not looking at my car", "has not seen the vehicle"}}},
      /*head_turn*/
      {{{"turned the head toward the road", "looks left and right", "glances over the shoulder at traffic",
         "turns to check the traffic"},
        {}}},
      /*hesitation*/
      {{{"is waiting", "hesitates at the edge", "is standing still", "seems unsure and pauses",
         "slowed down and stopped"},
        {"doesn't hesitate", "is not waiting", "does not stop"}}},
      /*step_back*/
      {{{"steps back", "is backing up", "went back to the sidewalk", "retreats to the curb",
         "is walking backward off the street"},
        {}}},
      /*commitment*/
      {{{"is stepping off the curb", "walks toward the road", "started walking into the street",
         "is stepping off the sidewalk", "is heading across"},
        {"isn't stepping off the curb", "is not walking toward the road", "has not started to cross"}}},
      /*distraction*/
      {{{"is on the phone", "is looking at the other side of the road", "is talking to a friend",
         "is looking down at a bag"},
        {}}},
      /*gesture*/ {{{"raised a hand", "waved thank you to the driver", "lifted a hand to signal"}, {}}},
      /*ego_slowing*/
      {{{"#my car is slowing down", "#the driver reduces speed", "#my car almost stopped",
         "#my car slows for the pedestrian"},
        {"#my car keeps its speed", "#my car is not slowing down"}}},
      /*crosswalk*/
      {{{"#Crosswalk.", "#there is a crosswalk", "#the road has a crosswalk", "#zebra crossing ahead"}, {}}},
      /*letting_pass*/
      {{{"is letting the vehicle pass", "waits for the car to go by first", "is holding back so my car can go"}, {}}},
      /*position*/
      {{{"is near the road", "is on the sidewalk", "is at the intersection", "is a few steps from the road",
         "is on the curb", "is close to the road"},
        {}}},
      /*road_factor*/
      {{{"#Turning lane.", "#three-lane one-way road", "#Bike path.", "#there are traffic signs",
         "#stop sign at the corner", "#construction cone on the right"},
        {}}},
  }};
  return p;
}

// The shifted family's wording: none of these phrases occurs in the common vocabulary.
const std::array<std::array<Phrases, 2>, kNumCues>& unseen_phrases() {
  static const std::array<std::array<Phrases, 2>, kNumCues> p{{
      /*gaze*/ {{{"has eyes on the ego vehicle", "is aware of us", "keeps staring at our hood"},
                 {"is oblivious to traffic", "has no idea we are here"}}},
      /*head_turn*/ {{{"swivels around scanning lanes", "peeks both directions"}, {}}},
      /*hesitation*/
      {{{"dithers on the kerb", "lingers motionless", "freezes mid-stride"}, {"shows zero doubt", "never pauses"}}},
      /*step_back*/ {{{"recoils onto the pavement", "shuffles rearward"}, {}}},
      /*commitment*/
      {{{"strides onto the asphalt", "marches into the carriageway", "launches across"},
        {"stays put on the pavement", "refuses the carriageway"}}},
      /*distraction*/ {{{"is glued to a smartphone", "chats away absent-minded"}, {}}},
      /*gesture*/ {{{"flags us down", "gives a thumbs-up"}, {}}},
      /*ego_slowing*/ {{{"#we brake gently", "#our vehicle decelerates"}, {"#we cruise on unchanged"}}},
      /*crosswalk*/ {{{"#Pelican crossing.", "#striped lines painted ahead"}, {}}},
      /*letting_pass*/ {{{"yields to our vehicle", "lets us proceed"}, {}}},
      /*position*/ {{{"hovers by the kerb", "stands beside the gutter"}, {}}},
      /*road_factor*/ {{{"#Roundabout.", "#Tram tracks.", "#dual carriageway"}, {}}},
  }};
  return p;
}

const Phrases kSubjects{"The pedestrian", "The target",     "The person", "He",       "She",
                        "The boy",        "the pedestrian", "The man",    "The woman"};
const Phrases kUnseenSubjects{"The walker", "Our subject", "This individual"};
const Phrases kRemarks{"",
                       "",
                       "",
                       "",
                       "It is a sunny day.",
                       "Nothing unusual.",
                       "Looks like a student.",
                       "Moving cars nearby.",
                       "another vehicle passing.",
                       "teh road is busy.",
                       "cars parked on the left."};
const Phrases kDistances{"about 5 feet", "about 10 feet", "about 15 feet", "a few feet", "about 20 feet"};

std::string clause(const std::string& subject, const std::string& predicate) {
  if (!predicate.empty() && predicate[0] == '#') return predicate.substr(1);
  return subject + " " + predicate;
}

std::string finish(std::string s) {
  if (s.empty()) return s;
  if (s.back() != '.') s += '.';
  return s;
}

}  // namespace

const std::vector<std::string>& cue_phrases(Cue cue, int value, bool unseen_wording) {
  const auto& table = unseen_wording ? unseen_phrases() : common_phrases();
  return table[static_cast<size_t>(cue)][static_cast<size_t>(value - 1)];
}

std::string render_description(const CueValues& cues, bool unseen_wording, Rng& rng) {
  const auto& subjects = unseen_wording ? kUnseenSubjects : kSubjects;
  const std::string subject = rng.pick(subjects);
  std::vector<std::string> clauses;
  for (int c = 0; c < kNumCues; ++c) {
    if (cues[static_cast<size_t>(c)] == 0) continue;
    const auto& phrases = cue_phrases(static_cast<Cue>(c), cues[static_cast<size_t>(c)], unseen_wording);
    std::string pred = rng.pick(phrases);
    if (static_cast<Cue>(c) == Cue::position && !unseen_wording && rng.bernoulli(0.3)) {
      pred = "is " + rng.pick(kDistances) + " from the road";
    }
    clauses.push_back(pred);
  }
  // Clause order is a z-independent wording choice: rotate by a random amount.
  if (clauses.size() > 1) {
    const int r = rng.uniform_int(0, static_cast<int>(clauses.size()) - 1);
    std::vector<std::string> rotated;
    for (size_t i = 0; i < clauses.size(); ++i)
      rotated.push_back(clauses[(i + static_cast<size_t>(r)) % clauses.size()]);
    clauses = rotated;
  }
  std::string text;
  bool after_subject_clause = false;  // "and ..." may only continue a clause about the person
  for (const auto& pred : clauses) {
    // Later clauses about the person continue the previous one with "and" some of the time.
    const bool coin = !text.empty() && pred[0] != '#' && rng.bernoulli(0.35);
    if (coin && after_subject_clause) {
      if (text.back() == '.') text.pop_back();
      text += " and " + pred;
      continue;
    }
    after_subject_clause = pred[0] != '#';
    if (coin) {
      // Same number of draws as a join (keeps the random stream): a plain sentence break.
      if (text.back() != '.') text += '.';
      text += " ";
    } else if (!text.empty()) {
      if (rng.bernoulli(0.3)) {
        if (text.back() == '.') text.pop_back();
        text += "; ";
      } else {
        if (text.back() != '.') text += '.';
        text += " ";
      }
    }
    text += clause(subject, pred);
  }
  if (text.empty()) text = unseen_wording ? "Our subject idles" : subject + " is there";
  text = finish(text);
  if (rng.bernoulli(0.15)) text[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(text[0])));
  const std::string& remark = rng.pick(kRemarks);
  if (!remark.empty()) text += " " + remark;
  return text;
}

std::string render_explanation(int speed, int direction, Rng& rng) {
  static const std::array<Phrases, 3> speed_text{{
      {"Keep going, nobody is in the way.", "Maintain speed; the road ahead is clear.", "Same speed, normal traffic."},
      {"Slow down, someone is about to cross.", "Reduce speed, a pedestrian is near the road.",
       "I'm slowing for the person at the curb."},
      {"Speed up, the pedestrian stepped back and is waiting.", "Accelerate, nobody is crossing.",
       "Go faster, the lane is free."},
  }};
  static const std::array<Phrases, 3> direction_text{
      {{"", " Going straight."}, {" Turning left at the intersection."}, {" Turning right; right-turn-only lane."}}};
  return rng.pick(speed_text[static_cast<size_t>(speed)]) + rng.pick(direction_text[static_cast<size_t>(direction)]);
}

}  // namespace curbside::data::synth
