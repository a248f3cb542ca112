#include "curbside/data/perception_only.hpp"

#include <algorithm>

namespace curbside::data {

void drop_annotator_inputs(PsiDataset& dataset) {
  for (PsiVideo& video : dataset.videos) {
    for (VideoFrame& frame : video.frames) {
      frame.driving.clear();
      frame.driving_label.reset();
    }
    for (PedestrianSegment& segment : video.segments) {
      for (AnnotatorLabels& annotator : segment.annotators) {
        std::fill(annotator.description.begin(), annotator.description.end(), kNoText);
      }
    }
  }
}

}  // namespace curbside::data
