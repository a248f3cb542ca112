#include "curbside/train/trainer.hpp"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "curbside/eval/calibration.hpp"
#include "curbside/eval/classification.hpp"
#include "curbside/model/bundle.hpp"
#include "curbside/train/bundle_export.hpp"
#include "curbside/train/toy_dataset.hpp"

namespace curbside::train {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path p = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

data::FeatureDataset toy(int64_t n_train, int64_t n_val, int64_t n_test, uint64_t seed = 1) {
  ToyDatasetOptions o;
  o.n_train = n_train;
  o.n_val = n_val;
  o.n_test = n_test;
  o.seed = seed;
  return make_toy_dataset(o);
}

TEST(GroupIds, DenseInOrderOfFirstAppearance) {
  ScaledSplit s;
  s.keys = {{"video_9", "track_1", 0}, {"video_9", "track_2", 1}, {"video_3", "track_1", 2}, {"video_9", "track_1", 3}};
  EXPECT_EQ(video_ids(s), (std::vector<int>{0, 0, 1, 0}));
  EXPECT_EQ(segment_ids(s), (std::vector<int>{0, 1, 2, 0}));
  EXPECT_TRUE(video_ids(ScaledSplit{}).empty());
}

TEST(RobustScaler, UsesLinearQuantilesAndReplacesZeroIqrByOne) {
  // Column 0: 1,2,3,4,100 -> q25 = 2, median 3, q75 = 4, iqr 2. Column 1 constant -> iqr 1.
  const std::vector<float> rows = {1, 7, 2, 7, 3, 7, 4, 7, 100, 7};
  const RobustScaler s = RobustScaler::fit(rows, 5, 2);
  EXPECT_FLOAT_EQ(s.median[0], 3.0f);
  EXPECT_FLOAT_EQ(s.iqr[0], 2.0f);
  EXPECT_FLOAT_EQ(s.median[1], 7.0f);
  EXPECT_FLOAT_EQ(s.iqr[1], 1.0f);
  std::vector<float> x = {5, 8};
  s.apply(x);
  EXPECT_FLOAT_EQ(x[0], 1.0f);
  EXPECT_FLOAT_EQ(x[1], 1.0f);
}

TEST(TrainingData, InteractionsAreProductsOfRawValues) {
  const data::FeatureDataset ds = toy(10, 5, 5);
  const auto& tr = ds.splits[0];
  const auto inter = compute_interactions(tr, ds.schema);
  // Pair 0 is attention[1] * positional[0] (toy_dataset.cpp).
  EXPECT_FLOAT_EQ(inter[3 * 6 + 0], tr.attention[3 * 6 + 1] * tr.positional[3 * 10 + 0]);
}

TEST(TrainingData, AblationZeroesTheStreamAndInteractionsBuiltFromIt) {
  const data::FeatureDataset ds = toy(20, 5, 5);
  auto td = prepare_training_data(ds, static_cast<int>(Stream::positional));
  ASSERT_TRUE(td.ok()) << td.status().to_string();
  for (float v : td->train.x[1]) ASSERT_EQ(v, 0.0f);
  // Pairs 0, 2, 3, 4 use positional; 1 and 5 do not.
  for (int64_t i = 0; i < td->train.n; ++i) {
    EXPECT_EQ(td->train.x[3][static_cast<size_t>(i * 6 + 0)], 0.0f);
    EXPECT_EQ(td->train.x[3][static_cast<size_t>(i * 6 + 4)], 0.0f);
  }
  double s1 = 0;
  for (int64_t i = 0; i < td->train.n; ++i) s1 += std::abs(td->train.x[3][static_cast<size_t>(i * 6 + 1)]);
  EXPECT_GT(s1, 0.0);
}

TEST(TrainingData, RejectsNonFiniteRawValueNamingSplitStreamAndFeature) {
  data::FeatureDataset ds = toy(10, 5, 5);
  ds.splits[1].situational[2 * 24 + 3] = std::nanf("");
  auto td = prepare_training_data(ds, -1);
  ASSERT_FALSE(td.ok());
  EXPECT_EQ(td.status().code(), ErrorCode::invalid_argument);
  EXPECT_EQ(td.status().message(), "split val: situational[3] (sit_f3) of sample 2 is not finite");
}

TEST(TrainingData, RejectsASoftLabelOutsideTheUnitIntervalNamingSplitAndSample) {
  data::FeatureDataset ds = toy(10, 5, 5);
  ds.splits[0].soft_label[4] = std::nanf("");
  auto td = prepare_training_data(ds, -1);
  ASSERT_FALSE(td.ok());
  EXPECT_EQ(td.status().message(), "split train: soft_label[4] = nan, expected a value in [0, 1]");
  ds.splits[0].soft_label[4] = 1.5f;
  EXPECT_FALSE(prepare_training_data(ds, -1).ok());
}

TEST(TrainingData, ParsesAblationNames) {
  EXPECT_EQ(parse_stream_name("pos").value(), 1);
  EXPECT_EQ(parse_stream_name("interaction").value(), 3);
  EXPECT_EQ(parse_stream_name("none").value(), -1);
  auto bad = parse_stream_name("posx");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("--ablate: unknown stream 'posx'"), std::string::npos);
}

