// The boosted-trees reference: it finds an interaction-only signal that no linear score can see
// (logistic regression stays at chance), predicts the same values on every run, and refuses
// bad parameters by name.
#include "curbside/baselines/boosted_trees.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "curbside/baselines/logistic_regression.hpp"
#include "curbside/eval/classification.hpp"

namespace curbside::baselines {
namespace {

// y depends on the sign of x0 · x1 only (an XOR): each feature alone carries no information.
struct Draw {
  Eigen::MatrixXd z;
  std::vector<int> y;
};

Draw interaction_only(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Draw d{Eigen::MatrixXd(n, 3), std::vector<int>(static_cast<size_t>(n))};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < 3; ++j) d.z(i, j) = normal(rng);
    const double eta = 3.0 * (d.z(i, 0) * d.z(i, 1) > 0 ? 1.0 : -1.0);
    d.y[static_cast<size_t>(i)] = u(rng) < 1.0 / (1.0 + std::exp(-eta)) ? 1 : 0;
  }
  return d;
}

TEST(BoostedTrees, BeatLogisticRegressionOnAnInteractionOnlySignal) {
  const Draw train = interaction_only(6000, 1), test = interaction_only(4000, 2);
  BoostedTreeParams p;
  p.rounds = 60;
  auto gbt = BoostedTrees::fit(train.z, train.y, p);
  ASSERT_TRUE(gbt.ok()) << gbt.status().to_string();
  auto p_gbt = gbt->predict(test.z);
  ASSERT_TRUE(p_gbt.ok()) << p_gbt.status().to_string();
  auto lr = LogisticRegression::fit(train.z, train.y, {});
  ASSERT_TRUE(lr.ok());
  const double auc_gbt = eval::auc_roc(*p_gbt, test.y), auc_lr = eval::auc_roc(lr->predict(test.z), test.y);
  EXPECT_GT(auc_gbt, 0.85);
  EXPECT_LT(std::abs(auc_lr - 0.5), 0.05);
  EXPECT_GT(auc_gbt, auc_lr + 0.3);
}

TEST(BoostedTrees, TheSameInputsGiveTheSamePredictions) {
  const Draw train = interaction_only(2000, 5);
  BoostedTreeParams p;
  p.rounds = 20;
  auto a = BoostedTrees::fit(train.z, train.y, p);
  auto b = BoostedTrees::fit(train.z, train.y, p);
  ASSERT_TRUE(a.ok() && b.ok());
  auto pa = a->predict(train.z);
  auto pb = b->predict(train.z);
  ASSERT_TRUE(pa.ok() && pb.ok());
  EXPECT_EQ(*pa, *pb);
}

TEST(BoostedTrees, RefusesBadParametersAndColumnCountsByName) {
  const Draw train = interaction_only(500, 7);
  BoostedTreeParams p;
  p.learning_rate = 0;
  auto bad = BoostedTrees::fit(train.z, train.y, p);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(bad.status().message().find("learning_rate"), std::string::npos);
  p = BoostedTreeParams{};
  p.rounds = 2;
  auto ok = BoostedTrees::fit(train.z, train.y, p);
  ASSERT_TRUE(ok.ok());
  auto wrong = ok->predict(Eigen::MatrixXd::Zero(3, 5));
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.status().message().find("5 columns"), std::string::npos);
  auto one_class = BoostedTrees::fit(train.z, std::vector<int>(500, 0), p);
  ASSERT_FALSE(one_class.ok());
  EXPECT_NE(one_class.status().message().find("one class"), std::string::npos);
}

}  // namespace
}  // namespace curbside::baselines
