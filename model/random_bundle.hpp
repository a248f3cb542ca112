// A valid bundle with random weights and a synthetic feature schema, for tests, fixtures and
// benchmarks (never for serving). Deterministic for a seed on every platform (mt19937 + own
// float conversion). Weights follow PyTorch's default init scale (U(±1/sqrt(fan_in))), LayerNorm
// gains near 1, Mahalanobis precisions symmetric positive definite, one scaler IQR of 0 per
// stream (exercising the "IQR 0 -> 1" rule), and a synthetic uncertainty reference (linear and
// quadratic quantile tables, ambiguity margin 0.02; no engine run).
//   Bundle b = make_random_bundle(RandomBundleOptions{});   // tiny dims by default
// Thread safety: pure function.
#pragma once

#include <cstdint>

#include "curbside/model/bundle.hpp"

namespace curbside {

struct RandomBundleOptions {
  int d = 8, heads = 2, layers = 1, ff = 32, d_z = 4;
  int n_att = 3, n_pos = 2, n_sit = 5, n_int = 2;  // n_int pairs, cycling over stream pairs
  uint32_t seed = 1;
  float weight_scale = 1.0f;  // multiplies every Linear weight (larger -> more extreme activations)
};

[[nodiscard]] FeatureSchema make_random_schema(int n_att, int n_pos, int n_sit, int n_int);
[[nodiscard]] Bundle make_random_bundle(const RandomBundleOptions& options);

}  // namespace curbside