TEST(TrainOptions, PresetsValidateAndTheShippedOneIsPaperPlusItsRecipe) {
  for (const char* name : {"paper", "shipped", "quick"}) {
    const auto o = preset_options(name);
    ASSERT_TRUE(o.ok()) << name;
    EXPECT_EQ(o->preset, name);
    EXPECT_TRUE(o->validate().ok()) << name << ": " << o->validate().to_string();
  }
  // scripts/train-default-model's recipe before it was a preset: --preset paper --seeds 5
  // --samples-per-epoch 6144 --input-noise 2 --select-every 5 --select-within-se 1 --fit-bias
  // --soft-targets. The preset is exactly that, but for its name.
  TrainOptions recipe = preset_options("paper").value();
  recipe.n_seeds = 5;
  recipe.samples_per_epoch = 6144;
  recipe.input_noise = {2.0, 2.0, 2.0, 2.0};
  recipe.select_every = 5;
  recipe.select_within_se = 1.0;
  recipe.fit_bias = true;
  recipe.soft_targets = true;
  nlohmann::json shipped = preset_options("shipped")->to_json();
  EXPECT_EQ(shipped["preset"], "shipped");
  shipped["preset"] = "paper";
  EXPECT_EQ(shipped, recipe.to_json());
  EXPECT_EQ(preset_options("quick")->n_seeds, 2);
  const auto bad = preset_options("slow");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(), "--preset: unknown preset 'slow' (expected paper, shipped or quick)");
}

