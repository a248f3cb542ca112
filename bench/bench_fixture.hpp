// The benchmark fixture shared by the engine and LibTorch benchmarks: one random bundle at the
// default dims (d=128, h=4, L=2, ff=512, d_z=32) with a realistic schema size (da=12, dp=10,
// ds=48, di=12), the engine Model built from it, and 256 raw samples.
// Thread safety: built once (function-local static), then read-only.
#pragma once

#include <ctime>
#include <memory>
#include <vector>

#include "curbside/model/model.hpp"
#include "curbside/model/random_bundle.hpp"

namespace curbside::bench {

// One core's FP32 FMA peak assumed here: 2 x 512-bit FMA pipes x 16 lanes x 2 flops x ~3.6 GHz
// (this host: AMD EPYC family 26, AVX-512F in lscpu; the clock is an assumption).
inline constexpr double kPeakGflopsPerCore = 230.0;

// CPU time of the calling thread in microseconds (CLOCK_THREAD_CPUTIME_ID).
inline double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

struct Fixture {
  Bundle bundle;
  std::shared_ptr<const Model> model;
  std::vector<std::vector<float>> att, pos, sit;
  std::vector<RawSample> samples;
  double flops_per_sample = 0;
};

inline double flops_per_sample(const ModelDims& m) {
  const double d = m.d, ff = m.ff, dz = m.d_z;
  double mac = 0;
  for (int s = 0; s < 4; ++s) mac += 3 * d * m.in[s] + d * d;  // encoders
  mac += m.layers * 4 * (3 * d * d + d * d + 2 * d * ff);      // layers (4 tokens)
  mac += (m.layers + 1) * 2 * 4 * 4 * d;                       // q·k and p·v
  mac += 4 * (3 * d * d + d * d);                              // cross attention
  mac += 4 * d * 3 * d + 2 * (3 * d * 2 * d) + 2 * (2 * d * d) + 2 * (d * d / 2) + d / 2 * d / 4 + d / 4;  // head
  mac += 2 * 4 * d * dz + 3 * dz * dz;  // vae + Mahalanobis
  return 2 * mac;
}

inline Fixture& fixture() {
  static Fixture f = [] {
    Fixture x;
    RandomBundleOptions o;
    o.d = 128;
    o.heads = 4;
    o.layers = 2;
    o.ff = 512;
    o.d_z = 32;
    o.n_att = 12;
    o.n_pos = 10;
    o.n_sit = 48;
    o.n_int = 12;
    o.seed = 9;
    x.bundle = make_random_bundle(o);
    x.model = *Model::from_bundle(x.bundle);
    uint32_t state = 12345;
    auto rnd = [&state] {
      state = state * 1664525u + 1013904223u;
      return static_cast<float>(state >> 8) / 16777216.0f * 4 - 2;
    };
    for (int i = 0; i < 256; ++i) {
      x.att.emplace_back(12);
      x.pos.emplace_back(10);
      x.sit.emplace_back(48);
      for (auto& v : x.att.back()) v = rnd();
      for (auto& v : x.pos.back()) v = rnd();
      for (auto& v : x.sit.back()) v = rnd();
    }
    for (int i = 0; i < 256; ++i) x.samples.push_back({x.att[i].data(), 12, x.pos[i].data(), 10, x.sit[i].data(), 48});
    x.flops_per_sample = flops_per_sample(x.bundle.config.dims);
    return x;
  }();
  return f;
}

}  // namespace curbside::bench
