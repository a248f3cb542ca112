// curbside-load: the multi-vehicle load generator. V vehicles x P pedestrians x R Hz for T
// seconds against curbsided (or, with --echo, against `curbside-dds-probe echo`, a bare DDS echo
// with no inference). Features are drawn from the bundle's training distribution
// (clients/feature_sampler.hpp), or with --replay TREE computed from a PSI-format tree's windows; with
// --observations the vehicles send raw observations of walking pedestrians instead
// (clients/walking_pedestrians.hpp) and the service featurises them. Measures end-to-end
// latency (source stamp -> answer receipt), loss, non-OK answers, client and service CPU, and the service's own status
// counters over the same interval. --find-max ramps the rate until p99 exceeds a bound.
//   curbside-load --model BUNDLE --vehicles 10 --pedestrians 20 --rate-hz 30 --duration-s 10 --csv out.csv
// The pieces, in the order main() runs them: LoadOptions (parse_options), LoadPeer (the DDS
// connection and where the answers go: AnswerTally), a VehicleSource (VehicleFrames from
// build_frames, or VehicleObservations), warm_up(),
// StepRunner (one step: LoadStep), StepReporter (its stdout line and CSV row), run_find_max().
#include <sys/resource.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "curbside/clients/answer_tally.hpp"
#include "curbside/clients/client_participant.hpp"
#include "curbside/clients/feature_publisher.hpp"
#include "curbside/clients/feature_sampler.hpp"
#include "curbside/clients/frame_builder.hpp"
#include "curbside/clients/load_step.hpp"
#include "curbside/clients/observation_publisher.hpp"
#include "curbside/clients/subscription.hpp"
#include "curbside/clients/walking_pedestrians.hpp"
#include "curbside/data/psi_reader.hpp"
#include "curbside/dds/probe_frames.hpp"
#include "curbside/dds/writer.hpp"
#include "curbside/model/bundle.hpp"

namespace {

using namespace curbside;
using namespace curbside::client;
using ProbeWriter = curbside::dds::Writer<msg::FeatureFramePubSubType>;
using ProbeSubscription = Subscription<msg::FeatureFramePubSubType>;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

int fail(const Status& s) {
  std::fprintf(stderr, "curbside-load: %s\n", s.to_string().c_str());
  return 1;
}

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
    if (field == 15) {
      st = std::stod(tok);
      break;
    }
  }
  return (ut + st) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// ---- options ------------------------------------------------------------------------------------

struct LoadOptions {
  std::string model, profile, csv_path, replay_tree;
  int vehicles = 10, pedestrians = 20, domain = -1, service_pid = 0, max_steps = 8;
  double rate_hz = 30, duration_s = 10, p99_bound_us = 3000, ramp = 1.5, wait_match_s = 15;
  bool find_max = false, echo = false, observations = false;
  std::string schedule = "spread";
  uint32_t seed = 1;
  std::vector<std::string> partitions;

  std::chrono::milliseconds wait_match() const {
    return std::chrono::milliseconds(static_cast<long>(wait_match_s * 1000));
  }
  LoadShape shape() const { return {echo, schedule, vehicles, pedestrians, observations}; }
};