TEST(TrainOptions, ValidateRefusesOutOfRangeValuesNamingTheOption) {
  auto refusal = [](void (*edit)(TrainOptions&)) {
    TrainOptions o = preset_options("paper").value();
    edit(o);
    const Status s = o.validate();
    EXPECT_EQ(s.code(), ErrorCode::invalid_argument);
    return s.message();
  };
  EXPECT_EQ(refusal([](TrainOptions& o) { o.epochs = 0; }), "--epochs: expected an integer >= 1, got 0");
  EXPECT_EQ(refusal([](TrainOptions& o) { o.n_seeds = 0; }), "--seeds: expected an integer >= 1, got 0");
  EXPECT_EQ(refusal([](TrainOptions& o) { o.model.dropout = 1; }), "--dropout: expected a number in [0, 1), got 1");
  EXPECT_EQ(refusal([](TrainOptions& o) { o.weight_decay = -0.5; }),
            "--weight-decay: expected a number >= 0, got -0.5");
  EXPECT_EQ(refusal([](TrainOptions& o) { o.mixup_alpha = std::nan(""); }),
            "--mixup-alpha: expected a number >= 0, got nan");
  EXPECT_EQ(refusal([](TrainOptions& o) { o.label_smoothing = 0.5; }),
            "--label-smoothing: expected a number in [0, 0.5), got 0.5");
  EXPECT_EQ(refusal([](TrainOptions& o) { o.input_noise[2] = -1; }),
            "--input-noise: expected finite numbers >= 0, got -1");
  EXPECT_EQ(refusal([](TrainOptions& o) { o.samples_per_epoch = -1; }),
            "--samples-per-epoch: expected an integer >= 1 (or 0: the training split size), got -1");
  EXPECT_EQ(refusal([](TrainOptions& o) { o.select_every = -5; }), "--select-every: expected an integer >= 0, got -5");
  EXPECT_EQ(refusal([](TrainOptions& o) { o.select_within_se = -1; }),
            "--select-within-se: expected a finite number >= 0, got -1");
  // Options without a flag are named by their field.
  EXPECT_EQ(refusal([](TrainOptions& o) { o.warmup_epochs = 221; }),
            "warmup_epochs: expected an integer in [0, epochs = 220], got 221");
  EXPECT_EQ(refusal([](TrainOptions& o) { o.lr = 0; }), "lr: expected a finite number > 0, got 0");
  EXPECT_EQ(refusal([](TrainOptions& o) { o.kl_end = -1e-3; }), "kl_end: expected a finite number >= 0, got -0.001");
  EXPECT_EQ(refusal([](TrainOptions& o) { o.model.heads = 3; }), "model.heads: 3 does not divide model.d = 128");
}

TEST(TrainOptions, ValidateRefusesAnOptionWithoutTheOneItNeeds) {
  TrainOptions o = preset_options("paper").value();
  o.select_within_se = 1.0;  // but select_every 0: there are no scored epochs to choose among
  EXPECT_EQ(o.validate().message(), "--select-within-se: needs --select-every > 0 (it chooses among scored epochs)");
  o.select_every = 5;
  EXPECT_TRUE(o.validate().ok());
}

// --holdout is scored only: a given path must be one, and it is not part of the options a
// seed's fingerprint and identity are made of (adding it reuses finished seeds).
TEST(TrainOptions, HoldoutMustNameADirectoryAndStaysOutOfTheFingerprint) {
  TrainOptions o = preset_options("shipped").value();
  const nlohmann::json before = o.to_json();
  o.holdout = " ";
  EXPECT_EQ(o.validate().message(), "--holdout: expected a feature dataset directory, got an empty path");
  o.holdout = "held_out_features";
  EXPECT_TRUE(o.validate().ok());
  EXPECT_EQ(o.to_json(), before);
}

TrainOptions tiny_options(uint64_t seed) {
  TrainOptions o = preset_options("quick").value();
  o.model.d = 16;
  o.model.ff = 32;
  o.model.d_z = 4;
  o.epochs = 4;
  o.warmup_epochs = 1;
  o.batch = 32;
  o.seed = seed;
  o.progress = false;
  return o;
}

// One seed trained from scratch (the module's initial weights follow o.seed).
SeedResult train_once(const TrainingData& td, const TrainOptions& o) {
  torch::manual_seed(static_cast<uint64_t>(o.seed));
  IntentModule m(model_config(o, td));
  return train_seed(m, td, o).value();
}

// Trains `o` for `epochs` epochs into a fresh checkpoint directory `name` (a checkpoint every
// epoch) and stops there; returns the options that resume that run to its end.
TrainOptions interrupt_after(const TrainingData& td, TrainOptions o, const std::string& name, int epochs) {
  o.checkpoint_dir = temp_dir(name).string();
  o.checkpoint_every = 1;
  o.stop_after_epochs = epochs;
  EXPECT_EQ(train_once(td, o).epochs_run, epochs);
  o.stop_after_epochs = 0;
  return o;
}

