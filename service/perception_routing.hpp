// Which bundle answers a frame: the perception-only companion (--perception-model) for an
// observation frame whose vehicle sent no annotator input, the served bundle for every other.
// "No annotator input" is read off the windows the extractor made: no_description = 1 and
// decision_missing = 1 in every row, i.e. no description and no driving decision in the 15
// observed frames of any of its pedestrians: the inputs model/perception-only was trained on
// (docs/model.md, "Perception-only bundle"). A frame with no window yet has nothing to infer and
// is answered by the served bundle. A FeatureFrame carries a client's own windows and is never
// rerouted.
//   const ModelGeneration& answering = answering_model(*generation, slot);   // after featurise
// Thread safety: a pure function.
#pragma once

#include "curbside/service/frame_slot.hpp"
#include "curbside/service/model_registry.hpp"

namespace curbside::service {

[[nodiscard]] const ModelGeneration& answering_model(const ModelGeneration& served, const FrameSlot& slot) noexcept;

}  // namespace curbside::service
