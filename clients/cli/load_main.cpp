// curbside-load: the multi-vehicle load generator. V vehicles x P pedestrians x R Hz for T
// seconds against curbsided (or, with --echo, against `curbside-dds-probe echo`, a bare DDS echo
// with no inference). Features are drawn from the bundle's training distribution
// (clients/feature_sampler.hpp), or with --replay TREE computed from a PSI-format tree's windows. Measures end-to-end latency (source stamp -> answer receipt),
// loss, non-OK answers, client and service CPU, and the service's own status counters over the
// same interval. --find-max ramps the rate until p99 exceeds a bound.
//   curbside-load --model BUNDLE --vehicles 10 --pedestrians 20 --rate-hz 30 --duration-s 10 --csv out.csv
#include <CLI/CLI.hpp>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "curbside/clients/client_participant.hpp"
#include "curbside/clients/feature_publisher.hpp"
#include "curbside/clients/feature_sampler.hpp"
#include "curbside/clients/frame_builder.hpp"
#include "curbside/data/psi_reader.hpp"
#include "curbside/clients/latency_stats.hpp"
#include "curbside/clients/subscription.hpp"
#include "curbside/dds/probe_frames.hpp"
#include "curbside/dds/writer.hpp"
#include "curbside/model/bundle.hpp"

namespace {

using namespace curbside;
using namespace curbside::client;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

double cpu_seconds_self() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e6;
}

