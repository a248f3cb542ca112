// curbside-eval-planner end to end on a tiny synthetic draw: curbside-synth, a random-weights
// bundle (curbside-demo-bundle), curbside-data extract with its state, curbside-infer, then the
// scorer. It writes the report, the JSON and both figures; the constant policies score as they
// must; a sidecar of another draw is refused (exit 1); --fit-policy writes a policy file the
// planner loads, for any bundle (here the random-weights one), and scores it as served.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "curbside/clients/planner_policy.hpp"

namespace curbside::planning {
namespace {

const std::string kBin = std::string(CURBSIDE_BINARY_DIR) + "/bin/";
// CTest runs each test of this file in a process of its own, in parallel: each gets its own
// folder, named after the test, so one process never removes another's draw.
const std::string& work_dir() {
  static const std::string dir = std::string(CURBSIDE_BINARY_DIR) + "/test-tmp/eval_planner_cli/" +
                                 ::testing::UnitTest::GetInstance()->current_test_info()->name();
  return dir;
}

int run(const std::string& command, const std::string& log) {
  const int rc = std::system((command + " > " + log + " 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// One tiny draw, featurised and answered once for every test of this file.
const std::string& draw() {
  static const std::string ready = [] {
    std::filesystem::remove_all(work_dir());
    std::filesystem::create_directories(work_dir());
    const std::string log = work_dir() + "/prepare.log";
    for (const std::string& c :
         {kBin + "curbside-synth --preset tiny --seed 3 --out " + work_dir() + "/tree",
          kBin + "curbside-synth --preset tiny --seed 4 --out " + work_dir() + "/other",
          kBin + "curbside-demo-bundle --data " + work_dir() + "/tree --out " + work_dir() + "/bundle",
          kBin + "curbside-data extract " + work_dir() + "/tree --out " + work_dir() + "/features --state " +
              work_dir() + "/bundle",
          kBin + "curbside-infer --model " + work_dir() + "/bundle --input " + work_dir() + "/features --output " +
              work_dir() + "/infer.csv"}) {
      if (run(c, log) != 0) return c + ": " + text_of(log);
    }
    return std::string();
  }();
  return ready;
}

TEST(EvalPlannerCli, ScoresEveryPolicyAndWritesTheReportAndFigures) {
  ASSERT_EQ(draw(), "");
  const std::string out = work_dir() + "/out", log = work_dir() + "/run.log";
  ASSERT_EQ(run(kBin + "curbside-eval-planner --features " + work_dir() + "/features --predictions " + work_dir() +
                    "/infer.csv --tree " + work_dir() + "/tree --out " + out + " --replicates 20",
                log),
            0)
      << text_of(log);
  for (const char* f : {"report.md", "report.json", "tradeoff_ego_normal.png", "tradeoff_all.png"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  }
  const nlohmann::json j = nlohmann::json::parse(text_of(out + "/report.json"));
  const nlohmann::json& all = j["groups"]["all"];
  for (const char* p :
       {"Curbside policy (served)", "Curbside policy", "Curbside p_cal alone", "kinematic: time to midline",
        "kinematic: distance to path", "logistic regression", "Bayes posterior", "always YIELD", "always GO"}) {
    EXPECT_TRUE(all.contains(p)) << p;
  }
  EXPECT_EQ(all["always YIELD"]["recall"]["value"], 1.0);
  EXPECT_EQ(all["always YIELD"]["false_yield"]["value"], 1.0);
  EXPECT_EQ(all["always GO"]["recall"]["value"], 0.0);
  EXPECT_LE(all["Bayes posterior"]["val_false_yield"].get<double>(), 0.10);
  EXPECT_TRUE(all["logistic regression"]["recall"].contains("lo"));
  EXPECT_GT(all["Curbside policy (served)"]["frames"].get<double>(), 0);
  EXPECT_NE(text_of(log).find("**test, ego/normal**"), std::string::npos) << text_of(log);
}

TEST(EvalPlannerCli, FitsAPolicyFileThePlannerLoadsAndScoresItWithEachRuleToggled) {
  ASSERT_EQ(draw(), "");
  const std::string out = work_dir() + "/fit", log = work_dir() + "/fit.log", file = work_dir() + "/bundle/policy.json";
  std::filesystem::remove(file);
  ASSERT_EQ(run(kBin + "curbside-eval-planner --features " + work_dir() + "/features --predictions " + work_dir() +
                    "/infer.csv --model " + work_dir() + "/bundle --fit-policy " + file +
                    " --target-false-yield 0.3 --out " + out + " --replicates 0",
                log),
            0)
      << text_of(log);
  auto policy = client::resolve_policy("", work_dir() + "/bundle");  // what curbside-planner --model BUNDLE reads
  ASSERT_TRUE(policy) << policy.status().to_string();
  EXPECT_EQ(policy->source, file);
  const nlohmann::json f = nlohmann::json::parse(text_of(file));
  EXPECT_EQ(f["evidence"]["target_false_yield"], 0.3);
  EXPECT_EQ(f["evidence"]["bundle"], "bundle");
  EXPECT_EQ(f["evidence"]["features"], "features");  // base names only: no path of the machine
  const nlohmann::json j = nlohmann::json::parse(text_of(out + "/report.json"));
  EXPECT_EQ(j["policy"], file);
  EXPECT_TRUE(j["groups"]["all"].contains("served, without the out-of-distribution rule"));
  EXPECT_TRUE(j["rules"].contains("Curbside policy (served)"));
  // --policy FILE scores that file; it and --fit-policy exclude each other (exit 2).
  EXPECT_EQ(run(kBin + "curbside-eval-planner --features " + work_dir() + "/features --predictions " + work_dir() +
                    "/infer.csv --policy " + file + " --out " + out + "2 --replicates 0",
                log),
            0)
      << text_of(log);
  EXPECT_EQ(run(kBin + "curbside-eval-planner --features x --predictions y --out z --policy " + file +
                    " --fit-policy " + file,
                log),
            2);
  std::filesystem::remove(file);
}

TEST(EvalPlannerCli, RefusesTheSidecarOfAnotherDraw) {
  ASSERT_EQ(draw(), "");
  const std::string log = work_dir() + "/other.log";
  EXPECT_EQ(run(kBin + "curbside-eval-planner --features " + work_dir() + "/features --predictions " + work_dir() +
                    "/infer.csv --tree " + work_dir() + "/other --out " + work_dir() + "/never --replicates 0",
                log),
            1);
  EXPECT_NE(text_of(log).find(work_dir() + "/other/synthetic_truth.json"), std::string::npos) << text_of(log);
  EXPECT_NE(text_of(log).find("(another draw?)"), std::string::npos) << text_of(log);
}

}  // namespace
}  // namespace curbside::planning