// --mixup-alpha 0 must mean "no MixUp" (lambda = 1), not a Beta(0, 0) draw (undefined), and
// the run stays finite and deterministic; a MixUp run of the same seed trains differently.
TEST(Trainer, MixUpOffTrainsDeterministicallyAndDiffersFromMixUp) {
  const data::FeatureDataset ds = toy(200, 50, 50);
  const TrainingData td = prepare_training_data(ds, -1).value();
  TrainOptions off = tiny_options(5);
  off.mixup_alpha = 0;  // only MixUp differs from tiny_options(5)
  const SeedResult a = train_once(td, off);
  const SeedResult b = train_once(td, off);
  EXPECT_EQ(a.test.logit, b.test.logit);
  for (float l : a.test.logit) ASSERT_TRUE(std::isfinite(l));
  EXPECT_NE(train_once(td, tiny_options(5)).test.logit, a.test.logit);
}

TEST(Trainer, SameSeedGivesIdenticalResultsAndResumeEqualsUninterrupted) {
  const data::FeatureDataset ds = toy(200, 50, 50);
  const TrainingData td = prepare_training_data(ds, -1).value();
  TrainOptions o = tiny_options(5);
  const SeedResult a = train_once(td, o);
  const SeedResult b = train_once(td, o);
  EXPECT_EQ(a.test.logit, b.test.logit);
  // A different seed gives different weights.
  EXPECT_NE(train_once(td, tiny_options(6)).test.logit, a.test.logit);
  // Interrupted after 2 of 4 epochs (checkpoint every epoch), then resumed.
  const SeedResult resumed = train_once(td, interrupt_after(td, o, "resume", 2));
  EXPECT_EQ(resumed.epochs_run, 2);
  ASSERT_EQ(resumed.test.logit.size(), a.test.logit.size());
  for (size_t i = 0; i < a.test.logit.size(); ++i) EXPECT_EQ(resumed.test.logit[i], a.test.logit[i]) << i;
}

TEST(Trainer, SelectionNoiseAndBiasFitResumeExactlyAndKeepTheBestValidationEpoch) {
  const data::FeatureDataset ds = toy(200, 50, 50);
  const TrainingData td = prepare_training_data(ds, -1).value();
  auto run = [&](const TrainOptions& o, IntentModule* keep = nullptr) {
    torch::manual_seed(static_cast<uint64_t>(o.seed));
    IntentModule m(model_config(o, td));
    SeedResult r = train_seed(m, td, o).value();
    if (keep != nullptr) *keep = m;
    return r;
  };
  TrainOptions o = tiny_options(5);
  o.epochs = 6;
  o.select_every = 1;
  o.input_noise = {0.5, 0.5, 0.5, 0.5};
  o.fit_bias = true;
  IntentModule kept{nullptr};
  const SeedResult a = run(o, &kept);
  // Every epoch's weights, from runs stopped after k epochs of the same 6-epoch schedule (no
  // selection happens in an unfinished run): returns the best epoch and its validation AUC.
  auto best_of_epochs = [&](const TrainingData& d, const TrainOptions& opt) {
    std::pair<int, double> best{0, -1.0};
    for (int k = 1; k <= opt.epochs; ++k) {
      TrainOptions partial = opt;
      partial.stop_after_epochs = k;
      torch::manual_seed(static_cast<uint64_t>(partial.seed));
      IntentModule mk(model_config(partial, d));
      (void)train_seed(mk, d, partial).value();
      const double auc = eval::auc_roc(predict(mk, d.val).p_raw, d.val.label);
      if (auc > best.second) best = {k, auc};
    }
    return best;
  };
  const auto [best_k, best_auc] = best_of_epochs(td, o);
  EXPECT_EQ(a.best_epoch, best_k);
  EXPECT_NEAR(a.best_epoch_val_auc, best_auc, 1e-9);
  // Here the last epoch may well be the best; with the validation labels inverted, learning makes
  // validation worse, so selection must keep an earlier epoch than the last.
  TrainingData inverted = td;
  for (auto& l : inverted.val.label) l = 1 - l;
  TrainOptions no_bias = o;
  no_bias.fit_bias = false;  // an intercept for anti-correlated logits is meaningless
  torch::manual_seed(static_cast<uint64_t>(no_bias.seed));
  IntentModule mi(model_config(no_bias, inverted));
  const SeedResult b = train_seed(mi, inverted, no_bias).value();
  const auto [best_inv, best_inv_auc] = best_of_epochs(inverted, no_bias);
  EXPECT_EQ(b.best_epoch, best_inv);
  EXPECT_NEAR(b.best_epoch_val_auc, best_inv_auc, 1e-9);
  EXPECT_LT(b.best_epoch, no_bias.epochs);
  // And the kept weights are the ones returned.
  const Predictions pv = predict(kept, td.val);
  EXPECT_NEAR(eval::auc_roc(pv.p_raw, td.val.label), a.best_epoch_val_auc, 1e-9);
  // The fitted intercept is folded into the module: its logits already include it.
  EXPECT_NE(a.logit_bias, 0.0);
  for (size_t i = 0; i < pv.logit.size(); ++i) EXPECT_NEAR(pv.logit[i], a.val.logit[i], 1e-4) << i;
  // Interrupted after 3 of 6 epochs, then resumed: the same selection and the same outputs.
  const SeedResult resumed = run(interrupt_after(td, o, "resume_select", 3));
  EXPECT_EQ(resumed.best_epoch, a.best_epoch);
  EXPECT_EQ(resumed.logit_bias, a.logit_bias);
  EXPECT_EQ(resumed.test.logit, a.test.logit);
}