// The exit code when the tool should stop here (0 after --help, 2 for a bad command line).
std::optional<int> parse_options(int argc, char** argv, LoadOptions& o) {
  CLI::App app{"curbside-load: V vehicles x P pedestrians x R Hz against curbsided (or a bare DDS echo)"};
  app.add_option("--model", o.model, "model bundle (schema hash and the training distribution)")->required();
  app.add_option("--vehicles", o.vehicles, "vehicles (keyed instances)")->check(CLI::Range(1, 2048));
  app.add_option("--pedestrians", o.pedestrians, "pedestrians per frame")->check(CLI::Range(1, 64));
  app.add_option("--rate-hz", o.rate_hz, "frames per second per vehicle (start rate with --find-max)")
      ->check(CLI::PositiveNumber);
  app.add_option("--duration-s", o.duration_s, "seconds per step")->check(CLI::PositiveNumber);
  app.add_option("--schedule", o.schedule,
                 "spread: vehicle v sends at phase v/V of each period, as unsynchronised cameras do; "
                 "burst: every vehicle on the same tick (the worst case)")
      ->check(CLI::IsMember({"spread", "burst"}));
  app.add_flag("--find-max", o.find_max,
               "ramp the rate by --ramp until p99 exceeds --p99-bound-us or answers are lost");
  app.add_option("--p99-bound-us", o.p99_bound_us, "p99 bound for --find-max");
  app.add_option("--ramp", o.ramp, "rate factor between --find-max steps")->check(CLI::Range(1.05, 10.0));
  app.add_option("--max-steps", o.max_steps, "steps of --find-max");
  auto* echo =
      app.add_flag("--echo", o.echo, "measure against `curbside-dds-probe echo` (no inference) instead of curbsided");
  app.add_option("--service-pid", o.service_pid, "pid of curbsided (or the echo) for its CPU use");
  app.add_option("--csv", o.csv_path, "append one row per step");
  app.add_option("--seed", o.seed, "feature sampler seed");
  auto* replay = app.add_option("--replay", o.replay_tree,
                                "take the features from this PSI-format tree's windows (bundle extractor) instead");
  auto* observations =
      app.add_flag("--observations", o.observations,
                   "send raw observations of pedestrians walking across the image on curbside/observations "
                   "(the service featurises them; each track holds a window from its 15th frame on)");
  app.add_option("--wait-match-s", o.wait_match_s, "wait this long for the peer");
  app.add_option("--profile", o.profile, "participant profile XML (default $CURBSIDE_DDS_PROFILE)");
  app.add_option("--domain", o.domain, "DDS domain (default $CURBSIDE_DDS_DOMAIN)");
  app.add_option("--partition", o.partitions, "DDS partition of this client's shard (repeatable; default: none)");
  observations->excludes(replay)->excludes(echo);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "curbside-load: %s (see --help)\n", e.what());
    return 2;
  }
  return std::nullopt;
}

// ---- the peer -----------------------------------------------------------------------------------

// The peer under load: curbsided (frames on curbside/features, answers on curbside/intent, its
// counters on curbside/status) or, with --echo, `curbside-dds-probe echo` (probe frames, echoed
// back: every echo counts as an OK answer). Answers go to the tally on the subscriptions' threads.
// Thread safety: send() from one thread; status_after() from any. The tally must outlive the peer.
class LoadPeer {
 public:
  // Creates the writer and readers and waits up to `wait` for the peer to match them.
  [[nodiscard]] static Result<std::unique_ptr<LoadPeer>> connect(curbside::dds::Participant& participant,
                                                                 const Bundle& bundle, const LoadShape& shape,
                                                                 std::chrono::milliseconds wait, AnswerTally& tally) {
    std::unique_ptr<LoadPeer> peer(new LoadPeer(tally));
    Status s = shape.echo ? peer->connect_echo(participant, wait)
                          : peer->connect_service(participant, bundle, shape.observations, wait);
    if (!s.ok()) return s;
    return peer;
  }

  [[nodiscard]] Status send(const msg::FeatureFrame& f) {
    return echo_writer_ ? echo_writer_->write(f) : pub_->publish(f);
  }
  [[nodiscard]] Status send(uint32_t vehicle, uint64_t frame_seq, const data::ObservationFrame& f) {
    return observations_->publish(vehicle, frame_seq, f);
  }

