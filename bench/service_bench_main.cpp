// curbside-bench-service: end-to-end latency and throughput of curbsided against a bare DDS echo
// (curbside-dds-probe echo, no inference) in the same run, same frames, same rate.
//   export CURBSIDE_DDS_PROFILE=deploy/profiles/loopback.xml CURBSIDE_DDS_DOMAIN=42 SKIP_DEFAULT_XML=1
//   build/bin/curbside-bench-service --model tests/fixtures/model/golden/bundle --vehicles 10 --pedestrians 20
//   --rate-hz 30 --duration-s 5
// Latency = receipt of the answer (intent, or the echoed frame) minus the frame's source stamp.
// A plain measured run, not Google Benchmark: the subject is two processes over DDS. The full
// load generator (curbside-load) is the clients issue.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "curbside/dds/dds_environment.hpp"
#include "curbside/dds/probe_frames.hpp"
#include "curbside/dds/reader.hpp"
#include "curbside/dds/writer.hpp"
#include "curbside/idl/curbsidePubSubTypes.h"
#include "curbside/model/model.hpp"

extern char** environ;

namespace {

using namespace std::chrono_literals;
using curbside::msg::FeatureFrame;

struct Options {
  std::string model;
  int vehicles = 10;
  int pedestrians = 20;
  double rate_hz = 30.0;
  double duration_s = 5.0;
  int workers = 2;
};

std::string bin_dir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  std::string p(buf, n > 0 ? static_cast<size_t>(n) : 0);
  return p.substr(0, p.find_last_of('/'));
}

pid_t spawn(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0].c_str(), nullptr, nullptr, args.data(), environ) != 0) return -1;
  return pid;
}

