#include "curbside/data/psi_reader.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "curbside/data/json_file.hpp"
#include "curbside/data/psi_extension.hpp"
#include "curbside/data/psi_raw.hpp"
#include "curbside/data/psi_segments.hpp"

namespace curbside::data {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

// Interns descriptions and explanations of one video; texts[0] is "".
class TextTable {
 public:
  explicit TextTable(std::vector<std::string>& texts) : texts_(texts) {
    texts_.assign(1, std::string());
    ids_.emplace(std::string(), kNoText);
  }
  TextId intern(const std::string& s) {
    const auto it = ids_.find(s);
    if (it != ids_.end()) return it->second;
    const auto id = static_cast<TextId>(texts_.size());
    texts_.push_back(s);
    ids_.emplace(s, id);
    return id;
  }

 private:
  std::vector<std::string>& texts_;
  std::unordered_map<std::string, TextId> ids_;
};

// Error helpers: "<file>: <json path>: <what>".
Status bad(const std::string& file, const std::string& path, const std::string& what) {
  return invalid_argument(file + ": " + (path.empty() ? std::string("<root>") : path) + ": " + what);
}

// json_type_name works on nlohmann::json; ordered_json shares value_t, so map through it.
template <typename J>
const char* type_name(const J& j) {
  switch (j.type()) {
    case J::value_t::null:
      return "null";
    case J::value_t::object:
      return "object";
    case J::value_t::array:
      return "array";
    case J::value_t::string:
      return "string";
    case J::value_t::boolean:
      return "boolean";
    case J::value_t::number_integer:
    case J::value_t::number_unsigned:
      return "integer";
    case J::value_t::number_float:
      return "number";
    default:
      return "other";
  }
}

template <typename J>
Status want(const J& j, bool ok, const char* expected, const std::string& file, const std::string& path) {
  if (ok) return Status::ok_status();
  return bad(file, path, std::string("expected ") + expected + ", got " + type_name(j));
}

// Finds a member; nullptr if absent.
template <typename J>
const J* member(const J& obj, const char* key) {
  const auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

template <typename J>
Result<const J*> required(const J& obj, const char* key, const std::string& file, const std::string& path) {
  const J* m = member(obj, key);
  if (m == nullptr) return not_found(file + ": " + json_child(path, key) + ": missing");
  return m;
}

// Frame ids index PsiVideo::frames, so a corrupt id must not allocate gigabytes. PSI clips have
// at most ~450 frames; 200000 is an hour at 30 fps with room to spare.
constexpr int kMaxFrameId = 200000;

// "frame_12" -> 12 (at most kMaxFrameId).
std::optional<int> frame_number(const std::string& key) {
  if (key.rfind("frame_", 0) != 0 || key.size() == 6 || key.size() > 12) return std::nullopt;
  int v = 0;
  for (size_t i = 6; i < key.size(); ++i) {
    if (key[i] < '0' || key[i] > '9') return std::nullopt;
    v = v * 10 + (key[i] - '0');
  }
  if (v > kMaxFrameId) return std::nullopt;
  return v;
}

// "track_7" -> 7, else -1.
int track_number(const std::string& s) {
  const size_t at = s.rfind("track_");
  if (at == std::string::npos) return -1;
  const char* begin = s.c_str() + at + 6;
  char* end = nullptr;
  const long v = std::strtol(begin, &end, 10);
  if (end == begin || *end != '\0' || v < 0 || v > 1000000000) return -1;
  return static_cast<int>(v);
}

// float(value) inside try/except, as the official reader: strings and numbers; anything else,
// or a non-finite value, is "no speed".
template <typename J>
std::optional<float> parse_speed(const J& v) {
  double d = 0;
  if (v.is_number()) {
    d = v.template get<double>();
  } else if (v.is_string()) {
    const std::string s = v.template get<std::string>();
    const char* begin = s.c_str();
    char* end = nullptr;
    d = std::strtod(begin, &end);
    if (end == begin) return std::nullopt;
    while (*end == ' ' || *end == '\t' || *end == '\n' || *end == '\r') ++end;
    if (*end != '\0') return std::nullopt;
  } else {
    return std::nullopt;
  }
  if (!std::isfinite(d)) return std::nullopt;
  return static_cast<float>(d);
}

// [x1, y1, x2, y2]; `center_x` gets (x1 + x2) / 2 in double.
template <typename J>
Status parse_box(const J& v, const std::string& file, const std::string& path, Box& out, double* center_x = nullptr) {
  if (!v.is_array() || v.size() != 4) {
    return bad(file, path,
               std::string("expected [x1, y1, x2, y2], got ") + type_name(v) +
                   (v.is_array() ? " of length " + std::to_string(v.size()) : ""));
  }
  double c[4];
  for (size_t i = 0; i < 4; ++i) {
    if (!v[i].is_number())
      return bad(file, json_index(path, i), std::string("expected a number, got ") + type_name(v[i]));
    c[i] = v[i].template get<double>();
    if (!std::isfinite(c[i])) return bad(file, json_index(path, i), "not finite");
  }
  out = Box{static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]), static_cast<float>(c[3])};
  if (center_x != nullptr) *center_x = (c[0] + c[2]) / 2;
  return Status::ok_status();
}

