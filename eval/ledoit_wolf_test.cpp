#include "curbside/eval/ledoit_wolf.hpp"

#include <random>

#include <gtest/gtest.h>

namespace curbside::eval {
namespace {

// Ledoit & Wolf (2004) in the paper's notation, written independently of the implementation:
// m = tr S / p, d2 = ||S - m I||_F^2 / p, bbar2 = (1/n^2) sum_k ||x_k x_k^T - S||_F^2 / p,
// b2 = min(bbar2, d2), shrinkage = b2 / d2.
double paper_shrinkage(const Eigen::MatrixXd& x) {
  const double n = static_cast<double>(x.rows()), p = static_cast<double>(x.cols());
  const Eigen::MatrixXd xc = x.rowwise() - x.colwise().mean();
  const Eigen::MatrixXd s = xc.transpose() * xc / n;
  const double m = s.trace() / p;
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(x.cols(), x.cols());
  const double d2 = (s - m * eye).squaredNorm() / p;
  double bbar2 = 0;
  for (Eigen::Index k = 0; k < x.rows(); ++k) {
    const Eigen::VectorXd v = xc.row(k).transpose();
    bbar2 += (v * v.transpose() - s).squaredNorm();
  }
  bbar2 /= n * n * p;
  return std::min(bbar2, d2) / d2;
}

TEST(LedoitWolf, MatchesHandDerivedTwoByTwoExample) {
  // Rows (1,0), (-1,0), (0,2), (0,-2): mean 0, S = diag(0.5, 2), m = 1.25, d2 = 0.5625,
  // each ||x x^T - S||^2 = 4.25, bbar2 = 17 / 32, shrinkage = (17/32) / (9/16) = 17/18,
  // covariance = S / 18 + (17/18) 1.25 I = diag(21.75/18, 23.25/18).
  Eigen::MatrixXd x(4, 2);
  x << 1, 0, -1, 0, 0, 2, 0, -2;
  const LedoitWolf lw = ledoit_wolf(x);
  EXPECT_NEAR(lw.shrinkage, 17.0 / 18.0, 1e-14);
  EXPECT_NEAR(lw.covariance(0, 0), 21.75 / 18.0, 1e-14);
  EXPECT_NEAR(lw.covariance(1, 1), 23.25 / 18.0, 1e-14);
  EXPECT_NEAR(lw.covariance(0, 1), 0.0, 1e-14);
  EXPECT_NEAR(lw.location.norm(), 0.0, 1e-15);
}

TEST(LedoitWolf, MatchesPaperFormulaOnRandomCorrelatedData) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  Eigen::MatrixXd x(40, 5);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const double common = g(rng);
    for (Eigen::Index j = 0; j < x.cols(); ++j) x(i, j) = 3.0 + common * (j + 1) * 0.5 + g(rng);
  }
  const LedoitWolf lw = ledoit_wolf(x);
  const double shrink = paper_shrinkage(x);
  EXPECT_NEAR(lw.shrinkage, shrink, 1e-12);
  EXPECT_GT(lw.shrinkage, 0.0);
  EXPECT_LT(lw.shrinkage, 1.0);
  const Eigen::MatrixXd xc = x.rowwise() - x.colwise().mean();
  const Eigen::MatrixXd s = xc.transpose() * xc / 40.0;
  const Eigen::MatrixXd expect = (1 - shrink) * s + shrink * (s.trace() / 5.0) * Eigen::MatrixXd::Identity(5, 5);
  EXPECT_NEAR((lw.covariance - expect).cwiseAbs().maxCoeff(), 0.0, 1e-12);
}

TEST(LedoitWolf, SingleFeatureIsThePlainVariance) {
  Eigen::MatrixXd x(3, 1);
  x << 1, 2, 6;  // mean 3, deviations -2, -1, 3 -> variance 14/3
  const LedoitWolf lw = ledoit_wolf(x);
  EXPECT_EQ(lw.shrinkage, 0.0);
  EXPECT_NEAR(lw.covariance(0, 0), 14.0 / 3.0, 1e-14);
}

