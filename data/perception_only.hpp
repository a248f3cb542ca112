// What a vehicle without human annotators knows of a PSI tree: the same boxes, road users and
// ego speed, but no pedestrian descriptions and no driving decisions. Applied to a loaded tree
// before feature extraction, it gives the features such a vehicle sends (no_description = 1,
// text_missing = 1, decision_missing = 1, their cues and fractions 0); the labels are untouched.
//   drop_annotator_inputs(dataset);  // then extract_feature_dataset(dataset, options, extractor)
// Thread safety: mutates the dataset; call before sharing it.
#pragma once

#include "curbside/data/psi_sample.hpp"

namespace curbside::data {

// Clears every frame's driving votes and label, and every annotator's descriptions (kNoText).
// The annotators' intents, the segments and the windows stay as they are.
void drop_annotator_inputs(PsiDataset& dataset);

}  // namespace curbside::data
