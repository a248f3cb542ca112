// curbside-train: trains the intent model (MODEL.md §7) for several seeds, each in its own worker
// process (deterministic: one intra-op thread and LibTorch's global RNG per process), picks the
// seed with the best validation F1, exports the bundle and writes the evaluation report. The
// command line (CLI11) picks a preset and overrides its values; TrainOptions::validate() checks
// the result once, before any data is read.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <ATen/Parallel.h>
#include <ATen/Version.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "curbside/baselines/holdout.hpp"
#include "curbside/baselines/reference_learners.hpp"
#include "curbside/data/feature_dataset.hpp"
#include "curbside/model/bundle.hpp"
#include "curbside/train/bundle_export.hpp"
#include "curbside/train/report.hpp"
#include "curbside/train/toy_dataset.hpp"
#include "curbside/train/trainer.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using namespace curbside;
using namespace curbside::train;

// What the command line asks for beyond the training options.
struct Args {
  std::string data, data_label, holdout_label, out, work, report, preset = "paper", ablate;
  int64_t toy = 0;
  int threads = 2, worker = -1;
  bool progress = true;
  TrainOptions opt;  // the preset with the command line's overrides; validated
};

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "curbside-train: %s (see --help)\n", msg.c_str());
  return 2;
}

bool parse_double(const std::string& s, double& v) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(s.c_str(), &end);
  if (errno != 0 || end == s.c_str() || *end != '\0' || !std::isfinite(x)) return false;
  v = x;
  return true;
}

bool parse_int(const std::string& s, int64_t& v) {
  char* end = nullptr;
  errno = 0;
  const long long x = std::strtoll(s.c_str(), &end, 10);
  if (errno != 0 || end == s.c_str() || *end != '\0') return false;
  v = x;
  return true;
}

// "S" -> {S, S, S, S}; "A,P,S,I" -> per stream; every value finite and >= 0.
std::optional<std::array<double, 4>> parse_noise(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    double x = 0;
    if (!parse_double(item, x) || x < 0) return std::nullopt;
    v.push_back(x);
  }
  if (v.size() == 1) return std::array<double, 4>{v[0], v[0], v[0], v[0]};
  if (v.size() == 4) return std::array<double, 4>{v[0], v[1], v[2], v[3]};
  return std::nullopt;
}

// Validators check the form of a value ("--epochs: expected an integer, got 'x'"); the ranges of
// the training options are TrainOptions::validate()'s, checked once the preset is applied.
CLI::Validator a_number() {
  return CLI::Validator(
      [](std::string& s) {
        double x = 0;
        return parse_double(s, x) ? std::string() : "expected a number, got '" + s + "'";
      },
      "");
}

CLI::Validator an_integer(int64_t lo = std::numeric_limits<int64_t>::min()) {
  const std::string want =
      lo == std::numeric_limits<int64_t>::min() ? "an integer" : "an integer >= " + std::to_string(lo);
  return CLI::Validator(
      [lo, want](std::string& s) {
        int64_t n = 0;
        return parse_int(s, n) && n >= lo ? std::string() : "expected " + want + ", got '" + s + "'";
      },
      "");
}

CLI::Validator a_noise_list() {
  return CLI::Validator(
      [](std::string& s) {
        return parse_noise(s) ? std::string() : "expected one number >= 0 or four separated by commas, got '" + s + "'";
      },
      "");
}

