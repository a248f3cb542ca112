#include "curbside/train/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>

#include "curbside/eval/calibration.hpp"
#include "curbside/eval/classification.hpp"
#include "curbside/eval/selective.hpp"
#include "curbside/train/checkpoint.hpp"
#include "curbside/train/epoch_selection.hpp"
#include "curbside/train/input_noise.hpp"

namespace curbside::train {
namespace {

using Clock = std::chrono::steady_clock;

torch::Tensor to_tensor(const std::vector<float>& v, int64_t n, int cols) {
  return torch::from_blob(const_cast<float*>(v.data()), {n, cols}, torch::kFloat32).clone();
}

std::array<torch::Tensor, 4> split_tensors(const ScaledSplit& s) {
  std::array<torch::Tensor, 4> t;
  for (int j = 0; j < 4; ++j) t[j] = to_tensor(s.x[j], s.n, s.dim[j]);
  return t;
}

double beta_sample(std::mt19937_64& rng, double alpha) {
  if (alpha <= 0) return 1.0;  // MixUp off: every sample keeps its own input and label
  std::gamma_distribution<double> g(alpha, 1.0);
  const double x = g(rng), y = g(rng);
  return x + y > 0 ? x / (x + y) : 0.5;
}

// Learning rate at optimiser step `step` (0-based) of `total`: linear warm-up to lr over
// `warm` steps, then cosine decay to 0 at the last step.
double lr_at(int64_t step, int64_t warm, int64_t total, double lr) {
  if (step < warm) return lr * static_cast<double>(step + 1) / static_cast<double>(warm);
  const double span = static_cast<double>(std::max<int64_t>(1, total - warm));
  const double t = static_cast<double>(step - warm) / span;
  return 0.5 * lr * (1.0 + std::cos(M_PI * t));
}

std::string fmt_duration(double s) {
  char buf[32];
  const int sec = static_cast<int>(s + 0.5);
  if (sec >= 3600)
    std::snprintf(buf, sizeof buf, "%dh%02dm", sec / 3600, (sec / 60) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dm%02ds", sec / 60, sec % 60);
  return buf;
}

std::string fingerprint(const TrainOptions& opt, const TrainingData& data) {
  nlohmann::json j = opt.to_json();
  for (const char* k : {"checkpoint_dir", "progress", "label", "n_seeds"}) j.erase(k);  // not this seed's training
  j["n_train"] = data.train.n;
  j["schema_hash"] = data.schema.hash();
  j["ablated_stream"] = data.ablated_stream;
  return j.dump();
}

std::string serialise(IntentModule& module) {
  std::ostringstream out;
  torch::save(module, out);
  return out.str();
}

void deserialise(IntentModule& module, const std::string& weights) {
  std::istringstream in(weights);
  torch::load(module, in);
}

// Every k-th sample so that at most `max_n` remain (deterministic, keeps the class mix).
ScaledSplit stride_subset(const ScaledSplit& s, int64_t max_n) {
  if (s.n <= max_n) return s;
  const int64_t stride = (s.n + max_n - 1) / max_n;
  ScaledSplit o;
  o.name = s.name;
  o.dim = s.dim;
  for (int64_t i = 0; i < s.n; i += stride) {
    for (int j = 0; j < 4; ++j) {
      const auto* row = s.x[j].data() + i * s.dim[j];
      o.x[j].insert(o.x[j].end(), row, row + s.dim[j]);
    }
    o.label.push_back(s.label[static_cast<size_t>(i)]);
    ++o.n;
  }
  return o;
}

// "2", "0.25", "1e-05": a number in a message, as short as it reads.
std::string fmt_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// invalid_argument "NAME: expected WANT, got VALUE".
Status expected(const char* name, const char* want, double got) {
  return invalid_argument(std::string(name) + ": expected " + want + ", got " + fmt_number(got));
}

}  // namespace

Status TrainOptions::validate() const {
  // Integers.
  if (!(model.d >= 1)) return expected("model.d", "an integer >= 1", model.d);
  if (!(model.heads >= 1)) return expected("model.heads", "an integer >= 1", model.heads);
  if (model.d % model.heads != 0) {
    return invalid_argument("model.heads: " + std::to_string(model.heads) +
                            " does not divide model.d = " + std::to_string(model.d));
  }
  if (!(model.layers >= 1)) return expected("model.layers", "an integer >= 1", model.layers);
  if (!(model.ff >= 1)) return expected("model.ff", "an integer >= 1", model.ff);
  if (!(model.d_z >= 1)) return expected("model.d_z", "an integer >= 1", model.d_z);
  if (!(epochs >= 1)) return expected("--epochs", "an integer >= 1", epochs);
  if (!(warmup_epochs >= 0 && warmup_epochs <= epochs)) {
    return invalid_argument("warmup_epochs: expected an integer in [0, epochs = " + std::to_string(epochs) + "], got " +
                            std::to_string(warmup_epochs));
  }
  if (!(batch >= 1)) return expected("batch", "an integer >= 1", batch);
  if (!(samples_per_epoch >= 0)) {
    return expected("--samples-per-epoch", "an integer >= 1 (or 0: the training split size)",
                    static_cast<double>(samples_per_epoch));
  }
  if (!(n_seeds >= 1)) return expected("--seeds", "an integer >= 1", n_seeds);
  if (!(select_every >= 0)) return expected("--select-every", "an integer >= 0", select_every);
  if (!(checkpoint_every >= 1)) return expected("checkpoint_every", "an integer >= 1", checkpoint_every);
  if (!(stop_after_epochs >= 0)) return expected("stop_after_epochs", "an integer >= 0", stop_after_epochs);
  // Real numbers: finite and in range (each comparison is written so that NaN fails it).
  if (!(model.dropout >= 0 && model.dropout < 1)) return expected("--dropout", "a number in [0, 1)", model.dropout);
  if (!(lr > 0 && std::isfinite(lr))) return expected("lr", "a finite number > 0", lr);
  if (!(weight_decay >= 0 && std::isfinite(weight_decay)))
    return expected("--weight-decay", "a number >= 0", weight_decay);
  if (!(clip_norm > 0 && std::isfinite(clip_norm))) return expected("clip_norm", "a finite number > 0", clip_norm);
  if (!(mixup_alpha >= 0 && std::isfinite(mixup_alpha))) return expected("--mixup-alpha", "a number >= 0", mixup_alpha);
  if (!(label_smoothing >= 0 && label_smoothing < 0.5))
    return expected("--label-smoothing", "a number in [0, 0.5)", label_smoothing);
  const std::pair<const char*, double> weights[] = {
      {"kl_start", kl_start}, {"kl_end", kl_end}, {"div_start", div_start}, {"div_end", div_end}};
  for (const auto& [name, w] : weights) {
    if (!(w >= 0 && std::isfinite(w))) return expected(name, "a finite number >= 0", w);
  }
  if (!(target_coverage > 0 && target_coverage <= 1))
    return expected("target_coverage", "a number in (0, 1]", target_coverage);
  for (double sd : input_noise) {
    if (!(sd >= 0 && std::isfinite(sd))) return expected("--input-noise", "finite numbers >= 0", sd);
  }
  if (!(select_within_se >= 0 && std::isfinite(select_within_se))) {
    return expected("--select-within-se", "a finite number >= 0", select_within_se);
  }
  if (holdout && holdout->find_first_not_of(" \t") == std::string::npos) {
    return invalid_argument("--holdout: expected a feature dataset directory, got an empty path");
  }
  // Dependencies.
  if (select_within_se > 0 && select_every <= 0) {
    return invalid_argument("--select-within-se: needs --select-every > 0 (it chooses among scored epochs)");
  }
  return Status();
}

nlohmann::json TrainOptions::to_json() const {
  return {{"preset", preset},
          {"d", model.d},
          {"heads", model.heads},
          {"layers", model.layers},
          {"ff", model.ff},
          {"d_z", model.d_z},
          {"dropout", model.dropout},
          {"epochs", epochs},
          {"warmup_epochs", warmup_epochs},
          {"batch", batch},
          {"lr", lr},
          {"weight_decay", weight_decay},
          {"clip_norm", clip_norm},
          {"mixup_alpha", mixup_alpha},
          {"label_smoothing", label_smoothing},
          {"kl_start", kl_start},
          {"kl_end", kl_end},
          {"div_start", div_start},
          {"div_end", div_end},
          {"target_coverage", target_coverage},
          {"input_noise", input_noise},
          {"fit_bias", fit_bias},
          {"soft_targets", soft_targets},
          {"select_every", select_every},
          {"select_within_se", select_within_se},
          {"samples_per_epoch", samples_per_epoch},
          {"n_seeds", n_seeds},
          {"seed", seed},
          {"checkpoint_dir", checkpoint_dir},
          {"progress", progress},
          {"label", label}};
}

Result<TrainOptions> preset_options(const std::string& name) {
  TrainOptions o;  // the defaults are MODEL.md §7's
  o.preset = name;
  if (name == "paper") return o;
  if (name == "shipped") {
    // model/default's recipe: paper, 6,144 draws per epoch and the four additions that docs/
    // training.md ("Beyond MODEL.md §7") measured and adopted against over-fitting and the
    // balanced sampler's prior shift.
    o.samples_per_epoch = 6144;
    o.input_noise = {2.0, 2.0, 2.0, 2.0};
    o.select_every = 5;
    o.select_within_se = 1.0;
    o.fit_bias = true;
    o.soft_targets = true;
    return o;
  }
  if (name == "quick") {
    // A small model for tests and smoke runs: same recipe, fewer and smaller everything.
    o.model.d = 32;
    o.model.heads = 4;
    o.model.layers = 1;
    o.model.ff = 128;
    o.model.d_z = 8;
    o.epochs = 30;
    o.warmup_epochs = 3;
    o.checkpoint_every = 10;
    o.n_seeds = 2;
    return o;
  }
  return invalid_argument("--preset: unknown preset '" + name + "' (expected paper, shipped or quick)");
}

IntentConfig model_config(const TrainOptions& opt, const TrainingData& data) {
  IntentConfig c = opt.model;
  for (int j = 0; j < 4; ++j) c.in_dim[j] = data.train.dim[j];
  return c;
}

Predictions predict(IntentModule& module, const ScaledSplit& split) {
  Predictions p;
  const int64_t n = split.n;
  p.logit.resize(static_cast<size_t>(n));
  p.p_raw.resize(static_cast<size_t>(n));
  p.kl_score.resize(static_cast<size_t>(n));
  p.attn.resize(static_cast<size_t>(n) * 16);
  p.mu.resize(n, module->config().d_z);
  if (n == 0) return p;
  module->eval();
  torch::NoGradGuard ng;
  const auto x = split_tensors(split);
  constexpr int64_t kChunk = 1024;
  for (int64_t b = 0; b < n; b += kChunk) {
    const int64_t e = std::min(n, b + kChunk);
    const IntentOutput o =
        module->forward({x[0].slice(0, b, e), x[1].slice(0, b, e), x[2].slice(0, b, e), x[3].slice(0, b, e)});
    const torch::Tensor kl = kl_divergence(o.mu.to(torch::kFloat64), o.logvar.to(torch::kFloat64));
    const auto logit = o.logit.to(torch::kFloat64).contiguous();
    const auto mu = o.mu.to(torch::kFloat64).contiguous();
    const auto attn = o.attn.contiguous();
    const auto klc = kl.contiguous();
    const double* lp = logit.data_ptr<double>();
    const double* kp = klc.data_ptr<double>();
    for (int64_t i = b; i < e; ++i) {
      const double l = lp[i - b];
      p.logit[static_cast<size_t>(i)] = l;
      p.p_raw[static_cast<size_t>(i)] = 1.0 / (1.0 + std::exp(-l));
      p.kl_score[static_cast<size_t>(i)] = 1.0 / (1.0 + std::exp(-kp[i - b]));
    }
    std::memcpy(p.attn.data() + b * 16, attn.data_ptr<float>(), sizeof(float) * static_cast<size_t>((e - b) * 16));
    const double* mp = mu.data_ptr<double>();
    for (int64_t i = b; i < e; ++i) {
      for (int c = 0; c < module->config().d_z; ++c) p.mu(i, c) = mp[(i - b) * module->config().d_z + c];
    }
  }
  return p;
}

namespace {

// What the optimiser steps draw from: the training split as tensors, each sample's target (its
// soft label with soft_targets, else its 0/1 label) and the indices of each class's samples.
struct TrainingSet {
  std::array<torch::Tensor, 4> x;
  torch::Tensor y;
  std::array<std::vector<int64_t>, 2> by_class;  // by the 0/1 label
};

// One training batch: the mixed, noised scaled inputs and the mixed, smoothed targets.
struct Batch {
  std::array<torch::Tensor, 4> x;
  torch::Tensor target;
};

// Optimiser steps per epoch (the epoch's draws floor-divided into batches, at least 1), of the
// warm-up and of the whole run.
struct Schedule {
  int64_t per_epoch = 1, warm = 0, total = 1;
};

// The clock of one train_seed call: its start, and the wall and CPU time of the optimiser steps
// alone (no evaluation, no checkpoint) over the epochs it ran.
struct RunClock {
  Clock::time_point t0 = Clock::now();
  double step_seconds = 0, step_cpu_seconds = 0;
  int epochs_run = 0;
};

// What the options need of the data: 2 training samples, soft labels for soft_targets, sample
// keys in validation for select_within_se.
Status check_data(const TrainingData& data, const TrainOptions& opt) {
  if (data.train.n < 2) return invalid_argument("train split: needs at least 2 samples");
  if (opt.soft_targets && data.train.soft_label.size() != data.train.label.size()) {
    return invalid_argument("--soft-targets: the training split has no soft_label values");
  }
  if (opt.select_within_se > 0 && data.val.keys.size() != data.val.label.size()) {
    return invalid_argument(
        "--select-within-se: the validation split has no sample keys (videos are the jackknife's groups)");
  }
  return Status();
}

// invalid_argument unless the split has both classes (class-balanced sampling needs them).
Result<TrainingSet> training_set(const ScaledSplit& train, bool soft_targets) {
  TrainingSet set;
  for (int64_t i = 0; i < train.n; ++i) set.by_class[train.label[static_cast<size_t>(i)]].push_back(i);
  if (set.by_class[0].empty() || set.by_class[1].empty()) {
    return invalid_argument("train split: label: both classes are needed for class-balanced sampling");
  }
  set.x = split_tensors(train);
  const torch::Tensor hard = torch::tensor(std::vector<float>(train.label.begin(), train.label.end()));
  set.y = soft_targets ? torch::tensor(train.soft_label) : hard;
  return set;
}

Schedule schedule_of(const TrainOptions& opt, int64_t n_train) {
  const int64_t per_epoch = opt.samples_per_epoch > 0 ? opt.samples_per_epoch : n_train;
  Schedule sc;
  sc.per_epoch = std::max<int64_t>(1, per_epoch / opt.batch);
  sc.total = sc.per_epoch * opt.epochs;
  sc.warm = sc.per_epoch * opt.warmup_epochs;
  return sc;
}

// Class-balanced sampling with replacement: each draw picks a class with probability 1/2, then
// a sample of that class uniformly (= weights 1 / n_class).
std::vector<int64_t> balanced_draws(const std::array<std::vector<int64_t>, 2>& by_class, int n, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> coin(0, 1);
  std::vector<int64_t> idx(static_cast<size_t>(n));
  for (auto& i : idx) {
    const auto& pool = by_class[coin(rng)];
    i = pool[std::uniform_int_distribution<size_t>(0, pool.size() - 1)(rng)];
  }
  return idx;
}

// A batch of balanced draws, each MixUp-mixed with a random partner in the batch by one
// lambda ~ Beta(alpha, alpha), input noise added, targets label-smoothed (MODEL.md §7).
Batch draw_batch(const TrainingSet& set, const TrainOptions& opt, std::mt19937_64& rng) {
  const std::vector<int64_t> idx = balanced_draws(set.by_class, opt.batch, rng);
  std::vector<int64_t> perm(idx.size());
  std::iota(perm.begin(), perm.end(), int64_t{0});
  std::shuffle(perm.begin(), perm.end(), rng);
  const double lam = beta_sample(rng, opt.mixup_alpha);
  const torch::Tensor it = torch::tensor(idx);
  const torch::Tensor pt = torch::tensor(perm);
  Batch b;
  for (int j = 0; j < 4; ++j) {
    const torch::Tensor a = set.x[j].index_select(0, it);
    b.x[j] = lam * a + (1.0 - lam) * a.index_select(0, pt);
  }
  add_input_noise(b.x, opt.input_noise);
  const torch::Tensor yb = set.y.index_select(0, it);
  const torch::Tensor ymix = lam * yb + (1.0 - lam) * yb.index_select(0, pt);
  b.target = (1.0 - opt.label_smoothing) * ymix + opt.label_smoothing / 2;
  return b;
}

// One AdamW step on `b` at optimiser step `step` of the run: lr by warm-up and cosine,
// lambda_KL and lambda_div annealed linearly over the run, gradients clipped. Returns the loss.
double optimiser_step(IntentModule& module, torch::optim::AdamW& optim, const Batch& b, const TrainOptions& opt,
                      const Schedule& sc, int64_t step) {
  const double frac = sc.total > 1 ? static_cast<double>(step) / static_cast<double>(sc.total - 1) : 1.0;
  const double lambda_kl = opt.kl_start + (opt.kl_end - opt.kl_start) * frac;
  const double lambda_div = opt.div_start + (opt.div_end - opt.div_start) * frac;
  const double lr = lr_at(step, sc.warm, sc.total, opt.lr);
  for (auto& g : optim.param_groups()) static_cast<torch::optim::AdamWOptions&>(g.options()).lr(lr);

  const IntentOutput o = module->forward(b.x);
  const torch::Tensor bce = torch::binary_cross_entropy_with_logits(o.logit, b.target);
  const torch::Tensor kl = kl_divergence(o.mu, o.logvar).mean();
  const torch::Tensor div = -o.z0.std(/*dim=*/0, /*unbiased=*/false).mean();
  const torch::Tensor loss = bce + lambda_kl * kl + lambda_div * div;
  optim.zero_grad();
  loss.backward();
  torch::nn::utils::clip_grad_norm_(module->parameters(), opt.clip_norm);
  optim.step();
  return loss.item<double>();
}

// Epoch `epoch` (0-based) of the run in training mode; returns its mean loss.
double train_epoch(IntentModule& module, TrainingState& st, const TrainingSet& set, const Schedule& sc,
                   const TrainOptions& opt, int epoch) {
  module->train();
  double loss_sum = 0;
  for (int64_t s = 0; s < sc.per_epoch; ++s) {
    const int64_t step = static_cast<int64_t>(epoch) * sc.per_epoch + s;
    const Batch b = draw_batch(set, opt, st.rng);
    loss_sum += optimiser_step(module, st.optim, b, opt, sc, step);
  }
  return loss_sum / static_cast<double>(sc.per_epoch);
}

// Progress lines on stderr (opt.progress): at most every 5 s, and after the last epoch. Their
// F1 is measured on a fixed stride subset of at most 2048 validation samples, at most every
// 30 s, so monitoring costs little; the post-training fits use the full split.
class ProgressLine {
 public:
  explicit ProgressLine(const ScaledSplit& val) : probe_(stride_subset(val, 2048)) {}