void ensure_frames(PsiVideo& v, int frame_id) {
  if (frame_id >= 0 && static_cast<size_t>(frame_id) >= v.frames.size()) v.frames.resize(frame_id + 1);
}

// ---- cv_annotation.json ----------------------------------------------------------------------

Status parse_cv(const json& root, const std::string& file, PsiVideo& video) {
  CURBSIDE_RETURN_IF_ERROR(want(root, root.is_object(), "an object", file, ""));
  auto frames = required(root, "frames", file, "");
  if (!frames) return frames.status();
  const json& fr = **frames;
  CURBSIDE_RETURN_IF_ERROR(want(fr, fr.is_object(), "an object", file, "frames"));
  for (const auto& [key, entry] : fr.items()) {
    const std::string fpath = json_child("frames", key);
    const auto id = frame_number(key);
    if (!id) return bad(file, fpath, "not a frame_<N> key with N <= " + std::to_string(kMaxFrameId));
    ensure_frames(video, *id);
    if (entry.is_null()) continue;  // "annotation or None" (FORMAT.md §2)
    CURBSIDE_RETURN_IF_ERROR(want(entry, entry.is_object(), "an object", file, fpath));
    VideoFrame& frame = video.frames[*id];
    frame.has_cv = true;
    if (const json* s = member(entry, "speed(km/hr)")) frame.speed_kmh = parse_speed(*s);
    const json* objects = member(entry, "cv_annotation");
    if (objects == nullptr || objects->is_null()) continue;
    const std::string opath = json_child(fpath, "cv_annotation");
    CURBSIDE_RETURN_IF_ERROR(want(*objects, objects->is_object(), "an object", file, opath));
    for (const auto& [okey, obj] : objects->items()) {
      const std::string path = json_child(opath, okey);
      CURBSIDE_RETURN_IF_ERROR(want(obj, obj.is_object(), "an object", file, path));
      RoadUser u;
      const size_t sep = okey.rfind("_track_");
      if (const json* t = member(obj, "object_type")) {
        CURBSIDE_RETURN_IF_ERROR(want(*t, t->is_string(), "a string", file, json_child(path, "object_type")));
        u.type = object_type_from_string(t->get<std::string>());
      } else {
        u.type = object_type_from_string(sep == std::string::npos ? okey : okey.substr(0, sep));
      }
      if (const json* t = member(obj, "track_id")) {
        CURBSIDE_RETURN_IF_ERROR(want(*t, t->is_string(), "a string", file, json_child(path, "track_id")));
        u.track_id = track_number(t->get<std::string>());
      } else {
        u.track_id = track_number(okey);
      }
      auto box = required(obj, "bbox", file, path);
      if (!box) return box.status();
      CURBSIDE_RETURN_IF_ERROR(parse_box(**box, file, json_child(path, "bbox"), u.box));
      frame.objects.push_back(u);
    }
  }
  return Status::ok_status();
}

