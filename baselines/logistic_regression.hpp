// L2-regularised logistic regression fitted by Newton's method (IRLS) on a standardised design
// matrix; the intercept is not penalised. The penalty is (l2 / 2)·|w|², so l2 = 1 / C of
// scikit-learn's LogisticRegression: the default l2 = 10 is tools/research/feature-ceiling's C = 0.1.
//   Result<LogisticRegression> lr = LogisticRegression::fit(z_train, y_train, {});
//   std::vector<double> p = lr->predict(z_val);
//   LogisticBaseline b = fit_logistic(train, schema, kAllStreams, 10.0);  // design matrix + scaler + fit
//   std::vector<double> q = b.predict(val, schema);
// Thread safety: immutable after fitting; share const.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "curbside/base/status.hpp"
#include "curbside/baselines/design_matrix.hpp"
#include "curbside/baselines/standardizer.hpp"

namespace curbside::baselines {

struct LogisticParams {
  double l2 = 10.0;         // penalty weight on the standardised coefficients (1 / C)
  int max_iterations = 50;  // Newton steps; stops earlier when no coefficient moves by 1e-8
};

class LogisticRegression {
 public:
  // z: standardised rows; label 0/1. invalid_argument for a size mismatch, one class only or a
  // negative l2; internal if a Newton step is not finite.
  static Result<LogisticRegression> fit(const Eigen::MatrixXd& z, const std::vector<int>& label,
                                        const LogisticParams& params);
  std::vector<double> predict(const Eigen::MatrixXd& z) const;  // P(label = 1)

  double bias() const noexcept { return bias_; }
  const Eigen::VectorXd& weights() const noexcept { return weights_; }  // one per column of z
  int iterations() const noexcept { return iterations_; }

 private:
  double bias_ = 0;
  Eigen::VectorXd weights_;
  int iterations_ = 0;
};

// The whole reference on a feature split: design matrix, standardisation fitted on `train`, fit.
struct LogisticBaseline {
  StreamSelection use = kAllStreams;
  Standardizer scaler;
  LogisticRegression model;
  std::vector<double> predict(const data::FeatureSplit& split, const FeatureSchema& schema) const;
};

// As LogisticRegression::fit on design_matrix(train, schema, use), for the research tools; a
// fit that fails (one class in train) leaves a model that predicts 0.5 for every window.
LogisticBaseline fit_logistic(const data::FeatureSplit& train, const FeatureSchema& schema, const StreamSelection& use,
                              double l2 = 10.0, int iterations = 50);

}  // namespace curbside::baselines
