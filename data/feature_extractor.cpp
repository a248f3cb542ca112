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

// Least-squares slope over given (t, y) points.
double slope_points(const std::vector<double>& t, const std::vector<double>& y) {
  const size_t n = t.size();
  if (n < 2) return 0.0;
  double tm = 0, ym = 0;
  for (size_t i = 0; i < n; ++i) {
    tm += t[i];
    ym += y[i];
  }
  tm /= static_cast<double>(n);
  ym /= static_cast<double>(n);
  double num = 0, den = 0;
  for (size_t i = 0; i < n; ++i) {
    num += (t[i] - tm) * (y[i] - ym);
    den += (t[i] - tm) * (t[i] - tm);
  }
  return den > 0 ? num / den : 0.0;
}

bool counts_as_vehicle(ObjectType t) { return is_vehicle(t) || t == ObjectType::bicycle; }

}  // namespace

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

void FeatureExtractor::extract(const WindowView& w, const VideoCache& cache, float* att, float* pos, float* sit) const {
  constexpr int T = kObservedFrames;
  // ---- attention: cue counts over each annotator's distinct descriptions of the window.
  std::vector<TextId> ids;
  w.descriptions(ids);
  for (int i = 0; i < kNumAttentionFeatures; ++i) att[i] = 0.0f;
  std::array<int, kNumDescriptionCues> stated{}, negated{};
  int n_descriptions = 0, n_annotators = 0;
  for (int a = 0; a < w.num_annotators(); ++a) {
    // An annotator's description changes only after its key frames, so a window holds few.
    std::array<TextId, kObservedFrames> seen{};
    int n_seen = 0;
    for (int t = 0; t < T; ++t) {
      const TextId id = w.description(a, t);
      if (id == kNoText || std::find(seen.begin(), seen.begin() + n_seen, id) != seen.begin() + n_seen) continue;
      seen[static_cast<size_t>(n_seen++)] = id;
      const CueFlags& f = cache.cues[id];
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

  // ---- positional: the target's boxes.
  double cx[T], yb[T], h[T];
  double h_mean = 0;
  for (int t = 0; t < T; ++t) {
    const Box& b = w.box(t);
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
  const auto& seg = w.segment();
  pos[kPosTrackAge] = std::min(kTrackAgeCapS, static_cast<float>(w.frame_id(T - 1) - seg.frame_ids.front()) / 30.0f);
  const size_t dash = seg.name.rfind('-');
  pos[kPosLaterSegment] = dash != std::string::npos && seg.name.substr(dash + 1) != "0" ? 1.0f : 0.0f;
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

  // ---- situational: ego speed, driving decisions, road users, text embedding.
  const int n_sit = schema_.dim(Stream::situational);
  for (int i = 0; i < n_sit; ++i) sit[i] = 0.0f;
  std::vector<double> st, sv;
  for (int t = 0; t < T; ++t) {
    if (auto s = w.speed_kmh(t)) {
      if (std::isfinite(*s)) {
        st.push_back(t);
        sv.push_back(*s);
      }
    }
  }
  if (sv.size() >= 2) {
    sit[kSitEgoSpeed] = static_cast<float>(sv.back());
    sit[kSitEgoAccel] = static_cast<float>(slope_points(st, sv) * 30.0);
  } else {
    sit[kSitEgoSpeed] = sv.empty() ? 0.0f : static_cast<float>(sv.back());
    sit[kSitSpeedMissing] = 1.0f;
  }
  int votes = 0, decrease = 0, increase = 0, turn = 0;
  for (int t = 0; t < T; ++t) {
    for (const DrivingVote& d : w.driving(t)) {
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
  std::vector<const RoadUser*> others;
  int n_ped = 0, n_veh = 0;
  for (int t = 0; t < T; ++t) {
    w.other_road_users(t, others);
    for (const RoadUser* u : others) {
      n_ped += u->type == ObjectType::pedestrian;
      n_veh += counts_as_vehicle(u->type);
    }
  }
  sit[kSitNumPedestrians] = static_cast<float>(n_ped) / T;
  sit[kSitNumVehicles] = static_cast<float>(n_veh) / T;
  w.other_road_users(T - 1, others);
  double nearest = 0;
  int near = 0;
  const double tcy = 0.5 * (w.box(T - 1).y1 + w.box(T - 1).y2);
  for (const RoadUser* u : others) {
    if (counts_as_vehicle(u->type)) nearest = std::max(nearest, static_cast<double>(u->box.height()));
    const double dx = std::abs(u->box.cx() - cx[T - 1]), dy = std::abs(0.5 * (u->box.y1 + u->box.y2) - tcy);
    if (dx <= 2.0 * h[T - 1] && dy <= h[T - 1]) ++near;
  }
  sit[kSitNearestVehicleHeight] = static_cast<float>(nearest);
  sit[kSitNoVehicle] = nearest > 0 ? 0.0f : 1.0f;
  sit[kSitLocalDensity] = static_cast<float>(near);
  if (ids.empty()) {
    sit[kSitTextMissing] = 1.0f;
  } else {
    // The window's document: all its distinct descriptions together (term counts summed).
    std::vector<float> acc(text_.vocabulary().size(), 0.0f);
    std::vector<int> touched;
    for (TextId id : ids) {
      for (const auto& [v, c] : cache.counts[id]) {
        if (acc[static_cast<size_t>(v)] == 0.0f) touched.push_back(v);
        acc[static_cast<size_t>(v)] += c;
      }
    }
    std::sort(touched.begin(), touched.end());
    TermCounts counts;
    counts.reserve(touched.size());
    for (int v : touched) counts.emplace_back(v, acc[static_cast<size_t>(v)]);
    text_.embed_counts(counts, sit + kSitTextFirst);
  }
}

}  // namespace curbside::data
