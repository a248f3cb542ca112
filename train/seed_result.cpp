#include "curbside/train/seed_result.hpp"

#include <cmath>

namespace curbside::train {
namespace {

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    std::vector<double> row(static_cast<size_t>(m.cols()));
    for (Eigen::Index c = 0; c < m.cols(); ++c) row[static_cast<size_t>(c)] = m(r, c);
    j.push_back(row);
  }
  return j;
}

Eigen::MatrixXd matrix_from_json(const nlohmann::json& j) {
  const Eigen::Index rows = static_cast<Eigen::Index>(j.size());
  const Eigen::Index cols = rows > 0 ? static_cast<Eigen::Index>(j[0].size()) : 0;
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    for (Eigen::Index c = 0; c < cols; ++c) m(r, c) = j[static_cast<size_t>(r)][static_cast<size_t>(c)].get<double>();
  }
  return m;
}

nlohmann::json predictions_json(const Predictions& p) {
  return {{"logit", p.logit}, {"p_raw", p.p_raw}, {"p_cal", p.p_cal},     {"kl_score", p.kl_score},
          {"d2", p.d2},       {"d2_cc", p.d2_cc}, {"abstain", p.abstain}, {"attn", p.attn}};
}

Predictions predictions_from_json(const nlohmann::json& j) {
  Predictions p;
  j.at("logit").get_to(p.logit);
  j.at("p_raw").get_to(p.p_raw);
  j.at("p_cal").get_to(p.p_cal);
  j.at("kl_score").get_to(p.kl_score);
  j.at("d2").get_to(p.d2);
  j.at("d2_cc").get_to(p.d2_cc);
  j.at("abstain").get_to(p.abstain);
  j.at("attn").get_to(p.attn);
  return p;
}

}  // namespace

void apply_fits(Predictions& p, double tau, const eval::MahalanobisStats& maha, double abstain_threshold) {
  const size_t n = p.logit.size();
  p.p_cal.resize(n);
  p.d2.resize(n);
  p.d2_cc.resize(n);
  p.abstain.resize(n);
  for (size_t i = 0; i < n; ++i) {
    p.p_cal[i] = 1.0 / (1.0 + std::exp(-p.logit[i] / tau));
    const Eigen::VectorXd mu = p.mu.row(static_cast<Eigen::Index>(i)).transpose();
    p.d2[i] = maha.d2(mu);
    p.d2_cc[i] = maha.d2_cc(mu);
    p.abstain[i] = p.d2_cc[i] > abstain_threshold ? 1 : 0;
  }
}

nlohmann::json selection_json(const std::vector<SelectionCandidate>& candidates) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& c : candidates) j.push_back(c.to_json());
  return j;
}

nlohmann::json SeedResult::to_json() const {
  return {{"seed", seed},
          {"tau", tau},
          {"logit_bias", logit_bias},
          {"threshold", threshold},
          {"abstain_threshold", abstain_threshold},
          {"maha",
           {{"mean", std::vector<double>(maha.mean.data(), maha.mean.data() + maha.mean.size())},
            {"precision", matrix_json(maha.precision)},
            {"class_means", matrix_json(maha.class_means)},
            {"class_precision", matrix_json(maha.class_precision)},
            {"shrinkage", maha.shrinkage},
            {"class_shrinkage", maha.class_shrinkage},
            {"lambda", maha.lambda},
            {"class_lambda", maha.class_lambda}}},
          {"val_f1", val_f1},
          {"val_mcc", val_mcc},
          {"val_auc", val_auc},
          {"train_seconds", train_seconds},
          {"samples_per_s", samples_per_s},
          {"samples_per_cpu_s", samples_per_cpu_s},
          {"epochs_run", epochs_run},
          {"best_epoch", best_epoch},
          {"best_epoch_val_auc", best_epoch_val_auc},
          {"selection", selection_json(selection)},
          {"val", predictions_json(val)},
          {"test", predictions_json(test)}};
}

Result<SeedResult> SeedResult::from_json(const nlohmann::json& j) {
  try {
    SeedResult r;
    r.seed = j.at("seed").get<uint64_t>();
    r.tau = j.at("tau").get<double>();
    r.logit_bias = j.value("logit_bias", 0.0);
    r.threshold = j.at("threshold").get<double>();
    r.abstain_threshold = j.at("abstain_threshold").get<double>();
    const auto& m = j.at("maha");
    const auto mean = m.at("mean").get<std::vector<double>>();
    r.maha.mean = Eigen::Map<const Eigen::VectorXd>(mean.data(), static_cast<Eigen::Index>(mean.size()));
    r.maha.precision = matrix_from_json(m.at("precision"));
    r.maha.class_means = matrix_from_json(m.at("class_means"));
    r.maha.class_precision = matrix_from_json(m.at("class_precision"));
    r.maha.shrinkage = m.at("shrinkage").get<double>();
    r.maha.class_shrinkage = m.at("class_shrinkage").get<double>();
    r.maha.lambda = m.at("lambda").get<double>();
    r.maha.class_lambda = m.at("class_lambda").get<double>();
    r.val_f1 = j.at("val_f1").get<double>();
    r.val_mcc = j.at("val_mcc").get<double>();
    r.val_auc = j.at("val_auc").get<double>();
    r.train_seconds = j.at("train_seconds").get<double>();
    r.samples_per_s = j.at("samples_per_s").get<double>();
    r.samples_per_cpu_s = j.value("samples_per_cpu_s", 0.0);
    r.epochs_run = j.at("epochs_run").get<int>();
    r.best_epoch = j.value("best_epoch", 0);
    r.best_epoch_val_auc = j.value("best_epoch_val_auc", 0.0);
    if (j.contains("selection")) {
      for (const auto& c : j.at("selection")) r.selection.push_back(SelectionCandidate::from_json(c));
    }
    r.val = predictions_from_json(j.at("val"));
    r.test = predictions_from_json(j.at("test"));
    return r;
  } catch (const std::exception& e) {
    return invalid_argument(std::string("seed result: ") + e.what());
  }
}

}  // namespace curbside::train