TEST(Trainer, SelectionWithinStandardErrorsKeepsAnEarlierRecordAndResumesExactly) {
  // 400 validation samples = 8 toy videos, the jackknife's groups.
  const data::FeatureDataset ds = toy(200, 400, 50);
  const TrainingData td = prepare_training_data(ds, -1).value();
  TrainOptions o = tiny_options(5);
  o.epochs = 6;
  o.select_every = 1;
  o.input_noise = {0.5, 0.5, 0.5, 0.5};
  const SeedResult best = train_once(td, o);
  ASSERT_FALSE(best.selection.empty());
  // The candidates are the records: rising validation AUC, the first scored epoch first, the
  // best last; k = 0 keeps the best.
  EXPECT_EQ(best.selection.front().epoch, 1);
  EXPECT_EQ(best.selection.back().epoch, best.best_epoch);
  EXPECT_TRUE(best.selection.back().chosen);
  for (size_t i = 1; i < best.selection.size(); ++i) {
    EXPECT_GT(best.selection[i].val_auc, best.selection[i - 1].val_auc) << i;
    EXPECT_GT(best.selection[i].epoch, best.selection[i - 1].epoch) << i;
  }
  // An unbounded tolerance keeps the first record, epoch 1, whose weights are the ones returned.
  TrainOptions any = o;
  any.select_within_se = 1e9;
  torch::manual_seed(static_cast<uint64_t>(any.seed));
  IntentModule kept(model_config(any, td));
  const SeedResult first = train_seed(kept, td, any).value();
  ASSERT_GT(best.selection.size(), 1u) << "the toy run must improve on its first epoch for this test";
  EXPECT_EQ(first.best_epoch, 1);
  EXPECT_TRUE(first.selection.front().chosen);
  EXPECT_FALSE(first.selection.back().chosen);
  for (size_t i = 0; i + 1 < first.selection.size(); ++i) EXPECT_GT(first.selection[i].se_gap, 0.0) << i;
  EXPECT_NEAR(eval::auc_roc(predict(kept, td.val).p_raw, td.val.label), first.best_epoch_val_auc, 1e-9);
  // One standard error: the choice obeys the rule as reported, and a resumed run makes it again.
  TrainOptions one = o;
  one.select_within_se = 1.0;
  const SeedResult a = train_once(td, one);
  int rule = 0;
  for (const auto& c : a.selection) {
    if (c.gap <= c.se_gap) {
      rule = c.epoch;
      break;
    }
  }
  if (rule == 0) rule = a.selection.back().epoch;
  EXPECT_EQ(a.best_epoch, rule);
  // Workers hand results to the parent as JSON: the candidates survive the trip.
  const SeedResult back = SeedResult::from_json(a.to_json()).value();
  ASSERT_EQ(back.selection.size(), a.selection.size());
  for (size_t i = 0; i < a.selection.size(); ++i) {
    EXPECT_EQ(back.selection[i].epoch, a.selection[i].epoch) << i;
    EXPECT_EQ(back.selection[i].se_gap, a.selection[i].se_gap) << i;
    EXPECT_EQ(back.selection[i].chosen, a.selection[i].chosen) << i;
  }
  const SeedResult resumed = train_once(td, interrupt_after(td, one, "resume_select_se", 3));
  EXPECT_EQ(resumed.best_epoch, a.best_epoch);
  EXPECT_EQ(resumed.test.logit, a.test.logit);
}

