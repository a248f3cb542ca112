// The exact Bayes posterior of a synthetic sample window (docs/data.md "Posterior"): given what a
// model can observe in the 15 observed frames, P(PSI label at the 16th frame = 1) and the latent
// intent posterior P(z = 1 at the 16th frame). Sums over the <= 3 latent phases the window can
// depend on and the track's clarity; Gaussian parts (box path, ego speed) are integrated in
// closed form.
//   WindowTruth t = window_truth(params, video, video.tracks[0], /*f0=*/30);
// Thread safety: pure function of its arguments.
#pragma once

#include <array>
#include <vector>

#include "curbside/synth/scene_model.hpp"

namespace curbside::data::synth {

// Which observations the posterior conditions on (all by default; subsets are diagnostics:
// the Bayes AUC with one evidence source removed, docs/data.md).
struct EvidenceMask {
  bool scene_prior = true;  // counts of other road users -> stationary prior
  bool kinematics = true;   // pedestrian box path
  bool speed = true;        // ego speed(km/hr)
  bool decisions = true;    // driving decisions of the driver annotators
  bool text = true;         // description cues of the pedestrian annotators
};

struct WindowTruth {
  double p_label = 0;                             // P(label = 1 | window), the quantity the model is scored against
  double p_latent = 0;                            // P(z = 1 at the label frame | window), the latent intent posterior
  std::array<double, kNumClarities> p_clarity{};  // P(track clarity = clear, mixed, ambiguous | window)
  // Sampled values (for tests and statistics; not observable).
  int label = 0;
  double soft_label = 0;
  int z = 0;
  int clarity = 0;
};

// The window's observed frames are f0 .. f0+14 and the label frame is f0+15; all 16 must be
// observed frames of `track`.
WindowTruth window_truth(const FamilyParams& params, const SyntheticVideo& video, const TargetTrack& track, int f0,
                         const EvidenceMask& mask = {});

// P(label = 1 | z, n annotators), marginal over the track's clarity.
double p_label_given_intent(const FamilyParams& params, int z, int n_annotators);
// P(label = 1 | clarity, z, n annotators): the track's clarity is seen through its box jitter.
double p_label_given_intent_and_clarity(const FamilyParams& params, int clarity, int z, int n_annotators);

}  // namespace curbside::data::synth
