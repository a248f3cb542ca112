// Ledoit–Wolf shrunk covariance exactly as scikit-learn's LedoitWolf (centring by the mean,
// Ledoit & Wolf 2004 shrinkage), precision by Cholesky, and the Mahalanobis statistics of
// MODEL.md §6 (class-agnostic and class-conditional with a tied covariance, Lee et al. 2018).
//   auto stats = curbside::eval::fit_mahalanobis(train_mu, train_labels);   // Result<...>
//   double d2 = curbside::eval::mahalanobis_d2(stats->mean, stats->precision, mu_row);
// Thread safety: pure functions; safe to call concurrently.
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "curbside/base/status.hpp"

namespace curbside::eval {

struct LedoitWolf {
  Eigen::VectorXd location;    // column means
  Eigen::MatrixXd covariance;  // (1 - shrinkage) * S + shrinkage * (tr S / p) * I
  double shrinkage = 0;        // in [0, 1]
};

// X is n × p (rows are samples), n >= 1, p >= 1. S is the maximum-likelihood covariance of the
// mean-centred X (divided by n). With p == 1 the shrinkage is 0, as in scikit-learn.
LedoitWolf ledoit_wolf(const Eigen::MatrixXd& x);

// (cov + lambda I)^-1 by Cholesky; invalid_argument naming `what` if not positive definite.
Result<Eigen::MatrixXd> precision_cholesky(const Eigen::MatrixXd& cov, double lambda, const char* what);

// The default ridge of MODEL.md §6: 1e-6 × trace(cov) / p.
double default_ridge(const Eigen::MatrixXd& cov);

// (x - m)^T P (x - m).
double mahalanobis_d2(const Eigen::VectorXd& mean, const Eigen::MatrixXd& precision, const Eigen::VectorXd& x);

struct MahalanobisStats {
  Eigen::VectorXd mean;             // m, class-agnostic mean of train mu       (maha.mean)
  Eigen::MatrixXd precision;        // (LW(train mu) + lambda I)^-1              (maha.precision)
  Eigen::MatrixXd class_means;      // 2 × d_z, rows class 0, class 1            (maha.class_means)
  Eigen::MatrixXd class_precision;  // (LW(class-centred mu) + lambda_c I)^-1    (maha.class_precision)
  double shrinkage = 0, class_shrinkage = 0;
  double lambda = 0, class_lambda = 0;

  double d2(const Eigen::VectorXd& x) const { return mahalanobis_d2(mean, precision, x); }
  // min_c (x - m_c)^T P_c (x - m_c).
  double d2_cc(const Eigen::VectorXd& x) const;
};

// mu is n × d_z, label[i] in {0, 1}. invalid_argument if sizes differ, a class has no sample,
// or a covariance is not positive definite after the ridge.
Result<MahalanobisStats> fit_mahalanobis(const Eigen::MatrixXd& mu, const std::vector<int>& label);

}  // namespace curbside::eval
