// Bootstrap intervals over videos: the weighted AUC equals eval::auc_roc with unit weights and
// a duplicated video with weight 2, the interval holds the point estimate and is reproducible,
// and correlated windows (one video) give no spread where independent ones would.
#include "curbside/baselines/video_bootstrap.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "curbside/eval/classification.hpp"

namespace curbside::baselines {
namespace {

TEST(WeightedAuc, EqualsTheUnweightedAucWithTiesAndCountsAWeightAsCopies) {
  const std::vector<double> s = {0.1, 0.4, 0.4, 0.8, 0.3, 0.4, 0.9};
  const std::vector<int> y = {0, 0, 1, 1, 1, 0, 1};
  EXPECT_DOUBLE_EQ(weighted_auc(s, y, std::vector<double>(s.size(), 1.0)), eval::auc_roc(s, y));
  std::vector<double> w(s.size(), 1.0);
  w[1] = 2.0;
  std::vector<double> s2 = s;
  std::vector<int> y2 = y;
  s2.push_back(s[1]);
  y2.push_back(y[1]);
  EXPECT_DOUBLE_EQ(weighted_auc(s, y, w), eval::auc_roc(s2, y2));
  EXPECT_TRUE(std::isnan(weighted_auc(s, std::vector<int>(s.size(), 1), w)));
}

struct Windows {
  std::vector<double> score;
  std::vector<int> label, video, segment;
};

Windows noisy_score(int videos, int per_video, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Windows w;
  for (int v = 0; v < videos; ++v) {
    for (int k = 0; k < per_video; ++k) {
      const int y = (k + v) % 2;
      w.score.push_back(y + g(rng));
      w.label.push_back(y);
      w.video.push_back(v);
      w.segment.push_back(v * 10 + k % 3);
    }
  }
  return w;
}

TEST(BootstrapAuc, TheIntervalHoldsThePointEstimateAndIsReproducible) {
  const Windows w = noisy_score(30, 40, 4);
  const AucEstimates a = bootstrap_auc(w.score, w.label, w.video, w.segment, {500, 9, 0.95});
  EXPECT_DOUBLE_EQ(a.pooled.value, eval::auc_roc(w.score, w.label));
  EXPECT_DOUBLE_EQ(a.within_segment.value, eval::within_group_auc(w.score, w.label, w.segment));
  EXPECT_EQ(a.videos, 30);
  EXPECT_EQ(a.segments, 90);
  EXPECT_EQ(a.n, 1200);
  for (const Estimate* e : {&a.pooled, &a.within_segment}) {
    EXPECT_LT(e->lo, e->value);
    EXPECT_GT(e->hi, e->value);
    EXPECT_LT(e->hi - e->lo, 0.15);
  }
  const AucEstimates b = bootstrap_auc(w.score, w.label, w.video, w.segment, {500, 9, 0.95});
  EXPECT_EQ(a.pooled.lo, b.pooled.lo);
  EXPECT_EQ(a.within_segment.hi, b.within_segment.hi);
  const AucEstimates other_seed = bootstrap_auc(w.score, w.label, w.video, w.segment, {500, 10, 0.95});
  EXPECT_NE(a.pooled.lo, other_seed.pooled.lo);
}

TEST(BootstrapAuc, ResamplesVideosNotWindows) {
  // All windows in one video: every replicate draws that video, so the interval has no width.
  Windows w = noisy_score(1, 400, 5);
  const AucEstimates one = bootstrap_auc(w.score, w.label, w.video, w.segment, {200, 1, 0.95});
  EXPECT_DOUBLE_EQ(one.pooled.lo, one.pooled.value);
  EXPECT_DOUBLE_EQ(one.pooled.hi, one.pooled.value);
  // The same windows as 400 videos of one window each: the windows are resampled, and it spreads.
  for (size_t i = 0; i < w.video.size(); ++i) w.video[i] = static_cast<int>(i);
  const AucEstimates many = bootstrap_auc(w.score, w.label, w.video, w.segment, {200, 1, 0.95});
  EXPECT_GT(many.pooled.hi - many.pooled.lo, 0.02);
}

TEST(BootstrapAuc, NoReplicatesGivePointEstimatesOnly) {
  const Windows w = noisy_score(5, 20, 6);
  const AucEstimates a = bootstrap_auc(w.score, w.label, w.video, w.segment, {0, 1, 0.95});
  EXPECT_TRUE(std::isfinite(a.pooled.value));
  EXPECT_TRUE(std::isnan(a.pooled.lo));
  EXPECT_TRUE(a.to_json()["auc"]["lo"].is_null());
}

}  // namespace
}  // namespace curbside::baselines
