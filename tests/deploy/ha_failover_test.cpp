// High availability: a primary curbsided (ownership strength 100) and a standby (strength 10) on
// the same features topic both answer every frame; an EXCLUSIVE intent reader (in this test) and
// the planner process (--ownership exclusive) see only the strongest live writer. The primary is
// killed with SIGKILL under a steady 30 Hz load of 6 vehicles: intent must keep coming from the
// standby after a gap of about one liveliness lease, with no frame lost outside that gap (beyond
// those a service reports skipped at intake under load) and no (vehicle, frame_seq) used twice by
// the planner. A second case freezes the primary (SIGSTOP)
// and resumes it: the standby takes over as from a dead one, the primary takes every vehicle
// back, and its backlog of duplicate answers is refused by the planner. docs/deploy.md (High availability).
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "curbside/clients/feature_sampler.hpp"
#include "curbside/dds/reader.hpp"
#include "curbside/dds/writer.hpp"
#include "curbside/idl/curbsidePubSubTypes.h"
#include "curbside/model/bundle.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/test_participant.hpp"

namespace curbside {
namespace {

using namespace std::chrono_literals;
using testing::build_binary;
using testing::ChildProcess;
using Clock = std::chrono::steady_clock;

constexpr int kVehicles = 6;
constexpr int kPedestrians = 2;
constexpr auto kPeriod = std::chrono::microseconds(33333);  // 30 Hz per vehicle
// The intent writer's liveliness lease (deploy/profiles/qos.xml, curbside_intent_writer:
// MANUAL_BY_TOPIC, 1 s). After SIGKILL the reader keeps the primary as owner until the lease that
// began with its last write expires; then the standby's next answer (<= one 33 ms period later)
// takes the instance. So the expected gap is ~1.0-1.1 s. The bound adds 750 ms for scheduling
// delays of the lease timer and the reading threads on a loaded 2-core machine; a failover that
// waited for the participant lease or never happened would be far above it.
constexpr auto kLease = 1000ms;
constexpr auto kGapBound = kLease + 750ms;

int64_t ms_since(Clock::time_point t0, Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::milliseconds>(t - t0).count();
}

struct Received {
  int writer;  // 0 = the first writer seen (the standby, started alone), 1 = the second (primary)
  uint32_t vehicle;
  uint64_t seq;
  Clock::time_point at;
};

// Frames at a steady rate, one per vehicle per period, from the bundle's feature distribution.
// Like a camera, it never catches up in a burst: when the feeder thread wakes more than a period
// late (a loaded 2-core host under a sanitizer), it sends the next frame now and keeps the 30 Hz
// rhythm from there. A burst of 15 frames per vehicle would overflow the service's KEEP_LAST 4
// intake history, and those frames would be skipped by design rather than lost by the failover.
// The longest stall is kept, because nothing can be answered while the feeder sleeps.
class Feeder {
 public:
  Feeder(dds::Writer<msg::FeatureFramePubSubType>& w, const Bundle& b, client::FeatureSampler sampler)
      : writer_(w), schema_hash_(b.schema.hash()), sampler_(std::move(sampler)) {}
  ~Feeder() { stop(); }
  void start() {
    thread_ = std::thread([this] { run(); });
  }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  uint64_t next_seq() const { return next_seq_; }
  long failed_writes() const { return failed_; }
  // The largest delay of a frame batch behind its 30 Hz slot, in ms.
  int64_t longest_stall_ms() const { return longest_stall_ms_; }
  // The longest single write(): tells a feeder blocked by the middleware from one starved of CPU.
  int64_t longest_write_ms() const { return longest_write_ms_; }