TEST(Trainer, SelectionWithinStandardErrorsRefusesWhatItCannotUse) {
  const data::FeatureDataset ds = toy(200, 50, 50);
  TrainingData td = prepare_training_data(ds, -1).value();
  auto refused = [&](const TrainOptions& o, const TrainingData& d) {
    torch::manual_seed(1);
    IntentModule m(model_config(o, d));
    const auto r = train_seed(m, d, o);
    return r.ok() ? std::string() : r.status().to_string();
  };
  TrainOptions o = tiny_options(1);
  o.select_within_se = 1.0;  // but no --select-every
  EXPECT_NE(refused(o, td).find("--select-every"), std::string::npos);
  o.select_every = 1;
  o.select_within_se = -1.0;
  EXPECT_NE(refused(o, td).find("--select-within-se"), std::string::npos);
  o.select_within_se = 1.0;
  td.val.keys.clear();
  EXPECT_NE(refused(o, td).find("sample keys"), std::string::npos);
}

TEST(Trainer, RefusesOptionsThatDoNotValidateBeforeTraining) {
  const data::FeatureDataset ds = toy(100, 40, 20);
  const TrainingData td = prepare_training_data(ds, -1).value();
  TrainOptions o = tiny_options(1);
  o.label_smoothing = 0.7;
  IntentModule m(model_config(o, td));
  const auto r = train_seed(m, td, o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "--label-smoothing: expected a number in [0, 0.5), got 0.7");
}

TEST(Trainer, SoftTargetsReplaceTheLabelInTheLoss) {
  // Soft labels that say the opposite of the 0/1 labels: with --soft-targets the model must learn
  // the inverse of the toy signal, without it the signal itself.
  const data::FeatureDataset ds = toy(600, 50, 300);
  TrainingData td = prepare_training_data(ds, -1).value();
  for (size_t i = 0; i < td.train.soft_label.size(); ++i) td.train.soft_label[i] = td.train.label[i] != 0 ? 0.0f : 1.0f;
  auto test_auc = [&](bool soft) {
    TrainOptions o = tiny_options(3);
    o.soft_targets = soft;
    torch::manual_seed(static_cast<uint64_t>(o.seed));
    IntentModule m(model_config(o, td));
    const SeedResult r = train_seed(m, td, o).value();
    return eval::auc_roc(r.test.p_raw, td.test.label);
  };
  EXPECT_GT(test_auc(false), 0.65);
  EXPECT_LT(test_auc(true), 0.35);
  // Without soft labels the option is refused, naming it.
  TrainingData none = td;
  none.train.soft_label.clear();
  TrainOptions o = tiny_options(3);
  o.soft_targets = true;
  IntentModule m(model_config(o, none));
  auto r = train_seed(m, none, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("--soft-targets"), std::string::npos) << r.status().message();
}