int reap(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

struct Result {
  long sent = 0, answered = 0;
  std::vector<double> latency_us;
  double seconds = 0;
};

void print(const char* name, Result& r) {
  std::sort(r.latency_us.begin(), r.latency_us.end());
  auto q = [&](double p) {
    if (r.latency_us.empty()) return 0.0;
    return r.latency_us[std::min(r.latency_us.size() - 1,
                                 static_cast<size_t>(p * static_cast<double>(r.latency_us.size())))];
  };
  std::printf("%-10s sent %7ld answered %7ld (%6.0f/s)  p50 %8.1f us  p99 %8.1f us  p99.9 %8.1f us  max %8.1f us\n",
              name, r.sent, r.answered, static_cast<double>(r.answered) / r.seconds, q(0.5), q(0.99), q(0.999),
              r.latency_us.empty() ? 0.0 : r.latency_us.back());
}

// Publishes frames at the rate for the duration on `writer`, collects answers from `take`.
template <typename W, typename TakeFn>
Result run(const Options& o, std::vector<FeatureFrame>& frames, W& writer, TakeFn take) {
  Result r;
  std::atomic<bool> done{false};
  std::thread rx([&] {
    while (!done) take(r);
    const auto until = std::chrono::steady_clock::now() + 2s;  // late answers
    while (r.answered < r.sent && std::chrono::steady_clock::now() < until) take(r);
  });
  const auto period = std::chrono::duration<double>(1.0 / o.rate_hz);
  const auto t0 = std::chrono::steady_clock::now();
  auto next = t0;
  for (uint64_t seq = 0; std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(o.duration_s); ++seq) {
    for (auto& f : frames) {
      f.frame_seq(seq);
      f.source_stamp_ns(curbside::dds::now_ns());
      if (writer.write(f).ok()) ++r.sent;
    }
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  done = true;
  rx.join();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"curbside-bench-service: curbsided end-to-end latency vs a bare DDS echo"};
  app.add_option("--model", o.model, "model bundle directory")->required();
  app.add_option("--vehicles", o.vehicles, "vehicles");
  app.add_option("--pedestrians", o.pedestrians, "pedestrians per frame (<= 64)");
  app.add_option("--rate-hz", o.rate_hz, "frames per second per vehicle");
  app.add_option("--duration-s", o.duration_s, "seconds per phase");
  app.add_option("--workers", o.workers, "curbsided workers");
  CLI11_PARSE(app, argc, argv);
  auto env = curbside::dds::DdsEnvironment::from_env();
  if (!env || env->profile_file.empty()) {
    std::fprintf(stderr, "curbside-bench-service: set CURBSIDE_DDS_PROFILE (and CURBSIDE_DDS_DOMAIN)\n");
    return 2;
  }
  auto model = curbside::Model::load(o.model);
  if (!model) {
    std::fprintf(stderr, "curbside-bench-service: %s\n", model.status().to_string().c_str());
    return 1;
  }
  const auto& d = (*model)->dims();
  const int dims[3] = {d.input_dim(curbside::Stream::attention), d.input_dim(curbside::Stream::positional),
                       d.input_dim(curbside::Stream::situational)};
  std::vector<FeatureFrame> frames(static_cast<size_t>(o.vehicles));
  for (int v = 0; v < o.vehicles; ++v) {
    auto& f = frames[static_cast<size_t>(v)];
    f.vehicle_id(static_cast<uint32_t>(v));
    f.schema_hash((*model)->schema().hash());
    for (int p = 0; p < o.pedestrians; ++p) {
      curbside::msg::PedestrianFeatures ped;
      ped.track_id(static_cast<uint32_t>(p));
      std::vector<float>* s[3] = {&ped.attention(), &ped.positional(), &ped.situational()};
      for (int k = 0; k < 3; ++k) {
        for (int i = 0; i < dims[k]; ++i) s[k]->push_back(0.5f * static_cast<float>((v + p + i) % 7) - 1.5f);
      }
      f.pedestrians().push_back(ped);
    }
  }
  auto participant = curbside::dds::Participant::create(env->participant_options("curbside-bench-service"));
  if (!participant) {
    std::fprintf(stderr, "curbside-bench-service: %s\n", participant.status().to_string().c_str());
    return 1;
  }
  std::printf("%d vehicles x %d pedestrians x %.0f Hz for %.0f s per phase\n", o.vehicles, o.pedestrians, o.rate_hz,
              o.duration_s);

  // Phase 1: bare DDS echo (no inference).
  {
    const long expected = static_cast<long>(o.vehicles * o.rate_hz * o.duration_s) + o.vehicles;
    const pid_t echo = spawn({bin_dir() + "/curbside-dds-probe", "--pedestrians", std::to_string(o.pedestrians), "echo",
                              "--duration-s", std::to_string(o.duration_s + 30), "--count", std::to_string(expected)});
    auto w = curbside::dds::Writer<curbside::msg::FeatureFramePubSubType>::create(
        **participant, curbside::dds::kProbeFramesTopic, "curbside_probe_reliable_writer");
    auto r = curbside::dds::Reader<curbside::msg::FeatureFramePubSubType>::create(
        **participant, curbside::dds::kProbeEchoTopic, "curbside_probe_reliable_reader");
    if (!w || !r || !(*w)->wait_for_matched(1, 20s) || !(*r)->wait_for_matched(1, 20s)) {
      std::fprintf(stderr, "curbside-bench-service: echo did not match\n");
      kill(echo, SIGKILL);
      reap(echo);
      return 1;
    }
    std::vector<FeatureFrame> got;
    Result res = run(o, frames, **w, [&](Result& acc) {
      if (!(*r)->wait_for_data(20ms)) return;
      got.clear();
      (*r)->take(got);
      const uint64_t now = curbside::dds::now_ns();
      for (const auto& f : got) {
        acc.latency_us.push_back(static_cast<double>(now - f.source_stamp_ns()) / 1e3);
        ++acc.answered;
      }
    });
    kill(echo, SIGTERM);
    reap(echo);
    print("dds-echo", res);
  }
  // Phase 2: curbsided.
  {
    const pid_t svc = spawn({bin_dir() + "/curbsided", "--model", o.model, "--workers", std::to_string(o.workers),
                             "--instance-id", "bench"});
    auto w = curbside::dds::Writer<curbside::msg::FeatureFramePubSubType>::create(**participant, "curbside/features",
                                                                                  "curbside_features_writer");
    auto r = curbside::dds::Reader<curbside::msg::IntentFramePubSubType>::create(**participant, "curbside/intent",
                                                                                 "curbside_intent_reader");
    if (!w || !r || !(*w)->wait_for_matched(1, 20s) || !(*r)->wait_for_matched(1, 20s)) {
      std::fprintf(stderr, "curbside-bench-service: curbsided did not match\n");
      kill(svc, SIGKILL);
      reap(svc);
      return 1;
    }
    std::this_thread::sleep_for(500ms);
    std::vector<curbside::msg::IntentFrame> got;
    long not_ok = 0;
    Result res = run(o, frames, **w, [&](Result& acc) {
      if (!(*r)->wait_for_data(20ms)) return;
      got.clear();
      (*r)->take(got);
      const uint64_t now = curbside::dds::now_ns();
      for (const auto& f : got) {
        acc.latency_us.push_back(static_cast<double>(now - f.source_stamp_ns()) / 1e3);
        ++acc.answered;
        not_ok += f.status() == curbside::msg::STATUS_OK ? 0 : 1;
      }
    });
    kill(svc, SIGTERM);
    const int rc = reap(svc);
    print("curbsided", res);
    std::printf("curbsided: %ld answers not OK, exit code %d\n", not_ok, rc);
  }
  return 0;
}