// Returns -1 when the run goes on, else the exit code.
int parse_args(int argc, char** argv, Args& a) {
  CLI::App app{
      "curbside-train: trains the intent model (MODEL.md §7) for several seeds, ships the seed with the best "
      "validation F1 as a bundle and writes the evaluation report.\n"
      "Presets: paper (MODEL.md §7 as written: d 128, 220 epochs, 5 seeds); shipped (the recipe of "
      "model/default: paper plus --samples-per-epoch 6144 --input-noise 2 --select-every 5 "
      "--select-within-se 1 --fit-bias --soft-targets); quick (d 32, 1 layer, 30 epochs, 2 seeds).\n"
      "The options below override the preset's values."};
  app.name("curbside-train");
  app.add_option("--data", a.data, "feature dataset written by `curbside-data extract`");
  app.add_option("--toy", a.toy, "built-in toy dataset with a known logistic signal, N training samples")
      ->check(an_integer(10));
  app.add_option("--out", a.out, "bundle directory to write (model.safetensors + model.json)");
  app.add_option("--preset", a.preset, "paper (default), shipped or quick");
  app.add_option("--ablate", a.ablate,
                 "zero this stream (att|pos|sit|int) and the interactions built from it in every split");
  app.add_option("--threads", a.threads, "seed worker processes run in parallel (default 2; 1 thread each)")
      ->check(an_integer(1));
  int n_seeds = 0, epochs = 0, select_every = 0;
  int64_t samples_per_epoch = 0;
  double dropout = 0, weight_decay = 0, mixup_alpha = 0, label_smoothing = 0, select_within_se = 0;
  std::string input_noise;
  CLI::Option* o_seeds =
      app.add_option("--seeds", n_seeds, "number of seeds 0..S-1 (the preset's: 5, quick 2)")->check(an_integer());
  CLI::Option* o_epochs =
      app.add_option("--epochs", epochs, "epoch count (warm-up scaled to 15/220)")->check(an_integer());
  CLI::Option* o_samples =
      app.add_option("--samples-per-epoch", samples_per_epoch,
                     "class-balanced draws per epoch (paper: the training split size; shipped: 6144)")
          ->check(an_integer());
  CLI::Option* o_dropout = app.add_option("--dropout", dropout, "dropout (0 <= P < 1; preset 0.1)")->check(a_number());
  CLI::Option* o_weight_decay =
      app.add_option("--weight-decay", weight_decay, "AdamW weight decay (W >= 0; preset 0.01)")->check(a_number());
  CLI::Option* o_mixup =
      app.add_option("--mixup-alpha", mixup_alpha, "MixUp's Beta(A, A) (A >= 0, 0 turns MixUp off; preset 0.2)")
          ->check(a_number());
  CLI::Option* o_smoothing =
      app.add_option("--label-smoothing", label_smoothing, "label smoothing (0 <= E < 0.5; preset 0.1)")
          ->check(a_number());
  CLI::Option* o_noise =
      app.add_option("--input-noise", input_noise,
                     "Gaussian noise of std S (IQR units) on scaled training inputs, one value for all streams "
                     "or four (a,p,s,i) separated by commas (paper 0, shipped 2)")
          ->type_name("S|A,P,S,I")
          ->check(a_noise_list());
  CLI::Option* o_select_every =
      app.add_option("--select-every", select_every,
                     "score validation AUC every E epochs and keep the best weights (0: the last; shipped 5)")
          ->check(an_integer());
  CLI::Option* o_within_se =
      app.add_option("--select-within-se", select_within_se,
                     "with --select-every: keep the earliest epoch that set a new best val AUC and trails "
                     "the best by at most K jackknife standard errors (videos as groups) of the paired "
                     "difference (0: the best epoch; shipped 1)")
          ->check(a_number());
  CLI::Option* o_fit_bias =
      app.add_flag("--fit-bias", "calibrate an intercept with tau, folded into the logit bias (shipped)");
  CLI::Option* o_soft = app.add_flag(
      "--soft-targets", "train on the soft label (mean annotator vote) instead of the 0/1 label (shipped)");
  app.add_option("--work", a.work,
                 "checkpoints and per-seed results (default BUNDLE.work); a rerun resumes killed seeds");
  app.add_option("--report", a.report, "report directory (default BUNDLE/report)");
  std::string holdout;
  CLI::Option* o_holdout =
      app.add_option("--holdout", holdout,
                     "a second feature dataset, extracted with --data's extractor state (curbside-data extract "
                     "--state): the report scores the model (every seed) and the reference learners on it; it "
                     "chooses nothing")
          ->type_name("DIR");
  app.add_option("--data-label", a.data_label,
                 "how provenance and the report name the data (default: the --data path)");
  app.add_option("--holdout-label", a.holdout_label, "how provenance names the --holdout data (default: its path)");
  CLI::Option* o_no_progress = app.add_flag("--no-progress", "no progress lines on stderr");
  CLI::Option* o_show_config =
      app.add_flag("--show-config", "print LibTorch's build configuration (BLAS in use) and exit");
  CLI::Option* o_worker = app.add_option("--worker", a.worker)->group("");  // internal: this process trains seed k
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    return usage_error(e.what());
  }
  if (*o_show_config) {
    std::fputs(at::show_config().c_str(), stdout);
    std::printf("intra-op threads: %d\n", at::get_num_threads());
    return 0;
  }
  if (*o_worker && a.worker < 0)
    return usage_error("--worker: expected a seed index >= 0, got " + std::to_string(a.worker));
  if (a.data.empty() == (a.toy == 0)) return usage_error("exactly one of --data DIR or --toy N is required");
  if (a.out.empty()) return usage_error("--out: missing (the bundle directory to write)");
  if (auto s = parse_stream_name(a.ablate); !s) return usage_error(s.status().message());
  auto preset = preset_options(a.preset);
  if (!preset) return usage_error(preset.status().message());
  TrainOptions& opt = a.opt = std::move(preset).value();
  if (*o_seeds) opt.n_seeds = n_seeds;
  if (*o_epochs) {
    opt.warmup_epochs = std::max(1, static_cast<int>(std::lround(epochs * 15.0 / 220.0)));
    opt.epochs = epochs;
  }
  if (*o_samples) opt.samples_per_epoch = samples_per_epoch;
  if (*o_dropout) opt.model.dropout = dropout;
  if (*o_weight_decay) opt.weight_decay = weight_decay;
  if (*o_mixup) opt.mixup_alpha = mixup_alpha;
  if (*o_smoothing) opt.label_smoothing = label_smoothing;
  if (*o_noise) opt.input_noise = *parse_noise(input_noise);
  if (*o_select_every) opt.select_every = select_every;
  if (*o_within_se) opt.select_within_se = select_within_se;
  if (*o_fit_bias) opt.fit_bias = true;
  if (*o_soft) opt.soft_targets = true;
  if (*o_holdout) opt.holdout = holdout;
  if (Status s = opt.validate(); !s.ok()) return usage_error(s.message());
  if (opt.holdout && a.toy > 0) return usage_error("--holdout: needs --data (the toy dataset has no extractor state)");
  a.progress = !*o_no_progress;
  if (a.work.empty()) a.work = a.out + ".work";
  if (a.report.empty()) a.report = (fs::path(a.out) / "report").string();
  return -1;
}

