#include "curbside/data/prediction_json.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "curbside/data/json_file.hpp"

namespace curbside::data {
namespace {

using nlohmann::json;

Status expect_object(const json& j, const std::string& name, const std::string& path) {
  if (j.is_object()) return Status::ok_status();
  return invalid_argument(name + ": " + (path.empty() ? "<root>" : path) + ": expected an object, got " +
                          json_type_name(j));
}

Result<double> number_field(const json& record, const char* key, const std::string& name, const std::string& path) {
  const auto it = record.find(key);
  if (it == record.end()) return not_found(name + ": " + json_child(path, key) + ": missing");
  if (!it->is_number()) {
    return invalid_argument(name + ": " + json_child(path, key) + ": expected a number, got " + json_type_name(*it));
  }
  const double v = it->get<double>();
  if (!std::isfinite(v)) return invalid_argument(name + ": " + json_child(path, key) + ": not finite");
  return v;
}

Result<int> integer_field(const json& record, const char* key, const std::string& name, const std::string& path) {
  auto v = number_field(record, key, name, path);
  if (!v) return v.status();
  if (*v != std::floor(*v) || std::fabs(*v) > 1e9) {
    return invalid_argument(name + ": " + json_child(path, key) + ": expected an integer class code");
  }
  return static_cast<int>(*v);
}

Result<std::optional<double>> optional_number(const json& record, const char* key, const std::string& name,
                                              const std::string& path) {
  if (record.find(key) == record.end()) return std::optional<double>();
  auto v = number_field(record, key, name, path);
  if (!v) return v.status();
  return std::optional<double>(*v);
}

}  // namespace

Result<IntentTable> parse_intent_json(const json& j, const std::string& name) {
  IntentTable table;
  CURBSIDE_RETURN_IF_ERROR(expect_object(j, name, ""));
  for (const auto& [video, tracks] : j.items()) {
    CURBSIDE_RETURN_IF_ERROR(expect_object(tracks, name, video));
    auto& vt = table[video];
    for (const auto& [track, frames] : tracks.items()) {
      const std::string tpath = json_child(video, track);
      CURBSIDE_RETURN_IF_ERROR(expect_object(frames, name, tpath));
      auto& ft = vt[track];
      for (const auto& [frame, record] : frames.items()) {
        const std::string fpath = json_child(tpath, frame);
        CURBSIDE_RETURN_IF_ERROR(expect_object(record, name, fpath));
        IntentRecord r;
        auto intent = number_field(record, "intent", name, fpath);
        if (!intent) return intent.status();
        r.intent = *intent;
        auto prob = optional_number(record, "intent_prob", name, fpath);
        if (!prob) return prob.status();
        r.intent_prob = *prob;
        auto dis = optional_number(record, "disagreement", name, fpath);
        if (!dis) return dis.status();
        r.disagreement = *dis;
        ft.emplace(frame, r);
      }
    }
  }
  return table;
}

Result<IntentTable> read_intent_json(const std::string& path) {
  auto j = read_json_file(path);
  if (!j) return j.status();
  return parse_intent_json(*j, path);
}

json intent_to_json(const IntentTable& table) {
  json out = json::object();
  for (const auto& [video, tracks] : table) {
    json& jv = out[video];
    jv = json::object();
    for (const auto& [track, frames] : tracks) {
      json& jt = jv[track];
      jt = json::object();
      for (const auto& [frame, r] : frames) {
        json rec = json::object();
        // An integral `intent` is written as an integer, as the baseline's int(round(p)) is.
        if (r.intent == std::floor(r.intent) && std::fabs(r.intent) < 1e9) {
          rec["intent"] = static_cast<int64_t>(r.intent);
        } else {
          rec["intent"] = r.intent;
        }
        if (r.intent_prob) rec["intent_prob"] = *r.intent_prob;
        if (r.disagreement) rec["disagreement"] = *r.disagreement;
        jt[frame] = std::move(rec);
      }
    }
  }
  return out;
}

Status write_intent_json(const IntentTable& table, const std::string& path) {
  return write_json_file(intent_to_json(table), path);
}

Result<IntentTable> intent_table_from_probabilities(const std::vector<std::string>& videos,
                                                    const std::vector<std::string>& tracks,
                                                    const std::vector<int>& frames, const std::vector<float>& probs) {
  const size_t n = probs.size();
  if (videos.size() != n || tracks.size() != n || frames.size() != n) {
    return invalid_argument("predictions: videos/tracks/frames/probs lengths differ");
  }
  IntentTable t;
  for (size_t i = 0; i < n; ++i) {
    const double p = probs[i];
    if (!std::isfinite(p)) {
      return invalid_argument("predictions[" + std::to_string(i) + "]: probability is not finite");
    }
    // Python round(): half to even under the default rounding mode.
    const IntentRecord r{std::nearbyint(p), p, std::nullopt};
    const bool inserted = t[videos[i]][tracks[i]].emplace(std::to_string(frames[i]), r).second;
    if (!inserted) {
      return invalid_argument("predictions[" + std::to_string(i) + "]: " + videos[i] + "." + tracks[i] + "." +
                              std::to_string(frames[i]) + " repeats");
    }
  }
  return t;
}

Result<DrivingTable> parse_driving_json(const json& j, const std::string& name) {
  DrivingTable table;
  CURBSIDE_RETURN_IF_ERROR(expect_object(j, name, ""));
  for (const auto& [video, frames] : j.items()) {
    CURBSIDE_RETURN_IF_ERROR(expect_object(frames, name, video));
    auto& vt = table[video];
    for (const auto& [frame, record] : frames.items()) {
      const std::string fpath = json_child(video, frame);
      CURBSIDE_RETURN_IF_ERROR(expect_object(record, name, fpath));
      auto speed = integer_field(record, "speed", name, fpath);
      if (!speed) return speed.status();
      auto direction = integer_field(record, "direction", name, fpath);
      if (!direction) return direction.status();
      vt.emplace(frame, DrivingRecord{*speed, *direction});
    }
  }
  return table;
}

Result<DrivingTable> read_driving_json(const std::string& path) {
  auto j = read_json_file(path);
  if (!j) return j.status();
  return parse_driving_json(*j, path);
}

json driving_to_json(const DrivingTable& table) {
  json out = json::object();
  for (const auto& [video, frames] : table) {
    json& jv = out[video];
    jv = json::object();
    for (const auto& [frame, r] : frames) jv[frame] = json{{"speed", r.speed}, {"direction", r.direction}};
  }
  return out;
}

Status write_driving_json(const DrivingTable& table, const std::string& path) {
  return write_json_file(driving_to_json(table), path);
}

}  // namespace curbside::data
