// curbsided lifecycle under load: SIGTERM answers every accepted frame and ends with a STOPPED
// status; hot reload (SIGHUP and the control topic) fails no frame, and a bad bundle is reported
// on status while the old model keeps serving; the /metrics endpoint reports what the status
// topic reports, in a format promtool accepts.
#include <signal.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <httplib.h>

#include "tests/service/service_harness.hpp"

namespace curbside {
namespace {

using namespace std::chrono_literals;
using testing::ServiceHarness;

// Writes frames for `vehicles` vehicles in rounds until `stop`; returns the frames written.
class Load {
 public:
  Load(ServiceHarness& h, int vehicles, std::chrono::microseconds round_gap) : h_(h) {
    thread_ = std::thread([this, vehicles, round_gap] {
      for (uint64_t seq = 0; !stop_; ++seq) {
        for (int v = 0; v < vehicles; ++v) {
          if (!h_.write(h_.frame(static_cast<uint32_t>(v), seq, static_cast<int>(seq) + v, 1 + v % 4))) {
            ++failed_writes_;
          } else {
            ++written_;
          }
        }
        std::this_thread::sleep_for(round_gap);
      }
    });
  }
  ~Load() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  long written() const { return written_; }
  long failed_writes() const { return failed_writes_; }

 private:
  ServiceHarness& h_;
  std::atomic<bool> stop_{false};
  std::atomic<long> written_{0}, failed_writes_{0};
  std::thread thread_;
};

void expect_per_vehicle_order_and_no_duplicates(const std::vector<msg::IntentFrame>& answers) {
  std::map<uint32_t, uint64_t> last;
  std::set<std::pair<uint32_t, uint64_t>> seen;
  for (const auto& a : answers) {
    EXPECT_TRUE(seen.insert({a.vehicle_id(), a.frame_seq()}).second)
        << "duplicate " << a.vehicle_id() << "/" << a.frame_seq();
    auto it = last.find(a.vehicle_id());
    if (it != last.end()) {
      EXPECT_GT(a.frame_seq(), it->second) << "vehicle " << a.vehicle_id();
    }
    last[a.vehicle_id()] = a.frame_seq();
  }
}

TEST(ServiceLifecycle, SigtermDuringLoadAnswersEveryAcceptedFrameAndPublishesStopped) {
  ServiceHarness h;
  ASSERT_TRUE(h.start({"--workers", "2", "--deadline-ms", "0", "--queue-capacity", "256"}));
  Load load(h, 8, 5ms);  // a load it carries under TSan too: overload sheds, which is not this test's subject
  ASSERT_TRUE(h.wait_for_answers(200, 30s)) << h.service().output();
  ASSERT_TRUE(h.service().send_signal(SIGTERM));
  std::this_thread::sleep_for(300ms);  // keep writing while it drains
  load.stop();
  ASSERT_EQ(h.service().wait_for_exit(30s), 0) << h.service().output();

  msg::ServiceStatus final_status;
  ASSERT_TRUE(h.wait_for_status([](const msg::ServiceStatus& s) { return s.state() == msg::STATE_STOPPED; }, 10s,
                                &final_status))
      << h.service().output();
  EXPECT_TRUE(h.wait_for_state(msg::STATE_DRAINING, 1s));
  // Every frame the service took in was answered, and we received each answer exactly once.
  EXPECT_GE(final_status.received(), 200u);  // intake may close right after the 200th answer
  EXPECT_EQ(final_status.answered(), final_status.received());
  std::this_thread::sleep_for(200ms);
  const auto answers = h.answers();
  EXPECT_EQ(answers.size(), final_status.answered());
  size_t ok = 0;
  std::map<int, size_t> by_status;
  for (const auto& a : answers) {
    ok += a.status() == msg::STATUS_OK ? 1 : 0;
    ++by_status[static_cast<int>(a.status())];
  }
  std::string counts;
  for (const auto& [code, n] : by_status) counts += " status " + std::to_string(code) + ": " + std::to_string(n);
  EXPECT_EQ(ok, answers.size()) << "a frame was answered with a failure during the drain;" << counts;
  expect_per_vehicle_order_and_no_duplicates(answers);
  EXPECT_LE(final_status.received(), static_cast<uint64_t>(load.written()));
}

TEST(ServiceLifecycle, HotReloadDuringLoadFailsNoFrameAndABadBundleIsReported) {
  ServiceHarness h;
  ASSERT_TRUE(h.start({"--workers", "2", "--deadline-ms", "0", "--queue-capacity", "256"}));
  // A load the service carries even under ThreadSanitizer on two shared cores (at 2 ms rounds a
  // TSan run shed 25 frames as overloaded: the service's right answer to overload, not this
  // test's subject).
  Load load(h, 8, 5ms);
  ASSERT_TRUE(h.wait_for_answers(100, 30s)) << h.service().output();
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(h.service().send_signal(SIGHUP));
    ASSERT_TRUE(h.wait_for_status(
        [&](const msg::ServiceStatus& s) { return s.reloads() >= static_cast<uint64_t>(i + 1); }, 20s))
        << h.service().output();
  }
  // A corrupt bundle through the control topic: rejected, reported, the old model keeps serving.
  msg::ControlRequest req;
  req.command(msg::CONTROL_RELOAD);
  req.instance_id("svc-test");
  req.model_path(testing::fixture("model/corrupt_checksum").c_str());
  ASSERT_TRUE(h.control().write(req).ok());
  msg::ServiceStatus rejected;
  ASSERT_TRUE(h.wait_for_status([](const msg::ServiceStatus& s) { return s.reload_failures() >= 1; }, 20s, &rejected))
      << h.service().output();
  EXPECT_NE(rejected.message().to_string().find("reload rejected, previous model kept"), std::string::npos)
      << rejected.message().to_string();
  EXPECT_NE(rejected.message().to_string().find("corrupt_checksum"), std::string::npos)
      << rejected.message().to_string();
  EXPECT_EQ(rejected.reloads(), 3u);
  EXPECT_EQ(rejected.model().name().to_string(), "bundle");
  const size_t before = h.answer_count();
  ASSERT_TRUE(h.wait_for_answers(before + 100, 30s));  // still serving
  load.stop();
  ASSERT_TRUE(h.service().send_signal(SIGTERM));
  ASSERT_EQ(h.service().wait_for_exit(30s), 0) << h.service().output();
  msg::ServiceStatus final_status;
  ASSERT_TRUE(h.wait_for_status([](const msg::ServiceStatus& s) { return s.state() == msg::STATE_STOPPED; }, 10s,
                                &final_status));
  std::this_thread::sleep_for(200ms);
  const auto answers = h.answers();
  size_t failed = 0;
  std::string why;
  for (const auto& a : answers) {
    if (a.status() == msg::STATUS_OK) continue;
    if (++failed <= 5)
      why += "\n  vehicle " + std::to_string(a.vehicle_id()) + " frame " + std::to_string(a.frame_seq()) + ": status " +
             std::to_string(a.status()) + " " + a.status_message().to_string();
  }
  EXPECT_EQ(failed, 0u) << "first failures:" << why;
  EXPECT_EQ(answers.size(), final_status.answered());
  EXPECT_EQ(final_status.answered(), final_status.received());
  expect_per_vehicle_order_and_no_duplicates(answers);
}

// A planner's intent reader (profile curbside_intent_reader: MANUAL_BY_TOPIC, 1 s lease) sees
// the service alive while it runs, not alive within about a lease once the process is frozen
// (SIGSTOP: no crash, no goodbye), and alive again when it resumes.
TEST(ServiceLifecycle, PlannerSeesLivelinessLostWhenTheServiceHangsAndRegainedWhenItResumes) {
  ServiceHarness h;
  ASSERT_TRUE(h.start({"--workers", "1"}));
  auto planner =
      dds::Reader<msg::IntentFramePubSubType>::create(h.participant(), "curbside/intent", "curbside_intent_reader");
  ASSERT_TRUE(planner.ok()) << planner.status().to_string();
  auto alive_count = [&] {
    eprosima::fastdds::dds::LivelinessChangedStatus st;
    (*planner)->get()->get_liveliness_changed_status(st);
    return st.alive_count;
  };
  auto wait_alive = [&](bool alive, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      if ((alive_count() > 0) == alive) return true;
      std::this_thread::sleep_for(20ms);
    }
    return false;
  };
  ASSERT_TRUE((*planner)->wait_for_matched(1, 20s));
  ASSERT_TRUE(wait_alive(true, 10s)) << "liveliness never asserted\n" << h.service().output();
  ASSERT_TRUE(h.service().send_signal(SIGSTOP));
  EXPECT_TRUE(wait_alive(false, 10s)) << "liveliness not lost after the service froze";
  ASSERT_TRUE(h.service().send_signal(SIGCONT));
  EXPECT_TRUE(wait_alive(true, 10s)) << "liveliness not regained";
  ASSERT_TRUE(h.service().send_signal(SIGTERM));
  EXPECT_EQ(h.service().wait_for_exit(30s), 0) << h.service().output();
}