  // The service's counters from the first status stamped after `after_ns`, or the latest one
  // (seen false if none) once `timeout` has passed.
  ServiceCounters status_after(uint64_t after_ns, std::chrono::milliseconds timeout) const {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      {
        std::lock_guard<std::mutex> lock(status_mu_);
        if (status_.seen && status_.stamp_ns > after_ns) return status_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::lock_guard<std::mutex> lock(status_mu_);
    return status_;
  }

 private:
  explicit LoadPeer(AnswerTally& tally) : tally_(tally) {}

  Status connect_echo(curbside::dds::Participant& participant, std::chrono::milliseconds wait) {
    auto w = ProbeWriter::create(participant, curbside::dds::kProbeFramesTopic, "curbside_probe_reliable_writer");
    if (!w) return w.status();
    echo_writer_ = std::move(*w);
    auto s = ProbeSubscription::create(participant, curbside::dds::kProbeEchoTopic, "curbside_probe_reliable_reader",
                                       [this](const msg::FeatureFrame& f) {
                                         tally_.on_answer(f.vehicle_id(), f.frame_seq(), f.source_stamp_ns(),
                                                          msg::STATUS_OK, curbside::dds::now_ns());
                                       });
    if (!s) return s.status();
    echo_sub_ = std::move(*s);
    if (!echo_writer_->wait_for_matched(1, wait) || !echo_sub_->wait_for_matched(1, wait)) {
      return unavailable("no `curbside-dds-probe echo` matched");
    }
    return {};
  }

  Status connect_service(curbside::dds::Participant& participant, const Bundle& bundle, bool observations,
                         std::chrono::milliseconds wait) {
    if (observations) {
      auto o = ObservationPublisher::create(participant);
      if (!o) return o.status();
      observations_ = std::move(*o);
    } else {
      auto p = FeaturePublisher::create(participant, &bundle.schema);
      if (!p) return p.status();
      pub_ = std::move(*p);
    }
    auto s = IntentSubscriber::create(participant, [this](const msg::IntentFrame& f) {
      const uint64_t now = curbside::dds::now_ns();
      const ServiceStamps stamps{f.receive_stamp_ns(), f.infer_stamp_ns(), f.publish_stamp_ns()};
      tally_.on_answer(f.vehicle_id(), f.frame_seq(), f.source_stamp_ns(), f.status(), now, &stamps);
    });
    if (!s) return s.status();
    intent_sub_ = std::move(*s);
    auto st = StatusSubscriber::create(participant, [this](const msg::ServiceStatus& x) {
      std::lock_guard<std::mutex> lock(status_mu_);
      status_ = service_counters(x);
    });
    if (!st) return st.status();
    status_sub_ = std::move(*st);
    const bool writer_matched =
        observations ? observations_->wait_for_matched(1, wait) : pub_->wait_for_matched(1, wait);
    if (!writer_matched || !intent_sub_->wait_for_matched(1, wait)) {
      return unavailable(std::string("no curbsided matched ") +
                         (observations ? "curbside/observations" : "curbside/features") + " and curbside/intent");
    }
    return {};
  }

  AnswerTally& tally_;
  mutable std::mutex status_mu_;
  ServiceCounters status_;  // the latest curbside/status sample
  // Writers before readers: the readers' threads, which use everything above, are joined first.
  std::unique_ptr<FeaturePublisher> pub_;
  std::unique_ptr<ObservationPublisher> observations_;
  std::unique_ptr<ProbeWriter> echo_writer_;
  std::unique_ptr<IntentSubscriber::Handle> intent_sub_;
  std::unique_ptr<ProbeSubscription> echo_sub_;
  std::unique_ptr<StatusSubscriber::Handle> status_sub_;
};

// ---- the frames ---------------------------------------------------------------------------------

// What the vehicles send, one frame per call. A frame the peer's writer refused does not use up
// its seq.
class VehicleSource {
 public:
  virtual ~VehicleSource() = default;
  virtual bool send(int v, LoadPeer& peer) = 0;
  virtual int vehicles() const = 0;
  // Per vehicle, the frame_seq its next frame carries.
  virtual const std::vector<uint64_t>& next_seq() const = 0;
};

// One pre-built frame per vehicle; each send refreshes seq and stamp (the features stay fixed
// per vehicle: the service's cost does not depend on the values).
class VehicleFrames final : public VehicleSource {
 public:
  explicit VehicleFrames(std::vector<msg::FeatureFrame> frames)
      : frames_(std::move(frames)), next_seq_(frames_.size(), 0) {}

