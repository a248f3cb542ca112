// The planner falls back to YIELD when curbsided dies: SIGKILL the service while a replay runs;
// the planner must switch every vehicle to YIELD within one liveliness lease (1 s, the intent
// writer's MANUAL_BY_TOPIC lease) of its last answer, and report the lost liveliness itself.
#include "tests/clients/clients_harness.hpp"

namespace curbside::testing {
namespace {

TEST(ClientsFallback, PlannerYieldsWithinOneLeaseAfterTheServiceIsKilled) {
  const auto& f = fixtures();
  auto service = start_service(f.bundle);
  ASSERT_TRUE(service);
  auto planner = ChildProcess::spawn(
      {build_binary("curbside-planner"), "--model", f.bundle, "--format", "json", "--duration-s", "40"});
  ASSERT_TRUE(planner.ok());
  ASSERT_TRUE(wait_for_output(**planner, "service matched", std::chrono::seconds(30))) << (*planner)->output();
  auto replay = ChildProcess::spawn({build_binary("curbside-replay"), "--model", f.bundle, "--data", f.tree,
                                     "--vehicles", "2", "--loop", "--duration-s", "30", "--quiet"});
  ASSERT_TRUE(replay.ok());
  ASSERT_TRUE(wait_for_output(**planner, "\"status\":\"OK\"", std::chrono::seconds(30))) << (*planner)->output();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));

  ASSERT_TRUE(service->send_signal(SIGKILL));
  ASSERT_TRUE(wait_for_output(**planner, "\"rule\":\"service_down\"", std::chrono::seconds(10)))
      << (*planner)->output();
  (*replay)->send_signal(SIGTERM);
  (*replay)->wait_for_exit(std::chrono::seconds(10));
  (*planner)->send_signal(SIGTERM);
  ASSERT_EQ((*planner)->wait_for_exit(std::chrono::seconds(20)), 0) << (*planner)->output();

  // Per vehicle: t of its last answer, then the first fallback after it.
  std::map<int, int64_t> last_answer_ms, first_fallback_ms, service_down_ms;
  std::map<int, std::string> first_rule;
  for (const auto& j : json_lines((*planner)->output())) {
    const std::string type = j.value("type", "");
    if (type == "decision") {
      const int v = j["vehicle"];
      EXPECT_EQ(first_fallback_ms.count(v), 0u) << "an answer after the fallback: " << j.dump();
      last_answer_ms[v] = j["t_ms"];
    } else if (type == "fallback") {
      const int v = j["vehicle"];
      EXPECT_EQ(j["action"], "YIELD");
      if (!first_fallback_ms.count(v)) {
        first_fallback_ms[v] = j["t_ms"];
        first_rule[v] = j["rule"];
      }
      if (j["rule"] == "service_down" && !service_down_ms.count(v)) service_down_ms[v] = j["t_ms"];
    }
  }
  ASSERT_EQ(last_answer_ms.size(), 2u);
  for (const auto& [v, t] : last_answer_ms) {
    ASSERT_EQ(first_fallback_ms.count(v), 1u) << "vehicle " << v;
    // YIELD within one lease of the last answer (the stale rule, 300 ms, usually fires first).
    EXPECT_LE(first_fallback_ms[v] - t, 1000) << "vehicle " << v << " first fallback " << first_rule[v];
    // And the planner noticed the lost liveliness itself (lease 1 s + the 50 ms planner tick
    // + Fast DDS's lease check, which runs on its own timer).
    ASSERT_EQ(service_down_ms.count(v), 1u) << "vehicle " << v;
    EXPECT_GE(service_down_ms[v], first_fallback_ms[v]);
  }
}

}  // namespace
}  // namespace curbside::testing
