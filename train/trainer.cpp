#include "curbside/train/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numeric>
#include <random>
#include <sstream>

#include <ATen/CPUGeneratorImpl.h>

#include "curbside/eval/calibration.hpp"
#include "curbside/eval/classification.hpp"
#include "curbside/eval/selective.hpp"
#include "curbside/train/epoch_selection.hpp"
#include "curbside/train/input_noise.hpp"

namespace curbside::train {
namespace {

namespace fs = std::filesystem;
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

// The checkpoint is a directory `ckpt` holding module.pt, optim.pt, rng.pt and state.json;
// a new one is written as `ckpt.next` and swapped in, so a kill never leaves a torn checkpoint.
struct Checkpoint {
  fs::path dir;
  fs::path current() const { return dir / "ckpt"; }
  fs::path next() const { return dir / "ckpt.next"; }
  fs::path old() const { return dir / "ckpt.old"; }
};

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

Result<SeedResult> train_seed(IntentModule& module, const TrainingData& data, const TrainOptions& opt) {
  at::set_num_threads(1);
  CURBSIDE_RETURN_IF_ERROR(opt.validate());
  if (data.train.n < 2) return invalid_argument("train split: needs at least 2 samples");
  if (opt.soft_targets && data.train.soft_label.size() != data.train.label.size()) {
    return invalid_argument("--soft-targets: the training split has no soft_label values");
  }
  if (opt.select_within_se > 0 && data.val.keys.size() != data.val.label.size()) {
    return invalid_argument(
        "--select-within-se: the validation split has no sample keys (videos are the jackknife's groups)");
  }
  std::vector<int64_t> by_class[2];
  for (int64_t i = 0; i < data.train.n; ++i) by_class[data.train.label[static_cast<size_t>(i)]].push_back(i);
  if (by_class[0].empty() || by_class[1].empty()) {
    return invalid_argument("train split: label: both classes are needed for class-balanced sampling");
  }
  module->train();
  torch::optim::AdamW optim(module->parameters(), torch::optim::AdamWOptions(opt.lr).weight_decay(opt.weight_decay));
  std::mt19937_64 rng(opt.seed * 0x9E3779B97F4A7C15ULL + 1);
  int start_epoch = 0;
  // Candidate weights by validation AUC (select_every > 0), serialised in memory; checkpoints
  // carry them so a resumed run selects exactly as an uninterrupted one.
  EpochSelection selection;

  const Checkpoint ck{opt.checkpoint_dir};
  const std::string fp = fingerprint(opt, data);
  if (!opt.checkpoint_dir.empty()) {
    std::error_code ec;
    fs::create_directories(ck.dir, ec);
    fs::path use = fs::exists(ck.current() / "state.json") ? ck.current()
                   : fs::exists(ck.old() / "state.json")   ? ck.old()
                                                           : fs::path();
    if (!use.empty()) {
      try {
        std::ifstream in(use / "state.json");
        const nlohmann::json st = nlohmann::json::parse(in);
        if (st.at("fingerprint").get<std::string>() != fp) {
          return invalid_argument((use / "state.json").string() +
                                  ": fingerprint: checkpoint was written with other options or data; "
                                  "delete the directory to start afresh");
        }
        torch::load(module, (use / "module.pt").string());
        torch::load(optim, (use / "optim.pt").string());
        torch::Tensor rng_state;
        torch::load(rng_state, (use / "rng.pt").string());
        at::Generator gen = at::detail::getDefaultCPUGenerator();  // a handle sharing the default
        gen.set_state(rng_state);
        std::istringstream rs(st.at("mt19937_64").get<std::string>());
        rs >> rng;
        start_epoch = st.at("epoch").get<int>();
        if (st.contains("selection")) {
          std::vector<EpochRecord> records;
          for (const auto& e : st.at("selection")) {
            EpochRecord rec{e.at("epoch").get<int>(), e.at("val_auc").get<double>(), {}};
            const std::string file = "record_" + std::to_string(rec.epoch) + ".pt";
            std::ifstream bin(use / file, std::ios::binary);
            rec.weights.assign(std::istreambuf_iterator<char>(bin), std::istreambuf_iterator<char>());
            if (rec.weights.empty()) throw std::runtime_error(file + ": missing or empty");
            records.push_back(std::move(rec));
          }
          selection.restore(std::move(records));
        }
        if (opt.progress)
          std::fprintf(stderr, "[%s] resumed from %s at epoch %d\n", opt.label.c_str(), use.string().c_str(),
                       start_epoch);
      } catch (const std::exception& e) {
        return invalid_argument((use / "state.json").string() + ": cannot resume: " + e.what());
      }
    }
  }

  const auto x = split_tensors(data.train);
  const torch::Tensor hard = torch::tensor(std::vector<float>(data.train.label.begin(), data.train.label.end()));
  const torch::Tensor y = opt.soft_targets ? torch::tensor(data.train.soft_label) : hard;
  const int64_t per_epoch = opt.samples_per_epoch > 0 ? opt.samples_per_epoch : data.train.n;
  const int64_t steps_per_epoch = std::max<int64_t>(1, per_epoch / opt.batch);
  const int64_t total_steps = steps_per_epoch * opt.epochs;
  const int64_t warm_steps = steps_per_epoch * opt.warmup_epochs;
  std::uniform_int_distribution<int> coin(0, 1);

  // Progress F1 is measured on a fixed stride subset of at most 2048 validation samples, at most
  // every 30 s, so monitoring costs little; the post-training fits use the full split.
  const ScaledSplit val_probe = stride_subset(data.val, 2048);
  const auto t0 = Clock::now();
  auto last_print = t0 - std::chrono::seconds(60);
  auto last_eval = last_print;
  double last_loss = 0, last_val_f1 = 0;
  double step_seconds = 0, step_cpu_seconds = 0;  // optimiser steps only (no eval, no checkpoint)
  int epochs_run = 0;
  for (int epoch = start_epoch; epoch < opt.epochs; ++epoch) {
    module->train();
    const auto e0 = Clock::now();
    const std::clock_t c0 = std::clock();
    double loss_sum = 0;
    for (int64_t s = 0; s < steps_per_epoch; ++s) {
      const int64_t step = static_cast<int64_t>(epoch) * steps_per_epoch + s;
      // Class-balanced sampling with replacement: each draw picks a class with probability 1/2,
      // then a sample of that class uniformly (= weights 1 / n_class).
      std::vector<int64_t> idx(static_cast<size_t>(opt.batch));
      for (auto& i : idx) {
        const auto& pool = by_class[coin(rng)];
        i = pool[std::uniform_int_distribution<size_t>(0, pool.size() - 1)(rng)];
      }
      std::vector<int64_t> perm(idx.size());
      std::iota(perm.begin(), perm.end(), int64_t{0});
      std::shuffle(perm.begin(), perm.end(), rng);
      const double lam = beta_sample(rng, opt.mixup_alpha);
      const torch::Tensor it = torch::tensor(idx);
      const torch::Tensor pt = torch::tensor(perm);
      std::array<torch::Tensor, 4> xb;
      for (int j = 0; j < 4; ++j) {
        const torch::Tensor a = x[j].index_select(0, it);
        xb[j] = lam * a + (1.0 - lam) * a.index_select(0, pt);
      }
      add_input_noise(xb, opt.input_noise);
      const torch::Tensor yb = y.index_select(0, it);
      const torch::Tensor ymix = lam * yb + (1.0 - lam) * yb.index_select(0, pt);
      const torch::Tensor target = (1.0 - opt.label_smoothing) * ymix + opt.label_smoothing / 2;

      const double frac = total_steps > 1 ? static_cast<double>(step) / static_cast<double>(total_steps - 1) : 1.0;
      const double lambda_kl = opt.kl_start + (opt.kl_end - opt.kl_start) * frac;
      const double lambda_div = opt.div_start + (opt.div_end - opt.div_start) * frac;
      const double lr = lr_at(step, warm_steps, total_steps, opt.lr);
      for (auto& g : optim.param_groups()) static_cast<torch::optim::AdamWOptions&>(g.options()).lr(lr);

      const IntentOutput o = module->forward(xb);
      const torch::Tensor bce = torch::binary_cross_entropy_with_logits(o.logit, target);
      const torch::Tensor kl = kl_divergence(o.mu, o.logvar).mean();
      const torch::Tensor div = -o.z0.std(/*dim=*/0, /*unbiased=*/false).mean();
      const torch::Tensor loss = bce + lambda_kl * kl + lambda_div * div;
      optim.zero_grad();
      loss.backward();
      torch::nn::utils::clip_grad_norm_(module->parameters(), opt.clip_norm);
      optim.step();
      loss_sum += loss.item<double>();
    }
    last_loss = loss_sum / static_cast<double>(steps_per_epoch);
    step_seconds += std::chrono::duration<double>(Clock::now() - e0).count();
    step_cpu_seconds += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    ++epochs_run;
    const bool last = epoch + 1 == opt.epochs || (opt.stop_after_epochs > 0 && epochs_run >= opt.stop_after_epochs);
    if (opt.select_every > 0 && ((epoch + 1) % opt.select_every == 0 || epoch + 1 == opt.epochs)) {
      const Predictions pv = predict(module, data.val);
      selection.offer(epoch + 1, eval::auc_roc(pv.p_raw, data.val.label), [&] { return serialise(module); });
    }
    if (!opt.checkpoint_dir.empty() && (last || (epoch + 1) % opt.checkpoint_every == 0)) {
      std::error_code ec;
      fs::remove_all(ck.next(), ec);
      fs::create_directories(ck.next());
      torch::save(module, (ck.next() / "module.pt").string());
      torch::save(optim, (ck.next() / "optim.pt").string());
      torch::save(at::detail::getDefaultCPUGenerator().get_state(), (ck.next() / "rng.pt").string());
      std::ostringstream rs;
      rs << rng;
      {
        std::ofstream out(ck.next() / "state.json");
        nlohmann::json st{{"fingerprint", fp}, {"epoch", epoch + 1}, {"mt19937_64", rs.str()}};
        if (!selection.empty()) {
          nlohmann::json recs = nlohmann::json::array();
          for (const EpochRecord& rec : selection.records()) {
            recs.push_back({{"epoch", rec.epoch}, {"val_auc", rec.val_auc}});
            std::ofstream(ck.next() / ("record_" + std::to_string(rec.epoch) + ".pt"), std::ios::binary) << rec.weights;
          }
          st["selection"] = recs;
        }
        out << st.dump();
      }
      fs::remove_all(ck.old(), ec);
      if (fs::exists(ck.current())) fs::rename(ck.current(), ck.old());
      fs::rename(ck.next(), ck.current());
      fs::remove_all(ck.old(), ec);
    }
    const auto now = Clock::now();
    const bool stop = opt.stop_after_epochs > 0 && epochs_run >= opt.stop_after_epochs;
    if (opt.progress && (last || now - last_print >= std::chrono::seconds(5))) {
      last_print = now;
      if (last || now - last_eval >= std::chrono::seconds(30)) {
        last_eval = now;
        const Predictions pv = predict(module, val_probe);
        last_val_f1 = eval::search_threshold(pv.p_raw, val_probe.label).f1;
      }
      const double vf1 = last_val_f1;
      const double el = std::chrono::duration<double>(Clock::now() - t0).count();
      const double eta = el / epochs_run * (opt.epochs - epoch - 1);
      const double sps = static_cast<double>(epochs_run * steps_per_epoch * opt.batch) / step_seconds;
      std::fprintf(stderr, "[%s] epoch %d/%d loss %.4f val_f1 %.4f lr %.2e %.0f samples/s ETA %s\n", opt.label.c_str(),
                   epoch + 1, opt.epochs, last_loss, vf1,
                   lr_at(std::min(total_steps - 1, (epoch + 1) * steps_per_epoch), warm_steps, total_steps, opt.lr),
                   sps, fmt_duration(eta).c_str());
    }
    if (stop) break;
  }
  SeedResult r;
  r.seed = opt.seed;
  r.epochs_run = epochs_run;
  r.best_epoch = start_epoch + epochs_run;  // the last epoch, unless selection keeps another
  const bool finished = start_epoch + epochs_run == opt.epochs;
  if (opt.select_every > 0 && finished && !selection.empty()) {
    const std::vector<int> video = video_ids(data.val);
    const EpochSelection::Choice pick =
        selection.choose(opt.select_within_se, data.val.label, video, [&](const EpochRecord& rec) {
          deserialise(module, rec.weights);
          return predict(module, data.val).p_raw;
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
  r.train_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const double draws = static_cast<double>(epochs_run * steps_per_epoch * opt.batch);
  r.samples_per_s = step_seconds > 0 ? draws / step_seconds : 0.0;
  r.samples_per_cpu_s = step_cpu_seconds > 0 ? draws / step_cpu_seconds : 0.0;

  // Post-training fits (MODEL.md §5–§7): tau on val NLL, threshold on val p_cal, Mahalanobis on
  // train mu, abstain threshold = val quantile of D2_cc at the target coverage.
  Predictions ptr = predict(module, data.train);
  r.val = predict(module, data.val);
  r.test = predict(module, data.test);
  if (opt.fit_bias) {
    // The class-balanced sampler trains at a 50 % prior; tau alone cannot move the intercept.
    const eval::BiasTemperature bt = eval::fit_bias_temperature(r.val.logit, data.val.label);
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
  } else {
    r.tau = eval::fit_temperature(r.val.logit, data.val.label);
  }
  auto maha = eval::fit_mahalanobis(ptr.mu, data.train.label);
  if (!maha) return maha.status();
  r.maha = std::move(maha.value());
  apply_fits(r.val, r.tau, r.maha, 0.0);
  r.abstain_threshold = eval::quantile(r.val.d2_cc, opt.target_coverage);
  apply_fits(r.val, r.tau, r.maha, r.abstain_threshold);
  apply_fits(r.test, r.tau, r.maha, r.abstain_threshold);
  const eval::ThresholdChoice th = eval::search_threshold(r.val.p_cal, data.val.label);
  r.threshold = th.threshold;
  r.val_f1 = th.f1;
  r.val_mcc = th.mcc;
  r.val_auc = eval::auc_roc(r.val.p_cal, data.val.label);
  r.val.mu.resize(0, 0);
  r.test.mu.resize(0, 0);
  return r;
}

}  // namespace curbside::train
