#include "curbside/baselines/logistic_regression.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace curbside::baselines {

Result<LogisticRegression> LogisticRegression::fit(const Eigen::MatrixXd& z, const std::vector<int>& label,
                                                   const LogisticParams& params) {
  if (static_cast<size_t>(z.rows()) != label.size())
    return invalid_argument("logistic regression: " + std::to_string(z.rows()) + " rows but " +
                            std::to_string(label.size()) + " labels");
  if (!(params.l2 >= 0)) return invalid_argument("logistic regression: l2 must be >= 0");
  const auto positives = std::count_if(label.begin(), label.end(), [](int y) { return y != 0; });
  if (positives == 0 || positives == static_cast<long>(label.size()))
    return invalid_argument("logistic regression: the training labels hold one class only");
  const Eigen::Index d = z.cols();
  Eigen::MatrixXd design(z.rows(), d + 1);
  design.col(0).setOnes();
  design.rightCols(d) = z;
  Eigen::VectorXd y(z.rows());
  for (Eigen::Index i = 0; i < y.size(); ++i) y(i) = label[static_cast<size_t>(i)] != 0 ? 1.0 : 0.0;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(d + 1);
  Eigen::VectorXd ridge = Eigen::VectorXd::Constant(d + 1, params.l2);
  ridge(0) = 0;  // the intercept is not penalised
  LogisticRegression m;
  for (int it = 0; it < params.max_iterations; ++it) {
    const Eigen::VectorXd eta = design * w;
    Eigen::VectorXd p(eta.size()), s(eta.size());
    for (Eigen::Index i = 0; i < eta.size(); ++i) {
      p(i) = 1.0 / (1.0 + std::exp(-eta(i)));
      s(i) = std::max(p(i) * (1 - p(i)), 1e-9);
    }
    const Eigen::VectorXd g = design.transpose() * (p - y) + ridge.cwiseProduct(w);
    Eigen::MatrixXd h = design.transpose() * s.asDiagonal() * design;
    h.diagonal() += ridge;
    const Eigen::VectorXd step = h.ldlt().solve(g);
    if (!step.allFinite())
      return internal_error("logistic regression: Newton step " + std::to_string(it) + " is not finite");
    w -= step;
    m.iterations_ = it + 1;
    if (step.cwiseAbs().maxCoeff() < 1e-8) break;
  }
  m.bias_ = w(0);
  m.weights_ = w.tail(d);
  return m;
}

std::vector<double> LogisticRegression::predict(const Eigen::MatrixXd& z) const {
  const Eigen::VectorXd eta = (z * weights_).array() + bias_;
  std::vector<double> p(static_cast<size_t>(eta.size()));
  for (Eigen::Index i = 0; i < eta.size(); ++i) p[static_cast<size_t>(i)] = 1.0 / (1.0 + std::exp(-eta(i)));
  return p;
}

std::vector<double> LogisticBaseline::predict(const data::FeatureSplit& split, const FeatureSchema& schema) const {
  const Eigen::MatrixXd z = scaler.apply(design_matrix(split, schema, use));
  if (model.weights().size() != z.cols()) return std::vector<double>(static_cast<size_t>(split.n), 0.5);
  return model.predict(z);
}

LogisticBaseline fit_logistic(const data::FeatureSplit& train, const FeatureSchema& schema, const StreamSelection& use,
                              double l2, int iterations) {
  LogisticBaseline b;
  b.use = use;
  const Eigen::MatrixXd x = design_matrix(train, schema, use);
  b.scaler = Standardizer::fit(x);
  auto fitted = LogisticRegression::fit(b.scaler.apply(x), binary_labels(train), {l2, iterations});
  if (fitted) b.model = std::move(fitted.value());
  return b;
}

}  // namespace curbside::baselines
