// The evaluation groups: non-shifted windows split by role, "all" without scene families, no role
// groups without roles; and score_groups scores each group on its own windows only.
#include "curbside/baselines/window_groups.hpp"

#include <gtest/gtest.h>

#include "curbside/baselines/group_scores.hpp"
#include "curbside/baselines/toy_features_test.hpp"
#include "curbside/eval/classification.hpp"

namespace curbside::baselines {
namespace {

TEST(EvaluationGroups, SplitTheNonShiftedWindowsByRole) {
  WindowSet w;
  w.label = {0, 1, 0, 1, 1};
  w.shifted = {0, 0, 1, 0, 0};
  w.bystander = {0, 1, 0, 0, 1};
  const auto g = evaluation_groups(w);
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g[0].name, "non_shifted");
  EXPECT_EQ(g[0].rows, (std::vector<size_t>{0, 1, 3, 4}));
  EXPECT_EQ(g[1].name, "ego_relevant");
  EXPECT_EQ(g[1].rows, (std::vector<size_t>{0, 3}));
  EXPECT_EQ(g[2].name, "bystanders");
  EXPECT_EQ(g[2].rows, (std::vector<size_t>{1, 4}));
}

TEST(EvaluationGroups, WithoutFlagsAllWindowsFormOneGroup) {
  WindowSet w;
  w.label = {0, 1, 1};
  const auto g = evaluation_groups(w);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0].name, "all");
  EXPECT_EQ(g[0].rows.size(), 3u);
}

TEST(EvaluationGroups, IdsAreDenseByVideoAndBySegment) {
  const std::vector<data::SampleKey> keys = {
      {"v2", "track_1", 1}, {"v1", "track_1", 2}, {"v2", "track_2", 3}, {"v2", "track_1", 4}};
  EXPECT_EQ(video_ids(keys), (std::vector<int>{0, 1, 0, 0}));
  EXPECT_EQ(segment_ids(keys), (std::vector<int>{0, 1, 2, 0}));
}

TEST(ScoreGroups, EachGroupIsScoredOnItsOwnWindows) {
  const data::FeatureDataset ds = toy_features(2, 2000);
  const data::FeatureSplit& s = ds.split("val");
  const std::vector<double> score(s.bayes_posterior.begin(), s.bayes_posterior.end());
  const WindowSet w = window_set(s);
  const nlohmann::json j = score_groups(score, w, {0, 1, 0.95});
  for (const WindowGroup& g : evaluation_groups(w)) {
    std::vector<double> sc;
    std::vector<int> y;
    for (size_t i : g.rows) {
      sc.push_back(score[i]);
      y.push_back(w.label[i]);
    }
    EXPECT_DOUBLE_EQ(j[g.name]["auc"]["value"].get<double>(), eval::auc_roc(sc, y)) << g.name;
    EXPECT_EQ(j[g.name]["n"].get<size_t>(), g.rows.size());
  }
  EXPECT_TRUE(j.contains("bystanders"));
}

}  // namespace
}  // namespace curbside::baselines