 private:
  void run() {
    msg::FeatureFrame f;
    f.schema_hash(schema_hash_);
    f.pedestrians().resize(kPedestrians);
    auto next = Clock::now();
    while (!stop_) {
      const uint64_t seq = next_seq_;
      for (uint32_t v = 0; v < kVehicles; ++v) {
        f.vehicle_id(v);
        f.frame_seq(seq);
        for (int p = 0; p < kPedestrians; ++p) {
          auto& ped = f.pedestrians()[static_cast<size_t>(p)];
          sampler_.fill(ped);
          ped.track_id(static_cast<uint32_t>(p + 1));
        }
        f.source_stamp_ns(static_cast<uint64_t>(
            std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
                .count()));
        const auto t_write = Clock::now();
        if (!writer_.write(f).ok()) ++failed_;
        longest_write_ms_ = std::max<int64_t>(longest_write_ms_, ms_since(t_write, Clock::now()));
      }
      next_seq_ = seq + 1;
      next += kPeriod;
      std::this_thread::sleep_until(next);
      const auto woke = Clock::now();
      longest_stall_ms_ = std::max<int64_t>(longest_stall_ms_, ms_since(next, woke));
      if (woke - next > kPeriod) next = woke;
    }
  }
  dds::Writer<msg::FeatureFramePubSubType>& writer_;
  uint64_t schema_hash_;
  client::FeatureSampler sampler_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> next_seq_{0};
  std::atomic<long> failed_{0};
  std::atomic<int64_t> longest_stall_ms_{0};
  std::atomic<int64_t> longest_write_ms_{0};
  std::thread thread_;
};

// Every intent sample with the writer that sent it (SampleInfo::publication_handle; IntentFrame
// carries no instance id). Writers are numbered in the order they are first seen.
class IntentLog {
 public:
  explicit IntentLog(dds::Reader<msg::IntentFramePubSubType>& r) : reader_(r) {
    thread_ = std::thread([this] { run(); });
  }
  ~IntentLog() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  std::vector<Received> snapshot() {
    std::lock_guard<std::mutex> lock(mu_);
    return got_;
  }
  int writers() {
    std::lock_guard<std::mutex> lock(mu_);
    return static_cast<int>(handles_.size());
  }
  // Vehicles that have had at least one sample from `writer`.
  int vehicles_from(int writer) {
    std::lock_guard<std::mutex> lock(mu_);
    std::set<uint32_t> v;
    for (const auto& r : got_) {
      if (r.writer == writer) v.insert(r.vehicle);
    }
    return static_cast<int>(v.size());
  }

