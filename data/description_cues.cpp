#include "data/description_cues.hpp"

#include <cctype>

namespace curbside::data {
namespace {

using Pattern = std::vector<std::string>;  // token sequence; a trailing '*' matches a prefix

struct CuePatterns {
  DescriptionCue cue;
  std::vector<Pattern> patterns;
};

const std::vector<CuePatterns>& patterns() {
  static const std::vector<CuePatterns> p{
      {kCueGaze,
       {{"looking", "at", "my", "car"}, {"looking", "at", "the", "car"}, {"looking", "at", "the", "vehicle"},
        {"looking", "at", "the", "driver"}, {"looking", "at", "me"}, {"looks", "at", "the", "car"}, {"looks", "at", "my", "car"},
        {"sees", "the", "car"}, {"see", "the", "car"}, {"saw", "the", "car"}, {"sees", "the", "driver"}, {"saw", "the", "driver"},
        {"seen", "the", "car"}, {"seen", "the", "vehicle"}, {"sees", "my", "car"}, {"noticed"}, {"notices"}, {"notice"},
        {"watching", "the", "vehicle"}, {"watching", "the", "car"}, {"watch", "the", "vehicle"}, {"watches", "the", "car"},
        {"eye", "contact"}, {"aware"}}},
      {kCueHeadTurn,
       {{"turned", "the", "head"}, {"turns", "the", "head"}, {"turned", "his", "head"}, {"turned", "her", "head"},
        {"turns", "his", "head"}, {"turns", "her", "head"}, {"looks", "left"}, {"looking", "left"}, {"left", "and", "right"},
        {"over", "the", "shoulder"}, {"check", "the", "traffic"}, {"checks", "the", "traffic"}, {"checking", "traffic"}}},
      {kCueHesitation,
       {{"waiting"}, {"waits"}, {"wait"}, {"hesitat*"}, {"standing", "still"}, {"stands", "still"}, {"pauses"}, {"paused"},
        {"stopped"}, {"stop"}, {"stops"}, {"unsure"}, {"stands"}, {"standing"}}},
      {kCueSteppingBack,
       {{"steps", "back"}, {"stepped", "back"}, {"step", "back"}, {"stepping", "back"}, {"backing", "up"}, {"backs", "up"},
        {"back", "to", "the", "sidewalk"}, {"back", "to", "the", "curb"}, {"back", "onto"}, {"went", "back"}, {"gone", "back"},
        {"retreat*"}, {"walking", "backward"}, {"walks", "backward"}, {"moved", "out", "of", "the", "way"}}},
      {kCueCommitment,
       {{"stepping", "off"}, {"steps", "off"}, {"stepped", "off"}, {"step", "off"}, {"walks", "toward", "the", "road"},
        {"walking", "toward", "the", "road"}, {"walking", "towards", "the", "road"}, {"into", "the", "street"},
        {"into", "the", "road"}, {"heading", "across"}, {"started", "to", "cross"}, {"starts", "to", "cross"},
        {"start", "to", "cross"}, {"begins", "to", "cross"}, {"about", "to", "cross"}, {"is", "crossing"}, {"are", "crossing"},
        {"went", "ahead"}, {"mid-road"}, {"middle", "of", "the", "road"}}},
      {kCueDistraction,
       {{"phone"}, {"other", "side", "of", "the", "road"}, {"talking"}, {"looking", "down"}, {"distracted"}, {"texting"}}},
      {kCueGesture, {{"raised", "a", "hand"}, {"lifted", "a", "hand"}, {"raises", "a", "hand"}, {"wave*"}, {"hand", "signal"}}},
      {kCueLettingPass,
       {{"letting"}, {"let", "the", "car"}, {"lets", "the", "car"}, {"go", "by"}, {"holding", "back"}, {"pass", "first"},
        {"go", "first"}, {"yield*"}}},
  };
  return p;
}

bool is_negator(const std::string& t) {
  static const std::vector<std::string> kNeg{"not", "no", "never", "without", "cannot", "nobody", "neither", "nor"};
  for (const auto& n : kNeg) {
    if (t == n) return true;
  }
  // Contractions: hasn't, doesn't, isn't, didn't, won't, can't, aren't, wasn't (and without
  // the apostrophe: hasnt, doesnt, isnt, didnt).
  if (t.size() > 3 && t.compare(t.size() - 3, 3, "n't") == 0) return true;
  static const std::vector<std::string> kBare{"hasnt", "doesnt", "isnt", "didnt", "wont", "cant", "arent", "wasnt", "havent"};
  for (const auto& n : kBare) {
    if (t == n) return true;
  }
  return false;
}

bool token_matches(const std::string& pattern, const std::string& token) {
  if (!pattern.empty() && pattern.back() == '*') return token.compare(0, pattern.size() - 1, pattern, 0, pattern.size() - 1) == 0;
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
    if (tok[i] == "stop" && (tok[i + 1] == "sign" || tok[i + 1] == "signs" || tok[i + 1] == "light")) tok[i] = "stop-" + tok[i + 1];
  }
  for (const auto& cp : patterns()) {
    for (const auto& pat : cp.patterns) {
      for (size_t i = 0; i + pat.size() <= tok.size(); ++i) {
        bool match = true;
        for (size_t k = 0; k < pat.size() && match; ++k) match = token_matches(pat[k], tok[i + k]);
        if (!match) continue;
        // Negated if a negator occurs earlier in the same clause, at most 3 tokens before.
        bool negated = false;
        for (size_t back = 1; back <= 3 && back <= i; ++back) {
          const std::string& t = tok[i - back];
          if (t == "|" || t == "and" || t == "but" || t == "then") break;
          if (is_negator(t)) negated = true;
        }
        (negated ? f.negated : f.stated)[static_cast<size_t>(cp.cue)] = 1;
      }
    }
  }
  return f;
}

}  // namespace curbside::data
