// The PSI competition's result JSON files (FORMAT.md §9): intent (video → track → frame →
// {intent, intent_prob[, disagreement]}) and driving decision (video → frame → {speed, direction}).
//   Result<IntentTable> gt = read_intent_json("val_intent_gt.json");
//   (*pred)["video_0112"]["track_13-0"]["83"] = IntentRecord{1, 0.73};
//   Status s = write_intent_json(*pred, "val_intent_pred.json");
// Thread safety: plain values and free functions.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "curbside/base/status.hpp"

namespace curbside::data {

struct IntentRecord {
  double intent = 0;                   // the official scorer rounds this half to even (§9.1)
  std::optional<double> intent_prob;   // ignored by the scorer
  std::optional<double> disagreement;  // GT files only; ignored by the scorer
};
// video → track (segment name) → frame id as written in the file ("83") → record.
using IntentTable = std::map<std::string, std::map<std::string, std::map<std::string, IntentRecord>>>;

struct DrivingRecord {
  int speed = 0;      // SpeedDecision code: maintain 0, decrease 1, increase 2
  int direction = 0;  // DirectionDecision code: straight 0, left 1, right 2
};
// video → frame id string → record.
using DrivingTable = std::map<std::string, std::map<std::string, DrivingRecord>>;

// `name` is what error messages call the file. Errors name the JSON path, e.g.
// "pred.json: video_0112.track_13-0.83.intent: expected a number, got string".
[[nodiscard]] Result<IntentTable> parse_intent_json(const nlohmann::json& j, const std::string& name);
[[nodiscard]] Result<IntentTable> read_intent_json(const std::string& path);
[[nodiscard]] nlohmann::json intent_to_json(const IntentTable& table);
[[nodiscard]] Status write_intent_json(const IntentTable& table, const std::string& path);

// A submission from per-sample probabilities, as the baseline writes it: intent = round(p) (half
// to even, so 0.5 -> 0) and intent_prob = p. `videos`, `tracks`, `frames` and `probs` are aligned.
// invalid_argument if the lengths differ or a key repeats.
[[nodiscard]] Result<IntentTable> intent_table_from_probabilities(const std::vector<std::string>& videos,
                                                                  const std::vector<std::string>& tracks,
                                                                  const std::vector<int>& frames,
                                                                  const std::vector<float>& probs);

[[nodiscard]] Result<DrivingTable> parse_driving_json(const nlohmann::json& j, const std::string& name);
[[nodiscard]] Result<DrivingTable> read_driving_json(const std::string& path);
[[nodiscard]] nlohmann::json driving_to_json(const DrivingTable& table);
[[nodiscard]] Status write_driving_json(const DrivingTable& table, const std::string& path);

}  // namespace curbside::data