// ---- pedestrian_intent.json ------------------------------------------------------------------

Status parse_pedestrians(const ordered_json& root, const std::string& file, bool extended, const PsiVideo& video,
                         TextTable& texts, std::vector<RawPedestrian>& out) {
  CURBSIDE_RETURN_IF_ERROR(want(root, root.is_object(), "an object", file, ""));
  auto peds = required(root, "pedestrians", file, "");
  if (!peds) return peds.status();
  CURBSIDE_RETURN_IF_ERROR(want(**peds, (*peds)->is_object(), "an object", file, "pedestrians"));
  for (const auto& [track, ped] : (*peds)->items()) {
    const std::string ppath = json_child("pedestrians", track);
    CURBSIDE_RETURN_IF_ERROR(want(ped, ped.is_object(), "an object", file, ppath));
    RawPedestrian p;
    p.track = track;
    const int tid = track_number(track);

    auto frames = required(ped, "observed_frames", file, ppath);
    if (!frames) return frames.status();
    const std::string fpath = json_child(ppath, "observed_frames");
    CURBSIDE_RETURN_IF_ERROR(want(**frames, (*frames)->is_array(), "an array", file, fpath));
    for (size_t i = 0; i < (*frames)->size(); ++i) {
      const ordered_json& f = (**frames)[i];
      const bool integral = f.is_number_integer() || f.is_number_unsigned() ||
                            (f.is_number_float() && f.get<double>() == std::floor(f.get<double>()));
      if (!integral) return bad(file, json_index(fpath, i), std::string("expected a frame id, got ") + type_name(f));
      const double d = f.get<double>();
      if (d < 0 || d > kMaxFrameId) {
        return bad(file, json_index(fpath, i), "frame id out of range 0.." + std::to_string(kMaxFrameId));
      }
      p.observed_frames.push_back(static_cast<int>(d));
    }
    const size_t n = p.observed_frames.size();

    auto cv = required(ped, "cv_annotations", file, ppath);
    if (!cv) return cv.status();
    const std::string cpath = json_child(ppath, "cv_annotations");
    CURBSIDE_RETURN_IF_ERROR(want(**cv, (*cv)->is_object(), "an object", file, cpath));
    auto boxes = required(**cv, "bboxes", file, cpath);
    if (!boxes) return boxes.status();
    const std::string bpath = json_child(cpath, "bboxes");
    CURBSIDE_RETURN_IF_ERROR(want(**boxes, (*boxes)->is_array(), "an array", file, bpath));
    if ((*boxes)->size() != n) {
      return bad(file, bpath,
                 "length " + std::to_string((*boxes)->size()) + " != observed_frames length " + std::to_string(n));
    }
    for (size_t i = 0; i < n; ++i) {
      const ordered_json& b = (**boxes)[i];
      Box box;
      double cx = 0;
      if (b.is_array() && b.empty()) {
        // An empty box (the README example shows them): take the target's box at that frame
        // from cv_annotation.json, which the baseline would otherwise lack too.
        const VideoFrame* vf = video.frame(p.observed_frames[i]);
        const RoadUser* found = nullptr;
        if (vf != nullptr) {
          for (const RoadUser& u : vf->objects) {
            if (u.type == ObjectType::pedestrian && u.track_id == tid && tid >= 0) found = &u;
          }
        }
        if (found == nullptr) {
          return bad(file, json_index(bpath, i),
                     "empty box and no cv_annotation box for pedestrian_" + track + " at frame " +
                         std::to_string(p.observed_frames[i]));
        }
        box = found->box;
        cx = (static_cast<double>(box.x1) + box.x2) / 2;
      } else {
        CURBSIDE_RETURN_IF_ERROR(parse_box(b, file, json_index(bpath, i), box, &cx));
      }
      p.bboxes.push_back(box);
      p.center_x.push_back(cx);
    }

    auto cog = required(ped, "cognitive_annotations", file, ppath);
    if (!cog) return cog.status();
    const std::string gpath = json_child(ppath, "cognitive_annotations");
    CURBSIDE_RETURN_IF_ERROR(want(**cog, (*cog)->is_object(), "an object", file, gpath));
    for (const auto& [aid, ann] : (*cog)->items()) {
      const std::string apath = json_child(gpath, aid);
      CURBSIDE_RETURN_IF_ERROR(want(ann, ann.is_object(), "an object", file, apath));
      RawAnnotator a;
      a.id = aid;
      for (const char* key : {"intent", "description", "key_frame"}) {
        auto list = required(ann, key, file, apath);
        if (!list) return list.status();
        const std::string lpath = json_child(apath, key);
        CURBSIDE_RETURN_IF_ERROR(want(**list, (*list)->is_array(), "an array", file, lpath));
        if ((*list)->size() != n) {
          return bad(file, lpath,
                     "length " + std::to_string((*list)->size()) + " != observed_frames length " + std::to_string(n));
        }
      }
      const ordered_json& intents = ann["intent"];
      const ordered_json& descs = ann["description"];
      const ordered_json& keys = ann["key_frame"];
      for (size_t i = 0; i < n; ++i) {
        const std::string ipath = json_index(json_child(apath, "intent"), i);
        const ordered_json& v = intents[i];
        CURBSIDE_RETURN_IF_ERROR(want(v, v.is_string(), "a string", file, ipath));
        const std::string s = v.get<std::string>();
        if (s.empty() && !extended) {
          a.intent.emplace_back();
        } else {
          const auto intent = intent_from_string(s);
          if (!intent) return bad(file, ipath, "unknown intent '" + s + "'");
          a.intent.emplace_back(*intent);
        }
        const ordered_json& d = descs[i];
        const std::string dpath = json_index(json_child(apath, "description"), i);
        CURBSIDE_RETURN_IF_ERROR(want(d, d.is_string(), "a string", file, dpath));
        a.description.push_back(texts.intern(d.get<std::string>()));
        const ordered_json& k = keys[i];
        const std::string kpath = json_index(json_child(apath, "key_frame"), i);
        CURBSIDE_RETURN_IF_ERROR(want(k, k.is_number() || k.is_boolean(), "a number", file, kpath));
        a.key_frame.push_back(k.is_boolean() ? (k.get<bool>() ? 1 : 0) : (k.get<double>() != 0 ? 1 : 0));
      }
      p.annotators.push_back(std::move(a));
    }
    out.push_back(std::move(p));
  }
  return Status::ok_status();
}

