// curbside-baselines end to end on a toy dataset: it prints the table, writes the JSON it
// prints, and refuses a held-out dataset featurised with another extractor state (exit 1).
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "curbside/baselines/toy_features_test.hpp"

namespace curbside::baselines {
namespace {

const std::string kTool = std::string(CURBSIDE_BINARY_DIR) + "/bin/curbside-baselines";

std::string fresh(const std::string& name) {
  const std::string dir = std::string(CURBSIDE_BINARY_DIR) + "/test-tmp/baselines_cli_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

int run(const std::string& args, const std::string& log) {
  const int rc = std::system((kTool + " " + args + " > " + log + " 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(BaselinesCli, FitsScoresAndWritesJsonWithAHoldout) {
  const std::string data = fresh("data"), holdout = fresh("holdout"), out = fresh("out") + ".json";
  ASSERT_TRUE(data::save_feature_dataset(toy_features(1, 1200), data).ok());
  data::FeatureDataset draw = toy_features(2, 400);
  draw.extractor_state = toy_features(1, 1).extractor_state;
  ASSERT_TRUE(data::save_feature_dataset(draw, holdout).ok());
  const std::string log = out + ".log";
  ASSERT_EQ(run("--data " + data + " --holdout " + holdout + " --out " + out + " --replicates 20", log), 0);
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["splits"]["holdout"]["n"], 1200);
  EXPECT_TRUE(j["splits"]["val"]["boosted_trees"]["bystanders"]["auc_within_segment"].contains("lo"));
  std::ifstream printed(log);
  const std::string text((std::istreambuf_iterator<char>(printed)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("| holdout (n 1200) | boosted_trees |"), std::string::npos) << text;
}

TEST(BaselinesCli, RefusesAHoldoutWithAnotherExtractorState) {
  const std::string data = fresh("data2"), holdout = fresh("holdout2");
  ASSERT_TRUE(data::save_feature_dataset(toy_features(1, 400), data).ok());
  ASSERT_TRUE(data::save_feature_dataset(toy_features(2, 400), holdout).ok());
  const std::string log = fresh("log2") + ".log";
  EXPECT_EQ(run("--data " + data + " --holdout " + holdout + " --replicates 0", log), 1);
  std::ifstream printed(log);
  const std::string text((std::istreambuf_iterator<char>(printed)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("extractor_state"), std::string::npos) << text;
}

}  // namespace
}  // namespace curbside::baselines
