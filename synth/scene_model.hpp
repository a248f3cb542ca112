// The generative model of the synthetic PSI-format scenes (docs/data.md "Generative model"):
// parameters per scene family, the sampled video (latent intent per key-frame phase, boxes,
// ego speed, driving decisions, annotator votes and description cues) and its sampler.
//   FamilyParams p = FamilyParams::normal();
//   SyntheticVideo v = sample_video(p, VideoPlan{"video_0001", 0, false}, rng);
// Thread safety: plain values; sample_video is reentrant (one Rng per call).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "curbside/synth/rng.hpp"

namespace curbside::data::synth {

inline constexpr int kPhaseFrames = 30;      // key moments every 30 frames (1 s at 30 fps)
inline constexpr int kMaxVideoFrames = 451;  // frame ids 0..450, as in the real val GT
inline constexpr double kImageWidth = 1280.0;
inline constexpr double kMidline = 640.0;

// Description cues. Each description carries one value per cue: 0 absent, 1 stated, 2 negated.
enum class Cue : int {
  gaze = 0,      // looking at / noticed the car (negated: has not noticed the car)
  head_turn,     // turns the head toward the road / looks left and right
  hesitation,    // waiting, hesitating, standing still (negated: does not hesitate)
  step_back,     // steps back, backs up, returns to the curb
  commitment,    // stepping off the curb, walking toward the road (negated: is not stepping off)
  distraction,   // on the phone, looking elsewhere
  gesture,       // raised hand, thank-you wave
  ego_slowing,   // my car slows down (negated: my car keeps its speed)
  crosswalk,     // a crosswalk is mentioned
  letting_pass,  // letting the vehicle pass first
  position,      // near the road / on the sidewalk (uninformative)
  road_factor,   // turning lane, bike path, traffic signs (uninformative)
  count
};
inline constexpr int kNumCues = static_cast<int>(Cue::count);
using CueValues = std::array<uint8_t, kNumCues>;

// Track clarity (how far the annotators' votes follow the intent): clear, mixed, ambiguous.
inline constexpr int kNumClarities = 3;

// Annotator votes.
enum Vote : uint8_t { kCross = 0, kNotSure = 1, kNotCross = 2 };

struct FamilyParams {
  bool shifted = false;
  // Scene: other road users present for the whole video.
  int n_vehicles_min = 0, n_vehicles_max = 6;
  int n_pedestrians_min = 0, n_pedestrians_max = 4;
  // Stationary P(intent = 1) = sigmoid(prior_b0 + prior_b_vehicles (n_veh - 2) + prior_b_peds (n_ped - 2)).
  double prior_b0 = 1.3, prior_b_vehicles = -0.4, prior_b_peds = 0.3;
  // Two-state Markov chain over phases: P(switch 0->1) = rate*pi, P(1->0) = rate*(1-pi).
  double switch_rate = 0.1;
  // Lateral distance from the midline in body heights at each key moment: N(mean[z], sd).
  std::array<double, 2> anchor_mean{2.0, 1.55};
  double anchor_sd = 0.35;
  // Per-frame jitter (body heights) per clarity (clear, mixed, ambiguous): a pedestrian whose
  // intent annotators find ambiguous dithers more, so the box path tells how far the label
  // follows the intent (the one label-side factor only the positional stream sees).
  std::array<double, kNumClarities> frame_sd{0.012, 0.022, 0.04};
  // Ego speed (km/h): video base N(mean, sd); anchor at each key moment base + offset[z] + N(0, sd).
  double speed_base_mean = 32.0, speed_base_sd = 3.0;
  std::array<double, 3> speed_offset{0.0, -5.0, 0.0};  // z = 0, z = 1, no target pedestrian
  double speed_anchor_sd = 2.0, speed_frame_sd = 0.4;
  double p_speed_missing = 0.06;  // whole video without speed(km/hr)
  // Driving decision per driver annotator and phase: P(maintain, decrease, increase | z / none).
  std::array<std::array<double, 3>, 3> decision{{{0.52, 0.20, 0.28}, {0.28, 0.60, 0.12}, {0.55, 0.20, 0.25}}};
  int n_drivers = 3;
  // Description cues: P(value | z) for value absent / stated / negated.
  std::array<std::array<std::array<double, 3>, 2>, kNumCues> cue{};
  bool unseen_wording = false;
  // Votes: clarity per track (clear, mixed, ambiguous), vote probabilities (cross, not_sure,
  // not_cross) per clarity and z.
  std::array<double, kNumClarities> clarity_prior{0.45, 0.40, 0.15};
  std::array<std::array<std::array<double, 3>, 2>, kNumClarities> vote{};
  int n_annotators_min = 9, n_annotators_max = 16;
  // The first key moment anyone annotates (0, 1 or 2): before it every annotator counts as
  // not_sure (the extension's forward fill starts at not_sure), so those labels are 0.5 -> 1.
  std::array<double, 3> first_annotated_prior{0.25, 0.40, 0.35};
  // Kinematics of the box: height grows by up to this fraction per frame (ego approaching).
  double max_growth_per_frame = 0.001;
  // Box gaps per target track (0, 1 or 2; each splits a PSI segment in two).
  std::array<double, 3> n_gaps_prior{0.70, 0.20, 0.10};
  // Bystanders: far target pedestrians (annotated like any target) that the ego does not react
  // to. Per ego-relevant track, P(0, 1, 2, 3 bystanders) inside its span, at most one per other
  // pedestrian slot. Their boxes are always smaller than any ego-relevant target's
  // (far_h0_max * (1 + 450 * max_growth_per_frame) < near_h0_min, tested), so the role is observable.
  std::array<double, 4> bystanders_prior{0.55, 0.25, 0.12, 0.08};
  double near_h0_min = 50.0, near_h0_max = 140.0;
  double far_h0_min = 24.0, far_h0_max = 34.0;

