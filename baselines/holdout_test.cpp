// The held-out dataset: its splits pooled into one, and a dataset featurised with another
// extractor state refused, naming the manifest field.
#include "curbside/baselines/holdout.hpp"

#include <filesystem>

#include <gtest/gtest.h>

#include "curbside/baselines/reference_learners.hpp"
#include "curbside/baselines/toy_features_test.hpp"

namespace curbside::baselines {
namespace {

std::string temp_dir(const std::string& name) {
  const std::string dir = std::string(CURBSIDE_BINARY_DIR) + "/test-tmp/baselines_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(PoolSplits, ConcatenatesEverySplitInOrder) {
  const data::FeatureDataset ds = toy_features(1, 100);
  const data::FeatureSplit h = pool_splits(ds, "holdout");
  EXPECT_EQ(h.name, "holdout");
  EXPECT_EQ(h.n, 300);
  EXPECT_EQ(h.attention.size(), 600u);
  EXPECT_EQ(h.bystander.size(), 300u);
  EXPECT_EQ(h.keys[100].video, ds.splits[1].keys[0].video);
}

TEST(LoadHoldout, RefusesAnotherExtractorStateAndAcceptsTheSame) {
  const data::FeatureDataset train = toy_features(1, 200);
  const std::string same = temp_dir("same"), other = temp_dir("other");
  data::FeatureDataset draw = toy_features(2, 120);
  draw.extractor_state = train.extractor_state;
  ASSERT_TRUE(data::save_feature_dataset(draw, same).ok());
  ASSERT_TRUE(data::save_feature_dataset(toy_features(3, 120), other).ok());
  auto ok = load_holdout(same, train);
  ASSERT_TRUE(ok.ok()) << ok.status().to_string();
  EXPECT_EQ(ok->n, 360);
  auto refused = load_holdout(other, train);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(refused.status().message().find("manifest.json: extractor_state"), std::string::npos);
  auto missing = load_holdout(temp_dir("missing"), train);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), ErrorCode::not_found);
}

TEST(ReferenceLearners, ScoreEverySplitByGroupAboveChance) {
  const data::FeatureDataset ds = toy_features(4, 4000);
  ReferenceParams params;
  params.trees.rounds = 40;
  params.bootstrap.replicates = 50;
  auto refs = ReferenceLearners::fit(ds.split("train"), ds.schema, params);
  ASSERT_TRUE(refs.ok()) << refs.status().to_string();
  EXPECT_EQ(refs->features(), 7);  // six raw features and one interaction
  auto j = evaluate_references(*refs, {&ds.split("val"), &ds.split("test")}, params);
  ASSERT_TRUE(j.ok()) << j.status().to_string();
  for (const char* split : {"val", "test"}) {
    for (const char* learner : {"logistic", "boosted_trees"}) {
      for (const char* group : {"non_shifted", "ego_relevant", "bystanders"}) {
        const nlohmann::json& e = (*j)["splits"][split][learner][group]["auc"];
        EXPECT_GT(e["value"].get<double>(), 0.75) << split << " " << learner << " " << group;
        EXPECT_LE(e["lo"].get<double>(), e["value"].get<double>());
      }
    }
  }
  EXPECT_EQ((*j)["params"]["boosted_trees"]["rounds"], 40);
}

}  // namespace
}  // namespace curbside::baselines
