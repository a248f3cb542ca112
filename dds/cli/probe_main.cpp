// curbside-dds-probe: a real two-process DDS round trip over the Curbside IDL types.
//   curbside-dds-probe echo --count 600          # answers every FeatureFrame on the echo topic
//   curbside-dds-probe ping --vehicles 2 --rate-hz 30 --duration-s 10
// `ping` prints round-trip latency percentiles, losses and reorderings; both exit non-zero on
// any loss or repeat (reordering is reported: Fast DDS 2.9.1 can reorder after a repair). Used by the integration tests
// and, until the service exists, by the demo.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <thread>
#include <vector>

#include "curbside/dds/dds_environment.hpp"
#include "curbside/dds/probe_frames.hpp"
#include "curbside/dds/reader.hpp"
#include "curbside/dds/writer.hpp"
#include "curbside/idl/curbsidePubSubTypes.h"

namespace {

using curbside::dds::Participant;
using curbside::dds::Reader;
using curbside::dds::Writer;
using FramePubSub = curbside::msg::FeatureFramePubSubType;
using curbside::msg::FeatureFrame;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

struct Options {
  std::string profile;
  std::string qos = "curbside_probe_reliable";
  int domain = -1;
  int count = 0;  // echo: stop after this many samples (0: until duration/signal)
  int vehicles = 2;
  double rate_hz = 30.0;  // ping: frames per second per vehicle (0: as fast as possible)
  double duration_s = 10.0;
  int pedestrians = 4;
};

int fail(const curbside::Status& s) {
  std::fprintf(stderr, "curbside-dds-probe: %s\n", s.to_string().c_str());
  return 1;
}

curbside::Result<std::unique_ptr<Participant>> make_participant(const Options& o, const char* name) {
  auto env = curbside::dds::DdsEnvironment::from_env();
  if (!env) return env.status();
  auto options = env->participant_options(name);
  if (!o.profile.empty()) {
    options.profile_files = {o.profile, curbside::dds::DdsEnvironment::default_qos_file(o.profile)};
  }
  if (o.domain >= 0) options.domain_id = o.domain;
  if (options.profile_files.empty()) {
    return curbside::invalid_argument("no DDS profile: pass --profile or set CURBSIDE_DDS_PROFILE");
  }
  return Participant::create(options);
}

int run_echo(const Options& o) {
  auto participant = make_participant(o, "curbside-dds-probe-echo");
  if (!participant) return fail(participant.status());
  auto reader = Reader<FramePubSub>::create(**participant, curbside::dds::kProbeFramesTopic, o.qos + "_reader");
  if (!reader) return fail(reader.status());
  auto writer = Writer<FramePubSub>::create(**participant, curbside::dds::kProbeEchoTopic, o.qos + "_writer");
  if (!writer) return fail(writer.status());

  curbside::dds::FrameLedger ledger;
  std::vector<FeatureFrame> got;
  long echoed = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.duration_s);
  while (!g_stop && (o.count == 0 || echoed < o.count) && std::chrono::steady_clock::now() < until) {
    if (!(*reader)->wait_for_data(std::chrono::milliseconds(100))) continue;
    got.clear();
    (*reader)->take(got);
    for (const auto& f : got) {
      if (auto s = ledger.observe(f.vehicle_id(), f.frame_seq()); !s.ok()) {
        std::fprintf(stderr, "curbside-dds-probe echo: %s\n", (*reader)->loss_report().c_str());
        return fail(s);
      }
      if (auto s = (*writer)->write(f); !s.ok()) return fail(s);
      ++echoed;
    }
  }
  // Let the last echoes be acknowledged before the participant goes away.
  if (!(*writer)->wait_for_acknowledgments(std::chrono::milliseconds(5000))) {
    std::fprintf(stderr, "curbside-dds-probe echo: echoes not acknowledged in 5 s\n");
  }
  std::printf("echo: %ld frames echoed, none repeated, %ld reordered (%s)\n", echoed, ledger.reordered(),
              (*reader)->loss_report().c_str());
  if (o.count > 0 && echoed < o.count) {
    std::fprintf(stderr, "curbside-dds-probe echo: expected %d frames, got %ld\n", o.count, echoed);
    return 1;
  }
  return 0;
}