  // After epoch `epoch` (0-based) with mean loss `loss`; `last`: the last epoch of this call.
  void epoch_done(IntentModule& module, const TrainOptions& opt, const Schedule& sc, const RunClock& clock, int epoch,
                  double loss, bool last) {
    const auto now = Clock::now();
    if (!opt.progress || !(last || due(last_print_, now, std::chrono::seconds(5)))) return;
    last_print_ = now;
    if (last || due(last_eval_, now, std::chrono::seconds(30))) {
      last_eval_ = now;
      const Predictions pv = predict(module, probe_);
      val_f1_ = eval::search_threshold(pv.p_raw, probe_.label).f1;
    }
    const double el = std::chrono::duration<double>(Clock::now() - clock.t0).count();
    const double eta = el / clock.epochs_run * (opt.epochs - epoch - 1);
    const double sps = static_cast<double>(clock.epochs_run * sc.per_epoch * opt.batch) / clock.step_seconds;
    std::fprintf(stderr, "[%s] epoch %d/%d loss %.4f val_f1 %.4f lr %.2e %.0f samples/s ETA %s\n", opt.label.c_str(),
                 epoch + 1, opt.epochs, loss, val_f1_,
                 lr_at(std::min(sc.total - 1, (epoch + 1) * sc.per_epoch), sc.warm, sc.total, opt.lr), sps,
                 fmt_duration(eta).c_str());
  }