TEST(Trainer, ResumeRefusesACheckpointOfOtherOptions) {
  const data::FeatureDataset ds = toy(100, 40, 20);
  const TrainingData td = prepare_training_data(ds, -1).value();
  TrainOptions o = tiny_options(1);
  o.epochs = 1;
  o.checkpoint_dir = temp_dir("refuse").string();
  {
    IntentModule m(model_config(o, td));
    ASSERT_TRUE(train_seed(m, td, o).ok());
  }
  o.lr = 5e-4;
  IntentModule m(model_config(o, td));
  auto r = train_seed(m, td, o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(r.status().message().find("state.json: fingerprint"), std::string::npos);
}

// The recipe end to end on data with a known posterior: a broken recipe (wrong labels, no
// learning, broken scaling or calibration) misses these floors.
TEST(Trainer, QuickRecipeLearnsTheToySignalAndExportsALoadableBundle) {
  const data::FeatureDataset ds = toy(3000, 800, 800, 4);
  const TrainingData td = prepare_training_data(ds, -1).value();
  TrainOptions o = preset_options("quick").value();
  o.epochs = 12;
  o.warmup_epochs = 2;
  o.seed = 0;
  o.progress = false;
  torch::manual_seed(0);
  IntentModule m(model_config(o, td));
  const SeedResult r = train_seed(m, td, o).value();
  // Bayes-optimal AUC of the generator's posterior on the in-distribution test samples.
  std::vector<double> post, p_cal, shifted_score;
  std::vector<int> y, shifted;
  for (int64_t i = 0; i < td.test.n; ++i) {
    shifted.push_back(td.test.shifted[static_cast<size_t>(i)]);
    shifted_score.push_back(r.test.d2[static_cast<size_t>(i)]);
    if (td.test.shifted[static_cast<size_t>(i)]) continue;
    post.push_back(td.test.bayes_posterior[static_cast<size_t>(i)]);
    p_cal.push_back(r.test.p_cal[static_cast<size_t>(i)]);
    y.push_back(td.test.label[static_cast<size_t>(i)]);
  }
  const double bayes_auc = eval::auc_roc(post, y);
  const double auc = eval::auc_roc(p_cal, y);
  EXPECT_GT(bayes_auc, 0.85);
  EXPECT_GT(auc, bayes_auc - 0.06) << "bayes " << bayes_auc;
  EXPECT_LT(eval::ece_class1(p_cal, y), 0.08);
  EXPECT_GT(r.tau, 0.2);
  EXPECT_LT(r.tau, 5.0);
  EXPECT_GT(r.val_f1, 0.7);
  // D2 flags the shifted (N(4, 1)) test scenes.
  EXPECT_GT(eval::auc_roc(shifted_score, shifted), 0.9);
  // About 90 % of validation samples are kept at the abstain threshold.
  double kept = 0;
  for (uint8_t a : r.val.abstain) kept += a == 0;
  EXPECT_NEAR(kept / static_cast<double>(r.val.abstain.size()), 0.9, 0.01);

  ExportStats st;
  st.scalers = td.scalers;
  st.maha = r.maha;
  st.calibration.tau = static_cast<float>(r.tau);
  st.calibration.threshold = static_cast<float>(r.threshold);
  st.calibration.abstain_threshold = static_cast<float>(r.abstain_threshold);
  st.calibration.target_coverage = 0.9f;
  st.calibration.maha_lambda = r.maha.lambda;
  st.calibration.maha_class_lambda = r.maha.class_lambda;
  auto b = make_bundle(m, td.schema, st);
  ASSERT_TRUE(b.ok()) << b.status().to_string();
  const fs::path dir = temp_dir("bundle");
  ASSERT_TRUE(save_bundle(*b, dir.string()).ok());
  auto loaded = load_bundle(dir.string());
  ASSERT_TRUE(loaded.ok()) << loaded.status().to_string();
  EXPECT_FLOAT_EQ(loaded->config.calibration.tau, static_cast<float>(r.tau));
  EXPECT_EQ(loaded->tensors.at("head.c2.weight").data.size(), static_cast<size_t>(o.model.d / 4));
}

}  // namespace
}  // namespace curbside::train
