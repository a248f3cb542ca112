#include "curbside/data/psi_sample.hpp"

#include <algorithm>

namespace curbside::data {

const char* to_string(Intent i) noexcept {
  switch (i) {
    case Intent::not_cross:
      return "not_cross";
    case Intent::not_sure:
      return "not_sure";
    case Intent::cross:
      return "cross";
  }
  return "unknown";
}

std::optional<Intent> intent_from_string(const std::string& s) noexcept {
  if (s == "cross") return Intent::cross;
  if (s == "not_cross") return Intent::not_cross;
  if (s == "not_sure") return Intent::not_sure;
  return std::nullopt;
}

const char* to_string(SpeedDecision s) noexcept {
  switch (s) {
    case SpeedDecision::maintain:
      return "maintainSpeed";
    case SpeedDecision::decrease:
      return "decreaseSpeed";
    case SpeedDecision::increase:
      return "increaseSpeed";
  }
  return "unknown";
}

const char* to_string(DirectionDecision d) noexcept {
  switch (d) {
    case DirectionDecision::straight:
      return "goStraight";
    case DirectionDecision::left:
      return "turnLeft";
    case DirectionDecision::right:
      return "turnRight";
  }
  return "unknown";
}

std::optional<SpeedDecision> speed_decision_from_string(const std::string& s) noexcept {
  if (s == "maintainSpeed") return SpeedDecision::maintain;
  if (s == "decreaseSpeed") return SpeedDecision::decrease;
  if (s == "increaseSpeed") return SpeedDecision::increase;
  return std::nullopt;
}

std::optional<DirectionDecision> direction_decision_from_string(const std::string& s) noexcept {
  if (s == "goStraight") return DirectionDecision::straight;
  if (s == "turnLeft") return DirectionDecision::left;
  if (s == "turnRight") return DirectionDecision::right;
  return std::nullopt;
}

namespace {
constexpr const char* kObjectTypeNames[kNumObjectTypes] = {
    "pedestrian",        "rider", "car", "bus", "bicycle", "semi-truck", "motorcycle", "traffic sign", "traffic light",
    "construction cone", "other"};
}  // namespace

const char* to_string(ObjectType t) noexcept {
  const int i = static_cast<int>(t);
  return i >= 0 && i < kNumObjectTypes ? kObjectTypeNames[i] : "other";
}

ObjectType object_type_from_string(const std::string& s) noexcept {
  for (int i = 0; i + 1 < kNumObjectTypes; ++i) {
    if (s == kObjectTypeNames[i]) return static_cast<ObjectType>(i);
  }
  // Tolerate the spellings a key might use instead of the documented type string (§2, unconfirmed).
  if (s == "semi_truck" || s == "semitruck") return ObjectType::semi_truck;
  if (s == "traffic_sign") return ObjectType::traffic_sign;
  if (s == "traffic_light") return ObjectType::traffic_light;
  if (s == "construction_cone") return ObjectType::construction_cone;
  return ObjectType::other;
}

const char* to_string(Split s) noexcept {
  switch (s) {
    case Split::train:
      return "train";
    case Split::val:
      return "val";
    case Split::test:
      return "test";
    case Split::none:
      return "none";
  }
  return "none";
}

VoteAggregate aggregate_votes(const std::vector<Intent>& votes) noexcept {
  VoteAggregate out;
  if (votes.empty()) return out;
  // Votes are multiples of 0.5, so the double sum is exact, as numpy's mean is for these inputs.
  double sum = 0;
  for (Intent v : votes) sum += intent_vote(v);
  const double mean = sum / static_cast<double>(votes.size());
  out.soft_label = static_cast<float>(mean);
  out.label = mean >= 0.5 ? 1 : 0;
  int disagree = 0;
  for (Intent v : votes) disagree += intent_vote(v) != static_cast<double>(out.label) ? 1 : 0;
  out.disagreement = static_cast<float>(static_cast<double>(disagree) / votes.size());
  return out;
}

void WindowView::descriptions(std::vector<TextId>& out) const {
  out.clear();
  for (int t = 0; t < kObservedFrames; ++t) {
    for (const AnnotatorLabels& a : segment_->annotators) {
      const TextId id = a.description[window_->start + t];
      if (id == kNoText) continue;
      if (std::find(out.begin(), out.end(), id) == out.end()) out.push_back(id);
    }
  }
}

void WindowView::other_road_users(int t, std::vector<const RoadUser*>& out) const {
  out.clear();
  for (const RoadUser& u : frame(t).objects) {
    if (u.type == ObjectType::pedestrian && u.track_id == segment_->track_id) continue;
    out.push_back(&u);
  }
}

}  // namespace curbside::data