fs::path seed_dir(const Args& a, int k) { return fs::path(a.work) / ("seed_" + std::to_string(k)); }

// What a finished seed's result.json must have been trained with to be reused.
nlohmann::json run_identity(const TrainOptions& opt, const TrainingData& td) {
  nlohmann::json j = opt.to_json();
  // Not what one seed is trained with: a rerun with more seeds reuses the finished ones.
  for (const char* k : {"seed", "n_seeds", "checkpoint_dir", "label", "progress"}) j.erase(k);
  j["n_train"] = td.train.n;
  j["n_val"] = td.val.n;
  j["schema_hash"] = td.schema.hash();
  j["ablated_stream"] = td.ablated_stream;
  return j;
}

Status write_text_atomic(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) return internal_error(tmp.string() + ": write failed");
  }
  std::error_code ec;
  fs::rename(tmp, p, ec);
  if (ec) return internal_error(p.string() + ": rename failed: " + ec.message());
  return Status();
}

int run_worker(const Args& a, const TrainingData& td, TrainOptions opt) {
  const fs::path dir = seed_dir(a, a.worker);
  std::error_code ec;
  fs::create_directories(dir, ec);
  opt.seed = static_cast<uint64_t>(a.worker);
  opt.checkpoint_dir = (dir / "checkpoint").string();
  opt.label = "seed " + std::to_string(a.worker);
  opt.progress = a.progress;
  torch::manual_seed(opt.seed);
  IntentModule module(model_config(opt, td));
  auto r = train_seed(module, td, opt);
  if (!r) {
    std::fprintf(stderr, "curbside-train: seed %d: %s\n", a.worker, r.status().to_string().c_str());
    return 1;
  }
  torch::save(module, (dir / "module.pt.tmp").string());
  fs::rename(dir / "module.pt.tmp", dir / "module.pt", ec);
  if (ec) {
    std::fprintf(stderr, "curbside-train: %s: %s\n", (dir / "module.pt").c_str(), ec.message().c_str());
    return 1;
  }
  nlohmann::json j = r->to_json();
  j["identity"] = run_identity(opt, td);
  const Status st = write_text_atomic(dir / "result.json", j.dump());
  if (!st.ok()) {
    std::fprintf(stderr, "curbside-train: %s\n", st.to_string().c_str());
    return 1;
  }
  return 0;
}