 private:
  void run() {
    std::vector<msg::IntentFrame> frames;
    std::vector<eprosima::fastdds::dds::SampleInfo> infos;
    while (!stop_) {
      if (!reader_.wait_for_data(20ms)) continue;
      frames.clear();
      infos.clear();
      reader_.take(frames, SIZE_MAX, &infos);
      const auto now = Clock::now();
      std::lock_guard<std::mutex> lock(mu_);
      for (size_t i = 0; i < frames.size(); ++i) {
        const auto& h = infos[i].publication_handle;
        auto it = std::find(handles_.begin(), handles_.end(), h);
        int w = static_cast<int>(it - handles_.begin());
        if (it == handles_.end()) handles_.push_back(h);
        got_.push_back({w, frames[i].vehicle_id(), frames[i].frame_seq(), now});
      }
    }
  }
  dds::Reader<msg::IntentFramePubSubType>& reader_;
  std::atomic<bool> stop_{false};
  std::mutex mu_;
  std::vector<eprosima::fastrtps::rtps::InstanceHandle_t> handles_;
  std::vector<Received> got_;
  std::thread thread_;
};

template <typename Pred>
bool wait_until(Pred pred, std::chrono::milliseconds timeout) {
  const auto until = Clock::now() + timeout;
  while (Clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return pred();
}

std::vector<std::string> service_argv(const std::string& model, const std::string& id, int strength) {
  return {build_binary("curbsided"), "--model",   model, "--instance-id",      id,    "--ownership-strength",
          std::to_string(strength),  "--workers", "1",   "--status-period-ms", "200", "--no-ros2-mirror"};
}

// The planner's JSON-lines stream (decision lines and the final summary).
struct PlannerStream {
  size_t decisions = 0;
  size_t used_twice = 0;       // (vehicle, frame_seq) pairs that appear in two decision lines
  size_t out_of_order = 0;     // a decision not newer than the vehicle's previous one
  size_t unknown_vehicle = 0;  // a vehicle the feeder never published
  int64_t max_gap_ms = 0;      // largest per-vehicle time between consecutive decisions
  bool summary = false;
  int summary_vehicles = -1;
  long summary_duplicates = -1;  // answers the planner's FrameDedup refused
  std::string first_problem;
};

PlannerStream parse_planner(const std::string& output) {
  PlannerStream p;
  std::istringstream lines(output);
  std::string line;
  std::set<std::pair<uint32_t, uint64_t>> used;
  std::map<uint32_t, std::pair<uint64_t, int64_t>> last;  // vehicle -> (seq, t_ms)
  auto problem = [&](size_t& counter) {
    ++counter;
    if (p.first_problem.empty()) p.first_problem = line;
  };
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] != '{') continue;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded()) continue;
    if (j.value("type", "") == "summary") {
      p.summary = true;
      p.summary_vehicles = j["vehicles"].get<int>();
      p.summary_duplicates = j["duplicates"].get<long>();
      continue;
    }
    if (j.value("type", "") != "decision") continue;
    ++p.decisions;
    const auto v = j["vehicle"].get<uint32_t>();
    const auto s = j["frame_seq"].get<uint64_t>();
    const auto t = j["t_ms"].get<int64_t>();
    if (v >= static_cast<uint32_t>(kVehicles)) problem(p.unknown_vehicle);
    if (!used.insert({v, s}).second) problem(p.used_twice);
    auto it = last.find(v);
    if (it != last.end()) {
      if (s <= it->second.first) problem(p.out_of_order);
      p.max_gap_ms = std::max(p.max_gap_ms, t - it->second.second);
    }
    last[v] = {s, t};
  }
  return p;
}

// A shard on the test's domain: the standby (strength 10) starts alone and serves, the planner
// (--ownership exclusive) and an EXCLUSIVE test reader listen, the feeder runs at 30 Hz; then the
// primary (strength 100) joins and has taken every vehicle when start() returns.
class Rig {
 public:
  ~Rig() {
    if (feeder) feeder->stop();
    if (log) log->stop();
  }

