#include "curbside/data/feature_extractor.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "curbside/data/feature_table.hpp"

namespace curbside::data {
namespace {

// Least-squares slope of y over t = 0..n-1.
double slope(const double* y, int n) {
  if (n < 2) return 0.0;
  const double tm = 0.5 * (n - 1);
  double num = 0, den = 0, ym = 0;
  for (int t = 0; t < n; ++t) ym += y[t];
  ym /= n;
  for (int t = 0; t < n; ++t) {
    num += (t - tm) * (y[t] - ym);
    den += (t - tm) * (t - tm);
  }
  return num / den;
}

// Least-squares slope over given (t[i], y[i]) points, i < n.
double slope_points(const double* t, const double* y, int n) {
  if (n < 2) return 0.0;
  double tm = 0, ym = 0;
  for (int i = 0; i < n; ++i) {
    tm += t[i];
    ym += y[i];
  }
  tm /= static_cast<double>(n);
  ym /= static_cast<double>(n);
  double num = 0, den = 0;
  for (int i = 0; i < n; ++i) {
    num += (t[i] - tm) * (y[i] - ym);
    den += (t[i] - tm) * (t[i] - tm);
  }
  return den > 0 ? num / den : 0.0;
}

bool counts_as_vehicle(ObjectType t) { return is_vehicle(t) || t == ObjectType::bicycle; }

}  // namespace

RoadUserCounts count_road_users(const RoadUser* objects, int n_objects, int target_track_id) noexcept {
  RoadUserCounts c;
  for (int i = 0; i < n_objects; ++i) {
    const RoadUser& u = objects[i];
    if (u.type == ObjectType::pedestrian && u.track_id == target_track_id) continue;
    c.pedestrians += u.type == ObjectType::pedestrian;
    c.vehicles += counts_as_vehicle(u.type);
  }
  return c;
}

Result<FeatureExtractor> FeatureExtractor::fit_texts(const std::vector<std::string>& texts,
                                                     const FeatureExtractorOptions& opt) {
  auto schema = build_feature_schema(opt.text.dims);
  if (!schema) return schema.status();
  auto text = TextEmbedding::fit(texts, opt.text);
  if (!text) return text.status();
  FeatureExtractor fx;
  fx.schema_ = std::move(*schema);
  fx.text_ = std::move(*text);
  return fx;
}

Result<FeatureExtractor> FeatureExtractor::fit(const PsiDataset& ds, Split train, const FeatureExtractorOptions& opt) {
  std::vector<std::string> texts;
  for (const auto& v : ds.videos) {
    if (v.split != train) continue;
    std::set<TextId> ids;
    for (const auto& seg : v.segments) {
      for (const auto& a : seg.annotators) ids.insert(a.description.begin(), a.description.end());
    }
    ids.erase(kNoText);
    for (TextId id : ids) texts.push_back(v.text(id));
  }
  if (texts.empty())
    return invalid_argument(std::string("feature extractor: the ") + to_string(train) +
                            " split has no descriptions to fit the text embedding on");
  return fit_texts(texts, opt);
}

nlohmann::json FeatureExtractor::state() const {
  return nlohmann::json{{"schema_version", kFeatureSchemaVersion}, {"text_embedding", text_.to_json()}};
}

Result<FeatureExtractor> FeatureExtractor::from_state(const nlohmann::json& state) {
  if (!state.is_object() || !state.contains("schema_version") || !state["schema_version"].is_string()) {
    return invalid_argument("extractor_state.schema_version must be a string");
  }
  if (state["schema_version"].get<std::string>() != kFeatureSchemaVersion) {
    return invalid_argument("extractor_state.schema_version: expected '" + std::string(kFeatureSchemaVersion) +
                            "', got '" + state["schema_version"].get<std::string>() + "'");
  }
  if (!state.contains("text_embedding")) return invalid_argument("extractor_state.text_embedding is missing");
  auto text = TextEmbedding::from_json(state["text_embedding"]);
  if (!text) return text.status();
  auto schema = build_feature_schema(text->dims());
  if (!schema) return schema.status();
  FeatureExtractor fx;
  fx.schema_ = std::move(*schema);
  fx.text_ = std::move(*text);
  return fx;
}

FeatureExtractor::VideoCache FeatureExtractor::prepare(const PsiVideo& video) const {
  VideoCache c;
  c.cues.reserve(video.texts.size());
  c.counts.resize(video.texts.size());
  for (size_t i = 0; i < video.texts.size(); ++i) {
    c.cues.push_back(detect_cues(video.texts[i]));
    if (i != kNoText) text_.add_counts(video.texts[i], c.counts[i]);
  }
  return c;
}

FeatureExtractor::Workspace FeatureExtractor::make_workspace(int max_window_texts) const {
  Workspace ws;
  const size_t n = static_cast<size_t>(std::max(0, max_window_texts));
  ws.ids.reserve(n);
  ws.acc.assign(text_.vocabulary().size(), 0.0f);
  ws.touched.reserve(text_.vocabulary().size());
  ws.counts.reserve(text_.vocabulary().size());
  return ws;
}

WindowTextCache FeatureExtractor::make_text_cache(int max_window_texts) const {
  WindowTextCache c;
  c.ids.reserve(static_cast<size_t>(std::max(0, max_window_texts)));
  c.embedding.assign(static_cast<size_t>(text_.dims()), 0.0f);
  return c;
}

void FeatureExtractor::extract(const WindowView& w, const VideoCache& cache, float* att, float* pos, float* sit) const {
  const PedestrianSegment& seg = w.segment();
  const int start = w.window().start;
  WindowInputs in;
  in.boxes = w.boxes();
  in.target_track_id = seg.track_id;
  in.track_age_frames = w.frame_id(kObservedFrames - 1) - seg.frame_ids.front();
  const size_t dash = seg.name.rfind('-');
  in.later_segment = dash != std::string::npos && seg.name.substr(dash + 1) != "0";
  for (int t = 0; t < kObservedFrames; ++t) {
    const VideoFrame& f = w.frame(t);
    WindowFrame& o = in.frames[static_cast<size_t>(t)];
    o.speed_kmh = f.speed_kmh;
    o.driving = f.driving.data();
    o.n_driving = static_cast<int>(f.driving.size());
    o.objects = f.objects.data();
    o.n_objects = static_cast<int>(f.objects.size());
    const RoadUserCounts others = count_road_users(o.objects, o.n_objects, seg.track_id);
    o.n_other_pedestrians = others.pedestrians;
    o.n_other_vehicles = others.vehicles;
  }
  std::vector<const TextId*> rows;
  rows.reserve(seg.annotators.size());
  for (const AnnotatorLabels& a : seg.annotators) rows.push_back(a.description.data() + start);
  in.description_rows = rows.data();
  in.n_description_rows = static_cast<int>(rows.size());
  in.cues = cache.cues.data();
  in.counts = cache.counts.data();
  Workspace ws;  // acc is sized on first use, as before the streaming path existed
  extract(in, ws, nullptr, att, pos, sit);
}

namespace {

// The attention stream; `ids` receives the window's distinct descriptions.
void attention_stream(const WindowInputs& in, std::vector<TextId>& ids, float* att) {
  constexpr int T = kObservedFrames;
  // ---- attention: cue counts over each annotator's distinct descriptions of the window.
  // The window's distinct descriptions, in order of first appearance (t outer, annotator inner).
  ids.clear();
  for (int t = 0; t < T; ++t) {
    for (int a = 0; a < in.n_description_rows; ++a) {
      const TextId id = in.description_rows[a][t];
      // A description usually holds for many frames: the same id as at t - 1 was seen then.
      if (id == kNoText || (t > 0 && id == in.description_rows[a][t - 1])) continue;
      if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
    }
  }
  for (int i = 0; i < kNumAttentionFeatures; ++i) att[i] = 0.0f;
  std::array<int, kNumDescriptionCues> stated{}, negated{};
  int n_descriptions = 0, n_annotators = 0;
  for (int a = 0; a < in.n_description_rows; ++a) {
    // An annotator's description changes only after its key frames, so a window holds few.
    std::array<TextId, kObservedFrames> seen{};
    int n_seen = 0;
    const TextId* row = in.description_rows[a];
    for (int t = 0; t < T; ++t) {
      const TextId id = row[t];
      if (id == kNoText || (t > 0 && id == row[t - 1]) ||
          std::find(seen.begin(), seen.begin() + n_seen, id) != seen.begin() + n_seen)
        continue;
      seen[static_cast<size_t>(n_seen++)] = id;
      const CueFlags& f = in.cues[id];
      for (size_t c = 0; c < kNumDescriptionCues; ++c) {
        stated[c] += f.stated[c];
        negated[c] += f.negated[c];
      }
    }
    n_descriptions += n_seen;
    n_annotators += n_seen > 0;
  }
  if (n_descriptions == 0) {
    att[kAttNoDescription] = 1.0f;
  } else {
    att[kAttLooking] = static_cast<float>(stated[kCueGaze]);
    att[kAttNotNoticed] = static_cast<float>(negated[kCueGaze]);
    att[kAttHeadTurn] = static_cast<float>(stated[kCueHeadTurn]);
    att[kAttHesitation] = static_cast<float>(stated[kCueHesitation]);
    att[kAttNotHesitating] = static_cast<float>(negated[kCueHesitation]);
    att[kAttSteppingBack] = static_cast<float>(stated[kCueSteppingBack]);
    att[kAttCommitment] = static_cast<float>(stated[kCueCommitment]);
    att[kAttNotCommitting] = static_cast<float>(negated[kCueCommitment]);
    att[kAttDistraction] = static_cast<float>(stated[kCueDistraction]);
    att[kAttGesture] = static_cast<float>(stated[kCueGesture]);
    att[kAttLettingPass] = static_cast<float>(stated[kCueLettingPass]);
    att[kAttEgoSlowing] = static_cast<float>(stated[kCueEgoSlowing]);
    att[kAttEgoNotSlowing] = static_cast<float>(negated[kCueEgoSlowing]);
    att[kAttCrosswalk] = static_cast<float>(stated[kCueCrosswalk]);
    att[kAttNumDescriptions] = static_cast<float>(n_descriptions);
    att[kAttNumAnnotators] = static_cast<float>(n_annotators);
  }
}

void positional_stream(const WindowInputs& in, float* pos) {
  constexpr int T = kObservedFrames;
  // ---- positional: the target's boxes.
  double cx[T], yb[T], h[T];
  double h_mean = 0;
  for (int t = 0; t < T; ++t) {
    const Box& b = in.boxes[t];
    cx[t] = b.cx();
    yb[t] = b.y2;
    h[t] = std::max(1.0, static_cast<double>(b.height()));  // a degenerate box counts as 1 px
    h_mean += h[t];
  }
  h_mean /= T;
  const double offset = cx[T - 1] - kImageMidlinePx;
  const double vx = slope(cx, T);
  const double side = offset >= 0 ? 1.0 : -1.0;
  const double toward = -side * vx;
  pos[kPosMidlineOffset] = static_cast<float>(offset);
  pos[kPosMidlineDistanceH] = static_cast<float>(std::abs(offset) / h[T - 1]);
  pos[kPosBottomY] = static_cast<float>(yb[T - 1]);
  pos[kPosHeight] = static_cast<float>(h[T - 1]);
  pos[kPosLateralVelocity] = static_cast<float>(vx);
  pos[kPosVerticalVelocity] = static_cast<float>(slope(yb, T));
  pos[kPosTowardPathVelocity] = static_cast<float>(toward);
  pos[kPosTowardPathVelocityH] = static_cast<float>(toward / h_mean);
  double ttm = kTimeToMidlineCapS;
  if (toward > 1e-9) ttm = std::min<double>(kTimeToMidlineCapS, std::abs(offset) / toward / 30.0);
  pos[kPosTimeToMidline] = static_cast<float>(ttm);
  pos[kPosHeightGrowth] = static_cast<float>(slope(h, T) / h_mean);
  pos[kPosTrackAge] = std::min(kTrackAgeCapS, static_cast<float>(in.track_age_frames) / 30.0f);
  pos[kPosLaterSegment] = in.later_segment ? 1.0f : 0.0f;
  // Second differences cancel a linear path and see a kink in it only once, so their rms is
  // the frame-to-frame jitter (sd sqrt(6) sigma for independent jitter sigma).
  double offset_h[T];
  for (int t = 0; t < T; ++t) offset_h[t] = (cx[t] - kImageMidlinePx) / h[t];
  double jitter_sq = 0;
  for (int t = 1; t + 1 < T; ++t) {
    const double d2 = offset_h[t + 1] - 2 * offset_h[t] + offset_h[t - 1];
    jitter_sq += d2 * d2;
  }
  pos[kPosLateralJitterH] = static_cast<float>(std::sqrt(jitter_sq / (T - 2) / 6.0));
}

// The situational stream but its text embedding (and text_missing).
void situational_stream(const WindowInputs& in, int n_sit, float* sit) {
  constexpr int T = kObservedFrames;
  // ---- situational: ego speed, driving decisions, road users, text embedding.
  for (int i = 0; i < n_sit; ++i) sit[i] = 0.0f;
  double st[T], sv[T];
  int n_speed = 0;
  for (int t = 0; t < T; ++t) {
    if (const auto& s = in.frames[static_cast<size_t>(t)].speed_kmh) {
      if (std::isfinite(*s)) {
        st[n_speed] = t;
        sv[n_speed] = *s;
        ++n_speed;
      }
    }
  }
  if (n_speed >= 2) {
    sit[kSitEgoSpeed] = static_cast<float>(sv[n_speed - 1]);
    sit[kSitEgoAccel] = static_cast<float>(slope_points(st, sv, n_speed) * 30.0);
  } else {
    sit[kSitEgoSpeed] = n_speed == 0 ? 0.0f : static_cast<float>(sv[n_speed - 1]);
    sit[kSitSpeedMissing] = 1.0f;
  }
  int votes = 0, decrease = 0, increase = 0, turn = 0;
  for (const WindowFrame& f : in.frames) {
    for (int i = 0; i < f.n_driving; ++i) {
      const DrivingVote& d = f.driving[i];
      ++votes;
      decrease += d.speed == SpeedDecision::decrease;
      increase += d.speed == SpeedDecision::increase;
      turn += d.direction != DirectionDecision::straight;
    }
  }
  if (votes > 0) {
    sit[kSitDecisionDecrease] = static_cast<float>(decrease) / static_cast<float>(votes);
    sit[kSitDecisionIncrease] = static_cast<float>(increase) / static_cast<float>(votes);
    sit[kSitDecisionTurn] = static_cast<float>(turn) / static_cast<float>(votes);
  } else {
    sit[kSitDecisionMissing] = 1.0f;
  }
  auto is_target = [&](const RoadUser& u) {
    return u.type == ObjectType::pedestrian && u.track_id == in.target_track_id;
  };
  int n_ped = 0, n_veh = 0;
  for (const WindowFrame& f : in.frames) {
    n_ped += f.n_other_pedestrians;
    n_veh += f.n_other_vehicles;
  }
  sit[kSitNumPedestrians] = static_cast<float>(n_ped) / T;
  sit[kSitNumVehicles] = static_cast<float>(n_veh) / T;
  double nearest = 0;
  int near = 0;
  const Box& last = in.boxes[T - 1];
  const double tcy = 0.5 * (last.y1 + last.y2);
  const double last_cx = last.cx();
  const double last_h = std::max(1.0, static_cast<double>(last.height()));  // as the positional stream's
  const WindowFrame& lf = in.frames[T - 1];
  for (int i = 0; i < lf.n_objects; ++i) {
    const RoadUser& u = lf.objects[i];
    if (is_target(u)) continue;
    if (counts_as_vehicle(u.type)) nearest = std::max(nearest, static_cast<double>(u.box.height()));
    const double dx = std::abs(u.box.cx() - last_cx), dy = std::abs(0.5 * (u.box.y1 + u.box.y2) - tcy);
    if (dx <= 2.0 * last_h && dy <= last_h) ++near;
  }
  sit[kSitNearestVehicleHeight] = static_cast<float>(nearest);
  sit[kSitNoVehicle] = nearest > 0 ? 0.0f : 1.0f;
  sit[kSitLocalDensity] = static_cast<float>(near);
}

}  // namespace

void FeatureExtractor::embed_window_text(const WindowInputs& in, Workspace& ws, WindowTextCache* text_cache,
                                         float* sit) const {
  float* emb = sit + kSitTextFirst;
  if (ws.ids.empty()) {
    sit[kSitTextMissing] = 1.0f;
  } else if (text_cache != nullptr && text_cache->valid && text_cache->ids == ws.ids) {
    std::copy(text_cache->embedding.begin(), text_cache->embedding.end(), emb);
  } else {
    // The window's document: all its distinct descriptions together (term counts summed; the
    // counts are small integers, so the sum is exact in any order).
    const size_t V = text_.vocabulary().size();
    if (ws.acc.size() != V) ws.acc.assign(V, 0.0f);
    ws.touched.clear();
    for (TextId id : ws.ids) {
      for (const auto& [v, c] : in.counts[id]) {
        if (ws.acc[static_cast<size_t>(v)] == 0.0f) ws.touched.push_back(v);
        ws.acc[static_cast<size_t>(v)] += c;
      }
    }
    std::sort(ws.touched.begin(), ws.touched.end());
    ws.counts.clear();
    for (int v : ws.touched) {
      ws.counts.emplace_back(v, ws.acc[static_cast<size_t>(v)]);
      ws.acc[static_cast<size_t>(v)] = 0.0f;
    }
    text_.embed_counts(ws.counts, emb);
    if (text_cache != nullptr) {
      text_cache->ids = ws.ids;
      text_cache->embedding.assign(emb, emb + text_.dims());
      text_cache->valid = true;
    }
  }
}

void FeatureExtractor::extract(const WindowInputs& in, Workspace& ws, WindowTextCache* text_cache, float* att,
                               float* pos, float* sit) const {
  attention_stream(in, ws.ids, att);
  positional_stream(in, pos);
  situational_stream(in, schema_.dim(Stream::situational), sit);
  embed_window_text(in, ws, text_cache, sit);
}

}  // namespace curbside::data
