#include "curbside/synth/scene_model.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "curbside/synth/description_text.hpp"

namespace curbside::data::synth {
namespace {

using CueRow = std::array<std::array<double, 3>, 2>;  // [z][absent, stated, negated]

CueRow cue_row(double a0, double s0, double n0, double a1, double s1, double n1) {
  return CueRow{{{a0, s0, n0}, {a1, s1, n1}}};
}

double round2(double x) { return std::round(x * 100.0) / 100.0; }

}  // namespace

FamilyParams FamilyParams::normal() {
  FamilyParams p;
  auto& c = p.cue;
  //                                           z = 0 (absent, stated, negated)  z = 1
  c[static_cast<int>(Cue::gaze)] = cue_row(0.55, 0.28, 0.17, 0.53, 0.32, 0.15);
  c[static_cast<int>(Cue::head_turn)] = cue_row(0.84, 0.16, 0.0, 0.81, 0.19, 0.0);
  c[static_cast<int>(Cue::hesitation)] = cue_row(0.76, 0.21, 0.03, 0.82, 0.14, 0.04);
  c[static_cast<int>(Cue::step_back)] = cue_row(0.91, 0.09, 0.0, 0.95, 0.05, 0.0);
  c[static_cast<int>(Cue::commitment)] = cue_row(0.78, 0.13, 0.09, 0.71, 0.23, 0.06);
  c[static_cast<int>(Cue::distraction)] = cue_row(0.90, 0.10, 0.0, 0.93, 0.07, 0.0);
  c[static_cast<int>(Cue::gesture)] = cue_row(0.97, 0.03, 0.0, 0.955, 0.045, 0.0);
  c[static_cast<int>(Cue::ego_slowing)] = cue_row(0.78, 0.14, 0.08, 0.75, 0.19, 0.06);
  c[static_cast<int>(Cue::crosswalk)] = cue_row(0.79, 0.21, 0.0, 0.75, 0.25, 0.0);
  c[static_cast<int>(Cue::letting_pass)] = cue_row(0.88, 0.12, 0.0, 0.94, 0.06, 0.0);
  c[static_cast<int>(Cue::position)] = cue_row(0.45, 0.55, 0.0, 0.45, 0.55, 0.0);
  c[static_cast<int>(Cue::road_factor)] = cue_row(0.6, 0.4, 0.0, 0.6, 0.4, 0.0);
  // Votes (cross, not_sure, not_cross) per clarity (clear, mixed, ambiguous) and z, fitted to the
  // soft labels of the real val GT (docs/data.md, "Votes").
  p.vote[0] = {{{0.05, 0.03, 0.92}, {0.96, 0.01, 0.03}}};
  p.vote[1] = {{{0.25, 0.22, 0.53}, {0.70, 0.15, 0.15}}};
  p.vote[2] = {{{0.40, 0.30, 0.30}, {0.48, 0.38, 0.14}}};
  return p;
}

FamilyParams FamilyParams::shifted_family() {
  FamilyParams p = normal();
  p.shifted = true;
  // Much denser scenes, erratic lateral motion, wording never seen in the normal family.
  p.n_vehicles_min = 9;
  p.n_vehicles_max = 16;
  p.n_pedestrians_min = 7;
  p.n_pedestrians_max = 14;
  p.frame_sd = {0.12, 0.12, 0.12};
  p.anchor_sd = 0.6;
  p.unseen_wording = true;
  return p;
}

double FamilyParams::stationary_intent(int n_vehicles, int n_pedestrians) const {
  const double logit = prior_b0 + prior_b_vehicles * (n_vehicles - 2) + prior_b_peds * (n_pedestrians - 2);
  return 1.0 / (1.0 + std::exp(-logit));
}

int SyntheticVideo::active_track(int global_phase) const {
  for (size_t i = 0; i < tracks.size(); ++i) {
    if (!tracks[i].ego_reacts) continue;
    const int g0 = tracks[i].start_frame / kPhaseFrames;
    if (global_phase >= g0 && global_phase <= g0 + tracks[i].n_phases) return static_cast<int>(i);
  }
  return -1;
}

double TargetTrack::soft_label_at(int frame) const {
  const int j = phase_of(frame);
  return j < first_annotated ? 0.5 : soft_label(votes[static_cast<size_t>(j)]);
}

double soft_label(const std::vector<uint8_t>& votes) {
  double s = 0;
  for (uint8_t v : votes) s += (v == kCross) ? 1.0 : (v == kNotSure ? 0.5 : 0.0);
  return votes.empty() ? 0.5 : s / static_cast<double>(votes.size());
}

namespace {

// One target track of J phases from key moment start_phase: latent intent chain, anchors, votes,
// descriptions, gaps and boxes (docs/data.md, "Generative model").
TargetTrack sample_track(const FamilyParams& p, Rng& rng, int track_id, int start_phase, int J, double pi, int n_annot,
                         bool ego_reacts) {
  TargetTrack t;
  t.track_id = track_id;
  t.start_frame = start_phase * kPhaseFrames;
  t.n_phases = J;
  t.ego_reacts = ego_reacts;
  t.clarity = rng.categorical(p.clarity_prior);
  t.first_annotated = rng.categorical(p.first_annotated_prior);
  t.side = rng.bernoulli(0.5) ? 1 : -1;
  t.h0 = ego_reacts ? rng.uniform(p.near_h0_min, p.near_h0_max) : rng.uniform(p.far_h0_min, p.far_h0_max);
  t.growth = rng.uniform(0.0, p.max_growth_per_frame);
  t.z.resize(static_cast<size_t>(J + 1));
  t.z[0] = rng.bernoulli(pi) ? 1 : 0;
  for (int j = 1; j <= J; ++j) {
    const uint8_t prev = t.z[static_cast<size_t>(j - 1)];
    const double p_switch = prev ? p.switch_rate * (1 - pi) : p.switch_rate * pi;
    t.z[static_cast<size_t>(j)] = rng.bernoulli(p_switch) ? static_cast<uint8_t>(1 - prev) : prev;
  }
  for (int j = 0; j <= J; ++j) t.anchor.push_back(rng.normal(p.anchor_mean[t.z[static_cast<size_t>(j)]], p.anchor_sd));
  for (int j = 0; j <= J; ++j) {
    const int z = t.z[static_cast<size_t>(j)];
    std::vector<uint8_t> votes(static_cast<size_t>(n_annot));
    for (int a = 0; a < n_annot; ++a) {
      // Votes persist while the intent does not change; a switch makes everyone look again.
      if (j > 0 && t.z[static_cast<size_t>(j - 1)] == z) {
        votes[static_cast<size_t>(a)] = t.votes.back()[static_cast<size_t>(a)];
      } else {
        votes[static_cast<size_t>(a)] =
            static_cast<uint8_t>(rng.categorical(p.vote[static_cast<size_t>(t.clarity)][static_cast<size_t>(z)]));
      }
    }
    t.votes.push_back(votes);
    std::vector<Description> descs(static_cast<size_t>(n_annot));
    for (auto& d : descs) {
      for (int c = 0; c < kNumCues; ++c)
        d.cues[static_cast<size_t>(c)] =
            static_cast<uint8_t>(rng.categorical(p.cue[static_cast<size_t>(c)][static_cast<size_t>(z)]));
      d.text = render_description(d.cues, p.unseen_wording, rng);
    }
    t.desc.push_back(std::move(descs));
  }
  // Missing boxes: up to two gaps, strictly inside a phase (never on a key moment) and never
  // in phases 0-1, so the first segment always starts at the track's first frame.
  std::set<int> missing;
  const int n_gaps = rng.categorical(p.n_gaps_prior);
  for (int g = 0; g < n_gaps; ++g) {
    const int ph = rng.uniform_int(2, J - 1);
    const int len = rng.uniform_int(1, 8);
    const int off = rng.uniform_int(2, kPhaseFrames - 1 - len);
    for (int k = 0; k < len; ++k) missing.insert(t.start_frame + ph * kPhaseFrames + off + k);
  }
  for (int f = t.start_frame; f <= t.end_frame(); ++f) {
    const double jitter =
        rng.normal(0.0, p.frame_sd[static_cast<size_t>(t.clarity)]);  // drawn for every frame, observed or not
    if (missing.count(f)) continue;
    const int j = t.phase_of(f);
    const int tau = f - t.start_frame - j * kPhaseFrames;
    const double a0 = t.anchor[static_cast<size_t>(j)];
    const double a1 = j < J ? t.anchor[static_cast<size_t>(j + 1)] : a0;
    const double rho = a0 + (a1 - a0) * tau / kPhaseFrames + jitter;
    const double h = t.h0 * (1.0 + t.growth * (f - t.start_frame));
    const double cx = kMidline + t.side * h * rho;
    const double w = 0.41 * h;
    const double yb = 355.0 + 1.25 * h;
    t.frames.push_back(f);
    t.boxes.push_back({round2(cx - w / 2), round2(yb - h), round2(cx + w / 2), round2(yb)});
  }
  return t;
}

}  // namespace

SyntheticVideo sample_video(const FamilyParams& p, const VideoPlan& plan, uint64_t seed) {
  Rng rng(seed);
  SyntheticVideo v;
  v.name = plan.name;
  v.shifted = p.shifted;
  v.annotation_task = rng.uniform_int(1, 12);
  const int n_annot = rng.uniform_int(p.n_annotators_min, p.n_annotators_max);
  std::set<int> uids;
  while (static_cast<int>(uids.size()) < n_annot + p.n_drivers) uids.insert(rng.uniform_int(1000, 9999));
  std::vector<int> uid_list(uids.begin(), uids.end());
  // Shuffle (Fisher–Yates with our Rng) so drivers and pedestrians get mixed ids.
  for (int i = static_cast<int>(uid_list.size()) - 1; i > 0; --i)
    std::swap(uid_list[static_cast<size_t>(i)], uid_list[static_cast<size_t>(rng.uniform_int(0, i))]);
  const std::string prefix = "nlp_vid_" + std::to_string(v.annotation_task) + "_uid_";
  for (int i = 0; i < n_annot; ++i) v.annotators.push_back(prefix + std::to_string(uid_list[static_cast<size_t>(i)]));
  for (int i = 0; i < p.n_drivers; ++i)
    v.drivers.push_back(prefix + std::to_string(uid_list[static_cast<size_t>(n_annot + i)]));
  std::sort(v.annotators.begin(), v.annotators.end());
  std::sort(v.drivers.begin(), v.drivers.end());

  v.n_other_vehicles = rng.uniform_int(p.n_vehicles_min, p.n_vehicles_max);
  v.n_other_pedestrians = rng.uniform_int(p.n_pedestrians_min, p.n_pedestrians_max);
  const double pi = p.stationary_intent(v.n_other_vehicles, v.n_other_pedestrians);

  // Ego-relevant target tracks, one after the other on the key-moment grid, each followed by its
  // bystanders. A bystander stands in for one of the other-pedestrian slots during its span, so
  // every frame still shows n_other_pedestrians pedestrians besides any one target.
  const int max_phase = (kMaxVideoFrames - 1) / kPhaseFrames;  // 15: frame 450
  int cursor = rng.uniform_int(0, 1);
  int next_id = rng.uniform_int(0, 20);
  while (max_phase - cursor >= 4) {
    const int J = rng.uniform_int(4, max_phase - cursor);
    v.tracks.push_back(sample_track(p, rng, next_id++, cursor, J, pi, n_annot, true));
    const int n_bystanders = std::min(rng.categorical(p.bystanders_prior), v.n_other_pedestrians);
    for (int b = 0; b < n_bystanders; ++b) {
      const int start = rng.uniform_int(cursor, cursor + J - 4);
      const int rest = cursor + J - start;  // phases left in the ego-relevant track's span
      const int Jb = rng.uniform_int(std::max(4, (rest + 1) / 2), rest);
      TargetTrack t = sample_track(p, rng, next_id++, start, Jb, pi, n_annot, false);
      t.slot = b;
      v.tracks.push_back(std::move(t));
    }
    cursor += J + 1;
  }
  int last_end = 60;
  for (const auto& t : v.tracks) last_end = std::max(last_end, t.end_frame());
  v.n_frames = std::min(kMaxVideoFrames, last_end + 1 + rng.uniform_int(0, 20));

  // Ego speed: anchors at every key moment, linear in between, per-frame noise.
  const int n_global = (v.n_frames - 1) / kPhaseFrames + 2;
  std::vector<int> state(static_cast<size_t>(n_global), 2);
  for (int g = 0; g < n_global; ++g) {
    const int ti = v.active_track(g);
    if (ti >= 0)
      state[static_cast<size_t>(g)] =
          v.tracks[static_cast<size_t>(ti)]
              .z[static_cast<size_t>(g - v.tracks[static_cast<size_t>(ti)].start_frame / kPhaseFrames)];
  }
  v.speed_missing = rng.bernoulli(p.p_speed_missing);
  const double base = rng.normal(p.speed_base_mean, p.speed_base_sd);
  std::vector<double> anchor(static_cast<size_t>(n_global));
  for (int g = 0; g < n_global; ++g)
    anchor[static_cast<size_t>(g)] =
        base + p.speed_offset[static_cast<size_t>(state[static_cast<size_t>(g)])] + rng.normal(0.0, p.speed_anchor_sd);
  for (int f = 0; f < v.n_frames; ++f) {
    const int g = f / kPhaseFrames;
    const int tau = f % kPhaseFrames;
    const double s = anchor[static_cast<size_t>(g)] +
                     (anchor[static_cast<size_t>(g + 1)] - anchor[static_cast<size_t>(g)]) * tau / kPhaseFrames +
                     rng.normal(0.0, p.speed_frame_sd);
    v.speed_kmh.push_back(round2(s));
  }
  // Driving decisions per driver and key-moment phase.
  v.decision_speed.assign(v.drivers.size(), {});
  v.decision_direction.assign(v.drivers.size(), {});
  v.decision_explanation.assign(v.drivers.size(), {});
  for (size_t d = 0; d < v.drivers.size(); ++d) {
    for (int g = 0; g < n_global; ++g) {
      const int sp = rng.categorical(p.decision[static_cast<size_t>(state[static_cast<size_t>(g)])]);
      const int dir = rng.categorical(std::array<double, 3>{0.9, 0.03, 0.07});
      v.decision_speed[d].push_back(static_cast<uint8_t>(sp));
      v.decision_direction[d].push_back(static_cast<uint8_t>(dir));
      v.decision_explanation[d].push_back(render_explanation(sp, dir, rng));
    }
  }
  // Other road users: a fixed number of "slots" per video, each filled for the whole video by a
  // succession of short tracks (a car leaves, another enters), so every frame shows exactly
  // n_other_vehicles vehicles and n_other_pedestrians pedestrians besides the target (a
  // bystander counts as the slot it stands in for; only box gaps make a frame show fewer).
  static const std::vector<std::string> kVehicleTypes{"car", "car",        "car",        "car",
                                                      "bus", "semi-truck", "motorcycle", "bicycle"};
  for (int slot = 0; slot < v.n_other_vehicles + v.n_other_pedestrians; ++slot) {
    const bool is_ped = slot >= v.n_other_vehicles;
    // Spans during which a bystander stands in for this slot (in time order).
    std::vector<std::pair<int, int>> taken;
    for (const auto& t : v.tracks) {
      if (is_ped && t.slot == slot - v.n_other_vehicles) taken.emplace_back(t.start_frame, t.end_frame());
    }
    int f = 0;
    size_t next_taken = 0;
    while (f < v.n_frames) {
      if (next_taken < taken.size() && f >= taken[next_taken].first) {
        f = taken[next_taken++].second + 1;
        continue;
      }
      const int free_until = next_taken < taken.size() ? taken[next_taken].first : v.n_frames;
      OtherRoadUser o;
      o.type = is_ped ? "pedestrian" : rng.pick(kVehicleTypes);
      o.track_id = next_id++;
      o.first_frame = f;
      const int len = std::min(free_until - f, rng.uniform_int(30, 90));
      const double h0 = is_ped ? rng.uniform(35, 120) : rng.uniform(30, 220);
      const double aspect =
          is_ped ? 0.4 : (o.type == "bus" || o.type == "semi-truck" ? 1.8 : (o.type == "car" ? 1.4 : 0.7));
      const double x0 = rng.uniform(80, 1200), vx = rng.normal(0, 0.6), dh = rng.normal(0, 0.08);
      for (int k = 0; k < len; ++k) {
        const double h = std::max(12.0, h0 + dh * k);
        const double cx = x0 + vx * k, w = aspect * h, yb = 350.0 + 1.2 * h;
        o.boxes.push_back({round2(cx - w / 2), round2(yb - h), round2(cx + w / 2), round2(yb)});
      }
      f += len;
      v.others.push_back(std::move(o));
    }
  }
  return v;
}

}  // namespace curbside::data::synth