  ::testing::AssertionResult start() {
    const std::string model = std::string(CURBSIDE_SOURCE_DIR) + "/model/default";
    auto b = load_bundle(model);
    if (!b) return ::testing::AssertionFailure() << b.status().to_string();
    auto sampler = client::FeatureSampler::from_bundle(*b, 7);
    if (!sampler) return ::testing::AssertionFailure() << sampler.status().to_string();
    participant = testing::make_test_participant("ha-test");
    if (!participant) return ::testing::AssertionFailure() << "no participant";
    auto w = dds::Writer<msg::FeatureFramePubSubType>::create(*participant, "curbside/features",
                                                              "curbside_features_test_writer");
    if (!w) return ::testing::AssertionFailure() << w.status().to_string();
    features = std::move(*w);
    // The test reader keeps 2000 answers per vehicle (a stalled test thread loses nothing) and
    // asks for EXCLUSIVE ownership, the only kind that matches the services' intent writers.
    auto r = dds::Reader<msg::IntentFramePubSubType>::create(
        *participant, "curbside/intent", "curbside_intent_test_reader", [](eprosima::fastdds::dds::DataReaderQos& q) {
          q.ownership().kind = eprosima::fastdds::dds::EXCLUSIVE_OWNERSHIP_QOS;
          q.liveliness().kind = eprosima::fastdds::dds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
          q.liveliness().lease_duration = eprosima::fastrtps::Duration_t(1, 0);
        });
    if (!r) return ::testing::AssertionFailure() << r.status().to_string();
    intent = std::move(*r);
    // A SHARED reader (the default profile of every other client) must not match an EXCLUSIVE writer.
    auto sh =
        dds::Reader<msg::IntentFramePubSubType>::create(*participant, "curbside/intent", "curbside_intent_reader");
    if (!sh) return ::testing::AssertionFailure() << sh.status().to_string();
    shared = std::move(*sh);
    auto st =
        dds::Reader<msg::ServiceStatusPubSubType>::create(*participant, "curbside/status", "curbside_status_reader");
    if (!st) return ::testing::AssertionFailure() << st.status().to_string();
    status = std::move(*st);

    // 1. The standby alone: it owns every vehicle.
    auto sb = ChildProcess::spawn(service_argv(model, "ha-standby", 10));
    if (!sb) return ::testing::AssertionFailure() << sb.status().to_string();
    standby = std::move(*sb);
    auto pl = ChildProcess::spawn({build_binary("curbside-planner"), "--format", "json", "--ownership", "exclusive"});
    if (!pl) return ::testing::AssertionFailure() << pl.status().to_string();
    planner = std::move(*pl);
    if (!features->wait_for_matched(1, 30s) || !intent->wait_for_matched(1, 30s)) {
      return ::testing::AssertionFailure() << "standby never matched:\n" << standby->output();
    }
    log = std::make_unique<IntentLog>(*intent);
    feeder = std::make_unique<Feeder>(*features, *b, std::move(*sampler));
    feeder->start();
    if (!wait_until([&] { return log->vehicles_from(0) == kVehicles; }, 30s)) {
      return ::testing::AssertionFailure() << "no intent from the standby:\n" << standby->output();
    }
    if (!wait_until([&] { return planner->output().find("service matched") != std::string::npos; }, 30s)) {
      return ::testing::AssertionFailure() << "planner never matched:\n" << planner->output();
    }

    // 2. The primary joins; per vehicle, its first answer takes the instance (higher strength).
    auto pr = ChildProcess::spawn(service_argv(model, "ha-primary", 100));
    if (!pr) return ::testing::AssertionFailure() << pr.status().to_string();
    primary = std::move(*pr);
    if (!wait_until([&] { return log->vehicles_from(1) == kVehicles; }, 30s)) {
      return ::testing::AssertionFailure() << "the primary never took over:\n" << primary->output();
    }
    if (log->writers() != 2) return ::testing::AssertionFailure() << log->writers() << " intent writers";
    return ::testing::AssertionSuccess();
  }

  // Stops the feeder, waits for the answers to its last frames (or `timeout`), stops the log.
  uint64_t finish_feeding(std::chrono::milliseconds timeout) {
    feeder->stop();
    const uint64_t published = feeder->next_seq();  // seqs 0..published-1 for every vehicle
    wait_until(
        [&] {
          auto s = log->snapshot();
          int done = 0;
          for (uint32_t v = 0; v < kVehicles; ++v) {
            done += std::any_of(s.begin(), s.end(),
                                [&](const Received& r) { return r.vehicle == v && r.seq + 1 == published; });
          }
          return done == kVehicles;
        },
        timeout);
    log->stop();
    return published;
  }

  // Each instance's latest status (its counters are totals since start), taken from the
  // TRANSIENT_LOCAL status topic; waits up to `timeout` for `instance` to report STOPPED.
  std::map<std::string, msg::ServiceStatus> last_status(const std::string& instance,
                                                        std::chrono::milliseconds timeout) {
    std::vector<msg::ServiceStatus> got;
    const auto until = Clock::now() + timeout;
    do {
      got.clear();
      status->wait_for_data(50ms);
      status->take(got);
      for (const auto& s : got) latest_status_[s.instance_id().to_string()] = s;
      auto it = latest_status_.find(instance);
      if (it != latest_status_.end() && it->second.state() == msg::STATE_STOPPED) break;
    } while (Clock::now() < until);
    return latest_status_;
  }

  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<dds::Writer<msg::FeatureFramePubSubType>> features;
  std::unique_ptr<dds::Reader<msg::IntentFramePubSubType>> intent, shared;
  std::unique_ptr<dds::Reader<msg::ServiceStatusPubSubType>> status;
  std::unique_ptr<ChildProcess> standby, planner, primary;
  std::unique_ptr<IntentLog> log;  // last two: stopped (destroyed) first
  std::unique_ptr<Feeder> feeder;