  static FamilyParams normal();
  static FamilyParams shifted_family();
  double stationary_intent(int n_vehicles, int n_pedestrians) const;
};

struct Description {
  CueValues cues{};
  std::string text;
};

struct TargetTrack {
  int track_id = 0;
  int start_frame = 0;  // a key moment (multiple of kPhaseFrames)
  int n_phases = 0;     // J: the track spans start .. start + J*kPhaseFrames; phases 0..J
  int clarity = 0;
  int first_annotated = 0;  // first annotated phase; earlier key moments have no annotation
  int side = 1;             // +1 right of the midline, -1 left
  bool ego_reacts = true;   // false for a bystander: ego speed and decisions ignore its intent
  int slot = -1;            // a bystander's other-pedestrian slot (it stands in for that slot)
  double h0 = 100, growth = 0;
  std::vector<uint8_t> z;                      // latent intent per phase (J+1)
  std::vector<double> anchor;                  // lateral distance (body heights) per key moment
  std::vector<std::vector<uint8_t>> votes;     // [phase][annotator]
  std::vector<std::vector<Description>> desc;  // [phase][annotator]
  std::vector<int> frames;                     // observed frame ids (gaps removed)
  std::vector<std::array<double, 4>> boxes;    // per observed frame, rounded to 0.01 px
  int end_frame() const { return start_frame + n_phases * kPhaseFrames; }
  int phase_of(int frame) const { return (frame - start_frame) / kPhaseFrames; }
  // Soft label (mean vote) at a frame of the track.
  double soft_label_at(int frame) const;
};

struct OtherRoadUser {
  std::string type;  // car, bus, semi-truck, motorcycle, bicycle, pedestrian
  int track_id = 0;
  int first_frame = 0;
  std::vector<std::array<double, 4>> boxes;  // frames first_frame .. first_frame + size - 1
};

struct VideoPlan {
  std::string name;  // "video_0001"
  int index = 0;     // position in the preset's video list
  bool shifted = false;
};

struct SyntheticVideo {
  std::string name;
  bool shifted = false;
  int n_frames = 0;
  int annotation_task = 1;              // n in nlp_vid_<n>_uid_<m>
  std::vector<std::string> annotators;  // pedestrian-intent annotator ids (key order = sorted)
  std::vector<std::string> drivers;     // driving-decision annotator ids
  bool speed_missing = false;
  std::vector<double> speed_kmh;                         // per frame, rounded to 0.01
  std::vector<std::vector<uint8_t>> decision_speed;      // [driver][global phase] 0 maintain 1 decrease 2 increase
  std::vector<std::vector<uint8_t>> decision_direction;  // [driver][global phase] 0 straight 1 left 2 right
  std::vector<std::vector<std::string>> decision_explanation;  // [driver][global phase]
  std::vector<OtherRoadUser> others;
  int n_other_vehicles = 0, n_other_pedestrians = 0;
  // Ego-relevant tracks do not overlap in time; each is followed by its bystanders, which lie
  // inside its span.
  std::vector<TargetTrack> tracks;
  // Global phase g covers frames g*P .. g*P+P-1; the ego-relevant track active in it or -1.
  int active_track(int global_phase) const;
};

SyntheticVideo sample_video(const FamilyParams& params, const VideoPlan& plan, uint64_t seed);

// Binary label of the PSI mean rule for one annotator vote vector (FORMAT.md §6.1).
double soft_label(const std::vector<uint8_t>& votes);

}  // namespace curbside::data::synth
