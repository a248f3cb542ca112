// Export of a trained IntentModule and its fitted statistics as a model bundle, through the
// engine's bundle format: tensor names and shapes come only from expected_tensors() (the one
// §8 table in model/tensor_names.hpp), and the uncertainty reference fitted by the serving
// engine (fit_uncertainty) on the validation split; save with curbside::save_bundle.
//   stats.validation = &dataset.split("val");                  // the raw validation windows
//   auto b = make_bundle(module, schema, stats);                // Result<Bundle>
//   if (b) st = save_bundle(*b, "out/bundle");
// Thread safety: reads the module; do not train it concurrently.
#pragma once

#include "curbside/data/feature_dataset.hpp"
#include "curbside/eval/ledoit_wolf.hpp"
#include "curbside/model/bundle.hpp"
#include "curbside/model/uncertainty_fit.hpp"
#include "curbside/train/intent_module.hpp"
#include "curbside/train/training_data.hpp"

namespace curbside::train {

ModelDims to_dims(const IntentConfig& c);

struct ExportStats {
  std::array<RobustScaler, 4> scalers;
  eval::MahalanobisStats maha;
  Calibration calibration;
  // The raw (unscaled) validation windows the uncertainty reference is fitted on
  // (docs/model.md, "Uncertainty"); not owned. Without it (exports of an untrained module in
  // tests) the reference is fitted on kScalerProbeWindows windows drawn from the scalers,
  // median + iqr * N(0, 1) per raw feature, and recorded as uncertainty.split = "scaler_probe":
  // such a bundle needs `curbside-model fit-uncertainty` before its percentiles mean anything.
  const data::FeatureSplit* validation = nullptr;
  UncertaintyFitOptions uncertainty;  // its split is set from the windows used
};

inline constexpr int kScalerProbeWindows = 512;

// Every name of expected_tensors(dims) is filled from the module's named_parameters() (learned
// weights) or from `stats` (maha.*, scaler.*); then the uncertainty reference is fitted with the
// serving engine (fit_uncertainty). internal error if the module has a parameter the table lacks
// or vice versa, or a shape differs; the fit's error if it fails; then check_bundle().
Result<Bundle> make_bundle(IntentModule& module, const FeatureSchema& schema, const ExportStats& stats);

}  // namespace curbside::train
