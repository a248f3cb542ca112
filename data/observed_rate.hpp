// A feature dataset's windows as a vehicle observing at a lower rate would send them: each video
// is streamed through the StreamingExtractor (streaming_extractor.hpp) with only every k-th
// frame observed (k = 30 / rate_hz; the grid frames between resampled), once per phase so that
// every window's newest frame is an observed one, and each window the stream produces replaces
// the offline row with the same key. Windows the stream does not produce (a segment's first
// windows, when its first frames fall between observations) are dropped. `curbside-data extract
// --observed-rate-hz R`, for measuring what a lower rate costs the model (docs/model.md).
//   auto fd = extract_feature_dataset(ds, opt, fx);
//   Result<ObservedRateCounts> n = observe_at_rate(ds, fx, 10, /*keep_full_rate_features=*/false, *fd);
// Thread safety: reentrant; single-threaded.
#pragma once

#include <cstdint>

#include "curbside/base/status.hpp"
#include "curbside/data/feature_dataset.hpp"
#include "curbside/data/feature_extractor.hpp"
#include "curbside/data/psi_sample.hpp"

namespace curbside::data {

struct ObservedRateCounts {
  int64_t windows = 0;     // rows before
  int64_t reproduced = 0;  // rows the lower-rate stream produced (the rows kept)
};

// rate_hz: 10, 15 or 30 (a divisor of 30 the extractor resamples; 30 streams every frame, and
// the features are then the offline ones bit for bit). keep_full_rate_features: keep the
// offline (30 Hz) values of the kept rows, the baseline on the same windows. `fx` must be the
// extractor `fd` was made with. Errors: another rate (invalid_argument).
[[nodiscard]] Result<ObservedRateCounts> observe_at_rate(const PsiDataset& ds, const FeatureExtractor& fx, int rate_hz,
                                                         bool keep_full_rate_features, FeatureDataset& fd);

}  // namespace curbside::data
