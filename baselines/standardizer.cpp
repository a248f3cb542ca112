#include "curbside/baselines/standardizer.hpp"

namespace curbside::baselines {

Standardizer Standardizer::fit(const Eigen::MatrixXd& x) {
  Standardizer st;
  st.mean = x.colwise().mean().transpose();
  st.scale = ((x.rowwise() - st.mean.transpose()).array().square().colwise().mean().sqrt()).transpose();
  for (Eigen::Index j = 0; j < st.scale.size(); ++j) {
    if (!(st.scale(j) > 1e-9)) st.scale(j) = 1.0;
  }
  return st;
}

Eigen::MatrixXd Standardizer::apply(const Eigen::MatrixXd& x) const {
  return ((x.rowwise() - mean.transpose()).array().rowwise() / scale.transpose().array()).matrix();
}

}  // namespace curbside::baselines