// ---- driving_decision.json -------------------------------------------------------------------

Status parse_driving(const ordered_json& root, const std::string& file, bool extended, TextTable& texts,
                     RawDriving& out) {
  CURBSIDE_RETURN_IF_ERROR(want(root, root.is_object(), "an object", file, ""));
  auto frames = required(root, "frames", file, "");
  if (!frames) return frames.status();
  CURBSIDE_RETURN_IF_ERROR(want(**frames, (*frames)->is_object(), "an object", file, "frames"));
  bool first = true;
  for (const auto& [key, entry] : (*frames)->items()) {
    const std::string fpath = json_child("frames", key);
    const auto id = frame_number(key);
    if (!id) return bad(file, fpath, "not a frame_<N> key with N <= " + std::to_string(kMaxFrameId));
    CURBSIDE_RETURN_IF_ERROR(want(entry, entry.is_object(), "an object", file, fpath));
    auto cog = required(entry, "cognitive_annotation", file, fpath);
    if (!cog) return cog.status();
    const std::string cpath = json_child(fpath, "cognitive_annotation");
    CURBSIDE_RETURN_IF_ERROR(want(**cog, (*cog)->is_object(), "an object", file, cpath));
    if (first) {
      for (const auto& [aid, unused] : (*cog)->items()) out.annotators.push_back(aid);
      first = false;
    }
    std::vector<RawDrivingVote> votes;
    for (const std::string& aid : out.annotators) {
      const std::string apath = json_child(cpath, aid);
      const ordered_json* ann = member(**cog, aid.c_str());
      if (ann == nullptr) return not_found(file + ": " + apath + ": missing (annotator of the first frame)");
      CURBSIDE_RETURN_IF_ERROR(want(*ann, ann->is_object(), "an object", file, apath));
      RawDrivingVote v;
      for (const char* field : {"driving_decision_speed", "driving_decision_direction", "explanation"}) {
        auto f = required(*ann, field, file, apath);
        if (!f) return f.status();
        CURBSIDE_RETURN_IF_ERROR(want(**f, (*f)->is_string(), "a string", file, json_child(apath, field)));
      }
      const std::string speed = (*ann)["driving_decision_speed"].get<std::string>();
      if (!speed.empty() || extended) {
        v.speed = speed_decision_from_string(speed);
        if (!v.speed)
          return bad(file, json_child(apath, "driving_decision_speed"), "unknown speed decision '" + speed + "'");
      }
      const std::string dir = (*ann)["driving_decision_direction"].get<std::string>();
      if (!dir.empty() || extended) {
        v.direction = direction_decision_from_string(dir);
        if (!v.direction) {
          return bad(file, json_child(apath, "driving_decision_direction"), "unknown direction decision '" + dir + "'");
        }
      }
      v.explanation = texts.intern((*ann)["explanation"].get<std::string>());
      if (const ordered_json* k = member(*ann, "key_frame")) {
        CURBSIDE_RETURN_IF_ERROR(
            want(*k, k->is_number() || k->is_boolean(), "a number", file, json_child(apath, "key_frame")));
        v.key_frame = k->is_boolean() ? (k->get<bool>() ? 1 : 0) : (k->get<double>() != 0 ? 1 : 0);
      }
      votes.push_back(v);
    }
    out.frame_keys.push_back(key);
    out.frame_ids.push_back(*id);
    out.votes.push_back(std::move(votes));
  }
  return Status::ok_status();
}