 private:
  // Whether `every` has passed since `last` (always, before the first time).
  static bool due(const std::optional<Clock::time_point>& last, Clock::time_point now, Clock::duration every) {
    return !last || now - *last >= every;
  }

  ScaledSplit probe_;
  std::optional<Clock::time_point> last_print_, last_eval_;
  double val_f1_ = 0;
};

// The epoch this call starts at: 0, or with a checkpoint directory the epochs done by the
// checkpoint it resumes (restoring module and st from it).
Result<int> start_epoch(const CheckpointDir& ck, IntentModule& module, TrainingState& st, const TrainOptions& opt) {
  if (opt.checkpoint_dir.empty()) return 0;
  const Result<Resumed> resumed = ck.resume(module, st);
  if (!resumed) return resumed.status();
  if (opt.progress && !resumed->from.empty()) {
    std::fprintf(stderr, "[%s] resumed from %s at epoch %d\n", opt.label.c_str(), resumed->from.string().c_str(),
                 resumed->epochs_done);
  }
  return resumed->epochs_done;
}

// Trains epochs [start, opt.epochs), or the first opt.stop_after_epochs of them. After each, every
// select_every-th and the last epoch are scored on the full validation split and offered to the
// selection, every checkpoint_every-th and the last of this call are checkpointed, and progress
// is printed. Returns the clock of the optimiser steps.
RunClock run_epochs(IntentModule& module, TrainingState& st, const TrainingSet& set, const Schedule& sc,
                    const TrainingData& data, const TrainOptions& opt, const CheckpointDir& ck, int start) {
  ProgressLine progress(data.val);
  RunClock clock;
  for (int epoch = start; epoch < opt.epochs; ++epoch) {
    const auto e0 = Clock::now();
    const std::clock_t c0 = std::clock();
    const double loss = train_epoch(module, st, set, sc, opt, epoch);
    clock.step_seconds += std::chrono::duration<double>(Clock::now() - e0).count();
    clock.step_cpu_seconds += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    ++clock.epochs_run;
    const bool stop = opt.stop_after_epochs > 0 && clock.epochs_run >= opt.stop_after_epochs;
    const bool last = epoch + 1 == opt.epochs || stop;
    if (opt.select_every > 0 && ((epoch + 1) % opt.select_every == 0 || epoch + 1 == opt.epochs)) {
      const Predictions pv = predict(module, data.val);
      st.selection.offer(epoch + 1, eval::auc_roc(pv.p_raw, data.val.label), [&] { return serialise(module); });
    }
    if (!opt.checkpoint_dir.empty() && (last || (epoch + 1) % opt.checkpoint_every == 0)) {
      ck.save(epoch + 1, module, st);
    }
    progress.epoch_done(module, opt, sc, clock, epoch, loss, last);
    if (stop) break;
  }
  return clock;
}

// Ends training on the weights the epoch selection chooses and records the choice in r.
void keep_selected(IntentModule& module, const EpochSelection& selection, const ScaledSplit& val,
                   const TrainOptions& opt, SeedResult& r) {
  const std::vector<int> video = video_ids(val);
  const EpochSelection::Choice pick =
      selection.choose(opt.select_within_se, val.label, video, [&](const EpochRecord& rec) {
        deserialise(module, rec.weights);
        return predict(module, val).p_raw;
      });
  const EpochRecord& kept = selection.records()[pick.index];
  deserialise(module, kept.weights);
  r.best_epoch = kept.epoch;
  r.best_epoch_val_auc = kept.val_auc;
  r.selection = pick.candidates;
  if (opt.progress) {
    const EpochRecord& top = selection.records().back();
    std::fprintf(stderr, "[%s] kept the weights of epoch %d (val AUC %.4f; best epoch %d, %.4f)\n", opt.label.c_str(),
                 kept.epoch, kept.val_auc, top.epoch, top.val_auc);
  }
}

// The wall time of this call's training, and its draws per wall and per CPU second of steps.
void record_timing(const RunClock& clock, const Schedule& sc, int batch, SeedResult& r) {
  r.train_seconds = std::chrono::duration<double>(Clock::now() - clock.t0).count();
  const double draws = static_cast<double>(clock.epochs_run * sc.per_epoch * batch);
  r.samples_per_s = clock.step_seconds > 0 ? draws / clock.step_seconds : 0.0;
  r.samples_per_cpu_s = clock.step_cpu_seconds > 0 ? draws / clock.step_cpu_seconds : 0.0;
}

// tau on validation NLL (MODEL.md §5). With fit_bias, an intercept fitted with it is folded
// into the logit layer's bias and into r's validation and test logits: the class-balanced
// sampler trains at a 50 % prior, and tau alone cannot move the intercept.
void fit_tau(IntentModule& module, const std::vector<int>& val_label, bool fit_bias, SeedResult& r) {
  if (!fit_bias) {
    r.tau = eval::fit_temperature(r.val.logit, val_label);
    return;
  }
  const eval::BiasTemperature bt = eval::fit_bias_temperature(r.val.logit, val_label);
  {
    torch::NoGradGuard no_grad;
    module->head->c2->bias.add_(bt.bias);
  }
  for (Predictions* p : {&r.val, &r.test}) {  // train predictions are used for mu only
    for (size_t i = 0; i < p->logit.size(); ++i) {
      p->logit[i] += bt.bias;
      p->p_raw[i] = 1.0 / (1.0 + std::exp(-p->logit[i]));
    }
  }
  r.logit_bias = bt.bias;
  r.tau = bt.tau;
}

// Mahalanobis statistics on train mu, abstain threshold = validation quantile of D2_cc at the
// target coverage, then the threshold searched on validation p_cal and the validation scores.
Status fit_ood_and_threshold(const Predictions& train, const TrainingData& data, double target_coverage,
                             SeedResult& r) {
  auto maha = eval::fit_mahalanobis(train.mu, data.train.label);
  if (!maha) return maha.status();
  r.maha = std::move(maha.value());
  apply_fits(r.val, r.tau, r.maha, 0.0);
  r.abstain_threshold = eval::quantile(r.val.d2_cc, target_coverage);
  apply_fits(r.val, r.tau, r.maha, r.abstain_threshold);
  apply_fits(r.test, r.tau, r.maha, r.abstain_threshold);
  const eval::ThresholdChoice th = eval::search_threshold(r.val.p_cal, data.val.label);
  r.threshold = th.threshold;
  r.val_f1 = th.f1;
  r.val_mcc = th.mcc;
  r.val_auc = eval::auc_roc(r.val.p_cal, data.val.label);
  return Status();
}

// The post-training fits (MODEL.md §5–§7) on the trained module: tau (and intercept) on val NLL,
// Mahalanobis on train mu, abstain threshold and threshold on val; fills r.val and r.test.
Status fit_post_training(IntentModule& module, const TrainingData& data, const TrainOptions& opt, SeedResult& r) {
  const Predictions ptr = predict(module, data.train);
  r.val = predict(module, data.val);
  r.test = predict(module, data.test);
  fit_tau(module, data.val.label, opt.fit_bias, r);
  CURBSIDE_RETURN_IF_ERROR(fit_ood_and_threshold(ptr, data, opt.target_coverage, r));
  r.val.mu.resize(0, 0);
  r.test.mu.resize(0, 0);
  return Status();
}

}  // namespace

Result<SeedResult> train_seed(IntentModule& module, const TrainingData& data, const TrainOptions& opt) {
  at::set_num_threads(1);
  CURBSIDE_RETURN_IF_ERROR(opt.validate());
  CURBSIDE_RETURN_IF_ERROR(check_data(data, opt));
  const Result<TrainingSet> set = training_set(data.train, opt.soft_targets);
  if (!set) return set.status();
  module->train();
  TrainingState st{
      torch::optim::AdamW(module->parameters(), torch::optim::AdamWOptions(opt.lr).weight_decay(opt.weight_decay)),
      std::mt19937_64(opt.seed * 0x9E3779B97F4A7C15ULL + 1), EpochSelection()};
  const CheckpointDir ck(opt.checkpoint_dir, fingerprint(opt, data));
  const Result<int> start = start_epoch(ck, module, st, opt);
  if (!start) return start.status();

  const Schedule sc = schedule_of(opt, data.train.n);
  const RunClock clock = run_epochs(module, st, *set, sc, data, opt, ck, *start);
  SeedResult r;
  r.seed = opt.seed;
  r.epochs_run = clock.epochs_run;
  r.best_epoch = *start + clock.epochs_run;  // the last epoch, unless selection keeps another
  const bool finished = *start + clock.epochs_run == opt.epochs;
  if (opt.select_every > 0 && finished && !st.selection.empty()) keep_selected(module, st.selection, data.val, opt, r);
  record_timing(clock, sc, opt.batch, r);
  CURBSIDE_RETURN_IF_ERROR(fit_post_training(module, data, opt, r));
  return r;
}

}  // namespace curbside::train
