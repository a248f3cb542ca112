#include "curbside/data/description_cues.hpp"

#include <cctype>

namespace curbside::data {
namespace {

using Pattern = std::vector<std::string>;  // token sequence; a trailing '*' matches a prefix

// Whose behaviour a pattern describes: the pedestrian's, the ego vehicle's (matched only in a
// clause about the ego) or neither (the scene: matched in any clause).
enum class About { pedestrian, ego, scene };

struct CuePatterns {
  DescriptionCue cue;
  About about;
  std::vector<Pattern> patterns;
  bool negates = false;  // the phrase itself states the opposite ("keeps its speed")
};

const std::vector<CuePatterns>& patterns() {
  static const std::vector<CuePatterns> p{
      {kCueGaze,
       About::pedestrian,
       {{"looking", "at", "my", "car"},
        {"looking", "at", "the", "car"},
        {"looking", "at", "the", "vehicle"},
        {"looking", "at", "the", "driver"},
        {"looking", "at", "me"},
        {"looks", "at", "the", "car"},
        {"looks", "at", "my", "car"},
        {"sees", "the", "car"},
        {"see", "the", "car"},
        {"saw", "the", "car"},
        {"sees", "the", "driver"},
        {"saw", "the", "driver"},
        {"seen", "the", "car"},
        {"seen", "the", "vehicle"},
        {"sees", "my", "car"},
        {"noticed"},
        {"notices"},
        {"notice"},
        {"watching", "the", "vehicle"},
        {"watching", "the", "car"},
        {"watch", "the", "vehicle"},
        {"watches", "the", "car"},
        {"eye", "contact"},
        {"aware"}}},
      {kCueHeadTurn,
       About::pedestrian,
       {{"turned", "the", "head"},
        {"turns", "the", "head"},
        {"turned", "his", "head"},
        {"turned", "her", "head"},
        {"turns", "his", "head"},
        {"turns", "her", "head"},
        {"looks", "left"},
        {"looking", "left"},
        {"left", "and", "right"},
        {"over", "the", "shoulder"},
        {"check", "the", "traffic"},
        {"checks", "the", "traffic"},
        {"checking", "traffic"}}},
      {kCueHesitation,
       About::pedestrian,
       {{"waiting"},
        {"waits"},
        {"wait"},
        {"hesitat*"},
        {"standing", "still"},
        {"stands", "still"},
        {"pauses"},
        {"paused"},
        {"stopped"},
        {"stop"},
        {"stops"},
        {"unsure"},
        {"stands"},
        {"standing"}}},
      {kCueSteppingBack,
       About::pedestrian,
       {{"steps", "back"},
        {"stepped", "back"},
        {"step", "back"},
        {"stepping", "back"},
        {"backing", "up"},
        {"backs", "up"},
        {"back", "to", "the", "sidewalk"},
        {"back", "to", "the", "curb"},
        {"back", "onto"},
        {"went", "back"},
        {"gone", "back"},
        {"retreat*"},
        {"walking", "backward"},
        {"walks", "backward"},
        {"moved", "out", "of", "the", "way"}}},
      {kCueCommitment,
       About::pedestrian,
       {{"stepping", "off"},
        {"steps", "off"},
        {"stepped", "off"},
        {"step", "off"},
        {"walks", "toward", "the", "road"},
        {"walking", "toward", "the", "road"},
        {"walking", "towards", "the", "road"},
        {"into", "the", "street"},
        {"into", "the", "road"},
        {"heading", "across"},
        {"started", "to", "cross"},
        {"starts", "to", "cross"},
        {"start", "to", "cross"},
        {"begins", "to", "cross"},
        {"about", "to", "cross"},
        {"is", "crossing"},
        {"are", "crossing"},
        {"went", "ahead"},
        {"mid-road"},
        {"middle", "of", "the", "road"}}},
      {kCueDistraction,
       About::pedestrian,
       {{"phone"},
        {"other", "side", "of", "the", "road"},
        {"talking"},
        {"looking", "down"},
        {"distracted"},
        {"texting"}}},
      {kCueGesture,
       About::pedestrian,
       {{"raised", "a", "hand"}, {"lifted", "a", "hand"}, {"raises", "a", "hand"}, {"wave*"}, {"hand", "signal"}}},
      {kCueLettingPass,
       About::pedestrian,
       {{"letting"},
        {"let", "the", "car"},
        {"lets", "the", "car"},
        {"go", "by"},
        {"holding", "back"},
        {"pass", "first"},
        {"go", "first"},
        {"yield*"}}},
      // Not "brake", "decelerate", "we" or "our": the shifted family's unseen wording uses them
      // (docs/data.md), and reading it would make that wording seen. Measured without effect on
      // the normal family (docs/training.md, "Feature schema 3").
      {kCueEgoSlowing,
       About::ego,
       {{"slow*"},
        {"stop"},
        {"stops"},
        {"stopped"},
        {"stopping"},
        {"halt*"},
        {"reduc*", "speed"},
        {"reduc*", "its", "speed"},
        {"lower*", "its", "speed"}}},
      {kCueEgoSlowing,
       About::ego,
       {{"keep*", "its", "speed"},
        {"keep*", "speed"},
        {"keep*", "going"},
        {"maintain*"},
        {"speed*", "up"},
        {"accelerat*"}},
       /*negates=*/true},
      {kCueCrosswalk, About::scene, {{"crosswalk*"}, {"zebra"}, {"pedestrian", "crossing"}}},
  };
  return p;
}

// Where a negation's scope ends: clause punctuation ("|") and the words that join clauses.
bool ends_clause(const std::string& t) { return t == "|" || t == "and" || t == "but" || t == "then"; }

// True if the tokens from i on open with a subject that is the ego vehicle or its driver.
bool ego_subject_at(const std::vector<std::string>& tok, size_t i) {
  if (i >= tok.size()) return false;
  const std::string& w0 = tok[i];
  static const std::string kNone;
  const std::string& w1 = i + 1 < tok.size() ? tok[i + 1] : kNone;
  if (w0 == "i" || w0 == "ego" || w0 == "driver") return true;
  if (w0 == "the") return w1 == "driver" || w1 == "ego";
  if (w0 == "my") return w1 == "car" || w1 == "vehicle" || w1 == "truck" || w1 == "driver" || w1 == "ego";
  return false;
}

// Per token: does its segment (a clause, also split at "while") open with an ego subject?
std::vector<uint8_t> ego_segments(const std::vector<std::string>& tok) {
  std::vector<uint8_t> ego(tok.size(), 0);
  bool in_ego = ego_subject_at(tok, 0);
  for (size_t i = 0; i < tok.size(); ++i) {
    if (ends_clause(tok[i]) || tok[i] == "while") {
      in_ego = ego_subject_at(tok, i + 1);
      continue;
    }
    ego[i] = in_ego;
  }
  return ego;
}

bool is_negator(const std::string& t) {
  static const std::vector<std::string> kNeg{"not", "no", "never", "without", "cannot", "nobody", "neither", "nor"};
  for (const auto& n : kNeg) {
    if (t == n) return true;
  }
  // Contractions: hasn't, doesn't, isn't, didn't, won't, can't, aren't, wasn't (and without
  // the apostrophe: hasnt, doesnt, isnt, didnt).
  if (t.size() > 3 && t.compare(t.size() - 3, 3, "n't") == 0) return true;
  static const std::vector<std::string> kBare{"hasnt", "doesnt", "isnt",  "didnt", "wont",
                                              "cant",  "arent",  "wasnt", "havent"};
  for (const auto& n : kBare) {
    if (t == n) return true;
  }
  return false;
}

bool token_matches(const std::string& pattern, const std::string& token) {
  if (!pattern.empty() && pattern.back() == '*')
    return token.compare(0, pattern.size() - 1, pattern, 0, pattern.size() - 1) == 0;
  return pattern == token;
}

}  // namespace

std::vector<std::string> cue_tokens(const std::string& text) {
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&]() {
    if (cur.empty()) return;
    out.push_back(cur);
    cur.clear();
  };
  for (char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || ch == '\'' || ch == '-') {
      cur.push_back(static_cast<char>(std::tolower(c)));
    } else {
      flush();
      if (ch == '.' || ch == ';' || ch == ',' || ch == '!' || ch == '?') out.push_back("|");
    }
  }
  flush();
  return out;
}

