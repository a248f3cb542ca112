// FeatureSampler: synthetic raw feature vectors drawn from a bundle's training distribution, as
// summarised by its RobustScaler statistics (scaler.<att|pos|sit>.median / .iqr): per feature
// x = median + (iqr / 1.349) * N(0, 1), i.e. a normal with the training median and the IQR of the
// data (an IQR of 0 gives the constant median). Used by curbside-load; deterministic by seed.
//   auto s = FeatureSampler::from_bundle(bundle, /*seed=*/1);   // Result<FeatureSampler>
//   s->fill(ped);                                                 // msg::PedestrianFeatures streams
// Thread safety: one FeatureSampler per thread (it owns its generator).
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "curbside/base/status.hpp"
#include "curbside/idl/curbside.h"
#include "curbside/model/bundle.hpp"

namespace curbside::client {

class FeatureSampler {
 public:
  [[nodiscard]] static Result<FeatureSampler> from_bundle(const Bundle& bundle, uint32_t seed);
  void fill(msg::PedestrianFeatures& p);
  const std::vector<float>& median(int stream) const { return median_[static_cast<size_t>(stream)]; }

 private:
  FeatureSampler() = default;
  std::array<std::vector<float>, 3> median_, sigma_;
  std::mt19937 rng_;
  std::normal_distribution<float> normal_{0.0f, 1.0f};
};

}  // namespace curbside::client