// Spawns `self ARGS --worker k` for each pending seed, at most `threads` at a time.
int run_workers(const Args& a, int argc, char** argv, const std::vector<int>& pending) {
  std::map<pid_t, int> running;
  size_t next = 0;
  int failures = 0;
  while (next < pending.size() || !running.empty()) {
    while (next < pending.size() && static_cast<int>(running.size()) < a.threads) {
      const int k = pending[next++];
      std::vector<std::string> args(argv, argv + argc);
      args.push_back("--worker");
      args.push_back(std::to_string(k));
      std::vector<char*> cargs;
      for (auto& s : args) cargs.push_back(s.data());
      cargs.push_back(nullptr);
      // One thread per worker everywhere: LibTorch intra-op (set in the worker), OpenMP and
      // OpenBLAS's own pool (read from the environment when the library loads).
      std::vector<std::string> env;
      for (char** e = environ; *e != nullptr; ++e) {
        if (std::strncmp(*e, "OPENBLAS_NUM_THREADS=", 21) != 0 && std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0)
          env.emplace_back(*e);
      }
      env.emplace_back("OPENBLAS_NUM_THREADS=1");
      env.emplace_back("OMP_NUM_THREADS=1");
      std::vector<char*> cenv;
      for (auto& s : env) cenv.push_back(s.data());
      cenv.push_back(nullptr);
      pid_t pid = 0;
      if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, cargs.data(), cenv.data()) != 0) {
        std::fprintf(stderr, "curbside-train: cannot start the worker for seed %d: %s\n", k, std::strerror(errno));
        return 1;
      }
      running[pid] = k;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::fprintf(stderr, "curbside-train: seed %d failed (status %d); rerun to resume it\n", it->second, status);
      ++failures;
    }
    running.erase(it);
  }
  return failures == 0 ? 0 : 1;
}

// The held-out dataset (--holdout), raw for the reference learners and scaled for the model.
struct Holdout {
  data::FeatureSplit raw;
  TrainingData scaled;  // scaled.test is the holdout; train and val are the training dataset's
};

// Checked against the training features (baselines::load_holdout) and scaled with the training
// scalers: prepare_training_data on {train, val, holdout as test} fits the same scalers again.
Result<Holdout> load_scaled_holdout(const std::string& dir, const data::FeatureDataset& ds, int ablate) {
  auto raw = baselines::load_holdout(dir, ds);
  if (!raw) return Status(raw.status().code(), "--holdout: " + raw.status().message());
  data::FeatureDataset with{ds.schema, ds.extractor_state, {ds.split("train"), ds.split("val"), *raw}};
  with.splits[2].name = "test";
  auto td = prepare_training_data(with, ablate);
  if (!td) return Status(td.status().code(), "--holdout " + dir + ": " + td.status().message());
  td->test.name = "holdout";
  return Holdout{std::move(*raw), std::move(*td)};
}

// Each seed's predictions on the holdout, from its module.pt, with its own fits.
Status predict_holdout(const Args& a, const TrainingData& td, const ScaledSplit& holdout,
                       const std::vector<SeedResult>& results, std::vector<Predictions>& out) {
  for (size_t k = 0; k < results.size(); ++k) {
    const fs::path file = seed_dir(a, static_cast<int>(k)) / "module.pt";
    IntentModule module(model_config(a.opt, td));
    try {
      torch::load(module, file.string());
    } catch (const std::exception& e) {
      return not_found(file.string() + ": " + e.what());
    }
    module->eval();
    Predictions p = predict(module, holdout);
    apply_fits(p, results[k].tau, results[k].maha, results[k].abstain_threshold);
    p.mu.resize(0, 0);
    p.attn.clear();
    out.push_back(std::move(p));
  }
  return Status();
}

// The reference learners fitted on the training split, scored on val, test and the holdout.
Result<nlohmann::json> reference_learners(const data::FeatureDataset& ds, const data::FeatureSplit* holdout_raw) {
  const baselines::ReferenceParams params;
  auto refs = baselines::ReferenceLearners::fit(ds.split("train"), ds.schema, params);
  if (!refs) return refs.status();
  return baselines::evaluate_references(*refs, {&ds.split("val"), &ds.split("test"), holdout_raw}, params);
}

// The training features: --data's dataset, or --toy's built-in one.
Result<data::FeatureDataset> load_dataset(const Args& a) {
  if (a.toy > 0) {
    ToyDatasetOptions o;
    o.n_train = a.toy;
    o.n_val = std::max<int64_t>(40, a.toy / 4);
    o.n_test = std::max<int64_t>(40, a.toy / 4);
    return make_toy_dataset(o);
  }
  return data::load_feature_dataset(a.data);
}

