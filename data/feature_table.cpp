#include "curbside/data/feature_table.hpp"

#include <cstdio>

namespace curbside::data {

Result<FeatureSchema> build_feature_schema(int text_dims) {
  if (text_dims < 1)
    return invalid_argument("feature schema: text_dims must be >= 1, got " + std::to_string(text_dims));
  const Stream A = Stream::attention, P = Stream::positional, S = Stream::situational;
  // Each annotator's description changes at most at a key frame, so a window shows one or two
  // per annotator. Counting them per annotator (two annotators writing the same text count
  // twice) keeps the weight of the evidence: the more annotators say it, the surer it is.
  const std::string count =
      "number of annotator descriptions visible in the 15 observed frames (each annotator's distinct ones) that ";
  std::vector<FeatureSpec> f{
      // Attention: psychological cues of the descriptions (data/description_cues.hpp), negation-aware.
      {"looking_at_vehicle", A, "count",
       count + "say the pedestrian looks at / sees / noticed the vehicle (not negated)"},
      {"not_noticed_vehicle", A, "count", count + "negate the gaze cue (\"hasn't noticed the car\")"},
      {"head_turn", A, "count", count + "mention a head turn or looking left and right (not negated)"},
      {"hesitation", A, "count", count + "mention waiting, hesitating, standing still or stopping (not negated)"},
      {"not_hesitating", A, "count", count + "negate the hesitation cue (\"doesn't hesitate\", \"is not waiting\")"},
      {"stepping_back", A, "count", count + "mention stepping or backing up / returning to the curb (not negated)"},
      {"commitment", A, "count",
       count + "mention stepping off the curb, walking toward the road or starting to cross (not negated)"},
      {"not_committing", A, "count", count + "negate the commitment cue (\"isn't stepping off the curb\")"},
      {"distraction", A, "count", count + "mention a phone, talking or looking elsewhere (not negated)"},
      {"gesture", A, "count", count + "mention a raised hand or a wave (not negated)"},
      {"letting_pass", A, "count", count + "mention letting the vehicle pass, holding back or yielding (not negated)"},
      {"ego_slowing", A, "count",
       count + "say the ego vehicle slows, stops or reduces its speed (a clause about my car / the driver)"},
      {"ego_not_slowing", A, "count", count + "say the ego vehicle keeps its speed or is not slowing"},
      {"crosswalk", A, "count", count + "mention a crosswalk or zebra crossing (not negated)"},
      {"n_descriptions", A, "count",
       "number of annotator descriptions visible in the 15 observed frames (each annotator's distinct non-empty ones)"},
      {"n_annotators", A, "count",
       "number of annotators with a description visible in the 15 observed frames (n_descriptions / n_annotators > 1: "
       "a key frame inside the window)"},
      {"no_description", A, "1", "1 if no description is visible in the window (all attention cues are then 0)"},
      // Positional: the target's box over observed frames t = 0..14 (slopes are least squares over t).
      {"midline_offset_px", P, "px",
       "box centre x at t = 14 minus the image midline 640 (negative: left of the ego path)"},
      {"midline_distance_h", P, "body heights", "|centre x - 640| / box height at t = 14"},
      {"bottom_y_px", P, "px", "box bottom edge y at t = 14"},
      {"height_px", P, "px", "box height at t = 14 (distance proxy)"},
      {"lateral_velocity_px", P, "px/frame", "least-squares slope of the box centre x over t = 0..14"},
      {"vertical_velocity_px", P, "px/frame", "least-squares slope of the box bottom edge over t = 0..14"},
      {"toward_path_velocity_px", P, "px/frame",
       "lateral velocity toward the midline: -sign(centre x - 640) * lateral_velocity_px"},
      {"toward_path_velocity_h", P, "body heights/frame", "toward_path_velocity_px / mean box height over the window"},
      {"time_to_midline_s", P, "s",
       "|centre x - 640| / toward_path_velocity_px / 30 fps when approaching, bounded at 10 s; 10 when not "
       "approaching"},
      {"height_growth", P, "1/frame", "least-squares slope of the box height / mean height (looming)"},
      {"track_age_s", P, "s",
       "time from the segment's first frame to t = 14 (how long the target has been tracked), bounded at 10 s"},
      {"later_segment", P, "1", "1 if the segment follows a gap in the track (name track_N-k with k >= 1)"},
      {"lateral_jitter_h", P, "body heights",
       "rms second difference of (centre x - 640) / box height over t = 0..14, / sqrt(6): the per-frame jitter about a "
       "smooth path"},
      // Situational: ego vehicle, other road users, text embedding.
      {"ego_speed_kmh", S, "km/h", "speed(km/hr) at the last observed frame that has one; 0 when missing"},
      {"ego_accel_kmh_s", S, "km/h/s",
       "least-squares slope of speed(km/hr) over the observed frames that have one, times 30 fps; 0 with < 2 values"},
      {"speed_missing", S, "1", "1 if fewer than 2 observed frames have speed(km/hr)"},
      {"decision_decrease", S, "1",
       "fraction of driving-decision votes (frames x driving annotators) that are decreaseSpeed"},
      {"decision_increase", S, "1", "fraction of driving-decision votes that are increaseSpeed"},
      {"decision_turn", S, "1", "fraction of driving-decision votes whose direction is turnLeft or turnRight"},
      {"decision_missing", S, "1", "1 if no observed frame has a driving decision"},
      {"n_pedestrians", S, "count", "mean number of other pedestrians per observed frame"},
      {"n_vehicles", S, "count",
       "mean number of vehicles (car, bus, semi-truck, motorcycle, bicycle) per observed frame"},
      {"nearest_vehicle_height_px", S, "px", "largest vehicle box height at t = 14 (nearest-vehicle size); 0 if none"},
      {"no_vehicle", S, "1", "1 if no vehicle is visible at t = 14"},
      {"local_density", S, "count",
       "other road users at t = 14 whose centre is within 2 target heights horizontally and 1 vertically of the "
       "target's centre"},
      {"text_missing", S, "1", "1 if no description is visible in the window (the text embedding is then 0)"},
  };
  for (int k = 0; k < text_dims; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "%s%02d", kTextFeaturePrefix, k);
    f.push_back(
        {name, S, "1",
         "LSA component " + std::to_string(k) +
             " of the l2-normalised TF-IDF (word 1-2-grams, training split) of the window's distinct descriptions"});
  }
  auto pair = [](Stream us, int u, Stream vs, int v) { return FeaturePair{us, u, vs, v}; };
  std::vector<FeaturePair> pairs{
      pair(A, kAttLooking, P, kPosMidlineDistanceH),        // looking x distance to the ego path
      pair(A, kAttLooking, P, kPosHeight),                  // looking x distance proxy (height)
      pair(A, kAttHesitation, S, kSitEgoAccel),             // hesitation x ego decelerating
      pair(A, kAttCommitment, P, kPosTowardPathVelocityH),  // commitment x approach
      pair(A, kAttSteppingBack, P, kPosTowardPathVelocityH),
      pair(A, kAttNotNoticed, S, kSitEgoSpeed),  // unaware x fast ego
      pair(A, kAttCommitment, S, kSitDecisionDecrease),
      pair(A, kAttLettingPass, S, kSitEgoSpeed),
      pair(P, kPosTowardPathVelocityH, S, kSitDecisionDecrease),
      pair(P, kPosMidlineDistanceH, S, kSitEgoAccel),
      pair(A, kAttHesitation, S, kSitNumVehicles),
      pair(P, kPosTimeToMidline, S, kSitEgoSpeed),
      // Dithering x intent evidence: how far the label follows the evidence depends on how
      // ambiguous the pedestrian looks (docs/data.md, "Generative model").
      pair(P, kPosLateralJitterH, S, kSitDecisionDecrease),
      pair(P, kPosLateralJitterH, A, kAttCommitment),
      pair(P, kPosLateralJitterH, A, kAttHesitation),
  };
  return FeatureSchema::create(kFeatureSchemaVersion, std::move(f), std::move(pairs));
}

}  // namespace curbside::data
