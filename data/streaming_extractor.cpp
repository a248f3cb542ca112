#include "curbside/data/streaming_extractor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "curbside/data/psi_segments.hpp"

namespace curbside::data {
namespace {

constexpr int kCellsPerTrack = kMaxDescribersPerTrack * kObservedFrames;
constexpr int kRunLenCap = 1 << 30;  // only "> 16" and ">= 15" matter

std::string at(const char* list, int i) { return std::string("observation.") + list + "[" + std::to_string(i) + "]"; }

bool valid_enum(int v, int n) { return v >= 0 && v < n; }

// Why a box is unusable, or nullptr.
const char* box_problem(const Box& b) {
  const float c[4] = {b.x1, b.y1, b.x2, b.y2};
  static const char* const kNotFinite[4] = {"x1 is not finite", "y1 is not finite", "x2 is not finite",
                                            "y2 is not finite"};
  for (int k = 0; k < 4; ++k) {
    if (!std::isfinite(c[k])) return kNotFinite[k];
  }
  if (b.x2 < b.x1) return "x2 < x1 (negative width)";
  if (b.y2 < b.y1) return "y2 < y1 (negative height)";
  if (b.x1 < -kImageWidthPx || b.x2 > 2 * kImageWidthPx || b.y1 < -kImageHeightPx || b.y2 > 2 * kImageHeightPx)
    return "more than one image size off the 1280x720 image";
  // A box wholly beside the image is accepted: trackers and PSI annotations (and the synthetic
  // scenes) keep an object that has just left the frame.
  return nullptr;
}

bool same_flags(const CueFlags& a, const CueFlags& b) { return a.stated == b.stated && a.negated == b.negated; }

bool flags_are_binary(const CueFlags& f) {
  for (size_t c = 0; c < kNumDescriptionCues; ++c) {
    if (f.stated[c] > 1 || f.negated[c] > 1) return false;
  }
  return true;
}

bool is_empty(const ObservedDescription& d) { return d.text.empty() && !d.cues.has_value(); }

}  // namespace

StreamingBatch::StreamingBatch(const FeatureSchema& schema)
    : dim_att_(static_cast<size_t>(schema.dim(Stream::attention))),
      dim_pos_(static_cast<size_t>(schema.dim(Stream::positional))),
      dim_sit_(static_cast<size_t>(schema.dim(Stream::situational))),
      windows_(kMaxPedestriansPerFrame),
      att_(kMaxPedestriansPerFrame * dim_att_),
      pos_(kMaxPedestriansPerFrame * dim_pos_),
      sit_(kMaxPedestriansPerFrame * dim_sit_) {}

Result<StreamingExtractor> StreamingExtractor::create(const FeatureExtractor& fx,
                                                      const StreamingExtractorOptions& options) {
  if (options.evict_after_frames < 1)
    return invalid_argument("streaming extractor options.evict_after_frames: " +
                            std::to_string(options.evict_after_frames) + " must be >= 1");
  return StreamingExtractor(fx, options);
}

StreamingExtractor::StreamingExtractor(const FeatureExtractor& fx, const StreamingExtractorOptions& options)
    : fx_(&fx),
      options_(options),
      tracks_(kMaxTracksPerVehicle),
      frames_(kObservedFrames),
      scratch_(std::make_unique<Scratch>()),
      ws_(fx.make_workspace(kCellsPerTrack)) {
  index_.reserve(kMaxTracksPerVehicle);
  free_slots_.reserve(kMaxTracksPerVehicle);
  for (Track& t : tracks_) {
    t.text_cache = fx.make_text_cache(kCellsPerTrack);
    t.free_entries.reserve(kCellsPerTrack + kMaxDescribersPerTrack + 1);
  }
  reset();
}

void StreamingExtractor::reset() {
  for (int slot = 0; slot < kMaxTracksPerVehicle; ++slot) {
    if (tracks_[static_cast<size_t>(slot)].live) evict(slot);
  }
  index_.clear();
  free_slots_.clear();
  for (int slot = kMaxTracksPerVehicle - 1; slot >= 0; --slot) free_slots_.push_back(slot);
  for (VehicleFrame& f : frames_) f.frame_index = -1;
  last_frame_ = -1;
  last_stamp_ns_ = 0;
}

bool StreamingExtractor::evictable(const Track& t, int64_t frame) const noexcept {
  return t.live && frame - t.last_seen > options_.evict_after_frames;
}

int StreamingExtractor::find_track(int32_t id) const noexcept {
  auto it = std::lower_bound(index_.begin(), index_.end(), std::make_pair(id, std::numeric_limits<int>::min()));
  return it != index_.end() && it->first == id ? it->second : -1;
}

void StreamingExtractor::evict(int slot) {
  Track& t = tracks_[static_cast<size_t>(slot)];
  auto it = std::lower_bound(index_.begin(), index_.end(), std::make_pair(t.id, std::numeric_limits<int>::min()));
  if (it != index_.end() && it->first == t.id) index_.erase(it);
  t.live = false;
  t.last_seen = -1;
  t.run_first = -1;
  t.run_len = 0;
  t.earlier_segment = false;
  for (Describer& d : t.describers) d = Describer{};
  t.free_entries.clear();
  for (size_t id = t.entries.size(); id-- > 1;) {
    t.entries[id].refs = 0;
    t.free_entries.push_back(static_cast<TextId>(id));
  }
  t.text_cache.invalidate();
  free_slots_.push_back(slot);
}

Status StreamingExtractor::validate(const ObservationFrame& f) {
  if (Status s = validate_clock_and_ego(f); !s.ok()) return s;
  if (Status s = validate_road_users(f); !s.ok()) return s;
  return validate_descriptions(f);
}

Status StreamingExtractor::validate_clock_and_ego(const ObservationFrame& f) const {
  const int64_t fi = f.frame_index;
  if (fi < 0) return invalid_argument("observation.frame_index: " + std::to_string(fi) + " is negative");
  if (last_frame_ >= 0 && fi <= last_frame_)
    return invalid_argument("observation.frame_index: " + std::to_string(fi) + " does not follow the last frame " +
                            std::to_string(last_frame_) + " (frames must go forward)");
  if (last_frame_ >= 0 && f.stamp_ns <= last_stamp_ns_)
    return invalid_argument("observation.stamp_ns: " + std::to_string(f.stamp_ns) + " does not follow the last " +
                            std::to_string(last_stamp_ns_) + " (time must go forward)");
  if (f.ego_speed_kmh && !std::isfinite(*f.ego_speed_kmh))
    return invalid_argument("observation.ego_speed_kmh: not finite");

  if (f.n_decisions < 0 || f.n_decisions > kMaxDecisionsPerFrame)
    return invalid_argument("observation.n_decisions: " + std::to_string(f.n_decisions) + " outside 0.." +
                            std::to_string(kMaxDecisionsPerFrame));
  if (f.n_decisions > 0 && f.decisions == nullptr) return invalid_argument("observation.decisions: null");
  for (int i = 0; i < f.n_decisions; ++i) {
    if (!valid_enum(static_cast<int>(f.decisions[i].speed), 3))
      return invalid_argument(at("decisions", i) + ".speed: not a SpeedDecision");
    if (!valid_enum(static_cast<int>(f.decisions[i].direction), 3))
      return invalid_argument(at("decisions", i) + ".direction: not a DirectionDecision");
  }
  return Status{};
}

Status StreamingExtractor::validate_road_users(const ObservationFrame& f) {
  Scratch& s = *scratch_;
  const int64_t fi = f.frame_index;
  if (f.n_road_users < 0 || f.n_road_users > kMaxRoadUsersPerFrame)
    return invalid_argument("observation.n_road_users: " + std::to_string(f.n_road_users) + " outside 0.." +
                            std::to_string(kMaxRoadUsersPerFrame));
  if (f.n_road_users > 0 && f.road_users == nullptr) return invalid_argument("observation.road_users: null");
  int n_ped = 0, n_new = 0;
  int n_kept = 0;
  for (const auto& [id, slot] : index_) n_kept += !evictable(tracks_[static_cast<size_t>(slot)], fi);
  for (int i = 0; i < f.n_road_users; ++i) {
    const RoadUser& u = f.road_users[i];
    if (!valid_enum(static_cast<int>(u.type), kNumObjectTypes))
      return invalid_argument(at("road_users", i) + ".type: not an ObjectType");
    if (u.track_id < 0)
      return invalid_argument(at("road_users", i) + ".track_id: " + std::to_string(u.track_id) + " is negative");
    if (const char* why = box_problem(u.box)) return invalid_argument(at("road_users", i) + ".box: " + why);
    if (u.type == ObjectType::pedestrian && ++n_ped > kMaxPedestriansPerFrame)
      return invalid_argument(at("road_users", i) + ": more than " + std::to_string(kMaxPedestriansPerFrame) +
                              " pedestrians in one frame");
    const int slot = find_track(u.track_id);
    const Track* t = slot >= 0 ? &tracks_[static_cast<size_t>(slot)] : nullptr;
    if (t != nullptr && !evictable(*t, fi)) {
      if (t->type != u.type)
        return invalid_argument(at("road_users", i) + ".type: track " + std::to_string(u.track_id) + " is a " +
                                to_string(t->type) + ", not a " + to_string(u.type) +
                                " (one class per track id while the track lives)");
    } else if (n_kept + ++n_new > kMaxTracksPerVehicle) {
      return invalid_argument(at("road_users", i) + ".track_id: track " + std::to_string(u.track_id) +
                              " would be one more than the " + std::to_string(kMaxTracksPerVehicle) +
                              " live tracks of this vehicle (a track is evicted " +
                              std::to_string(options_.evict_after_frames) + " frames after it was last seen)");
    }
    s.ids[static_cast<size_t>(i)] = {u.track_id, u.type == ObjectType::pedestrian};
  }
  std::sort(s.ids.begin(), s.ids.begin() + f.n_road_users);
  for (int i = 1; i < f.n_road_users; ++i) {
    if (s.ids[static_cast<size_t>(i)].first == s.ids[static_cast<size_t>(i - 1)].first)
      return invalid_argument("observation.road_users: track id " +
                              std::to_string(s.ids[static_cast<size_t>(i)].first) + " appears twice");
  }
  return Status{};
}

Status StreamingExtractor::validate_descriptions(const ObservationFrame& f) {
  Scratch& s = *scratch_;
  const int64_t fi = f.frame_index;
  if (f.n_descriptions < 0 || f.n_descriptions > kMaxDescriptionsPerFrame)
    return invalid_argument("observation.n_descriptions: " + std::to_string(f.n_descriptions) + " outside 0.." +
                            std::to_string(kMaxDescriptionsPerFrame));
  if (f.n_descriptions > 0 && f.descriptions == nullptr) return invalid_argument("observation.descriptions: null");
  int n_described = 0;
  for (int i = 0; i < f.n_descriptions; ++i) {
    const ObservedDescription& d = f.descriptions[i];
    if (d.text.size() > static_cast<size_t>(kMaxDescriptionBytes))
      return invalid_argument(at("descriptions", i) + ".text: " + std::to_string(d.text.size()) + " bytes, more than " +
                              std::to_string(kMaxDescriptionBytes));
    if (d.cues && !flags_are_binary(*d.cues))
      return invalid_argument(at("descriptions", i) + ".cues: every flag must be 0 or 1");
    const auto end = s.ids.begin() + f.n_road_users;
    const auto it = std::lower_bound(s.ids.begin(), end, std::make_pair(d.track_id, false));
    const bool found = it != end && it->first == d.track_id && it->second;
    if (!found)
      return invalid_argument(at("descriptions", i) + ".track_id: no pedestrian with track id " +
                              std::to_string(d.track_id) + " in this frame");
    if (!is_empty(d)) s.described[static_cast<size_t>(n_described++)] = {d.track_id, d.describer_id};
  }
  std::sort(s.described.begin(), s.described.begin() + n_described);
  for (int i = 0; i < n_described;) {
    int j = i;
    while (j < n_described && s.described[static_cast<size_t>(j)].first == s.described[static_cast<size_t>(i)].first)
      ++j;
    const int32_t track_id = s.described[static_cast<size_t>(i)].first;
    const int slot = find_track(track_id);
    const Track* t =
        slot >= 0 && !evictable(tracks_[static_cast<size_t>(slot)], fi) ? &tracks_[static_cast<size_t>(slot)] : nullptr;
    // The track's describers still within the window, sorted, against this frame's (sorted).
    std::array<uint32_t, kMaxDescribersPerTrack> live{};
    int n_live = 0;
    if (t != nullptr) {
      for (const Describer& d : t->describers) {
        if (d.used && d.last_frame > fi - kObservedFrames) live[static_cast<size_t>(n_live++)] = d.id;
      }
    }
    std::sort(live.begin(), live.begin() + n_live);
    int needed = n_live, l = 0;
    for (int k = i; k < j; ++k) {
      const uint32_t who = s.described[static_cast<size_t>(k)].second;
      if (k > i && who == s.described[static_cast<size_t>(k - 1)].second)
        return invalid_argument("observation.descriptions: describer " + std::to_string(who) + " describes track " +
                                std::to_string(track_id) + " twice");
      while (l < n_live && live[static_cast<size_t>(l)] < who) ++l;
      const bool known = l < n_live && live[static_cast<size_t>(l)] == who;
      if (!known && ++needed > kMaxDescribersPerTrack)
        return invalid_argument("observation.descriptions: track " + std::to_string(track_id) +
                                " would have more than " + std::to_string(kMaxDescribersPerTrack) +
                                " describers within 15 frames (describer " + std::to_string(who) + ")");
    }
    i = j;
  }
  return Status{};
}

void StreamingExtractor::observe(Track& t, const RoadUser& u, int64_t fi) {
  if (t.type == ObjectType::pedestrian) {
    // The runs of split_runs (psi_segments.cpp): a gap ends the run, and the frame after it is
    // dropped, so the next run starts one frame later.
    if (t.last_seen < 0) {
      t.run_first = fi;
      t.run_len = 1;
    } else if (fi == t.last_seen + 1) {
      if (t.run_len == 0) {
        t.run_first = fi;
        t.run_len = 1;
      } else {
        t.run_len = std::min(t.run_len + 1, kRunLenCap);
      }
    } else {
      if (t.run_len > kMaxTrackSize) t.earlier_segment = true;
      t.run_first = -1;
      t.run_len = 0;
    }
    t.boxes[static_cast<size_t>(fi % kObservedFrames)] = u.box;
  }
  t.last_seen = fi;
}

namespace {

Box lerp(const Box& a, const Box& b, float w) {
  return Box{a.x1 + (b.x1 - a.x1) * w, a.y1 + (b.y1 - a.y1) * w, a.x2 + (b.x2 - a.x2) * w, a.y2 + (b.y2 - a.y2) * w};
}

}  // namespace

void StreamingExtractor::resample(const ObservationFrame& f) {
  // The grid frames last_frame_ + 1 .. f.frame_index - 1 were not observed. Each is the last
  // observed frame held (votes, road users, counts, descriptions: discrete states a planner or a
  // describer holds until it says otherwise), with what moves continuously interpolated linearly
  // between the two observations: the box of every road user in both, and the ego speed when
  // both have one.
  Scratch& s = *scratch_;
  const int64_t fi = f.frame_index, last = last_frame_, n = fi - last;
  const VehicleFrame& prev = frames_[static_cast<size_t>(last % kObservedFrames)];
  for (int i = 0; i < f.n_road_users; ++i) s.current[static_cast<size_t>(i)] = {f.road_users[i].track_id, i};
  std::sort(s.current.begin(), s.current.begin() + f.n_road_users);
  const auto current_end = s.current.begin() + f.n_road_users;
  auto now_box = [&](int32_t id) -> const Box* {
    const auto it =
        std::lower_bound(s.current.begin(), current_end, std::make_pair(id, std::numeric_limits<int>::min()));
    return it != current_end && it->first == id ? &f.road_users[it->second].box : nullptr;
  };
  for (int64_t k = 1; k < n; ++k) {
    const float w = static_cast<float>(k) / static_cast<float>(n);
    VehicleFrame& g = frames_[static_cast<size_t>((last + k) % kObservedFrames)];
    g = prev;  // fixed-size arrays: no allocation
    g.frame_index = last + k;
    g.stamp_ns = prev.stamp_ns + (f.stamp_ns - prev.stamp_ns) / n * k;
    if (prev.speed_kmh && f.ego_speed_kmh) g.speed_kmh = *prev.speed_kmh + (*f.ego_speed_kmh - *prev.speed_kmh) * w;
    for (int j = 0; j < g.n_objects; ++j) {
      RoadUser& u = g.objects[static_cast<size_t>(j)];
      if (const Box* b = now_box(u.track_id)) u.box = lerp(prev.objects[static_cast<size_t>(j)].box, *b, w);
    }
  }
  // Pedestrians seen at both ends: their segment goes on through the filled frames, boxes
  // interpolated, each describer's description at the last observation held.
  for (int i = 0; i < f.n_road_users; ++i) {
    const RoadUser& u = f.road_users[i];
    const int slot = find_track(u.track_id);
    if (slot < 0) continue;
    Track& t = tracks_[static_cast<size_t>(slot)];
    if (t.type != ObjectType::pedestrian || u.type != ObjectType::pedestrian || t.last_seen != last) continue;
    const Box from = t.boxes[static_cast<size_t>(last % kObservedFrames)];
    for (int64_t k = 1; k < n; ++k) {
      const int64_t g = last + k;
      observe(t, RoadUser{u.type, u.track_id, lerp(from, u.box, static_cast<float>(k) / static_cast<float>(n))}, g);
      const int pos = static_cast<int>(g % kObservedFrames);
      for (Describer& d : t.describers) {
        if (!d.used) continue;
        const TextId held = d.cells[static_cast<size_t>(last % kObservedFrames)];
        if (held != kNoText) ++t.entries[held].refs;
        set_cell(t, d, pos, held);
      }
    }
  }
}

TextId StreamingExtractor::intern(Track& t, const Describer& d, const ObservedDescription& o) {
  auto matches = [&](const TextEntry& e) {
    return e.refs > 0 && e.has_cues == o.cues.has_value() && (!e.has_cues || same_flags(e.given, *o.cues)) &&
           std::string_view(e.text) == o.text;
  };
  TextId id = kNoText;
  if (d.current != kNoText && d.current < t.entries.size() && matches(t.entries[d.current])) {
    id = d.current;
  } else {
    for (size_t k = 1; k < t.entries.size() && id == kNoText; ++k) {
      if (matches(t.entries[k])) id = static_cast<TextId>(k);
    }
  }
  if (id == kNoText) {
    // A text new to this track: the one place a steady stream allocates (the cue detector and
    // the term counter), and the track's cached embedding is no longer valid.
    if (t.entries.empty()) {
      t.entries.emplace_back();
      t.cues.emplace_back();
      t.counts.emplace_back();
    }
    if (!t.free_entries.empty()) {
      id = t.free_entries.back();
      t.free_entries.pop_back();
    } else {
      id = static_cast<TextId>(t.entries.size());
      t.entries.emplace_back();
      t.cues.emplace_back();
      t.counts.emplace_back();
    }
    TextEntry& e = t.entries[id];
    e.text.assign(o.text.data(), o.text.size());
    e.has_cues = o.cues.has_value();
    e.given = o.cues.value_or(CueFlags{});
    t.cues[id] = e.has_cues ? e.given : detect_cues(e.text);
    t.counts[id].clear();
    fx_->text_embedding().add_counts(e.text, t.counts[id]);
    t.text_cache.invalidate();
  }
  ++t.entries[id].refs;  // held by the describer until set_cell() hands it to a cell
  return id;
}

void StreamingExtractor::set_cell(Track& t, Describer& d, int pos, TextId id) {
  const TextId old = d.cells[static_cast<size_t>(pos)];
  d.cells[static_cast<size_t>(pos)] = id;
  if (old != kNoText && --t.entries[old].refs == 0) t.free_entries.push_back(old);
}

void StreamingExtractor::forget_stale_describers(Track& t, int64_t fi) {
  // Describers not heard from within the window are forgotten; their cells hold nothing any
  // window of this frame or later reads.
  for (Describer& d : t.describers) {
    if (!d.used || d.last_frame > fi - kObservedFrames) continue;
    for (int k = 0; k < kObservedFrames; ++k) set_cell(t, d, k, kNoText);
    d = Describer{};
  }
}

void StreamingExtractor::describe(Track& t, const ObservedDescription& o) {
  Describer* d = nullptr;
  for (Describer& c : t.describers) {
    if (c.used && c.id == o.describer_id) d = &c;
  }
  if (d == nullptr) {
    for (Describer& c : t.describers) {
      if (!c.used) {
        d = &c;
        break;
      }
    }
    // validate() counted the slots, so one is free.
    d->used = true;
    d->id = o.describer_id;
    d->current = kNoText;
    for (int k = 0; k < kObservedFrames; ++k) set_cell(t, *d, k, kNoText);
  }
  d->pending = intern(t, *d, o);
}

void StreamingExtractor::record_descriptions(Track& t, int64_t fi) {
  const int pos = static_cast<int>(fi % kObservedFrames);
  for (Describer& d : t.describers) {
    if (!d.used) continue;
    set_cell(t, d, pos, d.pending);
    if (d.pending != kNoText) {
      d.current = d.pending;
      d.last_frame = fi;
    }
    d.pending = kNoText;
  }
}

void StreamingExtractor::emit(Track& t, const VehicleFrame& vf, StreamingBatch& out) {
  Scratch& s = *scratch_;
  const int64_t fi = vf.frame_index;
  WindowInputs in;
  for (int k = 0; k < kObservedFrames; ++k) {
    const size_t pos = static_cast<size_t>((fi - (kObservedFrames - 1) + k) % kObservedFrames);
    s.boxes[static_cast<size_t>(k)] = t.boxes[pos];
    const VehicleFrame& v = frames_[pos];
    WindowFrame& w = in.frames[static_cast<size_t>(k)];
    w.speed_kmh = v.speed_kmh;
    w.driving = v.driving.data();
    w.n_driving = v.n_driving;
    w.objects = v.objects.data();
    w.n_objects = v.n_objects;
    // The target is in every frame of its segment, once (ids are unique in a frame).
    w.n_other_pedestrians = v.counts.pedestrians - 1;
    w.n_other_vehicles = v.counts.vehicles;
  }
  in.boxes = s.boxes.data();
  in.target_track_id = t.id;
  in.track_age_frames = static_cast<int>(std::min<int64_t>(fi - t.run_first, kRunLenCap));
  in.later_segment = t.earlier_segment;
  int n_rows = 0;
  for (const Describer& d : t.describers) {
    if (!d.used) continue;
    auto& row = s.rows[static_cast<size_t>(n_rows)];
    for (int k = 0; k < kObservedFrames; ++k)
      row[static_cast<size_t>(k)] = d.cells[static_cast<size_t>((fi - (kObservedFrames - 1) + k) % kObservedFrames)];
    s.row_ptrs[static_cast<size_t>(n_rows++)] = row.data();
  }
  in.description_rows = s.row_ptrs.data();
  in.n_description_rows = n_rows;
  in.cues = t.cues.data();
  in.counts = t.counts.data();

  const int i = out.n_++;
  StreamingWindow& w = out.windows_[static_cast<size_t>(i)];
  w.track_id = t.id;
  w.frame_index = fi;
  w.stamp_ns = vf.stamp_ns;
  w.segment_first_frame = t.run_first;
  w.later_segment = t.earlier_segment;
  fx_->extract(in, ws_, &t.text_cache, out.att_.data() + static_cast<size_t>(i) * out.dim_att_,
               out.pos_.data() + static_cast<size_t>(i) * out.dim_pos_,
               out.sit_.data() + static_cast<size_t>(i) * out.dim_sit_);
}

Status StreamingExtractor::push(const ObservationFrame& f, StreamingBatch& out) {
  out.n_ = 0;
  const FeatureSchema& schema = fx_->schema();
  if (out.dim_att_ != static_cast<size_t>(schema.dim(Stream::attention)) ||
      out.dim_pos_ != static_cast<size_t>(schema.dim(Stream::positional)) ||
      out.dim_sit_ != static_cast<size_t>(schema.dim(Stream::situational)))
    return invalid_argument("streaming extractor: the output batch was made for another feature schema");
  if (Status s = validate(f); !s.ok()) return s;

  const int64_t fi = f.frame_index;
  for (size_t i = index_.size(); i-- > 0;) {  // evict() erases index_[i] only
    const int slot = index_[i].second;
    if (evictable(tracks_[static_cast<size_t>(slot)], fi)) evict(slot);
  }
  if (last_frame_ >= 0 && fi - last_frame_ >= 2 && fi - last_frame_ <= kMaxResampledStepFrames) resample(f);
  VehicleFrame& vf = frames_[static_cast<size_t>(fi % kObservedFrames)];
  vf.frame_index = fi;
  vf.stamp_ns = f.stamp_ns;
  vf.speed_kmh = f.ego_speed_kmh;
  vf.n_driving = f.n_decisions;
  for (int i = 0; i < f.n_decisions; ++i)
    vf.driving[static_cast<size_t>(i)] = DrivingVote{f.decisions[i].speed, f.decisions[i].direction, kNoText};
  vf.n_objects = f.n_road_users;
  std::copy(f.road_users, f.road_users + f.n_road_users, vf.objects.begin());
  vf.counts = count_road_users(f.road_users, f.n_road_users, kNoTarget);
  last_frame_ = fi;
  last_stamp_ns_ = f.stamp_ns;

  for (int i = 0; i < f.n_road_users; ++i) {
    const RoadUser& u = f.road_users[i];
    int slot = find_track(u.track_id);
    if (slot < 0) {
      slot = free_slots_.back();  // validate() checked the capacity
      free_slots_.pop_back();
      Track& t = tracks_[static_cast<size_t>(slot)];
      t.live = true;
      t.id = u.track_id;
      t.type = u.type;
      t.last_seen = -1;
      index_.insert(std::lower_bound(index_.begin(), index_.end(), std::make_pair(u.track_id, slot)),
                    std::make_pair(u.track_id, slot));
    }
    Track& t = tracks_[static_cast<size_t>(slot)];
    observe(t, u, fi);
    if (t.type == ObjectType::pedestrian) forget_stale_describers(t, fi);
  }
  for (int i = 0; i < f.n_descriptions; ++i) {
    const ObservedDescription& o = f.descriptions[i];
    if (!is_empty(o)) describe(tracks_[static_cast<size_t>(find_track(o.track_id))], o);
  }
  for (int i = 0; i < f.n_road_users; ++i) {
    const RoadUser& u = f.road_users[i];
    if (u.type != ObjectType::pedestrian) continue;
    Track& t = tracks_[static_cast<size_t>(find_track(u.track_id))];
    record_descriptions(t, fi);
    if (t.run_len >= kObservedFrames) emit(t, vf, out);
  }
  return Status{};
}

}  // namespace curbside::data
