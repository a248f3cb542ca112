// The MODEL.md §7 training recipe for one seed, and the post-training fits of §5–§6 (threshold,
// temperature, Mahalanobis statistics, abstain threshold) on the trained module.
//   auto opt = preset_options("shipped");  opt->seed = 3;
//   IntentModule m(model_config(*opt, data));
//   Result<SeedResult> r = train_seed(m, data, *opt);  // validates *opt; resumes from opt->checkpoint_dir
// Thread safety: train_seed uses LibTorch's process-global RNG and thread settings; run one
// seed per process (curbside-train spawns worker processes for parallel seeds).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "curbside/base/status.hpp"
#include "curbside/eval/ledoit_wolf.hpp"
#include "curbside/train/intent_module.hpp"
#include "curbside/train/seed_result.hpp"
#include "curbside/train/training_data.hpp"

namespace curbside::train {

struct TrainOptions {
  std::string preset = "paper";  // the preset these options started from (preset_options)
  IntentConfig model;            // in_dim is filled from the data by model_config()
  int epochs = 220;              // total, warm-up included
  int warmup_epochs = 15;
  int batch = 128;
  double lr = 1e-3, weight_decay = 1e-2, clip_norm = 1.0;
  double mixup_alpha = 0.2, label_smoothing = 0.1;
  double kl_start = 1e-4, kl_end = 1e-3, div_start = 1e-4, div_end = 1e-3;
  double target_coverage = 0.9;
  // Std of Gaussian noise added to every scaled input feature of a training batch (after MixUp),
  // in IQR units, per stream a, p, s, i; 0 = MODEL.md's recipe exactly. See docs/training.md
  // ("Beyond MODEL.md §7").
  std::array<double, 4> input_noise{0.0, 0.0, 0.0, 0.0};
  // Fit an intercept with tau on validation NLL and fold it into the logit layer's bias (Platt
  // scaling in MODEL.md §5's form); false = tau alone, as MODEL.md §5 says.
  bool fit_bias = false;
  // Train on the soft label (mean annotator vote, not_sure = 0.5) instead of the 0/1 label; MixUp
  // and label smoothing apply to it alike. false = the label, as MODEL.md §7 says. Sampling stays
  // class-balanced on the 0/1 label. See docs/training.md ("Beyond MODEL.md §7").
  bool soft_targets = false;
  // >0: every this many epochs (and at the last) score the full validation split by AUC and keep
  // the best weights; training ends on them. 0: the last epoch's weights, as MODEL.md §7 implies.
  int select_every = 0;
  // With select_every: > 0 keeps the earliest scored epoch that set a new best validation AUC
  // and trails the best one by at most this many standard errors of the paired difference
  // (jackknife over validation videos; EpochSelection). 0: the best epoch.
  double select_within_se = 0.0;
  int64_t samples_per_epoch = 0;  // 0: the training split size
  // Seeds 0..n_seeds-1 a run trains (curbside-train, one worker process each; the best by
  // validation F1 is shipped). train_seed trains `seed` alone and ignores this.
  int n_seeds = 5;
  uint64_t seed = 0;
  std::string checkpoint_dir;  // empty: no checkpoints
  int checkpoint_every = 5;    // epochs
  bool progress = true;        // progress lines on stderr
  std::string label;           // prefix of progress lines, e.g. "seed 2"
  int stop_after_epochs = 0;   // >0: return after this many epochs in this call (tests of resume)
  // curbside-train --holdout: a second feature dataset the report scores (model and reference
  // learners), never used for a choice. Not part of what a seed is trained with, so neither
  // to_json() nor the checkpoints' fingerprint carry it. nullopt: none; given, it must name a
  // directory (validate()).
  std::optional<std::string> holdout;

  // The one check of these options, for curbside-train's command line and train_seed alike:
  // ranges and dependencies (select_within_se needs select_every). invalid_argument naming the
  // option as curbside-train spells it ("--select-within-se: needs --select-every > 0 ..."), or
  // by its field where it has no flag ("clip_norm: ..."). What needs the data (soft labels,
  // sample keys) train_seed checks against the data.
  [[nodiscard]] Status validate() const;
  nlohmann::json to_json() const;
};

// The named recipes; each returns options that validate().
//   "paper":   MODEL.md §7 as written (d 128, 220 epochs), 5 seeds.
//   "shipped": the recipe of the shipped bundle model/default (scripts/train-default-model):
//              paper plus 6,144 class-balanced draws per epoch, input noise 2 IQR, selection
//              every 5th epoch within 1 SE, an intercept fitted with tau, soft targets.
//   "quick":   a small model for tests and smoke runs (d 32, 1 layer, 30 epochs), 2 seeds.
// invalid_argument naming --preset for any other name.
Result<TrainOptions> preset_options(const std::string& name);
IntentConfig model_config(const TrainOptions& opt, const TrainingData& data);

// Runs eval-mode inference over a split in chunks; fills logit, p_raw, kl_score, mu, attn.
Predictions predict(IntentModule& module, const ScaledSplit& split);

// Trains `module` (freshly constructed after torch::manual_seed(opt.seed), or restored from a
// checkpoint in opt.checkpoint_dir), then fits tau, threshold, Mahalanobis statistics and the
// abstain threshold. Sets LibTorch to 1 intra-op thread. invalid_argument if opt.validate()
// refuses, or the data lacks what the options need (soft labels, validation sample keys).
Result<SeedResult> train_seed(IntentModule& module, const TrainingData& data, const TrainOptions& opt);

}  // namespace curbside::train