template <typename T>
T mode_in_order(const std::vector<T>& values) {
  T mode = values.front();
  long best = 0;
  for (const T& v : values) {
    const long c = std::count(values.begin(), values.end(), v);
    if (c > best) {
      best = c;
      mode = v;
    }
  }
  return mode;
}

Result<ordered_json> read_ordered(const fs::path& path, const std::string& shown) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return not_found(shown + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  try {
    return ordered_json::parse(buffer.str());
  } catch (const nlohmann::json::exception& e) {
    return invalid_argument(shown + ": malformed JSON: " + e.what());
  }
}

// cv_annotation.json repeats each object's whole observed_frames list in every frame entry and
// carries pose and GPS we do not use; the parser callback drops those members while parsing
// instead of building them (about half the file by size).
Result<json> read_cv_json(const fs::path& path, const std::string& shown) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return not_found(shown + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const json::parser_callback_t skip_unused = [](int depth, json::parse_event_t event, json& parsed) {
    if (event != json::parse_event_t::key || depth < 3) return true;
    const std::string& k = parsed.get_ref<const std::string&>();
    return !(k == "observed_frames" || k == "skeleton" || k == "joints" || k == "gps" || k == "time" ||
             k == "groupId" || k == "groupID");
  };
  try {
    return json::parse(buffer.str(), skip_unused);
  } catch (const nlohmann::json::exception& e) {
    return invalid_argument(shown + ": malformed JSON: " + e.what());
  }
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

}  // namespace

