#include "curbside/eval/calibration.hpp"

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace curbside::eval {
namespace {

double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

// n labels drawn from sigmoid(l), l ~ N(0, 1.5^2), and the logits a model reports for them:
// scale * l + shift.
struct Scored {
  std::vector<double> logit;
  std::vector<int> y;
};
Scored draw_scored(int n, uint64_t seed, double scale, double shift) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scored s;
  for (int i = 0; i < n; ++i) {
    const double l = g(rng);
    s.y.push_back(u(rng) < sigmoid(l) ? 1 : 0);
    s.logit.push_back(scale * l + shift);
  }
  return s;
}

TEST(Calibration, BrierMatchesHandValue) { EXPECT_DOUBLE_EQ(brier({0.2, 0.7}, {0, 1}), (0.04 + 0.09) / 2); }

TEST(Calibration, EceClass1MatchesHandValue) {
  // 15 bins of width 1/15: 0.05 -> bin 0; 0.9 and 0.92 -> bin 13 (0.8667, 0.9333].
  // ECE = 1/3 |0 - 0.05| + 2/3 |0.5 - 0.91| = 0.29.
  EXPECT_NEAR(ece_class1({0.05, 0.9, 0.92}, {0, 1, 0}), 0.29, 1e-12);
  const auto bins = reliability_class1({0.05, 0.9, 0.92}, {0, 1, 0});
  ASSERT_EQ(bins.size(), 15u);
  EXPECT_EQ(bins[13].count, 2);
  EXPECT_NEAR(bins[13].mean_confidence, 0.91, 1e-12);
  EXPECT_NEAR(bins[13].mean_outcome, 0.5, 1e-12);
}

TEST(Calibration, EceConfidenceBinsMaxProbabilityAgainstCorrectness) {
  // conf = 0.95 (pred 0, y 0: correct), 0.9 (pred 1, y 1: correct), 0.92 (pred 1, y 0: wrong).
  // Bins 14 | 13, 13: 1/3 |1 - 0.95| + 2/3 |0.5 - 0.91| = 0.29.
  EXPECT_NEAR(ece_confidence({0.05, 0.9, 0.92}, {0, 1, 0}), 0.29, 1e-12);
  // A perfectly separated, confident classifier at p in {0, 1} has zero ECE.
  EXPECT_NEAR(ece_confidence({0.0, 1.0}, {0, 1}), 0.0, 1e-15);
}

TEST(Calibration, NllOfProbabilitiesAndLogitsAgree) {
  EXPECT_NEAR(nll({0.8, 0.3}, {1, 0}), -(std::log(0.8) + std::log(0.7)) / 2, 1e-15);
  const std::vector<double> l = {-3.0, 0.5, 2.0, 40.0, -40.0};
  const std::vector<int> y = {0, 1, 0, 1, 0};
  std::vector<double> p;
  for (double v : l) p.push_back(sigmoid(v / 2.0));
  EXPECT_NEAR(nll_logits(l, y, 2.0), nll(p, y), 1e-12);
}

TEST(Calibration, NllLogitsIsStableForHugeLogits) {
  EXPECT_NEAR(nll_logits({1000.0}, {0}), 1000.0, 1e-9);
  EXPECT_NEAR(nll_logits({-1000.0}, {0}), 0.0, 1e-12);
}

TEST(Calibration, FitTemperatureRecoversOverconfidenceAndZeroesTheGradient) {
  // The model reports 3 l, so the optimal tau is about 3.
  const auto [logit, y] = draw_scored(20000, 11, 3.0, 0.0);
  const double tau = fit_temperature(logit, y);
  EXPECT_NEAR(tau, 3.0, 0.15);
  // First-order condition of the NLL in s = 1/tau: sum (sigmoid(l / tau) - y) l = 0.
  double grad = 0;
  for (size_t i = 0; i < logit.size(); ++i) grad += (sigmoid(logit[i] / tau) - y[i]) * logit[i];
  EXPECT_NEAR(grad / static_cast<double>(logit.size()), 0.0, 1e-6);
  EXPECT_LT(nll_logits(logit, y, tau), nll_logits(logit, y, tau * 1.01));
  EXPECT_LT(nll_logits(logit, y, tau), nll_logits(logit, y, tau / 1.01));
}

TEST(Calibration, FitBiasTemperatureRecoversAShiftedOverconfidentLogit) {
  // The model reports 2 l - 1.5 (over-confident, biased toward 0).
  const auto [logit, y] = draw_scored(40000, 7, 2.0, -1.5);
  const BiasTemperature bt = fit_bias_temperature(logit, y);
  // sigmoid((2 l - 1.5 + bias) / tau) = sigmoid(l)  <=>  tau = 2, bias = 1.5.
  EXPECT_NEAR(bt.tau, 2.0, 0.1);
  EXPECT_NEAR(bt.bias, 1.5, 0.1);
  // Both first-order conditions hold at the optimum.
  double g_scale = 0, g_bias = 0;
  for (size_t i = 0; i < logit.size(); ++i) {
    const double r = sigmoid((logit[i] + bt.bias) / bt.tau) - y[i];
    g_scale += r * logit[i];
    g_bias += r;
  }
  EXPECT_NEAR(g_scale / static_cast<double>(logit.size()), 0.0, 1e-6);
  EXPECT_NEAR(g_bias / static_cast<double>(logit.size()), 0.0, 1e-6);
  // And it beats temperature alone, which cannot remove the bias.
  const double tau_only = fit_temperature(logit, y);
  std::vector<double> shifted(logit);
  for (auto& v : shifted) v += bt.bias;
  EXPECT_LT(nll_logits(shifted, y, bt.tau), nll_logits(logit, y, tau_only) - 0.01);
}

}  // namespace
}  // namespace curbside::eval
