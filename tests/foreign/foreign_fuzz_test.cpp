// foreign_fuzz_test: curbsided against a participant that is not ours (issue 23). While a
// well-behaved Fast DDS vehicle sends valid frames at 30 Hz through the ServiceHarness, the Cyclone
// DDS program curbside-foreign-fuzz (tests/foreign/fuzz: idlc types, no Curbside code) sends
// 100,000 malformed samples, 25,000 in sanitizer builds (XCDR2 and unknown encapsulations,
// oversize and lying lengths up to ~1 MiB, truncation, random and mutated bytes, ControlRequest
// garbage) and one well-formed hostile sample per 8 (extreme values, frame_seq jumps, odd stamps,
// 10,000 vehicles), and reads our answers with Cyclone. The pass criteria (README.md) are the
// steps of the test below.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/foreign/process_probe.hpp"
#include "tests/service/service_harness.hpp"

namespace curbside {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using testing::ServiceHarness;

constexpr uint32_t kVehicle = 1;      // the well-behaved vehicle (the fuzz never sends its id)
constexpr auto kFramePeriod = 33ms;   // ~30 Hz
constexpr auto kWarmUp = 2s;          // valid traffic before the RSS baseline is taken
constexpr int kFramesAfterFuzz = 30;  // one more second of valid frames, all answered OK
// Vehicle 1, publish - source stamp (the deadline is off), and whether it may be shed
// (OVERLOADED), per build flavour (CMakeLists.txt).
constexpr double kMaxLatencyS = CURBSIDE_FOREIGN_MAX_LATENCY_S;
constexpr bool kAllowShed = CURBSIDE_FOREIGN_ALLOW_SHED != 0;
// Per build flavour (CMakeLists.txt); plus one well-formed sample per 8 (--wellformed-every 8).
constexpr int kMalformed = CURBSIDE_FOREIGN_MALFORMED;
constexpr int kRateHz = CURBSIDE_FOREIGN_FUZZ_RATE_HZ;  // per build flavour (CMakeLists.txt)
// Bound on the service's RSS growth over its RSS after start-up and warm-up (per build flavour;
// CMakeLists.txt says what was measured).
constexpr long kRssGrowthBoundKiB = CURBSIDE_FOREIGN_RSS_GROWTH_MIB * 1024L;

// key=value tokens of the fuzz program's "foreign-fuzz: summary ..." line.
std::map<std::string, std::string> fuzz_summary(const std::string& output) {
  std::map<std::string, std::string> kv;
  const size_t at = output.rfind("foreign-fuzz: summary ");
  if (at == std::string::npos) return kv;
  std::istringstream line(output.substr(at, output.find('\n', at) - at));
  for (std::string token; line >> token;) {
    const size_t eq = token.find('=');
    if (eq != std::string::npos) kv[token.substr(0, eq)] = token.substr(eq + 1);
  }
  return kv;
}

// The first non-finite number in an answer, named ("" if none).
std::string nonfinite_field(const msg::IntentFrame& a) {
  for (size_t p = 0; p < a.pedestrians().size(); ++p) {
    const auto& d = a.pedestrians()[p];
    const std::pair<const char*, float> fields[] = {{"p_raw", d.p_raw()},
                                                    {"p_cal", d.p_cal()},
                                                    {"confidence", d.confidence()},
                                                    {"kl_score", d.kl_score()},
                                                    {"d2", d.d2()},
                                                    {"d2_class", d.d2_class()},
                                                    {"kl_percentile", d.kl_percentile()},
                                                    {"d2_percentile", d.d2_percentile()},
                                                    {"d2_class_percentile", d.d2_class_percentile()}};
    for (const auto& [name, v] : fields) {
      if (!std::isfinite(v)) return "pedestrians[" + std::to_string(p) + "]." + name + " = " + std::to_string(v);
    }
    for (const float v : {d.kl_percentile(), d.d2_percentile(), d.d2_class_percentile()}) {
      if (v < 0.0f || v > 1.0f) return "pedestrians[" + std::to_string(p) + "]: a percentile " + std::to_string(v);
    }
    if ((d.decision() == msg::DECISION_ABSTAIN) != (d.reason() != msg::REASON_CONFIDENT)) {
      return "pedestrians[" + std::to_string(p) + "]: decision and reason disagree";
    }
    for (size_t c = 0; c < d.attention().size(); ++c) {
      if (!std::isfinite(d.attention()[c]))
        return "pedestrians[" + std::to_string(p) + "].attention[" + std::to_string(c) + "]";
    }
  }
  return "";
}

std::string tail(const std::string& text, size_t n = 4000) {
  return text.size() <= n ? text : text.substr(text.size() - n);
}

std::string counters(const msg::ServiceStatus& s) {
  std::ostringstream o;
  o << "received=" << s.received() << " answered=" << s.answered() << " publish_failures=" << s.publish_failures()
    << " queue_depth=" << s.queue_depth() << " invalid=" << s.invalid() << " expired=" << s.expired()
    << " shed=" << s.shed() << " skipped=" << s.skipped() << " undecodable=" << s.undecodable()
    << " refused_vehicles=" << s.refused_vehicles() << " evicted_vehicles=" << s.evicted_vehicles()
    << " active_vehicles=" << s.active_vehicles();
  return o.str();
}

uint64_t realtime_ns() {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

class ForeignFuzz : public ::testing::Test {
 protected:
  // Deadline off: the claim is survival and correct answers, not latency under a flood on a
  // shared 2-core machine (vehicle 1's latency is bounded separately, generously).
  void start_and_warm_up() {
    ASSERT_TRUE(h_.start({"--workers", "2", "--deadline-ms", "0"}));
    for (auto until = Clock::now() + kWarmUp; Clock::now() < until; std::this_thread::sleep_for(kFramePeriod)) {
      ASSERT_TRUE(send_vehicle_frame());
    }
    rss_start_kib_ = rss_max_kib_ = h_.service_rss_kib();
    ASSERT_GT(rss_start_kib_, 0);
  }

  // Spawns the Cyclone participant (loopback only: cyclone_loopback.xml) and keeps vehicle 1
  // driving until it ends; curbsided must stay up throughout.
  void fuzz_while_driving() {
    ASSERT_EQ(setenv("CYCLONEDDS_URI", "file://" CURBSIDE_FOREIGN_CYCLONE_CONFIG, 1), 0);
    // The program stops itself at twice the time the rate implies (plus set-up); the test waits
    // 20 s more before calling it hung.
    const int max_seconds = 2 * (kMalformed + kMalformed / 8) / kRateHz + 30;
    auto spawned = testing::ChildProcess::spawn(fuzz_argv(max_seconds));
    ASSERT_TRUE(spawned.ok()) << spawned.status().to_string();
    testing::ChildProcess& fuzz = **spawned;
    fuzz_start_ = Clock::now();
    first_fuzz_seq_ = sent_at_.size();
    while (!testing::process_ended(fuzz.pid()) && Clock::now() - fuzz_start_ < std::chrono::seconds(max_seconds + 20)) {
      if (testing::process_ended(h_.service().pid())) {
        const int rc = h_.service().wait_for_exit(1s);
        FAIL() << "curbsided died during the fuzz, exit code " << rc
               << (rc > 128 ? " (killed by signal " + std::to_string(rc - 128) + ")" : "") << "\n--- curbsided:\n"
               << tail(h_.service().output()) << "\n--- fuzz:\n"
               << tail(fuzz.output());
      }
      ASSERT_TRUE(send_vehicle_frame());
      rss_max_kib_ = std::max(rss_max_kib_, h_.service_rss_kib());
      std::this_thread::sleep_for(kFramePeriod);
    }
    fuzz_end_ = Clock::now();
    const int rc = fuzz.wait_for_exit(5s);
    fuzz_out_ = fuzz.output();
    summary_ = fuzz_summary(fuzz_out_);
    std::printf(
        "foreign fuzz: fuzz phase %.1f s; curbsided RSS %ld KiB after start-up, max %ld KiB during the fuzz (+%ld KiB, "
        "bound +%ld KiB)\n--- fuzz program:\n%s",
        std::chrono::duration<double>(fuzz_end_ - fuzz_start_).count(), rss_start_kib_, rss_max_kib_,
        rss_max_kib_ - rss_start_kib_, kRssGrowthBoundKiB, tail(fuzz_out_, 16000).c_str());
    ASSERT_EQ(rc, 0)
        << "the fuzz program failed (1 set-up, 2 never matched, 3 a non-finite answer, 4 no answer read, 5 "
           "its --max-seconds ran out; -1 still running at the test's limit)";
    ASSERT_FALSE(testing::process_ended(h_.service().pid())) << "curbsided died at the end\n"
                                                             << tail(h_.service().output());
    ASSERT_FALSE(summary_.empty());
  }

  std::vector<std::string> fuzz_argv(int max_seconds) const {
    char hash[32];
    std::snprintf(hash, sizeof hash, "%llx", static_cast<unsigned long long>(h_.model().schema().hash()));
    const auto& d = h_.table().dims;
    std::vector<std::string> argv = {testing::build_binary("curbside-foreign-fuzz"),
                                     "--schema-hash",
                                     hash,
                                     "--dims",
                                     std::to_string(d[0]) + "," + std::to_string(d[1]) + "," + std::to_string(d[2]),
                                     "--count",
                                     std::to_string(kMalformed),
                                     "--rate",
                                     std::to_string(kRateHz),
                                     "--max-seconds",
                                     std::to_string(max_seconds),
                                     "--seed",
                                     "23",
                                     "--protect-vehicle",
                                     std::to_string(kVehicle),
                                     "--vehicles",
                                     "10000",
                                     "--progress-s",
                                     "5",
                                     "--expect-publishers",
                                     "3"};  // ours, its raw and its typed writer
    // CURBSIDE_FOREIGN_FUZZ_ARGS appends flags, to replay one category in this harness (README.md).
    if (const char* extra = std::getenv("CURBSIDE_FOREIGN_FUZZ_ARGS")) {
      std::istringstream words(extra);
      for (std::string w; words >> w;) argv.push_back(w);
    }
    return argv;
  }

  // One more second of frames after the fuzz; then waits (<= 15 s) for the last one's answer.
  void drive_after_fuzz() {
    last_fuzz_seq_ = sent_at_.size();
    for (int i = 0; i < kFramesAfterFuzz; ++i) {
      ASSERT_TRUE(send_vehicle_frame());
      std::this_thread::sleep_for(kFramePeriod);
    }
    for (auto until = Clock::now() + 15s; Clock::now() < until; std::this_thread::sleep_for(50ms)) {
      gather_vehicle_answers();
      if (answers_.count(sent_at_.size() - 1)) break;
    }
    gather_vehicle_answers();
  }

  void expect_answered_ok_after_fuzz() {
    uint64_t unanswered = 0;
    for (uint64_t seq = last_fuzz_seq_; seq < sent_at_.size(); ++seq) {
      if (!answers_.count(seq)) {
        ++unanswered;
      } else {
        EXPECT_EQ(answers_[seq].status(), msg::STATUS_OK) << answers_[seq].status_message().to_string();
      }
    }
    const auto st = h_.statuses();
    ASSERT_EQ(unanswered, 0u) << "of the " << kFramesAfterFuzz << " frames vehicle 1 sent after the fuzz (from frame "
                              << last_fuzz_seq_ << "); " << answers_.size() << " of its " << sent_at_.size()
                              << " frames were answered in all, the last "
                              << (answers_.empty() ? 0 : answers_.rbegin()->first) << "; our reader has "
                              << h_.answer_count() << " answers to all vehicles, the Cyclone reader read "
                              << summary_count("intents") << " (" << summary_count("watched") << " for vehicle 1, "
                              << summary_count("watched_ok")
                              << " OK); last status: " << (st.empty() ? "none" : counters(st.back()));
  }

  // Answered OK throughout: every answer OK and prompt, and in every second of the fuzz at least
  // one frame sent in that second answered.
  void expect_answered_ok_throughout() {
    // An answer to a frame vehicle 1 never sent means another participant on this domain sends
    // as vehicle 1 (two runs sharing a domain, tests/README.md), and nothing below would hold.
    ASSERT_TRUE(answers_.empty() || answers_.rbegin()->first < sent_at_.size())
        << "answers to vehicle 1's frame " << answers_.rbegin()->first << ", never sent (" << sent_at_.size()
        << " were): is another test run on this DDS domain?";
    double max_latency_s = 0;
    size_t not_ok = 0;
    for (const auto& [seq, a] : answers_) {
      if (kAllowShed && a.status() == msg::STATUS_OVERLOADED) continue;
      if (a.status() != msg::STATUS_OK && not_ok++ < 5) {
        ADD_FAILURE() << "vehicle 1 frame " << seq << ": " << a.status_message().to_string();
      }
      max_latency_s = std::max(max_latency_s, 1e-9 * static_cast<double>(a.publish_stamp_ns() - a.source_stamp_ns()));
    }
    EXPECT_EQ(not_ok, 0u) << "answers to vehicle 1 that were not STATUS_OK";
    EXPECT_LE(max_latency_s, kMaxLatencyS);
    const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(fuzz_end_ - fuzz_start_).count();
    std::vector<int> ok_in(static_cast<size_t>(seconds), 0);
    for (uint64_t seq = first_fuzz_seq_; seq < last_fuzz_seq_; ++seq) {
      const auto w = std::chrono::duration_cast<std::chrono::seconds>(sent_at_[seq] - fuzz_start_).count();
      if (w < seconds && answers_.count(seq) && answers_[seq].status() == msg::STATUS_OK)
        ++ok_in[static_cast<size_t>(w)];
    }
    std::string empty;
    for (size_t w = 0; w < ok_in.size(); ++w) {
      if (ok_in[w] == 0) empty += " " + std::to_string(w);
    }
    EXPECT_TRUE(empty.empty()) << "seconds of the fuzz without an OK answer to vehicle 1:" << empty;
    std::printf("foreign fuzz: vehicle 1 sent %zu frames, %zu answered, %zu not OK, max latency %.3f s\n",
                sent_at_.size(), answers_.size(), not_ok, max_latency_s);
  }

  // Neither our reader's answers (to any vehicle) nor the Cyclone reader's carry a non-finite number.
  void expect_finite_answers() {
    size_t nonfinite = 0;
    for (const auto& a : h_.answers()) {
      const std::string bad = nonfinite_field(a);
      if (!bad.empty() && nonfinite++ < 5) {
        ADD_FAILURE() << "vehicle " << a.vehicle_id() << " frame " << a.frame_seq() << ": " << bad;
      }
    }
    EXPECT_EQ(nonfinite, 0u);
    EXPECT_EQ(summary_.count("nonfinite") ? summary_.at("nonfinite") : "missing", "0");
    // The Cyclone reader decoded the percentiles and reasons within their contract, and saw decided pedestrians.
    EXPECT_EQ(summary_.count("inconsistent") ? summary_.at("inconsistent") : "missing", "0");
    EXPECT_GT(summary_count("confident") + summary_count("ambiguous") + summary_count("out_of_distribution"), 0u);
    EXPECT_GT(summary_count("intents"), 0u) << "the Cyclone reader read no answer";
    EXPECT_GE(summary_count("malformed"), static_cast<uint64_t>(kMalformed));
  }

  // Once traffic has stopped the counters add up, and refused samples were counted.
  void expect_counters_add_up() {
    const uint64_t quiet_ns = realtime_ns();
    msg::ServiceStatus st;
    const bool settled = h_.wait_for_status(
        [&](const msg::ServiceStatus& s) {
          return s.stamp_ns() > quiet_ns + 500'000'000ull && s.queue_depth() == 0 &&
                 s.answered() + s.publish_failures() + s.queue_depth() == s.received();
        },
        20s, &st);
    const auto all = h_.statuses();
    ASSERT_FALSE(all.empty());
    if (!settled) st = all.back();
    EXPECT_TRUE(settled) << "answered + publish_failures + queue_depth != received after traffic stopped: "
                         << counters(st);
    EXPECT_GT(st.undecodable(), 0u) << counters(st);
    std::printf("foreign fuzz: status after the fuzz: %s\n", counters(st).c_str());
  }

  void expect_rss_bounded() const { EXPECT_LE(rss_max_kib_ - rss_start_kib_, kRssGrowthBoundKiB); }

  void expect_clean_exit() {
    ASSERT_TRUE(h_.service().send_signal(SIGTERM));
    EXPECT_EQ(h_.service().wait_for_exit(30s), 0) << tail(h_.service().output());
  }

 private:
  uint64_t summary_count(const std::string& key) const {
    const auto it = summary_.find(key);
    return it == summary_.end() ? 0 : std::strtoull(it->second.c_str(), nullptr, 10);
  }
  ::testing::AssertionResult send_vehicle_frame() {
    const uint64_t seq = sent_at_.size();
    sent_at_.push_back(Clock::now());
    return h_.write(h_.frame(kVehicle, seq, static_cast<int>(seq), 1 + static_cast<int>(seq % 4)));
  }
  void gather_vehicle_answers() {
    answers_.clear();
    for (const auto& a : h_.answers()) {
      if (a.vehicle_id() == kVehicle) answers_[a.frame_seq()] = a;
    }
  }

  ServiceHarness h_;
  std::vector<Clock::time_point> sent_at_;        // vehicle 1's frames, by frame_seq
  std::map<uint64_t, msg::IntentFrame> answers_;  // vehicle 1's answers, by frame_seq
  uint64_t first_fuzz_seq_ = 0, last_fuzz_seq_ = 0;
  Clock::time_point fuzz_start_, fuzz_end_;
  long rss_start_kib_ = 0, rss_max_kib_ = 0;
  std::string fuzz_out_;
  std::map<std::string, std::string> summary_;
};

TEST_F(ForeignFuzz, CurbsidedSurvivesACycloneParticipantSendingMalformedAndHostileSamples) {
  ASSERT_NO_FATAL_FAILURE(start_and_warm_up());
  ASSERT_NO_FATAL_FAILURE(fuzz_while_driving());
  ASSERT_NO_FATAL_FAILURE(drive_after_fuzz());
  ASSERT_NO_FATAL_FAILURE(expect_answered_ok_after_fuzz());
  ASSERT_NO_FATAL_FAILURE(expect_answered_ok_throughout());
  expect_finite_answers();
  ASSERT_NO_FATAL_FAILURE(expect_counters_add_up());
  expect_rss_bounded();
  expect_clean_exit();
}

}  // namespace
}  // namespace curbside