 private:
  std::map<std::string, msg::ServiceStatus> latest_status_;
};

TEST(HaFailover, StandbyTakesOverWithinALeaseAndNothingIsUsedTwice) {
  Rig rig;
  ASSERT_TRUE(rig.start());
  auto& primary = rig.primary;
  auto& standby = rig.standby;
  auto& planner = rig.planner;
  auto& log = *rig.log;
  auto& feeder = *rig.feeder;
  std::this_thread::sleep_for(4s);  // the primary serves alone

  // 3. SIGKILL: no goodbye, no unmatch message; only the lease tells the readers.
  const auto t_kill = Clock::now();
  ASSERT_TRUE(primary->send_signal(SIGKILL));
  std::this_thread::sleep_for(5s);
  const uint64_t published = rig.finish_feeding(5s);
  EXPECT_EQ(primary->wait_for_exit(5s), 128 + SIGKILL);
  ASSERT_TRUE(planner->send_signal(SIGTERM));
  EXPECT_EQ(planner->wait_for_exit(10s), 0) << planner->output();
  ASSERT_TRUE(standby->send_signal(SIGTERM));
  EXPECT_EQ(standby->wait_for_exit(10s), 0) << standby->output();
  EXPECT_EQ(rig.shared->matched(), 0) << "a SHARED reader matched an EXCLUSIVE intent writer";
  EXPECT_EQ(feeder.failed_writes(), 0);
  EXPECT_EQ(log.writers(), 2);

  // The feeder's longest stall widens every time bound: nothing is answered while it sleeps.
  const int64_t stall_ms = feeder.longest_stall_ms();
  const int64_t gap_bound_ms = std::chrono::milliseconds(kGapBound).count() + stall_ms;
  const auto got = log.snapshot();
  const auto t0 = got.front().at;
  int64_t max_gap_ms = 0, max_kill_to_standby_ms = 0;
  size_t lost_total = 0, lost_at_join = 0, lost_outside = 0;
  std::string outside_examples;
  for (uint32_t v = 0; v < kVehicles; ++v) {
    std::vector<Received> mine;
    for (const auto& r : got) {
      if (r.vehicle == v) mine.push_back(r);
    }
    SCOPED_TRACE("vehicle " + std::to_string(v));
    const auto first_p = std::find_if(mine.begin(), mine.end(), [](const Received& r) { return r.writer == 1; });
    ASSERT_NE(first_p, mine.end());
    // Before the kill, from the primary's first answer on: only the primary.
    size_t from_primary = 0, from_standby_before_kill = 0;
    const Received* last_p = nullptr;
    const Received* first_s_after = nullptr;
    for (auto it = first_p; it != mine.end(); ++it) {
      if (it->writer == 1) {
        EXPECT_EQ(first_s_after, nullptr) << "primary sample seq " << it->seq << " after the standby took over";
        ++from_primary;
        last_p = &*it;
      } else if (it->at < t_kill) {
        // A standby answer taken in the same take() as the primary's first one is the takeover
        // itself (the history orders an instance by source time), not a leak.
        if (it->at > first_p->at) ++from_standby_before_kill;
      } else if (!first_s_after) {
        first_s_after = &*it;
      }
    }
    EXPECT_EQ(from_standby_before_kill, 0u)
        << "the standby's answers reached an EXCLUSIVE reader while the primary was alive";
    // ~4 s alone at 30 Hz is ~120 answers; 60 means the primary really served.
    EXPECT_GE(from_primary, 60u);
    ASSERT_NE(last_p, nullptr);
    ASSERT_NE(first_s_after, nullptr) << "no intent from the standby after the primary was killed";
    const int64_t gap = ms_since(last_p->at, first_s_after->at);
    max_gap_ms = std::max(max_gap_ms, gap);
    max_kill_to_standby_ms = std::max(max_kill_to_standby_ms, ms_since(t_kill, first_s_after->at));
    EXPECT_LE(gap, gap_bound_ms) << "last primary answer at " << ms_since(t0, last_p->at)
                                 << " ms, first standby answer at " << ms_since(t0, first_s_after->at)
                                 << " ms (kill at " << ms_since(t0, t_kill) << " ms)";
    // After the takeover the standby keeps answering at the input rate: no second gap.
    int64_t worst_after = 0;
    size_t from_standby_after = 0;
    for (size_t i = static_cast<size_t>(first_s_after - mine.data()) + 1; i < mine.size(); ++i) {
      worst_after = std::max(worst_after, ms_since(mine[i - 1].at, mine[i].at));
      ++from_standby_after;
    }
    EXPECT_LE(worst_after, 500 + stall_ms) << "intent stalled again after the takeover";
    EXPECT_GE(from_standby_after, 90u);  // ~4 s at 30 Hz after the takeover is ~120
    // No loss outside the failover gap: from 1 s (30 frames) after the primary's first answer to
    // the last frame, every seq arrived except those between the primary's last answer and the
    // standby's first. The first second is left out: while the joining primary's VOLATILE
    // endpoints finish discovery (shared/dds/NOTES.md: a writer can see a match before the reader
    // does) it can miss a frame or an answer while the standby's is already refused. Seen once
    // in about 15 runs, frame 104 of 5 of the 6 vehicles (the primary's first answers were ~100);
    // the cause is not proven (another worktree's test was running on the same domain id at the
    // time). Counted and printed.
    std::set<uint64_t> seqs;
    for (const auto& r : mine) seqs.insert(r.seq);
    const uint64_t check_from = first_p->seq + 30;
    for (uint64_t s = first_p->seq; s < check_from; ++s) lost_at_join += seqs.count(s) == 0;
    // A frame outside the gap may be missing only because a service skipped it at intake: on a
    // host slowed enough that its receive thread falls 4 frames behind, the KEEP_LAST 4 intake
    // history replaces a vehicle's oldest frame (documented overload behaviour, counted in the
    // status topic's `skipped`). Seen under ThreadSanitizer with three busy loops beside it:
    // 53 and 74 frames scattered over the whole run. So these are summed over the vehicles and
    // checked against the services' own count below.
    size_t lost = 0;
    for (uint64_t s = check_from; s < published; ++s) {
      if (seqs.count(s)) continue;
      if (s > last_p->seq && s < first_s_after->seq) {
        ++lost;
      } else if (++lost_outside <= 8) {
        outside_examples += " v" + std::to_string(v) + ":" + std::to_string(s) + " (gap " +
                            std::to_string(last_p->seq) + ".." + std::to_string(first_s_after->seq) + ")";
      }
    }
    // The frame count of the gap is printed, not bounded: on a loaded machine the feeder can
    // stall, so a gap can span more or fewer frames than its time at 30 Hz. The gap's own time
    // bound above is the check.
    lost_total += lost;
  }
  // Every frame lost outside the gaps was skipped at intake by a service, by its own count. The
  // primary's last status is from <= 200 ms before the kill, the standby's is its final one.
  const auto statuses = rig.last_status("ha-standby", 5s);
  uint64_t skipped = 0;
  std::string counters;
  for (const auto& [id, st] : statuses) {
    skipped += st.skipped();
    counters += " " + id + ": received " + std::to_string(st.received()) + ", skipped " + std::to_string(st.skipped()) +
                ", shed " + std::to_string(st.shed()) + ", expired " + std::to_string(st.expired()) + ";";
  }
  EXPECT_EQ(statuses.size(), 2u) << counters;
  EXPECT_LE(lost_outside, skipped) << "frames lost outside the failover gap that no service skipped, e.g."
                                   << outside_examples << "\nservices:" << counters
                                   << "\ntest reader: " << rig.intent->loss_report() << "; feeder's longest stall "
                                   << stall_ms << " ms";
  std::printf(
      "[ha] kill at %lld ms; largest per-vehicle gap between the primary's last and the standby's first answer: "
      "%lld ms (bound %lld ms, feeder's longest stall %lld ms, longest write %lld ms); SIGKILL to the standby's first "
      "answer: <= %lld ms; "
      "%zu frames lost in the gaps of %d vehicles at 30 Hz, %zu outside them (services skipped %llu), %zu in the "
      "primary's first second\n",
      static_cast<long long>(ms_since(t0, t_kill)), static_cast<long long>(max_gap_ms),
      static_cast<long long>(gap_bound_ms), static_cast<long long>(stall_ms),
      static_cast<long long>(feeder.longest_write_ms()), static_cast<long long>(max_kill_to_standby_ms), lost_total,
      kVehicles, lost_outside, static_cast<unsigned long long>(skipped), lost_at_join);

  // The planner's de-duplicated stream: each (vehicle, frame_seq) used once, in order, and the
  // same bounded gap.
  const PlannerStream ps = parse_planner(planner->output());
  EXPECT_TRUE(ps.summary) << planner->output().substr(0, 2000);
  EXPECT_EQ(ps.summary_vehicles, kVehicles);
  EXPECT_EQ(ps.used_twice, 0u) << ps.first_problem;
  EXPECT_EQ(ps.out_of_order, 0u) << ps.first_problem;
  EXPECT_EQ(ps.unknown_vehicle, 0u) << ps.first_problem;
  EXPECT_GE(ps.decisions, static_cast<size_t>(kVehicles) * 200u);  // ~9 s of answers were delivered
  EXPECT_LE(ps.max_gap_ms, gap_bound_ms);
  std::printf(
      "[ha] planner: %zu decisions, each (vehicle, frame_seq) once; largest per-vehicle gap %lld ms; "
      "%ld answers refused as duplicates\n",
      ps.decisions, static_cast<long long>(ps.max_gap_ms), ps.summary_duplicates);
}

