// Column standardisation fitted on the training rows: z = (x - mean) / sd, with the population
// standard deviation (ddof 0, as scikit-learn's StandardScaler) and a constant column's sd
// taken as 1.
//   Standardizer st = Standardizer::fit(x_train);
//   Eigen::MatrixXd z = st.apply(x_val);
// Thread safety: immutable after fit; share const.
#pragma once

#include <Eigen/Core>

namespace curbside::baselines {

struct Standardizer {
  Eigen::VectorXd mean, scale;

  static Standardizer fit(const Eigen::MatrixXd& x);
  Eigen::MatrixXd apply(const Eigen::MatrixXd& x) const;  // x.cols() must equal mean.size()
};

}  // namespace curbside::baselines
