// The MODEL.md §7 training recipe for one seed, and the post-training fits of §5–§6 (threshold,
// temperature, Mahalanobis statistics, abstain threshold) on the trained module.
//   auto opt = preset_options("quick");  opt->seed = 3;
//   IntentModule m(model_config(*opt, data));
//   Result<SeedResult> r = train_seed(m, data, *opt);       // resumes from opt->checkpoint_dir
// Thread safety: train_seed uses LibTorch's process-global RNG and thread settings; run one
// seed per process (curbside-train spawns worker processes for parallel seeds).
#pragma once

#include <cstdint>
#include <array>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "curbside/eval/ledoit_wolf.hpp"
#include "curbside/base/status.hpp"
#include "curbside/train/intent_module.hpp"
#include "curbside/train/seed_result.hpp"
#include "curbside/train/training_data.hpp"

namespace curbside::train {

struct TrainOptions {
  std::string preset = "paper";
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
  // Noise std for the situational stream's text embedding columns (text_lsa_*) alone, in IQR
  // units; < 0: the situational stream's input_noise. The embedding is the part of a window
  // that fingerprints its track, so it can take more noise than the scene counts next to it.
  double text_noise = -1.0;
  // Noise std for single features by name, in IQR units, overriding input_noise and text_noise
  // for that column; every name must be in the data's schema. For experiments on what the
  // noise blurs (docs/training.md, "What the input noise blurs"); the shipped recipe has none.
  std::map<std::string, double> feature_noise;
  // Probability that a scaled training input is replaced by its median (0) after MixUp, per
  // feature and sample; 0 = MODEL.md's recipe. Unlike noise it leaves the values it keeps exact.
  double feature_dropout = 0.0;
  // Fit an intercept with tau on validation NLL and fold it into the logit layer's bias (Platt
  // scaling in MODEL.md §5's form); false = tau alone, as MODEL.md §5 says.
  bool fit_bias = false;
  // Train on the soft label (mean annotator vote, not_sure = 0.5) instead of the 0/1 label; MixUp
  // and label smoothing apply to it alike. false = the label, as MODEL.md §7 says. Sampling stays
  // class-balanced on the 0/1 label. See docs/training.md ("Beyond MODEL.md §7").
  bool soft_targets = false;
  // With soft_targets: the target is w * soft label + (1 - w) * 0/1 label. 1 = the soft label
  // alone. Below 1 the target keeps the label's side of 0.5 where the vote sits on it: a window
  // whose annotators all say not_sure has soft label 0.5 but label 1 (FORMAT.md §6.1).
  double soft_target_weight = 1.0;
  // >0: every this many epochs (and at the last) score the full validation split by AUC and keep
  // the best weights; training ends on them. 0: the last epoch's weights, as MODEL.md §7 implies.
  int select_every = 0;
  // With select_every: > 0 keeps the earliest scored epoch that set a new best validation AUC
  // and trails the best one by at most this many standard errors of the paired difference
  // (jackknife over validation videos; EpochSelection). 0: the best epoch.
  double select_within_se = 0.0;
  // >0: keep an exponential moving average of the weights with this decay per optimiser step
  // (WeightAverage); selection scores it and training ends on it. 0: the raw weights, as MODEL.md
  // §7 says. See docs/training.md ("Beyond MODEL.md §7").
  double ema_decay = 0.0;
  int64_t samples_per_epoch = 0;  // 0: the training split size
  uint64_t seed = 0;
  std::string checkpoint_dir;     // empty: no checkpoints
  int checkpoint_every = 5;       // epochs
  bool progress = true;           // progress lines on stderr
  std::string label;              // prefix of progress lines, e.g. "seed 2"
  int stop_after_epochs = 0;      // >0: return after this many epochs in this call (tests of resume)

  nlohmann::json to_json() const;
};

// "paper": MODEL.md defaults (d 128, 220 epochs). "quick": d 32, 1 layer... see trainer.cpp.
Result<TrainOptions> preset_options(const std::string& name);
IntentConfig model_config(const TrainOptions& opt, const TrainingData& data);

// Runs eval-mode inference over a split in chunks; fills logit, p_raw, kl_score, mu, attn.
Predictions predict(IntentModule& module, const ScaledSplit& split);

// Trains `module` (freshly constructed after torch::manual_seed(opt.seed), or restored from a
// checkpoint in opt.checkpoint_dir), then fits tau, threshold, Mahalanobis statistics and the
// abstain threshold. Sets LibTorch to 1 intra-op thread.
Result<SeedResult> train_seed(IntentModule& module, const TrainingData& data, const TrainOptions& opt);

}  // namespace curbside::train
