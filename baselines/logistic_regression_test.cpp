// The logistic reference on a known linear signal: it recovers the sign and the ordering of the
// true coefficients and refuses inputs it cannot fit, naming them.
#include "curbside/baselines/logistic_regression.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "curbside/eval/classification.hpp"

namespace curbside::baselines {
namespace {

TEST(LogisticRegression, RecoversTheSignAndOrderingOfAKnownSignal) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double truth[4] = {2.0, -1.0, 0.5, 0.0};
  const int n = 20000;
  Eigen::MatrixXd z(n, 4);
  std::vector<int> y(n);
  for (int i = 0; i < n; ++i) {
    double eta = -0.3;
    for (int j = 0; j < 4; ++j) {
      z(i, j) = normal(rng);
      eta += truth[j] * z(i, j);
    }
    y[static_cast<size_t>(i)] = u(rng) < 1.0 / (1.0 + std::exp(-eta)) ? 1 : 0;
  }
  auto lr = LogisticRegression::fit(z, y, {});
  ASSERT_TRUE(lr.ok()) << lr.status().to_string();
  const Eigen::VectorXd& w = lr->weights();
  EXPECT_GT(w(0), w(2));
  EXPECT_GT(w(2), std::abs(w(3)));
  EXPECT_LT(w(1), 0.0);
  EXPECT_NEAR(w(0), 2.0, 0.1);
  EXPECT_NEAR(w(1), -1.0, 0.1);
  EXPECT_NEAR(w(3), 0.0, 0.05);
  EXPECT_NEAR(lr->bias(), -0.3, 0.1);
  EXPECT_GT(eval::auc_roc(lr->predict(z), y), 0.85);
}

TEST(LogisticRegression, AStrongerPenaltyShrinksTheCoefficients) {
  Eigen::MatrixXd z(4, 1);
  z << -1, -0.5, 0.5, 1;
  const std::vector<int> y = {0, 1, 0, 1};
  auto weak = LogisticRegression::fit(z, y, {0.1, 50});
  auto strong = LogisticRegression::fit(z, y, {100.0, 50});
  ASSERT_TRUE(weak.ok() && strong.ok());
  EXPECT_GT(weak->weights()(0), strong->weights()(0));
  EXPECT_GT(strong->weights()(0), 0.0);
}

TEST(LogisticRegression, RefusesOneClassAndMismatchedSizesByName) {
  Eigen::MatrixXd z = Eigen::MatrixXd::Ones(3, 2);
  auto one_class = LogisticRegression::fit(z, {1, 1, 1}, {});
  ASSERT_FALSE(one_class.ok());
  EXPECT_EQ(one_class.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(one_class.status().message().find("one class"), std::string::npos);
  auto sizes = LogisticRegression::fit(z, {0, 1}, {});
  ASSERT_FALSE(sizes.ok());
  EXPECT_NE(sizes.status().message().find("3 rows but 2 labels"), std::string::npos);
  auto penalty = LogisticRegression::fit(z, {0, 1, 0}, {-1.0, 10});
  ASSERT_FALSE(penalty.ok());
  EXPECT_NE(penalty.status().message().find("l2"), std::string::npos);
}

}  // namespace
}  // namespace curbside::baselines