int run_ping(const Options& o) {
  auto participant = make_participant(o, "curbside-dds-probe-ping");
  if (!participant) return fail(participant.status());
  auto writer = Writer<FramePubSub>::create(**participant, curbside::dds::kProbeFramesTopic, o.qos + "_writer");
  if (!writer) return fail(writer.status());
  auto reader = Reader<FramePubSub>::create(**participant, curbside::dds::kProbeEchoTopic, o.qos + "_reader");
  if (!reader) return fail(reader.status());
  if (!(*writer)->wait_for_matched(1, std::chrono::seconds(15)) ||
      !(*reader)->wait_for_matched(1, std::chrono::seconds(15))) {
    return fail(curbside::unavailable("no echo peer matched within 15 s"));
  }
  const int frames_per_vehicle =
      o.rate_hz > 0 ? std::max(1, static_cast<int>(o.rate_hz * o.duration_s)) : std::max(1, o.count);
  const long total = static_cast<long>(frames_per_vehicle) * o.vehicles;
  std::vector<double> rtt_us;
  rtt_us.reserve(static_cast<size_t>(total));
  curbside::dds::FrameLedger ledger;
  std::vector<FeatureFrame> got;
  long received = 0, corrupt = 0;

  auto drain = [&] {
    got.clear();
    (*reader)->take(got);
    const uint64_t now = curbside::dds::now_ns();
    for (const auto& f : got) {
      if (!ledger.observe(f.vehicle_id(), f.frame_seq()).ok()) ++corrupt;
      if (!curbside::dds::probe_frame_is_intact(f, o.pedestrians)) ++corrupt;
      rtt_us.push_back(static_cast<double>(now - f.source_stamp_ns()) / 1e3);
      ++received;
    }
  };

  const auto t0 = std::chrono::steady_clock::now();
  const auto period = o.rate_hz > 0 ? std::chrono::duration<double>(1.0 / o.rate_hz) : std::chrono::duration<double>(0);
  for (int seq = 0; seq < frames_per_vehicle && !g_stop; ++seq) {
    for (int v = 0; v < o.vehicles; ++v) {
      FeatureFrame f =
          curbside::dds::make_probe_frame(static_cast<uint32_t>(v), static_cast<uint64_t>(seq), o.pedestrians);
      if (auto s = (*writer)->write(f); !s.ok()) return fail(s);
    }
    if (o.rate_hz > 0) {
      const auto next = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * (seq + 1));
      while (std::chrono::steady_clock::now() < next) {
        if ((*reader)->wait_for_data(std::chrono::milliseconds(1))) drain();
      }
    }
    if (seq % 64 == 0) drain();
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (received < total && std::chrono::steady_clock::now() < deadline && !g_stop) {
    if ((*reader)->wait_for_data(std::chrono::milliseconds(50))) drain();
  }
  std::sort(rtt_us.begin(), rtt_us.end());
  auto q = [&](double p) {
    return rtt_us.empty() ? 0.0 : rtt_us[static_cast<size_t>(p * static_cast<double>(rtt_us.size() - 1))];
  };
  std::printf("ping: vehicles=%d frames=%ld received=%ld lost=%ld corrupt_or_repeated=%ld reordered=%ld\n", o.vehicles,
              total, received, total - received, corrupt, ledger.reordered());
  const char* env_profile = std::getenv("CURBSIDE_DDS_PROFILE");
  const std::string profile = !o.profile.empty() ? o.profile : env_profile ? env_profile : "?";
  const bool secure = std::getenv("CURBSIDE_DDS_SECURITY_DIR") && *std::getenv("CURBSIDE_DDS_SECURITY_DIR");
  std::printf("ping: round trip us p50=%.1f p99=%.1f max=%.1f (%s%s, %s)\n", q(0.5), q(0.99),
              rtt_us.empty() ? 0.0 : rtt_us.back(), profile.substr(profile.find_last_of('/') + 1).c_str(),
              secure ? " + DDS Security" : "", o.rate_hz > 0 ? "paced" : "burst");
  return (received == total && corrupt == 0) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"curbside-dds-probe: DDS round trip of Curbside FeatureFrame samples over a loopback profile"};
  app.require_subcommand(1);
  Options o;
  app.add_option("--profile", o.profile,
                 "Fast DDS participant profile file; qos.xml beside it is loaded too (default: $CURBSIDE_DDS_PROFILE)");
  app.add_option("--domain", o.domain, "DDS domain id (default: $CURBSIDE_DDS_DOMAIN or 0)")->check(CLI::Range(0, 232));
  app.add_option("--qos", o.qos, "QoS profile prefix: <prefix>_writer and <prefix>_reader");
  app.add_option("--pedestrians", o.pedestrians, "pedestrians per frame")->check(CLI::Range(0, 64));
  auto* echo = app.add_subcommand("echo", "answer every frame on the echo topic");
  echo->add_option("--count", o.count, "stop after this many frames (0: run for --duration-s)")
      ->check(CLI::NonNegativeNumber);
  echo->add_option("--duration-s", o.duration_s, "stop after this long")->check(CLI::PositiveNumber);
  auto* ping = app.add_subcommand("ping", "publish frames and time their echoes");
  ping->add_option("--vehicles", o.vehicles, "simulated vehicles (DDS instances)")->check(CLI::Range(1, 100000));
  ping->add_option("--rate-hz", o.rate_hz, "frames per second per vehicle (0: burst)")->check(CLI::NonNegativeNumber);
  ping->add_option("--duration-s", o.duration_s, "how long to publish when paced")->check(CLI::PositiveNumber);
  ping->add_option("--count", o.count, "frames per vehicle in burst mode")->check(CLI::NonNegativeNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (echo->parsed()) return run_echo(o);
  return run_ping(o);
}
