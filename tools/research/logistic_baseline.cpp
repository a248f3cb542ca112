#include "curbside/research/logistic_baseline.hpp"

#include <cmath>

#include <Eigen/Cholesky>

namespace curbside::data::synth {

Eigen::MatrixXd design_matrix(const FeatureSplit& s, const FeatureSchema& schema, const StreamSelection& use) {
  const int da = schema.dim(Stream::attention), dp = schema.dim(Stream::positional),
            dsit = schema.dim(Stream::situational);
  const int di = schema.dim(Stream::interaction);
  const int cols = (use[0] ? da : 0) + (use[1] ? dp : 0) + (use[2] ? dsit : 0) + (use[3] ? di : 0);
  Eigen::MatrixXd X(s.n, cols);
  for (int64_t r = 0; r < s.n; ++r) {
    const float* a = &s.attention[static_cast<size_t>(r * da)];
    const float* p = &s.positional[static_cast<size_t>(r * dp)];
    const float* q = &s.situational[static_cast<size_t>(r * dsit)];
    int c = 0;
    if (use[0])
      for (int j = 0; j < da; ++j) X(r, c++) = a[j];
    if (use[1])
      for (int j = 0; j < dp; ++j) X(r, c++) = p[j];
    if (use[2])
      for (int j = 0; j < dsit; ++j) X(r, c++) = q[j];
    if (use[3]) {
      auto raw = [&](Stream st, int i) -> double {
        return st == Stream::attention ? a[i] : (st == Stream::positional ? p[i] : q[i]);
      };
      for (const auto& pr : schema.pairs()) X(r, c++) = raw(pr.u_stream, pr.u_index) * raw(pr.v_stream, pr.v_index);
    }
  }
  return X;
}

LogisticBaseline fit_logistic(const FeatureSplit& train, const FeatureSchema& schema, const StreamSelection& use,
                              double l2, int iterations) {
  LogisticBaseline m;
  m.use = use;
  Eigen::MatrixXd X = design_matrix(train, schema, use);
  const int d = static_cast<int>(X.cols());
  m.mean = X.colwise().mean().transpose();
  m.scale = ((X.rowwise() - m.mean.transpose()).array().square().colwise().mean().sqrt()).transpose();
  for (int j = 0; j < d; ++j) {
    if (m.scale(j) < 1e-9) m.scale(j) = 1.0;
  }
  Eigen::MatrixXd Z(X.rows(), d + 1);
  Z.col(0).setOnes();
  Z.rightCols(d) = (X.rowwise() - m.mean.transpose()).array().rowwise() / m.scale.transpose().array();
  Eigen::VectorXd y(X.rows());
  for (int64_t i = 0; i < train.n; ++i) y(i) = train.label[static_cast<size_t>(i)];
  Eigen::VectorXd w = Eigen::VectorXd::Zero(d + 1);
  Eigen::MatrixXd R = Eigen::MatrixXd::Identity(d + 1, d + 1) * l2;
  R(0, 0) = 0;  // the bias is not penalised
  for (int it = 0; it < iterations; ++it) {
    const Eigen::VectorXd eta = Z * w;
    Eigen::VectorXd p(eta.size()), s(eta.size());
    for (Eigen::Index i = 0; i < eta.size(); ++i) {
      p(i) = 1.0 / (1.0 + std::exp(-eta(i)));
      s(i) = std::max(p(i) * (1 - p(i)), 1e-9);
    }
    const Eigen::VectorXd g = Z.transpose() * (p - y) + R * w;
    const Eigen::MatrixXd H = Z.transpose() * s.asDiagonal() * Z + R;
    const Eigen::VectorXd step = H.ldlt().solve(g);
    w -= step;
    if (step.cwiseAbs().maxCoeff() < 1e-8) break;
  }
  m.weights = w;
  return m;
}

std::vector<double> LogisticBaseline::predict(const FeatureSplit& split, const FeatureSchema& schema) const {
  const Eigen::MatrixXd X = design_matrix(split, schema, use);
  std::vector<double> out(static_cast<size_t>(split.n));
  for (int64_t i = 0; i < split.n; ++i) {
    double eta = weights(0);
    for (Eigen::Index j = 0; j < X.cols(); ++j) eta += weights(j + 1) * (X(i, j) - mean(j)) / scale(j);
    out[static_cast<size_t>(i)] = 1.0 / (1.0 + std::exp(-eta));
  }
  return out;
}

}  // namespace curbside::data::synth