  bool send(int v, LoadPeer& peer) override {
    auto& f = frames_[static_cast<size_t>(v)];
    f.frame_seq(next_seq_[static_cast<size_t>(v)]);
    f.source_stamp_ns(curbside::dds::now_ns());
    const Status s = peer.send(f);
    if (s.ok()) ++next_seq_[static_cast<size_t>(v)];
    return s.ok();
  }
  int vehicles() const override { return static_cast<int>(frames_.size()); }
  const std::vector<uint64_t>& next_seq() const override { return next_seq_; }

 private:
  std::vector<msg::FeatureFrame> frames_;
  std::vector<uint64_t> next_seq_;
};

// --observations: each vehicle's walking pedestrians (seeded by --seed and the vehicle), one
// camera frame further at every send, so the service keeps real track histories. A frame the
// writer refused is skipped on the camera's grid too, as a dropped camera frame would be.
class VehicleObservations final : public VehicleSource {
 public:
  VehicleObservations(int vehicles, int pedestrians, uint32_t seed) : next_seq_(static_cast<size_t>(vehicles), 0) {
    for (int v = 0; v < vehicles; ++v) walkers_.emplace_back(pedestrians, seed * 7919u + static_cast<uint32_t>(v));
  }

  bool send(int v, LoadPeer& peer) override {
    const auto i = static_cast<size_t>(v);
    const data::ObservationFrame& f = walkers_[i].next(static_cast<int64_t>(curbside::dds::now_ns()));
    const bool ok = peer.send(static_cast<uint32_t>(v), next_seq_[i], f).ok();
    if (ok) ++next_seq_[i];
    return ok;
  }
  int vehicles() const override { return static_cast<int>(walkers_.size()); }
  const std::vector<uint64_t>& next_seq() const override { return next_seq_; }

