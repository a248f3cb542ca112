// replay -> curbsided -> planner over loopback: every pedestrian the planner decides on gets the
// action the policy gives to curbside-infer's offline outputs for the same features (the replay
// dumps what it published).
#include <fstream>
#include <map>
#include <sstream>

#include "curbside/clients/planner_policy.hpp"
#include "curbside/model/bundle.hpp"
#include "tests/clients/clients_harness.hpp"

namespace curbside::testing {
namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  return out;
}

TEST(ClientsPipeline, PlannerDecisionsEqualThePolicyOverOfflineInference) {
  const auto& f = fixtures();
  auto bundle = load_bundle(f.bundle);
  ASSERT_TRUE(bundle.ok()) << bundle.status().to_string();
  auto service = start_service(f.bundle, {"--deadline-ms", "0"});  // correctness, not timing: no expiry
  ASSERT_TRUE(service);

  // The planner reads the default bundle's shipped policy (the demo bundle has none of its own);
  // the expected decisions below come from the same file, through the same resolution.
  const std::string policy_file = std::string(CURBSIDE_SOURCE_DIR) + "/model/default/" + client::kPolicyFileName;
  auto policy = client::resolve_policy(policy_file, f.bundle);
  ASSERT_TRUE(policy) << policy.status().to_string();
  auto planner = ChildProcess::spawn(
      {build_binary("curbside-planner"), "--model", f.bundle, "--policy", policy_file, "--format", "json"});
  ASSERT_TRUE(planner.ok());
  ASSERT_TRUE(wait_for_output(**planner, "service matched", std::chrono::seconds(30))) << (*planner)->output();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the service's writer matches the planner too

  const std::string dump = f.dir + "/published.csv";
  std::string replay_out;
  ASSERT_EQ(run_tool({build_binary("curbside-replay"), "--model", f.bundle, "--data", f.tree, "--vehicles", "2",
                      "--speed", "1", "--max-frames", "180", "--dump-csv", dump, "--quiet"},
                     &replay_out),
            0)
      << replay_out;
  EXPECT_NE(replay_out.find("replay: 180 frames"), std::string::npos) << replay_out;
  // Let the last answers arrive, then stop the planner (SIGTERM: it prints its summary).
  std::this_thread::sleep_for(std::chrono::seconds(1));
  ASSERT_TRUE((*planner)->send_signal(SIGTERM));
  ASSERT_EQ((*planner)->wait_for_exit(std::chrono::seconds(20)), 0) << (*planner)->output();

  const std::string infer_out = f.dir + "/infer.csv";
  std::string out;
  ASSERT_EQ(
      run_tool({build_binary("curbside-infer"), "--model", f.bundle, "--input", dump, "--output", infer_out}, &out), 0)
      << out;

  // Expected per (vehicle:seq:track): the policy on curbside-infer's outputs.
  const client::PolicyThresholds th = policy->thresholds;
  std::map<std::string, std::string> expected;
  std::ifstream in(infer_out);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const auto header = split_csv(line);
  auto col = [&](const std::string& name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  while (std::getline(in, line)) {
    const auto c = split_csv(line);
    ASSERT_EQ(c[col("status")], "ok") << line;
    msg::PedestrianIntent p;
    p.p_cal(std::stof(c[col("p_cal")]));
    p.kl_score(std::stof(c[col("kl_score")]));
    p.d2_class(std::stof(c[col("d2_cc")]));
    p.kl_percentile(std::stof(c[col("kl_percentile")]));
    p.d2_class_percentile(std::stof(c[col("d2_cc_percentile")]));
    p.decision(c[col("abstain")] == "1"    ? msg::DECISION_ABSTAIN
               : c[col("crossing")] == "1" ? msg::DECISION_CROSS
                                           : msg::DECISION_NO_CROSS);
    p.reason(c[col("reason")] == "ambiguous"             ? msg::REASON_AMBIGUOUS
             : c[col("reason")] == "out_of_distribution" ? msg::REASON_OUT_OF_DISTRIBUTION
                                                         : msg::REASON_CONFIDENT);
    expected[c[col("id")]] = client::to_string(client::decide_pedestrian(p, th).action);
  }
  ASSERT_GE(expected.size(), 180u);  // at least one pedestrian per frame

  size_t compared = 0, frames_ok = 0;
  std::map<std::string, int> per_action;
  nlohmann::json summary;
  for (const auto& j : json_lines((*planner)->output())) {
    if (j["type"] == "summary") summary = j;
    if (j["type"] != "decision" || j["status"] != "OK") continue;
    ++frames_ok;
    for (const auto& p : j["pedestrians"]) {
      const std::string id = std::to_string(j["vehicle"].get<int>()) + ":" +
                             std::to_string(j["frame_seq"].get<uint64_t>()) + ":" +
                             std::to_string(p["track"].get<uint32_t>());
      ASSERT_EQ(expected.count(id), 1u) << id;
      EXPECT_EQ(p["policy"], expected[id]) << id << " p_cal " << p["p_cal"];
      ++per_action[p["policy"].get<std::string>()];
      ++compared;
    }
  }
  // Paced at the dataset's 30 fps per vehicle (the service loses nothing at paced input):
  // every frame answered OK and decided once.
  EXPECT_EQ(frames_ok, 180u) << summary.dump();
  EXPECT_EQ(compared, expected.size());
  ASSERT_TRUE(summary.is_object()) << (*planner)->output();
  EXPECT_EQ(summary["frames"], frames_ok);
  EXPECT_EQ(summary["duplicates"], 0);
  EXPECT_EQ(summary["policy"], policy_file);
  // The demo bundle is not the one the file was fitted for, and the planner says so.
  EXPECT_NE((*planner)->output().find("WARNING: " + policy_file + " was fitted for the bundle with weights"),
            std::string::npos);
  EXPECT_EQ(summary["pedestrian_decisions"], compared);
  std::printf("compared %zu pedestrian decisions: GO %d, CAUTION %d, YIELD %d\n", compared, per_action["GO"],
              per_action["CAUTION"], per_action["YIELD"]);
  service->send_signal(SIGTERM);
  EXPECT_EQ(service->wait_for_exit(std::chrono::seconds(20)), 0);
}

// A bundle without policy.json and no --policy: the built-in policy, said on stderr and in the summary.
TEST(ClientsPipeline, APlannerWithoutAPolicyFileSaysItRunsTheBuiltInPolicy) {
  const auto& f = fixtures();
  auto planner = ChildProcess::spawn(
      {build_binary("curbside-planner"), "--model", f.bundle, "--format", "json", "--duration-s", "0.5"});
  ASSERT_TRUE(planner.ok());
  ASSERT_EQ((*planner)->wait_for_exit(std::chrono::seconds(20)), 0) << (*planner)->output();
  const std::string out = (*planner)->output();
  EXPECT_NE(out.find("WARNING: no policy file (" + f.bundle + "/policy.json absent): using the built-in policy"),
            std::string::npos)
      << out;
  bool seen = false;
  for (const auto& j : json_lines(out)) {
    if (j["type"] == "summary") seen = j["policy"] == "built-in";
  }
  EXPECT_TRUE(seen) << out;
  std::string bad;
  EXPECT_EQ(run_tool({build_binary("curbside-planner"), "--policy", f.dir + "/no_such_policy.json"}, &bad), 1) << bad;
  EXPECT_NE(bad.find("no_such_policy.json: cannot open the policy file"), std::string::npos) << bad;
}

// replay --observations -> curbsided (which featurises them) -> planner: every observation is
// answered OK and decided once; its pedestrians are first INSUFFICIENT_HISTORY, later decided.
TEST(ClientsPipeline, ReplayedObservationsAreAnsweredAndDecidedOnce) {
  const auto& f = fixtures();
  auto service = start_service(f.bundle, {"--deadline-ms", "0"});
  ASSERT_TRUE(service);
  auto planner = ChildProcess::spawn({build_binary("curbside-planner"), "--model", f.bundle, "--format", "json"});
  ASSERT_TRUE(planner.ok());
  ASSERT_TRUE(wait_for_output(**planner, "service matched", std::chrono::seconds(30))) << (*planner)->output();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::string replay_out;
  ASSERT_EQ(run_tool({build_binary("curbside-replay"), "--observations", "--data", f.tree, "--vehicles", "2", "--speed",
                      "1", "--max-frames", "120", "--quiet"},
                     &replay_out),
            0)
      << replay_out;
  EXPECT_NE(replay_out.find("replay: 120 observations"), std::string::npos) << replay_out;
  std::this_thread::sleep_for(std::chrono::seconds(1));
  ASSERT_TRUE((*planner)->send_signal(SIGTERM));
  ASSERT_EQ((*planner)->wait_for_exit(std::chrono::seconds(20)), 0) << (*planner)->output();
  size_t frames_ok = 0, pedestrians = 0;
  nlohmann::json summary;
  for (const auto& j : json_lines((*planner)->output())) {
    if (j["type"] == "summary") summary = j;
    if (j["type"] != "decision") continue;
    EXPECT_EQ(j["status"], "OK") << j.dump();
    ++frames_ok;
    pedestrians += j["pedestrians"].size();
  }
  EXPECT_EQ(frames_ok, 120u) << summary.dump();
  EXPECT_GT(pedestrians, 0u);
  ASSERT_TRUE(summary.is_object()) << (*planner)->output();
  EXPECT_EQ(summary["duplicates"], 0);
  service->send_signal(SIGTERM);
  EXPECT_EQ(service->wait_for_exit(std::chrono::seconds(20)), 0);
}

// The example of docs/clients.md, run for real: one frame of PSI observations in, the answer out.
TEST(ClientsPipeline, TheDocumentedExamplePublishesAFrameAndPrintsTheAnswer) {
  const auto& f = fixtures();
  auto service = start_service(f.bundle);
  ASSERT_TRUE(service);
  std::string out;
  EXPECT_EQ(run_tool({build_binary("curbside-example-publish-and-listen"), f.bundle, f.tree}, &out), 0) << out;
  EXPECT_NE(out.find("track "), std::string::npos) << out;
  EXPECT_NE(out.find(": p_cal 0."), std::string::npos) << out;
  EXPECT_EQ(run_tool({build_binary("curbside-example-publish-and-listen"), f.bundle}, &out), 2) << out;
  service->send_signal(SIGTERM);
  EXPECT_EQ(service->wait_for_exit(std::chrono::seconds(20)), 0);
}

// The live producer of docs/clients.md: raw observations of one walking pedestrian at 30 Hz; the
// service answers ABSTAIN / INSUFFICIENT_HISTORY until the track holds 15 frames, then decides.
TEST(ClientsPipeline, TheDocumentedLiveProducerGetsDecisionsOnceTheTrackHoldsAWindow) {
  const auto& f = fixtures();
  auto service = start_service(f.bundle);
  ASSERT_TRUE(service);
  std::string out;
  EXPECT_EQ(run_tool({build_binary("curbside-example-live-observations")}, &out), 0) << out;
  EXPECT_NE(out.find("track 7: p_cal 0.500 ABSTAIN (INSUFFICIENT_HISTORY)"), std::string::npos)
      << "short history first:\n"
      << out;
  EXPECT_NE(out.find("frame 90 track 7: p_cal"), std::string::npos) << "the last frame answered:\n" << out;
  service->send_signal(SIGTERM);
  EXPECT_EQ(service->wait_for_exit(std::chrono::seconds(20)), 0);
}

}  // namespace
}  // namespace curbside::testing
