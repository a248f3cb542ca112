#include "data/synthetic_truth.hpp"

#include <fstream>

#include <nlohmann/json.hpp>

namespace curbside::data {

const SyntheticSample* SyntheticTruth::find(const std::string& video, const std::string& track, int frame) const {
  auto it = samples_.find({video, track, frame});
  return it == samples_.end() ? nullptr : &it->second;
}

Result<SyntheticTruth> load_synthetic_truth(const std::string& path) {
  std::ifstream in(path);
  if (!in) return not_found(path + ": cannot open");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    return invalid_argument(path + ": malformed JSON (" + e.what() + ")");
  }
  if (!j.is_object() || j.value("format", std::string()) != "curbside-synthetic-truth-1") {
    return invalid_argument(path + ": format must be 'curbside-synthetic-truth-1'");
  }
  if (!j.contains("videos") || !j["videos"].is_object()) return invalid_argument(path + ": videos must be an object");
  SyntheticTruth t;
  for (const auto& [video, vj] : j["videos"].items()) {
    const std::string where = path + ": videos." + video;
    if (!vj.is_object() || !vj.contains("shifted") || !vj["shifted"].is_boolean()) return invalid_argument(where + ".shifted must be a boolean");
    if (!vj.contains("samples") || !vj["samples"].is_object()) return invalid_argument(where + ".samples must be an object");
    const bool shifted = vj["shifted"].get<bool>();
    for (const auto& [track, frames] : vj["samples"].items()) {
      for (const auto& [frame, x] : frames.items()) {
        const std::string w = where + ".samples." + track + "." + frame;
        if (!x.is_object() || !x.contains("p_label") || !x["p_label"].is_number()) return invalid_argument(w + ".p_label must be a number");
        SyntheticSample s;
        s.p_label = x["p_label"].get<float>();
        s.p_latent = x.value("p_latent", 0.0f);
        s.label = x.value("label", 0);
        s.shifted = shifted;
        int f = 0;
        try {
          f = std::stoi(frame);
        } catch (const std::exception&) {
          return invalid_argument(w + ": frame key is not an integer");
        }
        t.samples_[{video, track, f}] = s;
      }
    }
  }
  return t;
}

}  // namespace curbside::data