 private:
  std::vector<WalkingPedestrians> walkers_;
  std::vector<uint64_t> next_seq_;
};

// --replay: the features of the tree's first min(|windows|, `want`) windows, one pedestrian each.
Result<std::vector<msg::PedestrianFeatures>> replay_pedestrians(const std::string& tree, const Bundle& bundle,
                                                                size_t want) {
  auto builder = FrameBuilder::from_bundle(bundle);
  if (!builder) return builder.status();
  auto ds = data::read_psi_tree(tree);
  if (!ds) return ds.status();
  if (ds->windows.empty()) return invalid_argument(tree + ": no 15-frame window");
  const size_t n = std::min(ds->windows.size(), want);
  std::vector<data::FeatureExtractor::VideoCache> caches;
  for (const auto& v : ds->videos) caches.push_back(builder->extractor().prepare(v));
  std::vector<msg::PedestrianFeatures> replayed;
  for (size_t i = 0; i < n; ++i) {
    const auto& w = ds->windows[i];
    builder->begin(0, 0, 0);
    if (auto st = builder->add(0, data::WindowView(*ds, w), caches[static_cast<size_t>(w.video)]); !st.ok()) return st;
    replayed.push_back(builder->frame().pedestrians()[0]);
  }
  return replayed;
}

// With --replay, pedestrian k of vehicle v is window (v * P + k) mod |windows| of the tree;
// otherwise its features are drawn from the sampler.
Result<VehicleFrames> build_frames(const LoadOptions& o, const Bundle& bundle, FeatureSampler& sampler) {
  std::vector<msg::PedestrianFeatures> replayed;
  if (!o.replay_tree.empty()) {
    auto r =
        replay_pedestrians(o.replay_tree, bundle, static_cast<size_t>(o.vehicles) * static_cast<size_t>(o.pedestrians));
    if (!r) return r.status();
    replayed = std::move(*r);
  }
  std::vector<msg::FeatureFrame> frames(static_cast<size_t>(o.vehicles));
  for (int v = 0; v < o.vehicles; ++v) {
    auto& f = frames[static_cast<size_t>(v)];
    f.vehicle_id(static_cast<uint32_t>(v));
    f.schema_hash(bundle.schema.hash());
    f.pedestrians().resize(static_cast<size_t>(o.pedestrians));
    for (int p = 0; p < o.pedestrians; ++p) {
      auto& ped = f.pedestrians()[static_cast<size_t>(p)];
      if (!replayed.empty())
        ped = replayed[static_cast<size_t>(v * o.pedestrians + p) % replayed.size()];
      else
        sampler.fill(ped);
      ped.track_id(static_cast<uint32_t>(p + 1));
    }
  }
  return VehicleFrames(std::move(frames));
}

// ---- the warm-up --------------------------------------------------------------------------------

// One warm-up frame to every vehicle not warm yet; returns how many were cold.
int send_to_cold_vehicles(VehicleSource& frames, LoadPeer& peer, const AnswerTally& tally) {
  const std::vector<uint8_t> warm = tally.warm();
  int cold = 0;
  for (int v = 0; v < frames.vehicles(); ++v) {
    if (warm[static_cast<size_t>(v)]) continue;
    ++cold;
    (void)frames.send(v, peer);
  }
  return cold;
}

// Start-up handshake. Discovery is asymmetric: our writer can see the match before the
// service's reader has matched it back, and a VOLATILE frame written in that window is lost
// (shared/dds/NOTES.md). So every vehicle sends warm-up frames, every 100 ms, until one is
// answered: then both directions are known to work for it. Warm-up answers are never counted:
// the tally measures from the frames sent after this.
Status warm_up(VehicleSource& frames, LoadPeer& peer, AnswerTally& tally, std::chrono::milliseconds wait) {
  const auto until = std::chrono::steady_clock::now() + wait;
  int cold = frames.vehicles();
  while (cold > 0 && !g_stop) {
    if (std::chrono::steady_clock::now() > until) {
      return unavailable(std::to_string(cold) + " of " + std::to_string(frames.vehicles()) +
                         " vehicles got no answer to a warm-up frame within --wait-match-s");
    }
    cold = send_to_cold_vehicles(frames, peer, tally);
    if (cold > 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  tally.start_measuring(frames.next_seq());
  return {};
}

// ---- one step -----------------------------------------------------------------------------------

// Runs steps: every vehicle sends at `hz` for --duration-s on the --schedule, then the answers
// are drained and the step's numbers collected.
class StepRunner {
 public:
  StepRunner(const LoadOptions& o, LoadPeer& peer, VehicleSource& frames, AnswerTally& tally, uint64_t warm_ns)
      : o_(o), peer_(peer), frames_(frames), tally_(tally), warm_ns_(warm_ns) {}

  LoadStep run(double hz) {
    LoadStep r;
    r.rate_hz = hz;
    ServiceCounters before;
    if (!o_.echo) before = peer_.status_after(warm_ns_, std::chrono::milliseconds(3000));  // a status after the warm-up
    tally_.clear_step();
    const double cpu0 = cpu_seconds_self(), scpu0 = cpu_seconds_pid(o_.service_pid);
    const auto t0 = std::chrono::steady_clock::now();
    r.sent = send_for_the_step(hz, t0);
    const auto t_end = std::chrono::steady_clock::now();
    const uint64_t end_ns = curbside::dds::now_ns();
    drain(r.sent);
    r.seconds = std::chrono::duration<double>(t_end - t0).count();
    measure_cpu(r, t0, cpu0, scpu0);
    if (!o_.echo) r.service = counters_delta(before, peer_.status_after(end_ns, std::chrono::milliseconds(3000)));
    r.answers = tally_.summary();
    return r;
  }

 private:
  // Tick k at t0 + k periods; with --schedule spread vehicle v sends v/V of a period after it.
  // Returns the frames written.
  uint64_t send_for_the_step(double hz, std::chrono::steady_clock::time_point t0) {
    const auto period = std::chrono::duration<double>(1.0 / hz);
    const long ticks = std::max(1L, static_cast<long>(hz * o_.duration_s));
    const bool spread = o_.schedule == "spread";
    auto at = [&](double periods) {
      return t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * periods);
    };
    uint64_t sent = 0;
    for (long k = 0; k < ticks && !g_stop; ++k) {
      std::this_thread::sleep_until(at(static_cast<double>(k)));
      for (int v = 0; v < o_.vehicles; ++v) {
        if (spread && v > 0)
          std::this_thread::sleep_until(at(static_cast<double>(k) + static_cast<double>(v) / o_.vehicles));
        sent += frames_.send(v, peer_) ? 1 : 0;
      }
    }
    return sent;
  }

  // Until every answer arrived or 2 s without progress.
  void drain(uint64_t sent) const {
    uint64_t last = 0;
    auto last_change = std::chrono::steady_clock::now();
    while (!g_stop) {
      const uint64_t a = tally_.answers();
      if (a >= sent) break;
      if (a != last) {
        last = a;
        last_change = std::chrono::steady_clock::now();
      }
      if (std::chrono::steady_clock::now() - last_change > std::chrono::seconds(2)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  // Client and peer CPU over the step and its drain (wall time from t0 to now).
  void measure_cpu(LoadStep& r, std::chrono::steady_clock::time_point t0, double cpu0, double scpu0) const {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.client_cpu_pct = 100.0 * (cpu_seconds_self() - cpu0) / wall;
    const double scpu1 = cpu_seconds_pid(o_.service_pid);
    if (scpu0 >= 0 && scpu1 >= 0) {
      r.service_cpu_s = scpu1 - scpu0;
      r.service_cpu_pct = 100.0 * r.service_cpu_s / wall;
    }
  }

  const LoadOptions& o_;
  LoadPeer& peer_;
  VehicleSource& frames_;
  AnswerTally& tally_;
  uint64_t warm_ns_;  // a status stamped after this was sent after the warm-up
};

// ---- reporting ----------------------------------------------------------------------------------

// One line per step on stdout (bench/service-ab reads "latency p50 .. p90 .. p99 .." and
// "peer N%"), and with --csv one row appended per step.
class StepReporter {
 public:
  explicit StepReporter(LoadShape shape) : shape_(std::move(shape)) {}

  // Appends to `path` (empty: no CSV), writing the header first if the file is new.
  Status open_csv(const std::string& path) {
    if (path.empty()) return {};
    const bool fresh = !std::ifstream(path).good();
    csv_.open(path, std::ios::app);
    if (!csv_) return not_found(path + ": cannot open for writing");
    if (fresh) write_load_csv_header(csv_);
    return {};
  }

  void report(const LoadStep& r) {
    print_line(r);
    if (csv_.is_open()) {
      write_load_csv_row(csv_, shape_, r);
      csv_.flush();
    }
  }

 private:
  void print_line(const LoadStep& r) const {
    const AnswerSummary& a = r.answers;
    std::printf(
        "%s %d veh x %d ped @ %.1f Hz (%s), %.1f s: sent %llu, answered %llu, lost %llu, OK %llu, expired %llu, "
        "overloaded %llu, invalid %llu; latency p50 %.0f p90 %.0f p99 %.0f p99.9 %.0f max %.0f us; "
        "cpu client %.0f%%",
        shape_.mode(), shape_.vehicles, shape_.pedestrians, r.rate_hz, shape_.schedule.c_str(), r.seconds,
        static_cast<unsigned long long>(r.sent), static_cast<unsigned long long>(a.count),
        static_cast<unsigned long long>(lost_answers(r)), static_cast<unsigned long long>(a.ok),
        static_cast<unsigned long long>(a.expired), static_cast<unsigned long long>(a.overloaded),
        static_cast<unsigned long long>(a.invalid), a.p50_us, a.p90_us, a.p99_us, a.p999_us, a.max_us,
        r.client_cpu_pct);
    if (r.service_cpu_pct >= 0) std::printf(", peer %.0f%%", r.service_cpu_pct);
    if (!shape_.echo) {
      std::printf(
          "; service counters over the step: received %llu, answered %llu, expired %llu, shed %llu, skipped %llu",
          static_cast<unsigned long long>(r.service.received), static_cast<unsigned long long>(r.service.answered),
          static_cast<unsigned long long>(r.service.expired), static_cast<unsigned long long>(r.service.shed),
          static_cast<unsigned long long>(r.service.skipped));
      // Where the OK answers' microseconds went (AnswerTally's stages, from the answers' stamps).
      if (a.stages[0].count > 0) {
        std::printf("; stages p50/p99 us:");
        for (int i = 0; i < static_cast<int>(Stage::count); ++i) {
          std::printf(" %s %.0f/%.0f", stage_name(static_cast<Stage>(i)), a.stages[i].p50_us, a.stages[i].p99_us);
        }
      }
    }
    std::printf("\n");
    std::fflush(stdout);
  }

  LoadShape shape_;
  std::ofstream csv_;
};

// ---- --find-max ---------------------------------------------------------------------------------

// The summary line (bench/service-ab reads what follows "OK: "); best.rate_hz 0: no step was good.
void print_find_max(const LoadOptions& o, const LoadStep& best) {
  if (!(best.rate_hz > 0)) {
    std::printf("find-max: even %.1f Hz missed the bound\n", o.rate_hz);
    return;
  }
  const double ped_per_s = best.rate_hz * o.vehicles * o.pedestrians;
  std::printf(
      "find-max: highest rate with p99 <= %.0f us and every frame answered OK: %.1f Hz per vehicle = %.0f frames/s = "
      "%.0f pedestrians/s",
      o.p99_bound_us, best.rate_hz, best.rate_hz * o.vehicles, ped_per_s);
  // Per CPU-second of the peer: what the service does with the CPU it got, which on a machine
  // shared with this generator is less than all of its cores. Answered OK over the step and its
  // drain, against the peer's CPU time over the same interval.
  if (best.service_cpu_s > 0) {
    std::printf("; peer cpu %.0f%%, %.0f pedestrians answered per peer CPU-second", best.service_cpu_pct,
                static_cast<double>(best.answers.ok) * o.pedestrians / best.service_cpu_s);
  }
  std::printf("; client cpu %.0f%%\n", best.client_cpu_pct);
}

// Steps from --rate-hz, times --ramp each, until one misses the bound (find_max_accepts).
int run_find_max(const LoadOptions& o, StepRunner& runner, StepReporter& reporter) {
  LoadStep best;  // the highest good step; rate_hz 0 = none
  double hz = o.rate_hz;
  for (int i = 0; i < o.max_steps && !g_stop; ++i, hz *= o.ramp) {
    const LoadStep r = runner.run(hz);
    reporter.report(r);
    if (!find_max_accepts(r, o.p99_bound_us)) break;
    best = r;
  }
  print_find_max(o, best);
  return 0;
}

// ---- the run ------------------------------------------------------------------------------------

int run_load(const LoadOptions& o) {
  auto bundle = load_bundle(o.model);
  if (!bundle) return fail(bundle.status());
  auto sampler = FeatureSampler::from_bundle(*bundle, o.seed);
  if (!sampler) return fail(sampler.status());
  auto participant = make_client_participant({"curbside-load", o.profile, o.domain, o.partitions});
  if (!participant) return fail(participant.status());
  AnswerTally tally(static_cast<size_t>(o.vehicles));
  auto peer = LoadPeer::connect(**participant, *bundle, o.shape(), o.wait_match(), tally);
  if (!peer) return fail(peer.status());
  std::unique_ptr<VehicleSource> source;
  if (o.observations) {
    source = std::make_unique<VehicleObservations>(o.vehicles, o.pedestrians, o.seed);
  } else {
    auto frames = build_frames(o, *bundle, *sampler);
    if (!frames) return fail(frames.status());
    source = std::make_unique<VehicleFrames>(std::move(*frames));
  }
  if (Status s = warm_up(*source, **peer, tally, o.wait_match()); !s.ok()) return fail(s);
  StepRunner runner(o, **peer, *source, tally, curbside::dds::now_ns());
  StepReporter reporter(o.shape());
  if (Status s = reporter.open_csv(o.csv_path); !s.ok()) return fail(s);
  if (o.find_max) return run_find_max(o, runner, reporter);
  reporter.report(runner.run(o.rate_hz));
  return g_stop ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  LoadOptions options;
  if (const std::optional<int> exit_code = parse_options(argc, argv, options)) return *exit_code;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return run_load(options);
}
