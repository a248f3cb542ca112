// LibTorch side of the engine comparison: the trainer's IntentModule (MODEL.md §2-§6) loaded
// with the SAME weights as the engine fixture, eval mode, torch::InferenceMode, 1 intra-op
// thread. Built only with CURBSIDE_BUILD_TRAINING into curbside-bench-engine-vs-torch, which
// also contains the engine benchmarks, so both run in one process on one weights set.
// The module takes already-scaled streams (scaling and interactions are done once, outside the
// timed loop); the engine's timings include them.
#include <algorithm>
#include <chrono>
#include <cstring>
#include <ctime>
#include <vector>

#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include "bench_fixture.hpp"
#include "curbside/train/intent_module.hpp"

namespace {

using namespace curbside;

struct TorchFixture {
  train::IntentModule module{nullptr};
  std::array<torch::Tensor, 4> scaled;  // [256, n_s] each
};

TorchFixture& torch_fixture() {
  static TorchFixture t = [] {
    TorchFixture x;
    const auto& f = bench::fixture();
    const ModelDims& m = f.bundle.config.dims;
    train::IntentConfig c;
    c.d = m.d;
    c.heads = m.heads;
    c.layers = m.layers;
    c.ff = m.ff;
    c.d_z = m.d_z;
    c.in_dim = {m.in[0], m.in[1], m.in[2], m.in[3]};
    x.module = train::IntentModule(c);
    x.module->eval();
    torch::NoGradGuard no_grad;
    for (auto& p : x.module->named_parameters()) {
      const Tensor& src = f.bundle.tensors.at(p.key());
      std::memcpy(p.value().data_ptr<float>(), src.data.data(), src.data.size() * sizeof(float));
    }
    // Scaled inputs exactly as the engine computes them (MODEL.md §1).
    const int n = static_cast<int>(f.samples.size());
    for (int s = 0; s < 4; ++s) x.scaled[s] = torch::empty({n, m.in[s]});
    const char* sn[4] = {"att", "pos", "sit", "int"};
    for (int r = 0; r < n; ++r) {
      const float* raw[3] = {f.att[r].data(), f.pos[r].data(), f.sit[r].data()};
      std::vector<float> inter;
      for (const auto& p : f.bundle.schema.pairs()) {
        inter.push_back(raw[static_cast<int>(p.u_stream)][p.u_index] * raw[static_cast<int>(p.v_stream)][p.v_index]);
      }
      const float* vals[4] = {raw[0], raw[1], raw[2], inter.data()};
      for (int s = 0; s < 4; ++s) {
        const auto& med = f.bundle.tensors.at(std::string("scaler.") + sn[s] + ".median").data;
        const auto& iqr = f.bundle.tensors.at(std::string("scaler.") + sn[s] + ".iqr").data;
        float* dst = x.scaled[s].data_ptr<float>() + static_cast<std::ptrdiff_t>(r) * m.in[s];
        for (int i = 0; i < m.in[s]; ++i) dst[i] = (vals[s][i] - med[i]) / (iqr[i] == 0.0f ? 1.0f : iqr[i]);
      }
    }
    return x;
  }();
  return t;
}

void BM_TorchInfer(benchmark::State& state) {
  torch::set_num_threads(1);
  auto& t = torch_fixture();
  const auto& f = bench::fixture();
  const int batch = static_cast<int>(state.range(0));
  torch::InferenceMode guard;
  std::array<torch::Tensor, 4> in;
  for (int s = 0; s < 4; ++s) in[s] = t.scaled[s].narrow(0, 0, batch).contiguous();
  std::vector<double> us, cpu_us;  // per call: wall clock and this thread's CPU time
  us.reserve(1 << 20);
  cpu_us.reserve(1 << 20);
  for (auto _ : state) {
    const double c0 = bench::thread_cpu_us();
    const auto t0 = std::chrono::steady_clock::now();
    auto out = t.module->forward(in);
    // Everything the engine returns: probabilities, KL and the Mahalanobis distances.
    auto p = torch::sigmoid(out.logit);
    auto kl = train::kl_divergence(out.mu, out.logvar);
    auto diff = out.mu - torch::from_blob(const_cast<float*>(f.bundle.tensors.at("maha.mean").data.data()),
                                          {f.bundle.config.dims.d_z});
    auto d2 = (diff.matmul(torch::from_blob(const_cast<float*>(f.bundle.tensors.at("maha.precision").data.data()),
                                            {f.bundle.config.dims.d_z, f.bundle.config.dims.d_z})) *
               diff)
                  .sum(1);
    benchmark::DoNotOptimize(p.data_ptr<float>());
    benchmark::DoNotOptimize(kl.data_ptr<float>());
    benchmark::DoNotOptimize(d2.data_ptr<float>());
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = bench::thread_cpu_us();
    if (us.size() < us.capacity()) {
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      cpu_us.push_back(c1 - c0);
    }
  }
  state.SetItemsProcessed(state.iterations() * batch);
  std::sort(us.begin(), us.end());
  std::sort(cpu_us.begin(), cpu_us.end());
  if (!us.empty()) {
    state.counters["p50_us"] = us[us.size() / 2];
    state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
    state.counters["p50_cpu_us"] = cpu_us[cpu_us.size() / 2];
    state.counters["p99_cpu_us"] = cpu_us[std::min(cpu_us.size() - 1, cpu_us.size() * 99 / 100)];
  }
  state.counters["GFLOPs"] = benchmark::Counter(
      f.flops_per_sample * batch * 1e-9 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_TorchInfer)->Arg(1)->Arg(8)->Arg(32)->Arg(64)->Arg(128)->Arg(256);

}  // namespace
