#include "curbside/data/synthetic_truth.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "curbside/data/json_file.hpp"

namespace curbside::data {

namespace {
constexpr const char* kFormat = "curbside-synthetic-truth-1";
}

Result<double> SyntheticTruth::p_label(const std::string& video, const std::string& track, int frame) const {
  const std::string key = video + "." + track + "." + std::to_string(frame);
  const auto v = videos_.find(video);
  if (v == videos_.end()) return not_found(shown_ + ": videos." + video + ": missing");
  const auto t = v->second.p_label.find(track);
  if (t == v->second.p_label.end()) return not_found(shown_ + ": " + key + ": no such sample");
  const auto f = t->second.find(frame);
  if (f == t->second.end()) return not_found(shown_ + ": " + key + ": no such sample");
  return f->second;
}

Result<bool> SyntheticTruth::shifted(const std::string& video) const {
  const auto v = videos_.find(video);
  if (v == videos_.end()) return not_found(shown_ + ": videos." + video + ": missing");
  return v->second.shifted;
}

bool SyntheticTruth::has_roles() const noexcept {
  if (videos_.empty()) return false;
  for (const auto& [name, v] : videos_) {
    if (!v.roles_known) return false;
  }
  return true;
}

Result<bool> SyntheticTruth::bystander(const std::string& video, const std::string& track) const {
  const auto v = videos_.find(video);
  if (v == videos_.end()) return not_found(shown_ + ": videos." + video + ": missing");
  if (!v->second.p_label.count(track)) return not_found(shown_ + ": " + video + "." + track + ": no such segment");
  if (!v->second.roles_known) {
    return invalid_argument(shown_ + ": videos." + video +
                            ".bystander_segments: missing (regenerate the tree to get roles)");
  }
  return v->second.bystander_segments.count(track) > 0;
}

Result<SyntheticTruth> SyntheticTruth::parse(const std::string& path, const std::string& shown) {
  auto j = read_json_file(path, shown);
  if (!j) return j.status();
  auto bad = [&](const std::string& field, const std::string& what) {
    return invalid_argument(shown + ": " + field + ": " + what);
  };
  if (!j->is_object() || j->value("format", std::string()) != kFormat) {
    return bad("format", std::string("expected '") + kFormat + "'");
  }
  const auto vs = j->find("videos");
  if (vs == j->end() || !vs->is_object()) return bad("videos", "expected an object");
  SyntheticTruth t;
  t.shown_ = shown;
  for (const auto& [name, v] : vs->items()) {
    const std::string vp = "videos." + name;
    if (!v.is_object()) return bad(vp, "expected an object");
    Video out;
    if (!v.contains("split") || !v["split"].is_string()) return bad(vp + ".split", "expected a string");
    out.split = v["split"].get<std::string>();
    if (!v.contains("shifted") || !v["shifted"].is_boolean()) return bad(vp + ".shifted", "expected a boolean");
    out.shifted = v["shifted"].get<bool>();
    if (!v.contains("samples") || !v["samples"].is_object()) return bad(vp + ".samples", "expected an object");
    for (const auto& [track, frames] : v["samples"].items()) {
      const std::string tp = vp + ".samples." + track;
      if (!frames.is_object()) return bad(tp, "expected an object");
      auto& dst = out.p_label[track];
      for (const auto& [frame, rec] : frames.items()) {
        const std::string fp = tp + "." + frame;
        char* end = nullptr;
        const long f = std::strtol(frame.c_str(), &end, 10);
        if (frame.empty() || *end != '\0') return bad(fp, "frame key is not an integer");
        if (!rec.is_object() || !rec.contains("p_label") || !rec["p_label"].is_number()) {
          return bad(fp + ".p_label", "expected a number");
        }
        const double p = rec["p_label"].get<double>();
        if (!(p >= 0 && p <= 1)) return bad(fp + ".p_label", "not a probability");
        dst.emplace(static_cast<int>(f), p);
      }
    }
    if (v.contains("bystander_segments")) {
      const std::string bp = vp + ".bystander_segments";
      if (!v["bystander_segments"].is_array()) return bad(bp, "expected an array of segment names");
      for (const auto& seg : v["bystander_segments"]) {
        if (!seg.is_string()) return bad(bp, "expected an array of segment names");
        if (!out.p_label.count(seg.get<std::string>())) {
          return bad(bp, "'" + seg.get<std::string>() + "' is not a segment of " + vp + ".samples");
        }
        out.bystander_segments.insert(seg.get<std::string>());
      }
      out.roles_known = true;
    }
    t.videos_.emplace(name, std::move(out));
  }
  return t;
}

Result<std::optional<SyntheticTruth>> read_synthetic_truth(const std::string& root) {
  const std::filesystem::path path = std::filesystem::path(root) / "synthetic_truth.json";
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::optional<SyntheticTruth>();
  auto t = SyntheticTruth::parse(path.string(), "synthetic_truth.json");
  if (!t) return t.status();
  return std::optional<SyntheticTruth>(std::move(*t));
}

}  // namespace curbside::data
