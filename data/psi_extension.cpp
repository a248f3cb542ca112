#include "curbside/data/psi_extension.hpp"

#include <algorithm>
#include <numeric>

namespace curbside::data {

Intent mode_first_wins(const std::vector<Intent>& values) {
  Intent mode = values.empty() ? Intent::not_sure : values.front();
  long best = 0;
  for (Intent v : values) {
    const long c = std::count(values.begin(), values.end(), v);
    if (c > best) {  // strictly greater: the earliest of the tied values stays
      best = c;
      mode = v;
    }
  }
  return mode;
}

Status extend_intent_key_frames(RawPedestrian& p, const std::string& where) {
  const size_t n = p.observed_frames.size();
  if (p.bboxes.size() != n) {
    return invalid_argument(where + ".cv_annotations.bboxes: length " + std::to_string(p.bboxes.size()) +
                            " != observed_frames length " + std::to_string(n));
  }
  if (p.center_x.size() != n) return internal_error(where + ": center_x not aligned with bboxes");
  for (const RawAnnotator& a : p.annotators) {
    const std::string at = where + ".cognitive_annotations." + a.id;
    if (a.intent.size() != n || a.description.size() != n || a.key_frame.size() != n) {
      return invalid_argument(at + ": intent/description/key_frame lengths " + std::to_string(a.intent.size()) + "/" +
                              std::to_string(a.description.size()) + "/" + std::to_string(a.key_frame.size()) +
                              " != observed_frames length " + std::to_string(n));
    }
  }
  if (n == 0) return invalid_argument(where + ".observed_frames: empty");

  for (RawAnnotator& a : p.annotators) {
    // 1. Intent forward fill, starting from not_sure.
    Intent carried = Intent::not_sure;
    for (auto& v : a.intent) {
      if (v)
        carried = *v;
      else
        v = carried;
    }
    // 2. Description backward fill, starting from the last element (usually "").
    TextId back = a.description.back();
    for (size_t i = n; i-- > 0;) {
      if (a.description[i] == kNoText)
        a.description[i] = back;
      else
        back = a.description[i];
    }
  }

  // 3. Already-crossed cut.
  if (p.annotators.empty()) return Status::ok_status();
  std::vector<Intent> last_intents;
  std::vector<size_t> last_key_frames;
  for (const RawAnnotator& a : p.annotators) {
    last_intents.push_back(*a.intent.back());
    for (size_t i = n; i-- > 0;) {
      if (a.key_frame[i] != 0) {
        last_key_frames.push_back(i);
        break;
      }
    }
  }
  if (mode_first_wins(last_intents) != Intent::cross) return Status::ok_status();
  if (last_key_frames.empty()) {
    return invalid_argument(where +
                            ": already-crossed rule: the last intents' mode is cross but no "
                            "annotator has a key_frame != 0");
  }
  const size_t k = *std::max_element(last_key_frames.begin(), last_key_frames.end());
  const size_t e = n - 1;
  // Products in double, as Python evaluates them on the file's floats.
  auto side = [&](size_t i) { return p.center_x[i] - 640.0; };
  const double end_side = side(e);
  size_t cut = k;
  while (side(cut) * end_side < 0) ++cut;  // terminates at e at the latest (side(e)^2 >= 0)
  const size_t keep = cut + 1;
  p.observed_frames.resize(keep);
  p.bboxes.resize(keep);
  p.center_x.resize(keep);
  for (RawAnnotator& a : p.annotators) {
    a.intent.resize(keep);
    a.description.resize(keep);
    a.key_frame.resize(keep);
  }
  return Status::ok_status();
}

Status extend_driving_key_frames(RawDriving& d, const std::string& where) {
  const size_t nf = d.frame_keys.size();
  if (d.votes.size() != nf || d.frame_ids.size() != nf) {
    return internal_error(where + ": driving frames and votes are not aligned");
  }
  for (size_t f = 0; f < nf; ++f) {
    if (d.votes[f].size() != d.annotators.size()) {
      return invalid_argument(where + ": frames." + d.frame_keys[f] +
                              ".cognitive_annotation: does not hold every annotator of the first frame");
    }
  }
  if (nf == 0) return Status::ok_status();
  // Python's sorted() on str keys: byte-wise (code point) order.
  std::vector<size_t> order(nf);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return d.frame_keys[a] < d.frame_keys[b]; });
  for (size_t a = 0; a < d.annotators.size(); ++a) {
    SpeedDecision speed = SpeedDecision::maintain;
    DirectionDecision direction = DirectionDecision::straight;
    for (size_t f : order) {
      RawDrivingVote& v = d.votes[f][a];
      if (v.speed)
        speed = *v.speed;
      else
        v.speed = speed;
      if (v.direction)
        direction = *v.direction;
      else
        v.direction = direction;
    }
    TextId back = d.votes[order.back()][a].explanation;
    for (size_t i = nf; i-- > 0;) {
      RawDrivingVote& v = d.votes[order[i]][a];
      if (v.explanation == kNoText)
        v.explanation = back;
      else
        back = v.explanation;
    }
  }
  return Status::ok_status();
}

}  // namespace curbside::data
