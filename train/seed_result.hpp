// The outcome of training one seed: fitted calibration and Mahalanobis statistics and the
// per-sample validation/test outputs, serialisable as JSON so seed worker processes can hand
// their results to the parent. Plain C++ (no LibTorch).
//   SeedResult r = SeedResult::from_json(j).value();   double t = r.threshold;
// Thread safety: plain values.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "curbside/base/status.hpp"
#include "curbside/eval/ledoit_wolf.hpp"
#include "curbside/train/epoch_selection.hpp"

namespace curbside::train {

// Per-sample outputs on one split (after the post-training fits).
struct Predictions {
  std::vector<double> logit, p_raw, p_cal, kl_score, d2, d2_cc;
  std::vector<uint8_t> abstain;
  std::vector<float> attn;  // n × 16, row-major 4 × 4 per sample
  Eigen::MatrixXd mu;       // n × d_z (kept for train only)
};

struct SeedResult {
  uint64_t seed = 0;
  double tau = 1.0, threshold = 0.5, abstain_threshold = 0.0;
  double logit_bias = 0.0;  // intercept folded into the logit layer's bias (--fit-bias), else 0
  eval::MahalanobisStats maha;
  double val_f1 = 0, val_mcc = 0, val_auc = 0;
  double train_seconds = 0;                   // wall time of the training loop in this process
  double samples_per_s = 0;                   // class-balanced draws per wall second of optimiser steps
  double samples_per_cpu_s = 0;               // the same per CPU second (independent of machine load)
  int best_epoch = 0;                         // epoch whose weights were kept (select_every > 0), else the last
  double best_epoch_val_auc = 0;              // validation AUC of those weights at selection time
  std::vector<SelectionCandidate> selection;  // the epochs selection weighed (select_every > 0)
  int epochs_run = 0;                         // epochs trained in this process (less than total after resume)
  Predictions val, test;

  nlohmann::json to_json() const;
  static Result<SeedResult> from_json(const nlohmann::json& j);
};

// The candidates as a JSON array (SelectionCandidate::to_json each).
nlohmann::json selection_json(const std::vector<SelectionCandidate>& candidates);

// Fills p_cal, d2, d2_cc and abstain from the fitted quantities (needs p.mu).
void apply_fits(Predictions& p, double tau, const eval::MahalanobisStats& maha, double abstain_threshold);

}  // namespace curbside::train