TEST(LedoitWolf, PrecisionInvertsCovariancePlusRidge) {
  Eigen::MatrixXd cov(2, 2);
  cov << 2, 1, 1, 2;  // inverse of [[2.5,1],[1,2.5]] = [[2.5,-1],[-1,2.5]] / 5.25
  auto prec = precision_cholesky(cov, 0.5, "test");
  ASSERT_TRUE(prec.ok());
  EXPECT_NEAR((*prec)(0, 0), 2.5 / 5.25, 1e-14);
  EXPECT_NEAR((*prec)(0, 1), -1.0 / 5.25, 1e-14);
  EXPECT_NEAR(mahalanobis_d2(Eigen::Vector2d(0, 0), *prec, Eigen::Vector2d(1, 1)), (2.5 - 2 + 2.5) / 5.25, 1e-14);
}

TEST(LedoitWolf, PrecisionRejectsIndefiniteCovarianceNamingIt) {
  Eigen::MatrixXd cov(2, 2);
  cov << 1, 2, 2, 1;  // eigenvalues 3, -1
  auto prec = precision_cholesky(cov, 0.0, "maha.precision");
  ASSERT_FALSE(prec.ok());
  EXPECT_EQ(prec.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(prec.status().message().find("maha.precision"), std::string::npos);
}

TEST(LedoitWolf, FitMahalanobisUsesClassMeansAndTiedClassCentredCovariance) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  const int n = 60, d = 3;
  Eigen::MatrixXd mu(n, d);
  std::vector<int> y(n);
  for (int i = 0; i < n; ++i) {
    y[i] = i % 3 == 0 ? 1 : 0;
    for (int j = 0; j < d; ++j) mu(i, j) = g(rng) + (y[i] ? 4.0 : -1.0) * (j == 0);
  }
  auto st = fit_mahalanobis(mu, y);
  ASSERT_TRUE(st.ok()) << st.status().to_string();
  // Class means by direct averaging.
  Eigen::RowVectorXd m1 = Eigen::RowVectorXd::Zero(d);
  for (int i = 0; i < n; i += 3) m1 += mu.row(i);
  m1 /= 20.0;
  EXPECT_NEAR((st->class_means.row(1) - m1).norm(), 0.0, 1e-12);
  // Tied covariance: LW of class-centred rows plus the default ridge.
  Eigen::MatrixXd c = mu;
  for (int i = 0; i < n; ++i) c.row(i) -= st->class_means.row(y[i]);
  const LedoitWolf lwc = ledoit_wolf(c);
  Eigen::MatrixXd a = lwc.covariance;
  a.diagonal().array() += 1e-6 * lwc.covariance.trace() / d;
  EXPECT_NEAR((st->class_precision * a - Eigen::MatrixXd::Identity(d, d)).norm(), 0.0, 1e-9);
  const LedoitWolf lw = ledoit_wolf(mu);
  Eigen::MatrixXd b = lw.covariance;
  b.diagonal().array() += 1e-6 * lw.covariance.trace() / d;
  EXPECT_NEAR((st->precision * b - Eigen::MatrixXd::Identity(d, d)).norm(), 0.0, 1e-9);
  // D2_cc is the minimum over the two classes.
  const Eigen::VectorXd x = Eigen::Vector3d(4.0, 0.2, -0.3);
  const double d0 = mahalanobis_d2(st->class_means.row(0).transpose(), st->class_precision, x);
  const double d1 = mahalanobis_d2(st->class_means.row(1).transpose(), st->class_precision, x);
  EXPECT_DOUBLE_EQ(st->d2_cc(x), std::min(d0, d1));
  EXPECT_LT(d1, d0);
}

TEST(LedoitWolf, FitMahalanobisRejectsAMissingClass) {
  Eigen::MatrixXd mu = Eigen::MatrixXd::Random(5, 2);
  auto st = fit_mahalanobis(mu, {0, 0, 0, 0, 0});
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(st.status().message().find("class 1 has no sample"), std::string::npos);
}

}  // namespace
}  // namespace curbside::eval