// Every seed's result.json, refused when it was trained with other options or data.
Result<std::vector<SeedResult>> load_seed_results(const Args& a, const TrainingData& td) {
  std::vector<SeedResult> results;
  for (int k = 0; k < a.opt.n_seeds; ++k) {
    const fs::path p = seed_dir(a, k) / "result.json";
    std::ifstream in(p);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
      return invalid_argument(p.string() + ": " + e.what());
    }
    if (!j.contains("identity") || j["identity"] != run_identity(a.opt, td))
      return invalid_argument(p.string() + ": identity: this seed was trained with other options or data; delete " +
                              a.work + " or use another --work");
    auto r = SeedResult::from_json(j);
    if (!r) return Status(r.status().code(), p.string() + ": " + r.status().message());
    results.push_back(std::move(r.value()));
  }
  return results;
}

// The shipped seed: the highest validation F1, ties to the higher validation AUC (never test).
size_t best_seed(const std::vector<SeedResult>& results) {
  size_t best = 0;
  for (size_t k = 1; k < results.size(); ++k) {
    const auto& b = results[best];
    const auto& c = results[k];
    if (c.val_f1 > b.val_f1 || (c.val_f1 == b.val_f1 && c.val_auc > b.val_auc)) best = k;
  }
  return best;
}

// The shipped seed's module and fits as a bundle (provenance and metrics filled by the caller).
Result<Bundle> export_seed(const Args& a, const data::FeatureDataset& ds, const TrainingData& td, const SeedResult& br,
                           size_t best) {
  IntentModule module(model_config(a.opt, td));
  const fs::path file = seed_dir(a, static_cast<int>(best)) / "module.pt";
  try {
    torch::load(module, file.string());
  } catch (const std::exception& e) {
    return not_found(file.string() + ": " + e.what());
  }
  ExportStats st;
  st.scalers = td.scalers;
  st.maha = br.maha;
  st.calibration.tau = static_cast<float>(br.tau);
  st.calibration.threshold = static_cast<float>(br.threshold);
  st.calibration.abstain_threshold = static_cast<float>(br.abstain_threshold);
  st.calibration.target_coverage = static_cast<float>(a.opt.target_coverage);
  st.calibration.maha_lambda = br.maha.lambda;
  st.calibration.maha_class_lambda = br.maha.class_lambda;
  // The percentile tables and the ambiguity margin come from the engine on the raw validation
  // windows; an ablated model sees other inputs than the engine would give it, so it keeps the
  // scaler probe (recorded in the bundle as uncertainty.split).
  if (td.ablated_stream < 0) st.validation = &ds.split("val");
  return make_bundle(module, td.schema, st);
}

// model.json's provenance: the run's options, data, seeds and timing.
nlohmann::json provenance_json(const Args& a, const TrainingData& td, const std::vector<SeedResult>& results,
                               const SeedResult& br, double wall_s) {
  const TrainOptions& opt = a.opt;
  nlohmann::json seeds_info = nlohmann::json::array();
  for (const auto& r : results) {
    seeds_info.push_back({{"seed", r.seed},
                          {"val_f1", r.val_f1},
                          {"val_auc", r.val_auc},
                          {"tau", r.tau},
                          {"logit_bias", r.logit_bias},
                          {"best_epoch", r.best_epoch},
                          {"best_epoch_val_auc", r.best_epoch_val_auc},
                          {"selection", selection_json(r.selection)},
                          {"threshold", r.threshold},
                          {"train_seconds", r.train_seconds},
                          {"samples_per_s", r.samples_per_s},
                          {"samples_per_cpu_s", r.samples_per_cpu_s}});
  }
  nlohmann::json run = {
      {"tool", "curbside-train"},
      {"preset", opt.preset},
      {"data", a.toy > 0 ? "toy:" + std::to_string(a.toy) : (a.data_label.empty() ? a.data : a.data_label)},
      {"ablate", a.ablate.empty() ? "none" : a.ablate},
      {"options", opt.to_json()},
      {"seeds", seeds_info},
      {"best_seed", br.seed},
      {"wall_seconds_this_run", wall_s},
      {"workers", a.threads},
      {"n_train", td.train.n},
      {"n_val", td.val.n},
      {"n_test", td.test.n}};
  // Only when given: the default bundle's provenance is unchanged.
  if (opt.holdout) run["holdout"] = a.holdout_label.empty() ? *opt.holdout : a.holdout_label;
  run["options"].erase("checkpoint_dir");
  run["options"].erase("label");
  run["options"].erase("progress");
  return run;
}

