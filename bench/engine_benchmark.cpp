// Engine throughput and latency at the default dims (d=128, h=4, L=2, ff=512, d_z=32) with a
// realistic schema size (da=12, dp=10, ds=48, di=12) and random weights.
//   curbside-bench-engine --benchmark_min_time=0.5     (main() from benchmark::benchmark_main)
// Counters: items_per_second = samples/s; p50_us / p99_us = per-call latency percentiles;
// GFLOPs = useful FP32 work (2 x multiply-adds of the linears + attention); peak_frac =
// GFLOPs / (kPeakGflopsPerCore x threads).
#include <algorithm>
#include <chrono>
#include <ctime>
#include <memory>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>

#include <pthread.h>
#include <sched.h>
#include <semaphore.h>

#include "bench_fixture.hpp"
#include "curbside/base/cpu_affinity.hpp"

namespace {

// Named one by one: a using-directive here would reach torch_benchmark.cpp's LibTorch headers
// when CMake's unity build joins the two files (curbside::Tensor against at::Tensor).
using curbside::ErrorCode;
using curbside::PedestrianOutput;
using curbside::Workspace;
namespace bench = curbside::bench;
using curbside::bench::fixture;
using curbside::bench::Fixture;
using curbside::bench::kPeakGflopsPerCore;

void BM_EngineInfer(benchmark::State& state) {
  Fixture& f = fixture();
  const int batch = static_cast<int>(state.range(0));
  auto ws = Workspace::create(*f.model, batch);  // per thread
  std::vector<PedestrianOutput> out(static_cast<size_t>(batch));
  std::vector<double> us, cpu_us;  // per call: wall clock and this thread's CPU time
  us.reserve(1 << 20);
  cpu_us.reserve(1 << 20);
  for (auto _ : state) {
    const double c0 = bench::thread_cpu_us();
    const auto t0 = std::chrono::steady_clock::now();
    const ErrorCode e = f.model->infer(f.samples.data(), batch, *ws, out.data());
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(out.data());
    const double c1 = bench::thread_cpu_us();
    if (us.size() < us.capacity()) {
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      cpu_us.push_back(c1 - c0);
    }
  }
  state.SetItemsProcessed(state.iterations() * batch);
  std::sort(us.begin(), us.end());
  std::sort(cpu_us.begin(), cpu_us.end());
  if (!us.empty()) {  // averaged over threads (each thread's own percentile)
    state.counters["p50_us"] = benchmark::Counter(us[us.size() / 2], benchmark::Counter::kAvgThreads);
    state.counters["p99_us"] =
        benchmark::Counter(us[std::min(us.size() - 1, us.size() * 99 / 100)], benchmark::Counter::kAvgThreads);
    state.counters["p50_cpu_us"] = benchmark::Counter(cpu_us[cpu_us.size() / 2], benchmark::Counter::kAvgThreads);
    state.counters["p99_cpu_us"] = benchmark::Counter(cpu_us[std::min(cpu_us.size() - 1, cpu_us.size() * 99 / 100)],
                                                      benchmark::Counter::kAvgThreads);
  }
  state.counters["GFLOPs"] = benchmark::Counter(
      f.flops_per_sample * batch * 1e-9 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["peak_frac"] =
      benchmark::Counter(f.flops_per_sample * batch * 1e-9 * static_cast<double>(state.iterations()) /
                             (kPeakGflopsPerCore * state.threads()),
                         benchmark::Counter::kIsRate);
  state.counters["ws_KiB"] =
      benchmark::Counter(static_cast<double>(ws->bytes()) / 1024.0, benchmark::Counter::kAvgThreads);
}

// The engine as the service meets it at camera rates: one call every 33 ms (30 Hz), so the
// 4.3 MB of weights are no longer in the core's caches when a frame arrives. Arg = rows; with
// split, the rows run as two halves at once, the back half on a second thread woken from a
// POSIX semaphore, as a sleeping worker is: split 1 pins each thread to its own CPU as the
// service's workers are, split 2 leaves both to the scheduler. Time per frame, p50/p99;
// same_cpu = the fraction of frames whose two halves ended on one CPU (the scheduler's
// wake-affine placement, which pinning prevents).
void BM_EngineInferPaced(benchmark::State& state) {
  Fixture& f = fixture();
  const int rows = static_cast<int>(state.range(0));
  const bool split = state.range(1) != 0;
  const bool pinned = state.range(1) == 1;
  const int front = split ? rows / 2 : rows;
  auto ws = Workspace::create(*f.model, rows);
  auto peer_ws = Workspace::create(*f.model, rows);
  std::vector<PedestrianOutput> out(static_cast<size_t>(rows));
  sem_t go, done;
  sem_init(&go, 0, 0);
  sem_init(&done, 0, 0);
  bool stop = false;  // read by the peer only after a count of go: ordered by the semaphore
  // Each half on its own CPU, as the service pins its workers (base/cpu_affinity.hpp).
  const std::vector<int> cpus = curbside::allowed_cpus();
  cpu_set_t mask;
  const bool pin = pinned && cpus.size() >= 2 && pthread_getaffinity_np(pthread_self(), sizeof mask, &mask) == 0;
  if (pin) (void)curbside::pin_this_thread(cpus[0]);
  int peer_cpu = -1;  // written before each post of done, read after the wait
  int same_cpu = 0;
  std::thread peer;
  if (split) {
    peer = std::thread([&] {
      if (pin) (void)curbside::pin_this_thread(cpus[1]);
      while (true) {
        while (sem_wait(&go) != 0) {  // EINTR
        }
        if (stop) return;
        benchmark::DoNotOptimize(f.model->infer(f.samples.data() + front, rows - front, *peer_ws, out.data() + front));
        peer_cpu = sched_getcpu();
        sem_post(&done);
      }
    });
  }
  std::vector<double> us;
  for (auto _ : state) {
    std::this_thread::sleep_for(std::chrono::microseconds(33333));
    const auto t0 = std::chrono::steady_clock::now();
    if (split) sem_post(&go);
    benchmark::DoNotOptimize(f.model->infer(f.samples.data(), front, *ws, out.data()));
    if (split) {
      const int mine = sched_getcpu();
      while (sem_wait(&done) != 0) {
      }
      same_cpu += mine == peer_cpu ? 1 : 0;
    }
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(t);
    us.push_back(t * 1e6);
  }
  if (split) {
    stop = true;
    sem_post(&go);
    peer.join();
  }
  if (pin) (void)pthread_setaffinity_np(pthread_self(), sizeof mask, &mask);
  sem_destroy(&go);
  sem_destroy(&done);
  std::sort(us.begin(), us.end());
  state.counters["p50_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
  if (split) state.counters["same_cpu"] = static_cast<double>(same_cpu) / static_cast<double>(us.size());
  state.SetItemsProcessed(state.iterations() * rows);
}

// Single-thread series: rates over this process's CPU time (robust when the shared machine is
// loaded); the two-thread series uses wall time, the only meaningful clock for scaling.
// 20 and 200: one frame and one 10-vehicle burst of bench/service-end-to-end (issue 27's targets).
BENCHMARK(BM_EngineInfer)->Arg(1)->Arg(8)->Arg(20)->Arg(32)->Arg(64)->Arg(128)->Arg(200)->Arg(256);
BENCHMARK(BM_EngineInfer)->Arg(1)->Arg(64)->Arg(128)->Threads(2)->UseRealTime();
// 180 frames: 6 s each. Rows 1 and 20 (one frame), 64 (the largest frame), 100 (a worker's half
// of a 10-vehicle burst) and 200 (the whole burst; split, it is the burst on both cores).
BENCHMARK(BM_EngineInferPaced)
    ->ArgNames({"rows", "split"})
    ->Args({1, 0})
    ->Args({20, 0})
    ->Args({20, 1})
    ->Args({20, 2})
    ->Args({64, 0})
    ->Args({64, 1})
    ->Args({100, 0})
    ->Args({100, 1})
    ->Args({200, 1})
    ->UseManualTime()
    ->Iterations(180);

}  // namespace
