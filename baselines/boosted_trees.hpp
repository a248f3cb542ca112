// Gradient-boosted trees (XGBoost's C API, Debian's libxgboost-dev) on the reference learners'
// standardised design matrix. The hyper-parameters are fixed a priori (baselines/README.md):
// shallow loss-guided trees with large leaves, because the windows of one track are strongly
// correlated and small leaves would memorise tracks. Deterministic: one thread, the
// histogram method, no row or column subsampling, a fixed seed.
//   Result<BoostedTrees> gbt = BoostedTrees::fit(z_train, y_train, {});
//   Result<std::vector<double>> p = gbt->predict(z_val);
// Thread safety: fit and predict of one model must not run concurrently (XGBoost caches
// prediction state in the booster); distinct models are independent.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "curbside/base/status.hpp"

namespace curbside::baselines {

struct BoostedTreeParams {
  int rounds = 300;              // boosting iterations (trees)
  double learning_rate = 0.05;   // XGBoost eta
  int max_leaves = 15;           // leaves per tree, grown best-first (grow_policy lossguide)
  double min_child_weight = 50;  // hessian sum per leaf; p(1-p) <= 1/4, so >= 200 windows per leaf
  double l2 = 1.0;               // XGBoost lambda, on the leaf weights
  int max_bin = 256;             // histogram bins per feature
  uint64_t seed = 0;

  nlohmann::json to_json() const;
};

class BoostedTrees {
 public:
  // z: rows × features; label 0/1. invalid_argument for a size mismatch, one class only or a
  // parameter out of range (naming it); internal with XGBoost's message if the library fails.
  static Result<BoostedTrees> fit(const Eigen::MatrixXd& z, const std::vector<int>& label,
                                  const BoostedTreeParams& params);
  // P(label = 1) per row; z must have the training matrix's column count.
  Result<std::vector<double>> predict(const Eigen::MatrixXd& z) const;

 private:
  struct Booster;  // owns the XGBoost BoosterHandle
  std::shared_ptr<Booster> booster_;
  Eigen::Index cols_ = 0;
};

}  // namespace curbside::baselines
