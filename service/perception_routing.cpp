#include "curbside/service/perception_routing.hpp"

namespace curbside::service {

const ModelGeneration& answering_model(const ModelGeneration& served, const FrameSlot& slot) noexcept {
  if (!served.perception || !slot.is_observation || slot.n_rows == 0) return served;
  for (int row = 0; row < slot.n_rows; ++row) {
    const bool described = slot.stream(row, 0)[served.no_description_index] != 1.0f;
    const bool decided = slot.stream(row, 2)[served.decision_missing_index] != 1.0f;
    if (described || decided) return served;
  }
  return *served.perception;
}

}  // namespace curbside::service