Result<PsiVideo> read_psi_video(const std::string& annotations_dir, const std::string& video_name,
                                const std::string& shown_prefix, bool force_key_frame_extension) {
  const fs::path dir(annotations_dir);
  PsiVideo video;
  video.name = video_name;
  TextTable texts(video.texts);
  auto shown = [&](const std::string& rel) { return shown_prefix + rel; };

  // cv_annotation.json
  const std::string cv_rel = "cv_annotation/" + video_name + "/cv_annotation.json";
  {
    auto cv = read_cv_json(dir / cv_rel, shown(cv_rel));
    if (!cv) return cv.status();
    CURBSIDE_RETURN_IF_ERROR(parse_cv(*cv, shown(cv_rel), video));
  }

  // pedestrian_intent.json: extended if present (unless forced), else key-frame + extension.
  const std::string ext_rel = "cognitive_annotation_extended/" + video_name + "/pedestrian_intent.json";
  const std::string key_rel = "cognitive_annotation_key_frame/" + video_name + "/pedestrian_intent.json";
  const bool use_extended = !force_key_frame_extension && is_file(dir / ext_rel);
  const std::string ped_rel = use_extended ? ext_rel : key_rel;
  std::vector<RawPedestrian> pedestrians;
  {
    auto j = read_ordered(dir / ped_rel, shown(ped_rel));
    if (!j) return j.status();
    CURBSIDE_RETURN_IF_ERROR(parse_pedestrians(*j, shown(ped_rel), use_extended, video, texts, pedestrians));
  }
  for (RawPedestrian& p : pedestrians) {
    const std::string where = shown(ped_rel) + ": " + json_child("pedestrians", p.track);
    if (!use_extended && !p.observed_frames.empty()) {
      CURBSIDE_RETURN_IF_ERROR(extend_intent_key_frames(p, where));
    }
    auto segs = build_segments(p, where);
    if (!segs) return segs.status();
    for (PedestrianSegment& s : *segs) {
      ensure_frames(video, s.frame_ids.back());
      video.segments.push_back(std::move(s));
    }
  }

  // driving_decision.json: optional (PSI 1.0 has none).
  const std::string dext_rel = "cognitive_annotation_extended/" + video_name + "/driving_decision.json";
  const std::string dkey_rel = "cognitive_annotation_key_frame/" + video_name + "/driving_decision.json";
  const bool dext = !force_key_frame_extension && is_file(dir / dext_rel);
  const std::string drv_rel = dext ? dext_rel : dkey_rel;
  if (dext || is_file(dir / dkey_rel)) {
    auto j = read_ordered(dir / drv_rel, shown(drv_rel));
    if (!j) return j.status();
    RawDriving d;
    CURBSIDE_RETURN_IF_ERROR(parse_driving(*j, shown(drv_rel), dext, texts, d));
    if (!dext) CURBSIDE_RETURN_IF_ERROR(extend_driving_key_frames(d, shown(drv_rel)));
    video.driving_annotators = d.annotators;
    for (size_t f = 0; f < d.frame_ids.size(); ++f) {
      ensure_frames(video, d.frame_ids[f]);
      VideoFrame& frame = video.frames[d.frame_ids[f]];
      frame.driving.clear();
      std::vector<SpeedDecision> speeds;
      std::vector<DirectionDecision> directions;
      for (const RawDrivingVote& v : d.votes[f]) {
        frame.driving.push_back(DrivingVote{*v.speed, *v.direction, v.explanation});
        speeds.push_back(*v.speed);
        directions.push_back(*v.direction);
      }
      if (!frame.driving.empty()) {
        frame.driving_label = DrivingLabel{mode_in_order(speeds), mode_in_order(directions)};
      }
    }
  }
  return video;
}

Result<std::vector<std::pair<std::string, Split>>> read_split_file(const std::string& path, const std::string& shown) {
  auto j = read_ordered(path, shown);
  if (!j) return j.status();
  CURBSIDE_RETURN_IF_ERROR(want(*j, j->is_object(), "an object", shown, ""));
  std::vector<std::pair<std::string, Split>> out;
  std::map<std::string, Split> seen;
  for (const auto& [name, list] : j->items()) {
    Split split;
    if (name == "train")
      split = Split::train;
    else if (name == "val")
      split = Split::val;
    else if (name == "test")
      split = Split::test;
    else
      return bad(shown, name, "unknown split (expected train, val or test)");
    CURBSIDE_RETURN_IF_ERROR(want(list, list.is_array(), "an array", shown, name));
    for (size_t i = 0; i < list.size(); ++i) {
      CURBSIDE_RETURN_IF_ERROR(want(list[i], list[i].is_string(), "a string", shown, json_index(name, i)));
      const std::string v = list[i].get<std::string>();
      const auto [it, inserted] = seen.emplace(v, split);
      if (!inserted) {
        return bad(shown, json_index(name, i), v + " is already in split " + to_string(it->second));
      }
      out.emplace_back(v, split);
    }
  }
  return out;
}