// What the report sets beside the model: the reference learners, and every seed on the holdout.
Status comparisons_for_report(const Args& a, const data::FeatureDataset& ds, const TrainingData& td,
                              const std::optional<Holdout>& holdout, const std::vector<SeedResult>& results,
                              ReportComparisons& out) {
  if (a.toy == 0) {
    if (a.progress) std::fprintf(stderr, "curbside-train: fitting the reference learners (curbside::baselines)\n");
    auto refs = reference_learners(ds, holdout ? &holdout->raw : nullptr);
    if (!refs) return Status(refs.status().code(), "reference learners: " + refs.status().message());
    out.references = std::move(refs.value());
  }
  if (holdout) {
    out.holdout = &holdout->scaled.test;
    return predict_holdout(a, td, holdout->scaled.test, results, out.holdout_predictions);
  }
  return Status();
}

int fail(const Status& s) {
  std::fprintf(stderr, "curbside-train: %s\n", s.to_string().c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (const int rc = parse_args(argc, argv, a); rc >= 0) return rc;
  at::set_num_threads(1);
  const auto t0 = std::chrono::steady_clock::now();

  auto loaded = load_dataset(a);
  if (!loaded) return fail(loaded.status());
  const data::FeatureDataset ds = std::move(loaded.value());
  auto td = prepare_training_data(ds, parse_stream_name(a.ablate).value());
  if (!td) {
    std::fprintf(stderr, "curbside-train: %s: %s\n", a.data.c_str(), td.status().to_string().c_str());
    return 1;
  }
  const TrainOptions& opt = a.opt;
  if (a.worker >= 0) return run_worker(a, *td, opt);
  std::optional<Holdout> holdout;  // loaded before training, so that a bad one fails at once
  if (opt.holdout) {
    auto h = load_scaled_holdout(*opt.holdout, ds, parse_stream_name(a.ablate).value());
    if (!h) return fail(h.status());
    holdout = std::move(h.value());
  }

  std::error_code ec;
  fs::create_directories(a.work, ec);
  if (ec) {
    std::fprintf(stderr, "curbside-train: %s: cannot create: %s\n", a.work.c_str(), ec.message().c_str());
    return 1;
  }
  std::vector<int> pending;
  for (int k = 0; k < opt.n_seeds; ++k) {
    if (!fs::exists(seed_dir(a, k) / "result.json")) pending.push_back(k);
  }
  std::fprintf(
      stderr,
      "curbside-train: %zu train / %zu val / %zu test samples, %d seed(s) (%zu to train), preset %s, %d worker(s)\n",
      static_cast<size_t>(td->train.n), static_cast<size_t>(td->val.n), static_cast<size_t>(td->test.n), opt.n_seeds,
      pending.size(), opt.preset.c_str(), a.threads);
  if (!pending.empty() && run_workers(a, argc, argv, pending) != 0) return 1;

  auto seeds = load_seed_results(a, *td);
  if (!seeds) return fail(seeds.status());
  const std::vector<SeedResult>& results = *seeds;
  const size_t best = best_seed(results);
  const SeedResult& br = results[best];
  auto bundle = export_seed(a, ds, *td, br, best);
  if (!bundle) return fail(bundle.status());

  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const nlohmann::json run = provenance_json(a, *td, results, br, wall_s);
  bundle->provenance = run;
  bundle->extractor_state = ds.extractor_state.is_null() ? nlohmann::json::object() : ds.extractor_state;
  bundle->metrics = {{"validation", {{"f1", br.val_f1}, {"mcc", br.val_mcc}, {"auc", br.val_auc}}},
                     {"test_best_seed", summarise_seed(br, td->test)}};
  std::string sha;
  if (Status s = save_bundle(*bundle, a.out, &sha); !s.ok()) return fail(s);
  ReportComparisons comparisons;
  if (Status s = comparisons_for_report(a, ds, *td, holdout, results, comparisons); !s.ok()) return fail(s);
  if (td->test.n > 0) {
    if (Status s = write_report(results, best, *td, run, a.report, comparisons); !s.ok()) return fail(s);
  }
  std::fprintf(stderr, "curbside-train: wrote %s (best seed %llu, val F1 %.4f, sha256 %s) and %s in %.1f s\n",
               a.out.c_str(), static_cast<unsigned long long>(br.seed), br.val_f1, sha.c_str(), a.report.c_str(),
               wall_s);
  return 0;
}
