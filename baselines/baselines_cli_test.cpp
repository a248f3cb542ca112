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

// The model's answers in curbside-infer's CSV: a p_cal equal to the label ranks perfectly, so the
// model's row says AUC 1 where the references do not.
TEST(BaselinesCli, ScoresTheModelsPredictionsBesideTheReferences) {
  const std::string data = fresh("data3"), out = fresh("out3") + ".json", csv = fresh("infer3") + ".csv";
  const data::FeatureDataset ds = toy_features(1, 1200);
  ASSERT_TRUE(data::save_feature_dataset(ds, data).ok());
  std::ofstream infer(csv);
  infer << "row,id,status,error,p_cal\n";
  int row = 0;
  for (const data::FeatureSplit& s : ds.splits) {
    for (size_t i = 0; i < s.keys.size(); ++i) {
      const data::SampleKey& k = s.keys[i];
      infer << ++row << ',' << s.name << '/' << k.video << '/' << k.track << '/' << k.frame << ",ok,,"
            << (s.label[i] > 0.5f ? 1.0 : 0.0) << "\n";
    }
  }
  infer.close();
  const std::string log = out + ".log";
  ASSERT_EQ(run("--data " + data + " --predictions " + csv + " --out " + out + " --replicates 0", log), 0);
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  const std::string group = j["splits"]["test"]["model"].contains("non_shifted") ? "non_shifted" : "all";
  EXPECT_EQ(j["splits"]["test"]["model"][group]["auc"]["value"], 1.0) << j["splits"]["test"].dump();
  EXPECT_EQ(j["splits"]["test"]["model_rejected"], 0);
  std::ifstream printed(log);
  const std::string text((std::istreambuf_iterator<char>(printed)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("| test (n "), std::string::npos) << text;
  EXPECT_NE(text.find(") | model | 1.000"), std::string::npos) << text;
  // Holdout predictions need a holdout (and --predictions): a bad command line.
  EXPECT_EQ(run("--data " + data + " --predictions " + csv + " --holdout-predictions " + csv, log), 2);
}

}  // namespace
}  // namespace curbside::baselines
