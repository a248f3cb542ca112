#include "curbside/eval/ledoit_wolf.hpp"

#include <algorithm>
#include <string>

namespace curbside::eval {

LedoitWolf ledoit_wolf(const Eigen::MatrixXd& x) {
  const Eigen::Index n = x.rows(), p = x.cols();
  LedoitWolf r;
  r.location = x.colwise().mean().transpose();
  const Eigen::MatrixXd xc = x.rowwise() - r.location.transpose();
  const Eigen::MatrixXd emp = (xc.transpose() * xc) / static_cast<double>(n);
  if (p == 1) {
    r.covariance = emp;
    r.shrinkage = 0;
    return r;
  }
  // scikit-learn's ledoit_wolf_shrinkage, written with the same quantities:
  //   beta_  = sum((X^2)^T X^2),  delta_ = sum((X^T X)^2) / n^2
  //   beta   = (beta_ / n - delta_) / (p n)
  //   delta  = (delta_ - 2 mu tr(S) + p mu^2) / p,   mu = tr(S) / p
  //   shrinkage = min(beta, delta) / delta  (0 if beta == 0)
  const Eigen::MatrixXd x2 = xc.array().square().matrix();
  const double nd = static_cast<double>(n), pd = static_cast<double>(p);
  const double trace = emp.trace();
  const double mu = trace / pd;
  const double beta_sum = (x2.transpose() * x2).sum();
  const double delta_sum = (xc.transpose() * xc).array().square().sum() / (nd * nd);
  double beta = (beta_sum / nd - delta_sum) / (pd * nd);
  double delta = (delta_sum - 2.0 * mu * trace + pd * mu * mu) / pd;
  beta = std::min(beta, delta);
  r.shrinkage = beta == 0 ? 0.0 : beta / delta;
  r.covariance = (1.0 - r.shrinkage) * emp;
  r.covariance.diagonal().array() += r.shrinkage * mu;
  return r;
}

Result<Eigen::MatrixXd> precision_cholesky(const Eigen::MatrixXd& cov, double lambda, const char* what) {
  Eigen::MatrixXd a = cov;
  a.diagonal().array() += lambda;
  Eigen::LLT<Eigen::MatrixXd> llt(a);
  if (llt.info() != Eigen::Success) {
    return invalid_argument(std::string(what) + ": covariance is not positive definite");
  }
  Eigen::MatrixXd prec = llt.solve(Eigen::MatrixXd::Identity(a.rows(), a.cols()));
  // Symmetrise away rounding so the stored matrix is exactly symmetric.
  return Eigen::MatrixXd(0.5 * (prec + prec.transpose()));
}

double default_ridge(const Eigen::MatrixXd& cov) { return 1e-6 * cov.trace() / static_cast<double>(cov.rows()); }

double mahalanobis_d2(const Eigen::VectorXd& mean, const Eigen::MatrixXd& precision, const Eigen::VectorXd& x) {
  const Eigen::VectorXd d = x - mean;
  return d.dot(precision * d);
}

double MahalanobisStats::d2_cc(const Eigen::VectorXd& x) const {
  const double d0 = mahalanobis_d2(class_means.row(0).transpose(), class_precision, x);
  const double d1 = mahalanobis_d2(class_means.row(1).transpose(), class_precision, x);
  return std::min(d0, d1);
}

Result<MahalanobisStats> fit_mahalanobis(const Eigen::MatrixXd& mu, const std::vector<int>& label) {
  if (static_cast<size_t>(mu.rows()) != label.size()) {
    return invalid_argument("fit_mahalanobis: mu has " + std::to_string(mu.rows()) + " rows but labels has " +
                            std::to_string(label.size()));
  }
  const Eigen::Index d = mu.cols();
  MahalanobisStats s;
  const LedoitWolf lw = ledoit_wolf(mu);
  s.mean = lw.location;
  s.shrinkage = lw.shrinkage;
  s.lambda = default_ridge(lw.covariance);
  auto prec = precision_cholesky(lw.covariance, s.lambda, "maha.precision");
  if (!prec) return prec.status();
  s.precision = std::move(prec.value());

  s.class_means = Eigen::MatrixXd::Zero(2, d);
  Eigen::Index count[2] = {0, 0};
  for (Eigen::Index i = 0; i < mu.rows(); ++i) {
    const int c = label[static_cast<size_t>(i)] != 0 ? 1 : 0;
    s.class_means.row(c) += mu.row(i);
    ++count[c];
  }
  for (int c = 0; c < 2; ++c) {
    if (count[c] == 0) {
      return invalid_argument("fit_mahalanobis: labels: class " + std::to_string(c) + " has no sample");
    }
    s.class_means.row(c) /= static_cast<double>(count[c]);
  }
  Eigen::MatrixXd centred(mu.rows(), d);
  for (Eigen::Index i = 0; i < mu.rows(); ++i) {
    centred.row(i) = mu.row(i) - s.class_means.row(label[static_cast<size_t>(i)] != 0 ? 1 : 0);
  }
  const LedoitWolf lwc = ledoit_wolf(centred);
  s.class_shrinkage = lwc.shrinkage;
  s.class_lambda = default_ridge(lwc.covariance);
  auto cprec = precision_cholesky(lwc.covariance, s.class_lambda, "maha.class_precision");
  if (!cprec) return cprec.status();
  s.class_precision = std::move(cprec.value());
  return s;
}

}  // namespace curbside::eval
