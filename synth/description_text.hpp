// Templated annotator text for the synthetic scenes: a description is rendered from its cue
// values (scene_model.hpp Cue) with varied, z-independent wording in the style of FORMAT.md §13.
// Every (cue, value) has its own phrases, so the cue values can be read back from the text; that
// is what makes conditioning on the text equal to conditioning on the cue values.
//   std::string s = render_description(cues, /*unseen_wording=*/false, rng);
// Thread safety: pure functions of their arguments (the Rng is the caller's).
#pragma once

#include <string>
#include <vector>

#include "curbside/synth/rng.hpp"
#include "curbside/synth/scene_model.hpp"

namespace curbside::data::synth {

std::string render_description(const CueValues& cues, bool unseen_wording, Rng& rng);
// Driving-decision explanation: depends on the decision only (speed code 0 maintain,
// 1 decrease, 2 increase; direction 0 straight, 1 left, 2 right).
std::string render_explanation(int speed, int direction, Rng& rng);
// The phrases of one cue value (value 1 stated, 2 negated), for tests.
const std::vector<std::string>& cue_phrases(Cue cue, int value, bool unseen_wording);

}  // namespace curbside::data::synth
