// curbside-synth -> PSI reader -> feature extraction -> logistic-regression sanity baseline.
// The baseline must beat chance clearly on val; the Bayes posterior's AUC is the ceiling.
// 48 videos (27 / 9 / 12), not the 16 of `tiny`: labels are strongly correlated within a track
// (per-track clarity, persistent votes) and video-level covariates (base speed, road users)
// confound a 57-feature regression fitted on 8 videos, so tiny's 4 val videos say little.
#include <chrono>
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "curbside/baselines/logistic_regression.hpp"
#include "curbside/data/feature_extraction.hpp"
#include "curbside/data/psi_reader.hpp"
#include "curbside/eval/classification.hpp"
#include "curbside/synth/synth_tree.hpp"

namespace curbside::data::synth {
namespace {
namespace fs = std::filesystem;

std::vector<int> labels_of(const FeatureSplit& s) {
  std::vector<int> y;
  for (float v : s.label) y.push_back(v > 0.5f ? 1 : 0);
  return y;
}

TEST(SynthEndToEnd, LogisticBaselineBeatsChanceBelowTheBayesCeiling) {
  const fs::path root = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" / "synth_e2e";
  fs::remove_all(root);
  SynthConfig cfg;
  cfg.n_videos = 48;
  cfg.seed = 11;
  ASSERT_TRUE(write_synthetic_tree(cfg, root.string()).ok());
  ReaderOptions ropt;
  ropt.threads = 2;
  auto ds = read_psi_tree(root.string(), ropt);
  ASSERT_TRUE(ds.ok()) << ds.status().to_string();
  auto truth = read_synthetic_truth(root.string());
  ASSERT_TRUE(truth.ok()) << truth.status().to_string();
  ASSERT_TRUE(truth->has_value());
  ExtractionOptions opt;
  opt.synthetic_truth = &**truth;
  auto fd = extract_feature_dataset(*ds, opt);
  ASSERT_TRUE(fd.ok()) << fd.status().to_string();
  const FeatureSplit& train = fd->split("train");
  const FeatureSplit& val = fd->split("val");
  ASSERT_GT(train.n, 4000);
  ASSERT_GT(val.n, 1000);
  for (const auto* v : {&train.attention, &train.positional, &train.situational}) {
    for (float x : *v) ASSERT_TRUE(std::isfinite(x));
  }
  const baselines::LogisticBaseline lr =
      baselines::fit_logistic(train, fd->schema, {true, true, true, true}, 300.0);  // strong L2: ~70 training tracks
  const double auc_lr = eval::auc_roc(lr.predict(val, fd->schema), labels_of(val));
  std::vector<double> bayes(val.bayes_posterior.begin(), val.bayes_posterior.end());
  const double auc_bayes = eval::auc_roc(bayes, labels_of(val));
  std::printf("48-video val: logistic AUC %.4f, Bayes AUC %.4f (n_train %lld, n_val %lld)\n", auc_lr, auc_bayes,
              static_cast<long long>(train.n), static_cast<long long>(val.n));
  EXPECT_GT(auc_lr, 0.65);
  EXPECT_GT(auc_bayes, 0.75);
  EXPECT_LT(auc_lr, auc_bayes + 0.02);
}

}  // namespace
}  // namespace curbside::data::synth