// utime + stime of another process from /proc/PID/stat; < 0 if unreadable.
double cpu_seconds_pid(int pid) {
  if (pid <= 0) return -1;
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto rp = s.rfind(')');
  if (rp == std::string::npos) return -1;
  std::istringstream in(s.substr(rp + 2));
  std::string tok;
  double ut = 0, st = 0;
  for (int field = 3; in >> tok; ++field) {
    if (field == 14) ut = std::stod(tok);
    if (field == 15) { st = std::stod(tok); break; }
  }
  return (ut + st) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

struct Counters {
  uint64_t received = 0, answered = 0, invalid = 0, expired = 0, shed = 0, skipped = 0;
  uint64_t stamp_ns = 0;
  bool seen = false;
};

struct Shared {
  std::mutex mu;
  LatencyStats latency_us;
  std::vector<std::vector<uint8_t>> got;  // per vehicle, per frame_seq: answers received
  uint64_t answers = 0, duplicates = 0, ok = 0, expired = 0, overloaded = 0, invalid = 0, other = 0;
  Counters status;
  // Frames below measured_from[v] were warm-up frames: their answers only mark the vehicle warm.
  std::vector<uint64_t> measured_from;
  std::vector<uint8_t> warm;

  void on_answer(uint32_t vehicle, uint64_t seq, uint64_t source_ns, int status) {
    const uint64_t now = curbside::dds::now_ns();
    std::lock_guard<std::mutex> lock(mu);
    if (vehicle >= got.size()) return;
    if (seq < measured_from[vehicle]) {
      warm[vehicle] = 1;
      return;
    }
    auto& g = got[vehicle];
    if (seq >= g.size()) g.resize(seq + 1024, 0);
    if (g[seq]++) { ++duplicates; return; }
    ++answers;
    latency_us.add(now >= source_ns ? static_cast<double>(now - source_ns) / 1e3 : 0.0);
    if (status == msg::STATUS_OK) ++ok;
    else if (status == msg::STATUS_EXPIRED) ++expired;
    else if (status == msg::STATUS_OVERLOADED) ++overloaded;
    else if (status == msg::STATUS_INVALID_ARGUMENT) ++invalid;
    else ++other;
  }
};

struct Step {
  double rate_hz = 0;
  uint64_t sent = 0, answers = 0, ok = 0, expired = 0, overloaded = 0, invalid = 0, other = 0, duplicates = 0;
  double p50 = 0, p90 = 0, p99 = 0, p999 = 0, max = 0;
  double client_cpu_pct = 0, service_cpu_pct = -1, service_cpu_s = -1;  // over the step and its drain
  Counters svc;  // deltas over the step
  double seconds = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"curbside-load: V vehicles x P pedestrians x R Hz against curbsided (or a bare DDS echo)"};
  std::string model, profile, csv_path, replay_tree;
  int vehicles = 10, pedestrians = 20, domain = -1, service_pid = 0, max_steps = 8;
  double rate_hz = 30, duration_s = 10, p99_bound_us = 3000, ramp = 1.5, wait_match_s = 15;
  bool find_max = false, echo = false;
  std::string schedule = "spread";
  uint32_t seed = 1;
  app.add_option("--model", model, "model bundle (schema hash and the training distribution)")->required();
  app.add_option("--vehicles", vehicles, "vehicles (keyed instances)")->check(CLI::Range(1, 2048));
  app.add_option("--pedestrians", pedestrians, "pedestrians per frame")->check(CLI::Range(1, 64));
  app.add_option("--rate-hz", rate_hz, "frames per second per vehicle (start rate with --find-max)")->check(CLI::PositiveNumber);
  app.add_option("--duration-s", duration_s, "seconds per step")->check(CLI::PositiveNumber);
  app.add_option("--schedule", schedule,
                 "spread: vehicle v sends at phase v/V of each period, as unsynchronised cameras do; "
                 "burst: every vehicle on the same tick (the worst case)")
      ->check(CLI::IsMember({"spread", "burst"}));
  app.add_flag("--find-max", find_max, "ramp the rate by --ramp until p99 exceeds --p99-bound-us or answers are lost");
  app.add_option("--p99-bound-us", p99_bound_us, "p99 bound for --find-max");
  app.add_option("--ramp", ramp, "rate factor between --find-max steps")->check(CLI::Range(1.05, 10.0));
  app.add_option("--max-steps", max_steps, "steps of --find-max");
  app.add_flag("--echo", echo, "measure against `curbside-dds-probe echo` (no inference) instead of curbsided");
  app.add_option("--service-pid", service_pid, "pid of curbsided (or the echo) for its CPU use");
  app.add_option("--csv", csv_path, "append one row per step");
  app.add_option("--seed", seed, "feature sampler seed");
  app.add_option("--replay", replay_tree, "take the features from this PSI-format tree's windows (bundle extractor) instead");
  app.add_option("--wait-match-s", wait_match_s, "wait this long for the peer");
  app.add_option("--profile", profile, "participant profile XML (default $CURBSIDE_DDS_PROFILE)");
  app.add_option("--domain", domain, "DDS domain (default $CURBSIDE_DDS_DOMAIN)");
  std::vector<std::string> partitions;
  app.add_option("--partition", partitions, "DDS partition of this client's shard (repeatable; default: none)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "curbside-load: %s (see --help)\n", e.what());
    return 2;
  }
  auto fail = [](const Status& s) { std::fprintf(stderr, "curbside-load: %s\n", s.to_string().c_str()); return 1; };
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  auto bundle = load_bundle(model);
  if (!bundle) return fail(bundle.status());
  auto sampler = FeatureSampler::from_bundle(*bundle, seed);
  if (!sampler) return fail(sampler.status());
  auto participant = make_client_participant({"curbside-load", profile, domain, partitions});
  if (!participant) return fail(participant.status());

  Shared shared;
  shared.got.resize(static_cast<size_t>(vehicles));
  shared.measured_from.assign(static_cast<size_t>(vehicles), UINT64_MAX);  // everything is warm-up until measured
  shared.warm.assign(static_cast<size_t>(vehicles), 0);
  std::unique_ptr<FeaturePublisher> pub;
  std::unique_ptr<curbside::dds::Writer<msg::FeatureFramePubSubType>> echo_writer;
  std::unique_ptr<IntentSubscriber::Handle> intent_sub;
  std::unique_ptr<Subscription<msg::FeatureFramePubSubType>> echo_sub;
  std::unique_ptr<StatusSubscriber::Handle> status_sub;
  const auto wait = std::chrono::milliseconds(static_cast<long>(wait_match_s * 1000));
  if (echo) {
    auto w = curbside::dds::Writer<msg::FeatureFramePubSubType>::create(**participant, curbside::dds::kProbeFramesTopic, "curbside_probe_reliable_writer");
    if (!w) return fail(w.status());
    echo_writer = std::move(*w);
    auto s = Subscription<msg::FeatureFramePubSubType>::create(
        **participant, curbside::dds::kProbeEchoTopic, "curbside_probe_reliable_reader", [&](const msg::FeatureFrame& f) {
          shared.on_answer(f.vehicle_id(), f.frame_seq(), f.source_stamp_ns(), msg::STATUS_OK);
        });
    if (!s) return fail(s.status());
    echo_sub = std::move(*s);
    if (!echo_writer->wait_for_matched(1, wait) || !echo_sub->wait_for_matched(1, wait)) {
      return fail(unavailable("no `curbside-dds-probe echo` matched"));
    }
  } else {
    auto p = FeaturePublisher::create(**participant, &bundle->schema);
    if (!p) return fail(p.status());
    pub = std::move(*p);
    auto s = IntentSubscriber::create(**participant, [&](const msg::IntentFrame& f) {
      shared.on_answer(f.vehicle_id(), f.frame_seq(), f.source_stamp_ns(), f.status());
    });
    if (!s) return fail(s.status());
    intent_sub = std::move(*s);
    auto st = StatusSubscriber::create(**participant, [&](const msg::ServiceStatus& x) {
      std::lock_guard<std::mutex> lock(shared.mu);
      shared.status = {x.received(), x.answered(), x.invalid(), x.expired(), x.shed(), x.skipped(), x.stamp_ns(), true};
    });
    if (!st) return fail(st.status());
    status_sub = std::move(*st);
    if (!pub->wait_for_matched(1, wait) || !intent_sub->wait_for_matched(1, wait)) {
      return fail(unavailable("no curbsided matched curbside/features and curbside/intent"));
    }
  }
  // One pre-built frame per vehicle; each send refreshes seq and stamp (the features stay fixed
  // per vehicle: the service's cost does not depend on the values).
  std::vector<msg::FeatureFrame> frames(static_cast<size_t>(vehicles));
  // With --replay, pedestrian k of vehicle v is window (v * P + k) mod |windows| of the tree.
  std::vector<msg::PedestrianFeatures> replayed;
  if (!replay_tree.empty()) {
    auto builder = FrameBuilder::from_bundle(*bundle);
    if (!builder) return fail(builder.status());
    auto ds = data::read_psi_tree(replay_tree);
    if (!ds) return fail(ds.status());
    if (ds->windows.empty()) return fail(invalid_argument(replay_tree + ": no 15-frame window"));
    const size_t want = std::min(ds->windows.size(), static_cast<size_t>(vehicles) * static_cast<size_t>(pedestrians));
    std::vector<data::FeatureExtractor::VideoCache> caches;
    for (const auto& v : ds->videos) caches.push_back(builder->extractor().prepare(v));
    for (size_t i = 0; i < want; ++i) {
      const auto& w = ds->windows[i];
      builder->begin(0, 0, 0);
      if (auto st = builder->add(0, data::WindowView(*ds, w), caches[static_cast<size_t>(w.video)]); !st.ok()) return fail(st);
      replayed.push_back(builder->frame().pedestrians()[0]);
    }
  }
  for (int v = 0; v < vehicles; ++v) {
    auto& f = frames[static_cast<size_t>(v)];
    f.vehicle_id(static_cast<uint32_t>(v));
    f.schema_hash(bundle->schema.hash());
    f.pedestrians().resize(static_cast<size_t>(pedestrians));
    for (int p = 0; p < pedestrians; ++p) {
      auto& ped = f.pedestrians()[static_cast<size_t>(p)];
      if (!replayed.empty()) ped = replayed[static_cast<size_t>(v * pedestrians + p) % replayed.size()];
      else sampler->fill(ped);
      ped.track_id(static_cast<uint32_t>(p + 1));
    }
  }
  std::vector<uint64_t> seq(static_cast<size_t>(vehicles), 0);
  auto send = [&](int v) {
    auto& f = frames[static_cast<size_t>(v)];
    f.frame_seq(seq[static_cast<size_t>(v)]++);
    f.source_stamp_ns(curbside::dds::now_ns());
    const Status s = echo ? echo_writer->write(f) : pub->publish(f);
    if (!s.ok()) --seq[static_cast<size_t>(v)];
    return s.ok();
  };

  // Start-up handshake. Discovery is asymmetric: our writer can see the match before the
  // service's reader has matched it back, and a VOLATILE frame written in that window is lost
  // (shared/dds/NOTES.md). So every vehicle sends warm-up frames, every 100 ms, until one is
  // answered: then both directions are known to work for it. Warm-up answers are never counted.
  {
    const auto until = std::chrono::steady_clock::now() + wait;
    int cold = vehicles;
    while (cold > 0 && !g_stop) {
      if (std::chrono::steady_clock::now() > until) {
        return fail(unavailable(std::to_string(cold) + " of " + std::to_string(vehicles) +
                                " vehicles got no answer to a warm-up frame within --wait-match-s"));
      }
      std::vector<uint8_t> warm;
      {
        std::lock_guard<std::mutex> lock(shared.mu);
        warm = shared.warm;
      }
      cold = 0;
      for (int v = 0; v < vehicles; ++v) {
        if (warm[static_cast<size_t>(v)]) continue;
        ++cold;
        (void)send(v);
      }
      if (cold > 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    std::lock_guard<std::mutex> lock(shared.mu);
    for (int v = 0; v < vehicles; ++v) shared.measured_from[static_cast<size_t>(v)] = seq[static_cast<size_t>(v)];
  }
  const uint64_t warm_ns = curbside::dds::now_ns();

  auto snapshot_status = [&](uint64_t after_ns, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      {
        std::lock_guard<std::mutex> lock(shared.mu);
        if (shared.status.seen && shared.status.stamp_ns > after_ns) return shared.status;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::lock_guard<std::mutex> lock(shared.mu);
    return shared.status;
  };

  std::ofstream csv;
  if (!csv_path.empty()) {
    const bool fresh = !std::ifstream(csv_path).good();
    csv.open(csv_path, std::ios::app);
    if (!csv) return fail(not_found(csv_path + ": cannot open for writing"));
    if (fresh) {
      csv << "mode,schedule,vehicles,pedestrians,rate_hz,seconds,sent,answers,lost,ok,expired,overloaded,invalid,other,"
             "p50_us,p90_us,p99_us,p999_us,max_us,client_cpu_pct,service_cpu_pct,svc_received,svc_answered,"
             "svc_expired,svc_shed,svc_skipped\n";
    }
  }

  auto run_step = [&](double hz) {
    Step r;
    r.rate_hz = hz;
    Counters before;
    if (!echo) before = snapshot_status(warm_ns, std::chrono::milliseconds(3000));  // a status after the warm-up
    {
      std::lock_guard<std::mutex> lock(shared.mu);
      shared.latency_us.clear();
      shared.answers = shared.duplicates = shared.ok = shared.expired = shared.overloaded = shared.invalid = shared.other = 0;
    }
    const double cpu0 = cpu_seconds_self(), scpu0 = cpu_seconds_pid(service_pid);
    const auto t0 = std::chrono::steady_clock::now();
    const auto period = std::chrono::duration<double>(1.0 / hz);
    const long ticks = std::max(1L, static_cast<long>(hz * duration_s));
    const bool spread = schedule == "spread";
    auto at = [&](double periods) { return t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * periods); };
    for (long k = 0; k < ticks && !g_stop; ++k) {
      std::this_thread::sleep_until(at(static_cast<double>(k)));
      for (int v = 0; v < vehicles; ++v) {
        if (spread && v > 0) std::this_thread::sleep_until(at(static_cast<double>(k) + static_cast<double>(v) / vehicles));
        r.sent += send(v) ? 1 : 0;
      }
    }
    const auto t_end = std::chrono::steady_clock::now();
    const uint64_t end_ns = curbside::dds::now_ns();
    // Drain: until every answer arrived or 2 s without progress.
    uint64_t last = 0;
    auto last_change = std::chrono::steady_clock::now();
    while (!g_stop) {
      uint64_t a;
      { std::lock_guard<std::mutex> lock(shared.mu); a = shared.answers; }
      if (a >= r.sent) break;
      if (a != last) { last = a; last_change = std::chrono::steady_clock::now(); }
      if (std::chrono::steady_clock::now() - last_change > std::chrono::seconds(2)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    r.seconds = std::chrono::duration<double>(t_end - t0).count();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.client_cpu_pct = 100.0 * (cpu_seconds_self() - cpu0) / wall;
    const double scpu1 = cpu_seconds_pid(service_pid);
    if (scpu0 >= 0 && scpu1 >= 0) {
      r.service_cpu_s = scpu1 - scpu0;
      r.service_cpu_pct = 100.0 * r.service_cpu_s / wall;
    }
    if (!echo) {
      const Counters after = snapshot_status(end_ns, std::chrono::milliseconds(3000));
      r.svc = {after.received - before.received, after.answered - before.answered, after.invalid - before.invalid,
               after.expired - before.expired, after.shed - before.shed, after.skipped - before.skipped, 0, after.seen};
    }
    std::lock_guard<std::mutex> lock(shared.mu);
    r.answers = shared.answers;
    r.ok = shared.ok;
    r.expired = shared.expired;
    r.overloaded = shared.overloaded;
    r.invalid = shared.invalid;
    r.other = shared.other;
    r.duplicates = shared.duplicates;
    r.p50 = shared.latency_us.percentile(0.5);
    r.p90 = shared.latency_us.percentile(0.9);
    r.p99 = shared.latency_us.percentile(0.99);
    r.p999 = shared.latency_us.percentile(0.999);
    r.max = shared.latency_us.max();
    return r;
  };

  auto report = [&](const Step& r) {
    const uint64_t lost = r.sent > r.answers ? r.sent - r.answers : 0;
    std::printf("%s %d veh x %d ped @ %.1f Hz (%s), %.1f s: sent %llu, answered %llu, lost %llu, OK %llu, expired %llu, "
                "overloaded %llu, invalid %llu; latency p50 %.0f p90 %.0f p99 %.0f p99.9 %.0f max %.0f us; "
                "cpu client %.0f%%",
                echo ? "echo" : "service", vehicles, pedestrians, r.rate_hz, schedule.c_str(), r.seconds,
                static_cast<unsigned long long>(r.sent), static_cast<unsigned long long>(r.answers),
                static_cast<unsigned long long>(lost), static_cast<unsigned long long>(r.ok),
                static_cast<unsigned long long>(r.expired), static_cast<unsigned long long>(r.overloaded),
                static_cast<unsigned long long>(r.invalid), r.p50, r.p90, r.p99, r.p999, r.max, r.client_cpu_pct);
    if (r.service_cpu_pct >= 0) std::printf(", peer %.0f%%", r.service_cpu_pct);
    if (!echo) {
      std::printf("; service counters over the step: received %llu, answered %llu, expired %llu, shed %llu, skipped %llu",
                  static_cast<unsigned long long>(r.svc.received), static_cast<unsigned long long>(r.svc.answered),
                  static_cast<unsigned long long>(r.svc.expired), static_cast<unsigned long long>(r.svc.shed),
                  static_cast<unsigned long long>(r.svc.skipped));
    }
    std::printf("\n");
    std::fflush(stdout);
    if (csv.is_open()) {
      csv << (echo ? "echo" : "service") << ',' << schedule << ',' << vehicles << ',' << pedestrians << ',' << r.rate_hz << ',' << r.seconds
          << ',' << r.sent << ',' << r.answers << ',' << lost << ',' << r.ok << ',' << r.expired << ',' << r.overloaded
          << ',' << r.invalid << ',' << r.other << ',' << r.p50 << ',' << r.p90 << ',' << r.p99 << ',' << r.p999 << ','
          << r.max << ',' << r.client_cpu_pct << ',' << r.service_cpu_pct << ',' << r.svc.received << ','
          << r.svc.answered << ',' << r.svc.expired << ',' << r.svc.shed << ',' << r.svc.skipped << '\n';
      csv.flush();
    }
  };

  if (!find_max) {
    const Step r = run_step(rate_hz);
    report(r);
    return g_stop ? 1 : 0;
  }
  Step best;  // the highest good step; rate_hz 0 = none
  double hz = rate_hz;
  for (int i = 0; i < max_steps && !g_stop; ++i, hz *= ramp) {
    const Step r = run_step(hz);
    report(r);
    const bool lost = r.answers + r.sent / 1000 < r.sent;
    const bool bad = r.ok + r.ok / 1000 + 1 < r.answers;
    if (r.p99 > p99_bound_us || lost || bad) break;
    best = r;
  }
  if (best.rate_hz > 0) {
    const double ped_per_s = best.rate_hz * vehicles * pedestrians;
    std::printf("find-max: highest rate with p99 <= %.0f us and every frame answered OK: %.1f Hz per vehicle = %.0f frames/s = %.0f pedestrians/s",
                p99_bound_us, best.rate_hz, best.rate_hz * vehicles, ped_per_s);
    // Per CPU-second of the peer: what the service does with the CPU it got, which on a machine
    // shared with this generator is less than all of its cores. Answered OK over the step and its
    // drain, against the peer's CPU time over the same interval.
    if (best.service_cpu_s > 0) {
      std::printf("; peer cpu %.0f%%, %.0f pedestrians answered per peer CPU-second", best.service_cpu_pct,
                  static_cast<double>(best.ok) * pedestrians / best.service_cpu_s);
    }
    std::printf("; client cpu %.0f%%\n", best.client_cpu_pct);
  } else {
    std::printf("find-max: even %.1f Hz missed the bound\n", rate_hz);
  }
  return 0;
}
