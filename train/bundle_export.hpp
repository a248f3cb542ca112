// Export of a trained IntentModule and its fitted statistics as a model bundle, through the
// engine's bundle format: tensor names and shapes come only from expected_tensors() (the one
// §8 table in model/tensor_names.hpp); save with curbside::save_bundle.
//   auto b = make_bundle(module, data, seed_result, 0.9);   // Result<Bundle>
//   if (b) st = save_bundle(*b, "out/bundle");
// Thread safety: reads the module; do not train it concurrently.
#pragma once

#include "curbside/eval/ledoit_wolf.hpp"
#include "curbside/model/bundle.hpp"
#include "curbside/train/intent_module.hpp"
#include "curbside/train/training_data.hpp"

namespace curbside::train {

ModelDims to_dims(const IntentConfig& c);

struct ExportStats {
  std::array<RobustScaler, 4> scalers;
  eval::MahalanobisStats maha;
  Calibration calibration;
};

// Every name of expected_tensors(dims) is filled from the module's named_parameters() (learned
// weights) or from `stats` (maha.*, scaler.*). internal error if the module has a parameter the
// table lacks or vice versa, or a shape differs; then check_bundle().
Result<Bundle> make_bundle(IntentModule& module, const FeatureSchema& schema, const ExportStats& stats);

}  // namespace curbside::train