CueFlags detect_cues(const std::string& text) {
  CueFlags f;
  std::vector<std::string> tok = cue_tokens(text);
  // "stop sign" / "stop light" are road factors, not a pedestrian stopping.
  for (size_t i = 0; i + 1 < tok.size(); ++i) {
    if (tok[i] == "stop" && (tok[i + 1] == "sign" || tok[i + 1] == "signs" || tok[i + 1] == "light"))
      tok[i] = "stop-" + tok[i + 1];
  }
  const std::vector<uint8_t> ego = ego_segments(tok);
  for (const auto& cp : patterns()) {
    for (const auto& pat : cp.patterns) {
      for (size_t i = 0; i + pat.size() <= tok.size(); ++i) {
        if (cp.about == About::pedestrian && ego[i]) continue;
        if (cp.about == About::ego && !ego[i]) continue;
        bool match = true;
        for (size_t k = 0; k < pat.size() && match; ++k) match = token_matches(pat[k], tok[i + k]);
        if (!match) continue;
        // Negated if a negator occurs earlier in the same clause, at most 3 tokens before.
        bool negated = false;
        for (size_t back = 1; back <= 3 && back <= i; ++back) {
          const std::string& t = tok[i - back];
          if (ends_clause(t)) break;
          if (is_negator(t)) negated = true;
        }
        (negated != cp.negates ? f.negated : f.stated)[static_cast<size_t>(cp.cue)] = 1;
      }
    }
  }
  return f;
}

}  // namespace curbside::data
