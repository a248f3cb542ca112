// The feature schema table of curbside-features-3: every feature of the attention, positional
// and situational streams with its unit and definition, and the interaction pair list
// (MODEL.md §1). The extractor (feature_extractor.hpp) fills features in exactly this order.
//   Result<FeatureSchema> s = build_feature_schema(/*text_dims=*/32);
// Thread safety: pure function.
#pragma once

#include "curbside/base/status.hpp"
#include "curbside/model/feature_schema.hpp"

namespace curbside::data {

inline constexpr const char* kFeatureSchemaVersion = "curbside-features-3";
// Name prefix of the text embedding columns: text_lsa_00, text_lsa_01, ... (situational stream).
inline constexpr const char* kTextFeaturePrefix = "text_lsa_";

// Attention stream indices.
enum AttentionFeature : int {
  kAttLooking = 0,
  kAttNotNoticed,
  kAttHeadTurn,
  kAttHesitation,
  kAttNotHesitating,
  kAttSteppingBack,
  kAttCommitment,
  kAttNotCommitting,
  kAttDistraction,
  kAttGesture,
  kAttLettingPass,
  kAttEgoSlowing,
  kAttEgoNotSlowing,
  kAttCrosswalk,
  kAttNumDescriptions,
  kAttNumAnnotators,
  kAttNoDescription,
  kNumAttentionFeatures
};
// Positional stream indices.
enum PositionalFeature : int {
  kPosMidlineOffset = 0,
  kPosMidlineDistanceH,
  kPosBottomY,
  kPosHeight,
  kPosLateralVelocity,
  kPosVerticalVelocity,
  kPosTowardPathVelocity,
  kPosTowardPathVelocityH,
  kPosTimeToMidline,
  kPosHeightGrowth,
  kPosTrackAge,
  kPosLaterSegment,
  kPosLateralJitterH,
  kNumPositionalFeatures
};
// Situational stream indices; the text embedding follows at kSitTextFirst.
enum SituationalFeature : int {
  kSitEgoSpeed = 0,
  kSitEgoAccel,
  kSitSpeedMissing,
  kSitDecisionDecrease,
  kSitDecisionIncrease,
  kSitDecisionTurn,
  kSitDecisionMissing,
  kSitNumPedestrians,
  kSitNumVehicles,
  kSitNearestVehicleHeight,
  kSitNoVehicle,
  kSitLocalDensity,
  kSitTextMissing,
  kSitTextFirst
};

inline constexpr float kTimeToMidlineCapS = 10.0f;  // bound of time_to_midline_s
inline constexpr float kTrackAgeCapS = 10.0f;       // bound of track_age_s

[[nodiscard]] Result<FeatureSchema> build_feature_schema(int text_dims);

}  // namespace curbside::data
