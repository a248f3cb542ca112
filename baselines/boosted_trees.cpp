#include "curbside/baselines/boosted_trees.hpp"

#include <xgboost/c_api.h>

#include <algorithm>
#include <limits>
#include <string>

namespace curbside::baselines {
namespace {

Status xgb_error(const char* what) { return internal_error(std::string("XGBoost ") + what + ": " + XGBGetLastError()); }

// Row-major float copy of z, the layout XGDMatrixCreateFromMat reads.
std::vector<float> row_major(const Eigen::MatrixXd& z) {
  std::vector<float> out(static_cast<size_t>(z.rows() * z.cols()));
  for (Eigen::Index r = 0; r < z.rows(); ++r)
    for (Eigen::Index c = 0; c < z.cols(); ++c)
      out[static_cast<size_t>(r * z.cols() + c)] = static_cast<float>(z(r, c));
  return out;
}

// A DMatrix owned for one call.
struct Matrix {
  DMatrixHandle h = nullptr;
  Matrix() = default;
  Matrix(const Matrix&) = delete;
  Matrix& operator=(const Matrix&) = delete;
  ~Matrix() {
    if (h) XGDMatrixFree(h);
  }
};

Status make_matrix(const Eigen::MatrixXd& z, Matrix& m) {
  const std::vector<float> rows = row_major(z);
  // No value is missing in a feature dataset; NaN marks none of them.
  if (XGDMatrixCreateFromMat(rows.data(), static_cast<bst_ulong>(z.rows()), static_cast<bst_ulong>(z.cols()),
                             std::numeric_limits<float>::quiet_NaN(), &m.h) != 0)
    return xgb_error("DMatrix");
  return Status();
}

Status check_params(const BoostedTreeParams& p) {
  if (p.rounds < 1) return invalid_argument("boosted trees: rounds must be >= 1");
  if (!(p.learning_rate > 0 && p.learning_rate <= 1))
    return invalid_argument("boosted trees: learning_rate must be in (0, 1]");
  if (p.max_leaves < 2) return invalid_argument("boosted trees: max_leaves must be >= 2");
  if (!(p.min_child_weight >= 0)) return invalid_argument("boosted trees: min_child_weight must be >= 0");
  if (!(p.l2 >= 0)) return invalid_argument("boosted trees: l2 must be >= 0");
  if (p.max_bin < 2) return invalid_argument("boosted trees: max_bin must be >= 2");
  return Status();
}

}  // namespace

struct BoostedTrees::Booster {
  BoosterHandle h = nullptr;
  ~Booster() {
    if (h) XGBoosterFree(h);
  }
};

nlohmann::json BoostedTreeParams::to_json() const {
  return {{"library", "xgboost"},
          {"rounds", rounds},
          {"learning_rate", learning_rate},
          {"max_leaves", max_leaves},
          {"min_child_weight", min_child_weight},
          {"l2", l2},
          {"max_bin", max_bin},
          {"seed", seed},
          {"grow_policy", "lossguide"},
          {"tree_method", "hist"},
          {"threads", 1}};
}

Result<BoostedTrees> BoostedTrees::fit(const Eigen::MatrixXd& z, const std::vector<int>& label,
                                       const BoostedTreeParams& params) {
  if (static_cast<size_t>(z.rows()) != label.size())
    return invalid_argument("boosted trees: " + std::to_string(z.rows()) + " rows but " + std::to_string(label.size()) +
                            " labels");
  CURBSIDE_RETURN_IF_ERROR(check_params(params));
  const auto positives = std::count_if(label.begin(), label.end(), [](int y) { return y != 0; });
  if (positives == 0 || positives == static_cast<long>(label.size()))
    return invalid_argument("boosted trees: the training labels hold one class only");
  Matrix train;
  CURBSIDE_RETURN_IF_ERROR(make_matrix(z, train));
  std::vector<float> y(label.size());
  for (size_t i = 0; i < y.size(); ++i) y[i] = label[i] != 0 ? 1.0f : 0.0f;
  if (XGDMatrixSetFloatInfo(train.h, "label", y.data(), static_cast<bst_ulong>(y.size())) != 0)
    return xgb_error("labels");
  BoostedTrees m;
  m.booster_ = std::make_shared<Booster>();
  m.cols_ = z.cols();
  if (XGBoosterCreate(&train.h, 1, &m.booster_->h) != 0) return xgb_error("booster");
  const std::pair<const char*, std::string> settings[] = {{"objective", "binary:logistic"},
                                                          {"booster", "gbtree"},
                                                          {"tree_method", "hist"},
                                                          {"grow_policy", "lossguide"},
                                                          {"max_depth", "0"},
                                                          {"max_leaves", std::to_string(params.max_leaves)},
                                                          {"min_child_weight", std::to_string(params.min_child_weight)},
                                                          {"eta", std::to_string(params.learning_rate)},
                                                          {"lambda", std::to_string(params.l2)},
                                                          {"max_bin", std::to_string(params.max_bin)},
                                                          {"subsample", "1"},
                                                          {"colsample_bytree", "1"},
                                                          {"base_score", "0.5"},
                                                          {"seed", std::to_string(params.seed)},
                                                          {"nthread", "1"},
                                                          {"verbosity", "0"}};
  for (const auto& [key, value] : settings) {
    if (XGBoosterSetParam(m.booster_->h, key, value.c_str()) != 0) return xgb_error(key);
  }
  for (int it = 0; it < params.rounds; ++it) {
    if (XGBoosterUpdateOneIter(m.booster_->h, it, train.h) != 0) return xgb_error("boosting round");
  }
  return m;
}

Result<std::vector<double>> BoostedTrees::predict(const Eigen::MatrixXd& z) const {
  if (!booster_) return invalid_argument("boosted trees: predict on a model that was never fitted");
  if (z.cols() != cols_)
    return invalid_argument("boosted trees: " + std::to_string(z.cols()) + " columns, the model was fitted on " +
                            std::to_string(cols_));
  Matrix m;
  CURBSIDE_RETURN_IF_ERROR(make_matrix(z, m));
  bst_ulong n = 0;
  const float* out = nullptr;
  if (XGBoosterPredict(booster_->h, m.h, 0, 0, 0, &n, &out) != 0) return xgb_error("predict");
  if (n != static_cast<bst_ulong>(z.rows())) return internal_error("XGBoost predict: " + std::to_string(n) + " values");
  return std::vector<double>(out, out + n);
}

}  // namespace curbside::baselines
