// Engine throughput and latency at the default dims (d=128, h=4, L=2, ff=512, d_z=32) with a
// realistic schema size (da=12, dp=10, ds=48, di=12) and random weights.
//   curbside-bench-engine --benchmark_min_time=0.5
// Counters: items_per_second = samples/s; p50_us / p99_us = per-call latency percentiles;
// GFLOPs = useful FP32 work (2 x multiply-adds of the linears + attention); peak_frac =
// GFLOPs / (kPeakGflopsPerCore x threads).
#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "model/model.hpp"
#include "model/random_bundle.hpp"

namespace {

using namespace curbside;

// One core's FP32 FMA peak assumed here: 2 x 512-bit FMA pipes x 16 lanes x 2 flops x ~3.6 GHz
// (this host: AMD EPYC family 26, AVX-512F in lscpu; the clock is an assumption).
constexpr double kPeakGflopsPerCore = 230.0;

struct Fixture {
  Bundle bundle;
  std::shared_ptr<const Model> model;
  std::vector<std::vector<float>> att, pos, sit;
  std::vector<RawSample> samples;
  double flops_per_sample = 0;
};

double flops_per_sample(const ModelDims& m) {
  const double d = m.d, ff = m.ff, dz = m.d_z;
  double mac = 0;
  for (int s = 0; s < 4; ++s) mac += 3 * d * m.in[s] + d * d;             // encoders
  mac += m.layers * 4 * (3 * d * d + d * d + 2 * d * ff);                  // layers (4 tokens)
  mac += (m.layers + 1) * 2 * 4 * 4 * d;                                   // q·k and p·v
  mac += 4 * (3 * d * d + d * d);                                          // cross attention
  mac += 4 * d * 3 * d + 2 * (3 * d * 2 * d) + 2 * (2 * d * d) + 2 * (d * d / 2) + d / 2 * d / 4 + d / 4;  // head
  mac += 2 * 4 * d * dz + 3 * dz * dz;                                     // vae + Mahalanobis
  return 2 * mac;
}

Fixture& fixture() {
  static Fixture f = [] {
    Fixture x;
    RandomBundleOptions o;
    o.d = 128; o.heads = 4; o.layers = 2; o.ff = 512; o.d_z = 32;
    o.n_att = 12; o.n_pos = 10; o.n_sit = 48; o.n_int = 12; o.seed = 9;
    x.bundle = make_random_bundle(o);
    x.model = *Model::from_bundle(x.bundle);
    uint32_t state = 12345;
    auto rnd = [&state] { state = state * 1664525u + 1013904223u; return static_cast<float>(state >> 8) / 16777216.0f * 4 - 2; };
    for (int i = 0; i < 256; ++i) {
      x.att.emplace_back(12); x.pos.emplace_back(10); x.sit.emplace_back(48);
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

void BM_EngineInfer(benchmark::State& state) {
  Fixture& f = fixture();
  const int batch = static_cast<int>(state.range(0));
  auto ws = Workspace::create(*f.model, batch);  // per thread
  std::vector<PedestrianOutput> out(static_cast<size_t>(batch));
  std::vector<double> us;
  us.reserve(1 << 20);
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const ErrorCode e = f.model->infer(f.samples.data(), batch, *ws, out.data());
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(out.data());
    if (us.size() < us.capacity()) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  state.SetItemsProcessed(state.iterations() * batch);
  std::sort(us.begin(), us.end());
  if (!us.empty()) {
    state.counters["p50_us"] = us[us.size() / 2];
    state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
  }
  state.counters["GFLOPs"] = benchmark::Counter(f.flops_per_sample * batch * 1e-9 * static_cast<double>(state.iterations()),
                                                benchmark::Counter::kIsRate);
  state.counters["peak_frac"] = benchmark::Counter(
      f.flops_per_sample * batch * 1e-9 * static_cast<double>(state.iterations()) / kPeakGflopsPerCore,
      benchmark::Counter::kIsRate);
  if (state.thread_index() == 0) state.counters["ws_KiB"] = static_cast<double>(ws->bytes()) / 1024.0;
}

BENCHMARK(BM_EngineInfer)->Arg(1)->Arg(8)->Arg(32)->Arg(64)->Arg(128)->Arg(256)->UseRealTime();
BENCHMARK(BM_EngineInfer)->Arg(1)->Arg(64)->Arg(128)->Threads(2)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