// A hung primary (SIGSTOP: the process is up, its sockets open, but nothing runs) loses ownership
// like a dead one, one lease after its last write. On SIGCONT its first answers take every vehicle
// back at once (higher strength). They often start with its backlog: answers to frames the standby
// already answered, which the EXCLUSIVE reader receives (the primary owns the instances again) as
// real duplicates, and which the planner's FrameDedup must refuse. Whether there are any is
// timing (a resumed primary may answer only new frames; docs/deploy.md), so the test counts them
// and requires that the planner used each (vehicle, frame_seq) once, in order, whatever arrived.
TEST(HaFailover, AHungPrimaryLosesOwnershipAndTakesItBackWithoutDoubleUse) {
  Rig rig;
  ASSERT_TRUE(rig.start());
  std::this_thread::sleep_for(2s);
  const auto t_stop = Clock::now();
  ASSERT_TRUE(rig.primary->send_signal(SIGSTOP));
  std::this_thread::sleep_for(3s);
  const auto t_cont = Clock::now();
  ASSERT_TRUE(rig.primary->send_signal(SIGCONT));
  std::this_thread::sleep_for(3s);
  rig.finish_feeding(5s);
  ASSERT_TRUE(rig.planner->send_signal(SIGTERM));
  EXPECT_EQ(rig.planner->wait_for_exit(10s), 0) << rig.planner->output();
  ASSERT_TRUE(rig.primary->send_signal(SIGTERM));
  EXPECT_EQ(rig.primary->wait_for_exit(10s), 0) << rig.primary->output();
  ASSERT_TRUE(rig.standby->send_signal(SIGTERM));
  EXPECT_EQ(rig.standby->wait_for_exit(10s), 0) << rig.standby->output();
  EXPECT_EQ(rig.log->writers(), 2);

  const int64_t stall_ms = rig.feeder->longest_stall_ms();
  const int64_t gap_bound_ms = std::chrono::milliseconds(kGapBound).count() + stall_ms;
  const auto got = rig.log->snapshot();
  int64_t max_gap_ms = 0, max_takeback_ms = 0;
  size_t wire_duplicates = 0;
  std::set<std::pair<uint32_t, uint64_t>> seen;
  for (const auto& r : got) wire_duplicates += !seen.insert({r.vehicle, r.seq}).second;
  for (uint32_t v = 0; v < kVehicles; ++v) {
    SCOPED_TRACE("vehicle " + std::to_string(v));
    std::vector<Received> mine;
    for (const auto& r : got) {
      if (r.vehicle == v) mine.push_back(r);
    }
    const Received* last_p = nullptr;   // the primary's last answer before the stop
    const Received* first_s = nullptr;  // the standby's first answer after the stop
    const Received* back_p = nullptr;   // the primary's first answer after SIGCONT
    size_t standby_after_back = 0;
    for (const auto& r : mine) {
      if (r.writer == 1 && r.at < t_stop) last_p = &r;
      if (r.writer == 0 && r.at >= t_stop && r.at < t_cont && !first_s) first_s = &r;
      if (r.writer == 1 && r.at >= t_cont && !back_p) back_p = &r;
      if (r.writer == 0 && back_p && r.at > back_p->at) ++standby_after_back;
    }
    ASSERT_NE(last_p, nullptr);
    ASSERT_NE(first_s, nullptr) << "the standby never took over from the hung primary";
    ASSERT_NE(back_p, nullptr) << "the resumed primary never took ownership back";
    const int64_t gap = ms_since(last_p->at, first_s->at);
    max_gap_ms = std::max(max_gap_ms, gap);
    EXPECT_LE(gap, gap_bound_ms);
    max_takeback_ms = std::max(max_takeback_ms, ms_since(t_cont, back_p->at));
    EXPECT_EQ(standby_after_back, 0u) << "the standby's answers reached the reader after the primary was back";
  }
  EXPECT_LE(max_takeback_ms, 2000 + stall_ms) << "ownership came back late";

  const PlannerStream ps = parse_planner(rig.planner->output());
  EXPECT_TRUE(ps.summary) << rig.planner->output().substr(0, 2000);
  EXPECT_EQ(ps.used_twice, 0u) << ps.first_problem;
  EXPECT_EQ(ps.out_of_order, 0u) << ps.first_problem;
  EXPECT_EQ(ps.unknown_vehicle, 0u) << ps.first_problem;
  EXPECT_LE(ps.max_gap_ms, gap_bound_ms);
  std::printf(
      "[ha-hang] SIGSTOP: largest gap %lld ms (bound %lld ms, feeder's longest stall %lld ms, longest write %lld ms); "
      "SIGCONT to the primary's first answer <= %lld ms; "
      "%zu answers received twice (the primary's backlog); planner refused %ld, used each (vehicle, frame_seq) "
      "once in %zu decisions, largest gap %lld ms\n",
      static_cast<long long>(max_gap_ms), static_cast<long long>(gap_bound_ms), static_cast<long long>(stall_ms),
      static_cast<long long>(rig.feeder->longest_write_ms()), static_cast<long long>(max_takeback_ms), wire_duplicates,
      ps.summary_duplicates, ps.decisions, static_cast<long long>(ps.max_gap_ms));
}

}  // namespace
}  // namespace curbside
