// summarise_seed's calibration by group: base rates, ECE per scene family, and the bound that a
// bias and tau fitted on the group itself reach. Two families miscalibrated by opposite known
// intercepts: each family alone can be recalibrated, the mixture cannot.
#include "curbside/train/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include <gtest/gtest.h>

#include "curbside/baselines/group_scores.hpp"
#include "curbside/eval/classification.hpp"
#include "curbside/train/report_comparison.hpp"

namespace curbside::train {
namespace {

struct Draw {
  SeedResult r;
  ScaledSplit test;
};

// Labels follow sigmoid(z); the "model" reports sigmoid(z + offset) with offset -1.5 on the
// normal family and +1.5 on the shifted one (too low, then too high).
Draw draw(int n_per_family) {
  Draw d;
  std::mt19937 rng(11);
  std::normal_distribution<double> z_dist(0.0, 2.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int family = 0; family < 2; ++family) {
    const double offset = family ? 1.5 : -1.5;
    for (int i = 0; i < n_per_family; ++i) {
      const double z = z_dist(rng);
      const int y = u(rng) < 1.0 / (1.0 + std::exp(-z)) ? 1 : 0;
      const double logit = z + offset;
      d.r.test.logit.push_back(logit);
      d.r.test.p_cal.push_back(1.0 / (1.0 + std::exp(-logit)));
      d.r.test.kl_score.push_back(0.0);
      d.r.test.d2.push_back(family);
      d.r.test.d2_cc.push_back(family);
      d.r.test.abstain.push_back(static_cast<uint8_t>(family));
      d.test.label.push_back(y);
      d.test.shifted.push_back(static_cast<uint8_t>(family));
    }
  }
  d.test.n = static_cast<int64_t>(d.test.label.size());
  d.test.name = "test";
  return d;
}

TEST(SummariseSeed, CalibrationByFamilyAndTheRecalibrationBound) {
  const Draw d = draw(20000);
  const nlohmann::json j = summarise_seed(d.r, d.test);
  double rate[2] = {0, 0};
  for (size_t i = 0; i < d.test.label.size(); ++i) rate[d.test.shifted[i]] += d.test.label[i];
  EXPECT_DOUBLE_EQ(j["base_rate_in_distribution"].get<double>(), rate[0] / 20000);
  EXPECT_DOUBLE_EQ(j["base_rate_shifted"].get<double>(), rate[1] / 20000);
  EXPECT_DOUBLE_EQ(j["abstain_rate_in_distribution"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["abstain_rate_shifted"].get<double>(), 1.0);
  // A shift of 1.5 in the logit leaves each family far from calibrated...
  EXPECT_GT(j["ece_class1_cal_in_distribution"].get<double>(), 0.15);
  EXPECT_GT(j["ece_class1_cal_shifted"].get<double>(), 0.15);
  // ...but a bias fitted on the family undoes it (sampling noise of 20k draws, 15 bins)...
  EXPECT_LT(j["ece_class1_test_fit_bound_in_distribution"].get<double>(), 0.02);
  EXPECT_LT(j["ece_class1_test_fit_bound_shifted"].get<double>(), 0.02);
  // ...while no single bias and tau serve both families at once. (Bins pool the families, whose
  // errors partly cancel there, so the pooled bound is smaller than each family's raw ECE.)
  const double family_bound = std::max(j["ece_class1_test_fit_bound_in_distribution"].get<double>(),
                                       j["ece_class1_test_fit_bound_shifted"].get<double>());
  EXPECT_GT(j["ece_class1_test_fit_bound"].get<double>(), 3 * family_bound);
  std::printf("[report] ECE class-1 bound: pooled %.4f, per family <= %.4f\n",
              j["ece_class1_test_fit_bound"].get<double>(), family_bound);
  EXPECT_LT(j["mean_p_cal_in_distribution"].get<double>(), j["base_rate_in_distribution"].get<double>());
  EXPECT_GT(j["mean_p_cal_shifted"].get<double>(), j["base_rate_shifted"].get<double>());
  EXPECT_TRUE(j.contains("auc_shifted"));
}

// Roles split the non-shifted windows only; each role's AUC is the AUC of exactly its windows.
TEST(SummariseSeed, RolesSplitTheNonShiftedWindows) {
  Draw d = draw(3000);
  std::vector<double> p_bystander;
  std::vector<int> y_bystander;
  int ego_relevant = 0;
  for (size_t i = 0; i < d.test.label.size(); ++i) {
    const bool bystander = i % 3 == 0;
    d.test.bystander.push_back(bystander ? 1 : 0);
    if (bystander) d.r.test.p_cal[i] = 0.5 * d.r.test.p_cal[i] + 0.5 * ((i / 3) % 2);  // noisier: a lower AUC
    if (d.test.shifted[i]) continue;
    if (bystander) {
      p_bystander.push_back(d.r.test.p_cal[i]);
      y_bystander.push_back(d.test.label[i]);
    } else {
      ++ego_relevant;
    }
  }
  const nlohmann::json j = summarise_seed(d.r, d.test);
  EXPECT_EQ(j["n_bystander"].get<size_t>(), p_bystander.size());
  EXPECT_EQ(j["n_ego_relevant"].get<int>(), ego_relevant);
  EXPECT_EQ(j["n_in_distribution"].get<int>(), 3000);
  EXPECT_DOUBLE_EQ(j["auc_bystander"].get<double>(), eval::auc_roc(p_bystander, y_bystander));
  EXPECT_LT(j["auc_bystander"].get<double>(), j["auc_ego_relevant"].get<double>() - 0.05);
  EXPECT_FALSE(j.contains("bayes_auc_bystander"));  // no posterior in this draw
}

// The within-segment AUC ranks each pedestrian segment's own windows: a score offset per segment
// changes the pooled AUC but not it.
TEST(SummariseSeed, AucWithinSegmentIgnoresOffsetsBetweenSegments) {
  Draw d = draw(3000);
  std::vector<double> p;
  std::vector<int> y, segment;
  for (size_t i = 0; i < d.test.label.size(); ++i) {
    const int seg = static_cast<int>(i / 20);
    d.test.keys.push_back(
        {"video_" + std::to_string(seg / 5), "track_" + std::to_string(seg % 5), static_cast<int>(i)});
    d.r.test.p_cal[i] = 0.2 * d.r.test.p_cal[i] + 0.8 * (seg % 2);  // every other segment lifted
    if (d.test.shifted[i]) continue;
    p.push_back(d.r.test.p_cal[i]);
    y.push_back(d.test.label[i]);
    segment.push_back(seg);
  }
  const nlohmann::json j = summarise_seed(d.r, d.test);
  EXPECT_DOUBLE_EQ(j["auc_within_segment_in_distribution"].get<double>(), eval::within_group_auc(p, y, segment));
  EXPECT_GT(j["auc_within_segment_in_distribution"].get<double>(), j["auc_in_distribution"].get<double>() + 0.05);
  EXPECT_FALSE(j.contains("bayes_auc_within_segment"));  // no posterior in this draw
  d.test.keys.clear();
  EXPECT_FALSE(summarise_seed(d.r, d.test).contains("auc_within_segment"));
}

TEST(SummariseSeed, RealDataHasNoFamilyKeys) {
  Draw d = draw(500);
  d.test.shifted.clear();
  const nlohmann::json j = summarise_seed(d.r, d.test);
  EXPECT_TRUE(j["ece_class1_test_fit_bound"].is_number());
  EXPECT_TRUE(j["base_rate"].is_number());
  EXPECT_FALSE(j.contains("ece_class1_cal_shifted"));
  EXPECT_FALSE(j.contains("auc_shifted"));
  EXPECT_FALSE(j.contains("auc_bystander"));
}

TEST(SummariseSeed, MacroF1IsTheMeanOfBothClassesF1) {
  const Draw d = draw(2000);
  const nlohmann::json j = summarise_seed(d.r, d.test);
  EXPECT_DOUBLE_EQ(j["macro_f1"].get<double>(), (j["class0_f1"].get<double>() + j["class1_f1"].get<double>()) / 2);
  EXPECT_NE(j["macro_f1"].get<double>(), j["f1"].get<double>());
}

// A run with the reference learners and a holdout: metrics.json carries both and the model's
// scores on the same groups, and report.md puts them side by side and prints the holdout.
TEST(WriteReport, IncludesTheReferenceLearnersAndTheHoldout) {
  Draw d = draw(1500);
  for (size_t i = 0; i < d.test.label.size(); ++i) {
    d.test.bystander.push_back(i % 3 == 0 ? 1 : 0);
    d.test.keys.push_back({"video_" + std::to_string(i / 60), "track_" + std::to_string(i / 20 % 3), 0});
    d.test.bayes_posterior.push_back(static_cast<float>(d.r.test.p_cal[i]));
    d.r.test.attn.insert(d.r.test.attn.end(), 16, 1.0f / 16);
  }
  d.test.x[0].assign(d.test.label.size(), 0.0f);
  d.test.dim = {1, 0, 0, 0};
  TrainingData data;
  data.test = d.test;
  data.val = d.test;
  data.val.name = "val";
  data.train.name = "train";
  d.r.val = d.r.test;
  const std::vector<SeedResult> seeds = {d.r, d.r};
  ReportComparisons c;
  ScaledSplit holdout = d.test;
  holdout.name = "holdout";
  c.holdout = &holdout;
  c.holdout_predictions = {d.r.test, d.r.test};
  // Stand-ins for baselines::evaluate_references: the posterior as one learner, noise as the other.
  const baselines::WindowSet w{d.test.label, d.test.shifted, d.test.bystander, d.test.keys};
  std::vector<double> noise(d.test.label.size());
  for (size_t i = 0; i < noise.size(); ++i) noise[i] = static_cast<double>((i * 7919) % 101);
  const std::vector<double> bayes(d.test.bayes_posterior.begin(), d.test.bayes_posterior.end());
  for (const char* split : {"val", "test", "holdout"}) {
    c.references["splits"][split] = {{"n", d.test.n},
                                     {"logistic", baselines::score_groups(bayes, w, {20, 1, 0.95})},
                                     {"boosted_trees", baselines::score_groups(noise, w, {20, 1, 0.95})}};
  }
  const std::string dir = std::string(CURBSIDE_BINARY_DIR) + "/test-tmp/report_with_references";
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(write_report(seeds, 0, data, {{"preset", "test"}}, dir, c).ok());
  std::ifstream mj(dir + "/metrics.json");
  const nlohmann::json m = nlohmann::json::parse(mj);
  ASSERT_TRUE(m.contains("comparison"));
  EXPECT_EQ(m["comparison"]["references"], c.references);
  const nlohmann::json& model = m["comparison"]["model"]["holdout"];
  EXPECT_EQ(model["per_seed"].size(), 2u);
  EXPECT_DOUBLE_EQ(model["best_seed"]["non_shifted"]["auc"]["value"].get<double>(),
                   c.references["splits"]["holdout"]["logistic"]["non_shifted"]["auc"]["value"].get<double>());
  EXPECT_TRUE(model["best_seed"]["bystanders"]["auc_within_segment"]["lo"].is_number());
  EXPECT_EQ(m["holdout"]["n"], d.test.n);
  EXPECT_TRUE(m["holdout"]["mean_std"]["macro_f1"]["mean"].is_number());
  std::ifstream md_file(dir + "/report.md");
  const std::string md((std::istreambuf_iterator<char>(md_file)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("## Against reference learners"), std::string::npos);
  EXPECT_NE(md.find("| holdout | bystanders (n "), std::string::npos) << md;
  EXPECT_NE(md.find("model, holdout"), std::string::npos);
  EXPECT_NE(md.find("| macro_f1 |"), std::string::npos);
  // Without comparisons the report has neither section.
  const std::string plain = dir + "_plain";
  std::filesystem::remove_all(plain);
  ASSERT_TRUE(write_report(seeds, 0, data, {{"preset", "test"}}, plain).ok());
  std::ifstream plain_md(plain + "/report.md");
  const std::string text((std::istreambuf_iterator<char>(plain_md)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.find("reference learners"), std::string::npos);
  EXPECT_EQ(text.find("model, holdout"), std::string::npos);
}

}  // namespace
}  // namespace curbside::train