Result<PsiDataset> read_psi_tree(const std::string& root_dir, const ReaderOptions& options) {
  const fs::path root(root_dir);
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return not_found(root_dir + ": not a directory");
  // Annotation trees in lookup order (FORMAT.md §1); "" is ROOT itself.
  std::vector<std::string> trees;
  for (const char* t : {"PSI2.0_TrainVal", "PSI2.0_Test", "PSI1.0", ""}) {
    if (fs::is_directory(root / t / "annotations", ec)) trees.emplace_back(t);
  }
  if (trees.empty()) {
    return not_found(root_dir + ": no annotations/ folder under PSI2.0_TrainVal, PSI2.0_Test, PSI1.0 or the root");
  }
  auto rel = [](const std::string& tree, const std::string& tail) { return tree.empty() ? tail : tree + "/" + tail; };

  std::string split_path = options.split_file, split_shown = options.split_file;
  if (split_path.empty()) {
    for (const std::string& t : trees) {
      for (const char* f : {"splits/PSI2_split.json", "splits/PSI1_split.json"}) {
        if (split_path.empty() && is_file(root / rel(t, f))) {
          split_shown = rel(t, f);
          split_path = (root / split_shown).string();
        }
      }
    }
    if (split_path.empty())
      return not_found(root_dir + ": no splits/PSI2_split.json or PSI1_split.json; pass a split file");
  }
  auto split = read_split_file(split_path, split_shown);
  if (!split) return split.status();

  struct Job {
    std::string video;
    Split split;
  };
  std::vector<Job> jobs;
  for (const auto& [v, s] : *split) {
    if (std::find(options.splits.begin(), options.splits.end(), s) != options.splits.end()) jobs.push_back({v, s});
  }
  std::sort(jobs.begin(), jobs.end(), [](const Job& a, const Job& b) { return a.video < b.video; });

  std::vector<std::optional<Result<PsiVideo>>> results(jobs.size());
  std::atomic<size_t> next{0};
  std::mutex progress_mutex;
  size_t done = 0;
  auto worker = [&]() {
    for (size_t i; (i = next.fetch_add(1)) < jobs.size();) {
      const Job& job = jobs[i];
      std::string tree;
      bool found = false;
      for (const std::string& t : trees) {
        std::error_code e;
        const fs::path a = root / rel(t, "annotations");
        if (fs::is_directory(a / "cv_annotation" / job.video, e) ||
            fs::is_directory(a / "cognitive_annotation_key_frame" / job.video, e) ||
            fs::is_directory(a / "cognitive_annotation_extended" / job.video, e)) {
          tree = t;
          found = true;
          break;
        }
      }
      if (!found) {
        results[i] = Result<PsiVideo>(
            not_found(job.video + " (" + split_shown + "): no annotation folder for it under " + root_dir));
      } else {
        const std::string prefix = rel(tree, "annotations/");
        auto r = read_psi_video((root / prefix).string(), job.video, prefix, options.force_key_frame_extension);
        if (r) r->split = job.split;
        results[i] = std::move(r);
      }
      if (options.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        options.progress(++done, jobs.size(), job.video);
      }
    }
  };
  const int threads = std::max(1, std::min<int>(options.threads, static_cast<int>(jobs.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();

  PsiDataset ds;
  for (size_t i = 0; i < jobs.size(); ++i) {
    Result<PsiVideo>& r = *results[i];
    if (!r) {
      if (!options.skip_bad) return r.status();
      ds.skipped.push_back(SkippedVideo{jobs[i].video, r.status().to_string()});
      continue;
    }
    const int index = static_cast<int>(ds.videos.size());
    const int stride = jobs[i].split == Split::train ? options.train_stride : options.eval_stride;
    ds.videos.push_back(std::move(*r));
    auto windows = build_windows(ds.videos.back(), index, stride);
    ds.windows.insert(ds.windows.end(), windows.begin(), windows.end());
  }
  return ds;
}

}  // namespace curbside::data