// The port comes from curbsided's own start-up line (it binds an ephemeral port on loopback).
int metrics_port_from(const std::string& output) {
  const std::string key = "metrics on http://127.0.0.1:";
  const auto at = output.find(key);
  return at == std::string::npos ? -1 : std::atoi(output.c_str() + at + key.size());
}

// The value of an unlabelled sample line "NAME VALUE"; -1 if absent. (No std::regex: GCC 12
// warns inside <regex> under ASan, and warnings are errors.)
double metric_value(const std::string& body, const std::string& name) {
  const std::string key = "\n" + name + " ";
  const auto at = body.find(key);
  return at == std::string::npos ? -1.0 : std::atof(body.c_str() + at + key.size());
}

TEST(ServiceLifecycle, MetricsEndpointReportsTheStatusCountersAndHealthWhileServing) {
  ServiceHarness h;
  ASSERT_TRUE(h.start({"--workers", "1", "--deadline-ms", "0", "--metrics-listen", "127.0.0.1:0"}));
  const int port = metrics_port_from(h.service().output());
  ASSERT_GT(port, 0) << h.service().output();
  // Paced per vehicle (50 ms): faster rounds are thinned by the reader's KEEP_LAST 4 when the
  // receive thread is slow (seen under TSan: fewer than 20 of 30 taken), a documented limit.
  for (uint64_t seq = 0; seq < 10; ++seq) {
    for (uint32_t v = 0; v < 3; ++v) ASSERT_TRUE(h.write(h.frame(v, seq, static_cast<int>(seq + v), 2)));
    std::this_thread::sleep_for(50ms);
  }
  // The claim is "/metrics says what the status topic says": compare with a status sample once
  // the counters have stopped moving. That is once every vehicle's last frame is answered (KEEP_LAST
  // thins the oldest frames, never the newest, and answers of a vehicle arrive in order), and a
  // status counts exactly the answers we hold. A status with merely answered == received can be
  // one taken while frames were still arriving (seen: 12 against /metrics' 30).
  const auto last_frames_answered = [&] {
    std::set<uint32_t> done;
    for (const auto& a : h.answers()) {
      if (a.frame_seq() == 9) done.insert(a.vehicle_id());
    }
    return done.size() == 3;
  };
  ASSERT_TRUE(curbside::dds::poll_until(last_frames_answered, 30s)) << h.service().output();
  const uint64_t held = h.answer_count();
  msg::ServiceStatus settled;
  ASSERT_TRUE(h.wait_for_status(
      [&](const msg::ServiceStatus& st) { return st.received() == held && st.answered() == held; }, 30s, &settled))
      << "answers held: " << held << "\n"
      << h.service().output();

  httplib::Client client("127.0.0.1", port);
  std::string body;
  const auto deadline = std::chrono::steady_clock::now() + 10s;  // the endpoint follows the ~200 ms status
  while (std::chrono::steady_clock::now() < deadline) {
    auto r = client.Get("/metrics");
    ASSERT_TRUE(r) << "no HTTP answer on port " << port;
    body = r->body;
    if (r->status == 200 &&
        metric_value(body, "curbside_frames_answered_total") == static_cast<double>(settled.answered()))
      break;
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_EQ(metric_value(body, "curbside_frames_received_total"), static_cast<double>(settled.received())) << body;
  EXPECT_EQ(metric_value(body, "curbside_frames_answered_total"), static_cast<double>(settled.answered())) << body;
  EXPECT_EQ(metric_value(body, "curbside_frames_invalid_total"), 0) << body;
  // Serving means READY or DEGRADED. The status turns DEGRADED only while frames are shed, expire
  // or are skipped (seen under ThreadSanitizer, where the receive thread falls behind and KEEP_LAST
  // thins a vehicle's frames), so DEGRADED must come with one of those counters above zero.
  const bool ready = body.find("curbside_state{state=\"READY\"} 1") != std::string::npos;
  const bool degraded = body.find("curbside_state{state=\"DEGRADED\"} 1") != std::string::npos;
  EXPECT_TRUE(ready || degraded) << body;
  if (degraded) {
    EXPECT_GT(metric_value(body, "curbside_frames_shed_total") + metric_value(body, "curbside_frames_expired_total") +
                  metric_value(body, "curbside_frames_skipped_total"),
              0)
        << body;
  }
  EXPECT_NE(body.find("instance_id=\"svc-test\""), std::string::npos) << body;
  auto health = client.Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  EXPECT_TRUE(health->body == "READY\n" || health->body == "DEGRADED\n") << health->body;

  // The live exposition passes promtool (format and lint).
  const std::string path = ::testing::TempDir() + "curbsided_live_metrics.txt";
  FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fwrite(body.data(), 1, body.size(), f);
  std::fclose(f);
  EXPECT_EQ(std::system(("promtool check metrics < '" + path + "'").c_str()), 0) << body;

  ASSERT_TRUE(h.service().send_signal(SIGTERM));
  EXPECT_EQ(h.service().wait_for_exit(30s), 0) << h.service().output();
}

}  // namespace
}  // namespace curbside
