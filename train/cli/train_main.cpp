// curbside-train: trains the intent model (MODEL.md §7) for several seeds, each in its own worker
// process (deterministic: one intra-op thread and LibTorch's global RNG per process), picks the
// seed with the best validation F1, exports the bundle and writes the evaluation report.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <ATen/Parallel.h>
#include <ATen/Version.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "curbside/data/feature_dataset.hpp"
#include "curbside/model/bundle.hpp"
#include "curbside/train/bundle_export.hpp"
#include "curbside/train/input_augmentation.hpp"
#include "curbside/train/report.hpp"
#include "curbside/train/toy_dataset.hpp"
#include "curbside/train/trainer.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using namespace curbside;
using namespace curbside::train;

constexpr const char* kUsage =
    "usage: curbside-train (--data DIR | --toy N) --out BUNDLE [--seeds S] [--preset quick|paper]\n"
    "                      [--ablate att|pos|sit|int] [--threads N] [--epochs E]\n"
    "                      [--samples-per-epoch K] [--dropout P] [--weight-decay W]\n"
    "                      [--mixup-alpha A] [--label-smoothing E]\n"
    "                      [--input-noise S|A,P,S,I] [--text-noise S]\n"
    "                      [--feature-noise NAME=S[,NAME=S...]] [--select-every E]\n"
    "                      [--select-within-se K] [--fit-bias]\n"
    "                      [--soft-targets] [--soft-target-weight W] [--feature-dropout P]\n"
    "                      [--ema-decay B]\n"
    "                      [--work DIR] [--report DIR] [--no-progress]\n"
    "  --data DIR            feature dataset written by `curbside-data extract`\n"
    "  --toy N               built-in toy dataset with a known logistic signal, N training samples\n"
    "  --out BUNDLE          bundle directory to write (model.safetensors + model.json)\n"
    "  --seeds S             number of seeds 0..S-1 (default 5 for paper, 2 for quick)\n"
    "  --preset P            paper (MODEL.md defaults, 220 epochs) or quick (small, 30 epochs)\n"
    "  --ablate STREAM       zero that stream (and interactions built from it) in every split\n"
    "  --threads N           seed worker processes run in parallel (default 2; 1 thread each)\n"
    "  --epochs E            override the preset's epoch count (warm-up scaled to 15/220)\n"
    "  --samples-per-epoch K class-balanced draws per epoch (default: training split size)\n"
    "  --dropout P           override the preset's dropout (0 <= P < 1; default 0.1)\n"
    "  --weight-decay W      override the preset's AdamW weight decay (W >= 0; default 0.01)\n"
    "  --mixup-alpha A       override MixUp's Beta(A, A) (A >= 0, 0 turns MixUp off; default 0.2)\n"
    "  --label-smoothing E   override the label smoothing (0 <= E < 0.5; default 0.1)\n"
    "  --input-noise S       Gaussian noise of std S (IQR units) on scaled training inputs, one value\n"
    "                        for all streams or four (a,p,s,i) separated by commas (default 0)\n"
    "  --text-noise S        noise std for the text embedding columns (text_lsa_*) alone\n"
    "                        (default: the situational stream's --input-noise)\n"
    "  --feature-noise LIST  noise std for single features by schema name (NAME=S, comma-separated),\n"
    "                        overriding --input-noise and --text-noise for them (e.g. height_px=0)\n"
    "  --feature-dropout P   replace each scaled training input by its median with probability P (default 0)\n"
    "  --select-every E      score validation AUC every E epochs and keep the best weights (default 0: last)\n"
    "  --select-within-se K  with --select-every: keep the earliest epoch that set a new best val AUC\n"
    "                        and trails the best by at most K jackknife standard errors (videos as\n"
    "                        groups) of the paired difference (default 0: the best epoch)\n"
    "  --fit-bias            calibrate an intercept with tau (folded into the logit bias; default: tau only)\n"
    "  --soft-targets        train on the soft label (mean annotator vote) instead of the 0/1 label\n"
    "  --soft-target-weight W  with --soft-targets: train on W * soft label + (1 - W) * label\n"
    "                        (0 <= W <= 1; default 1: the soft label alone)\n"
    "  --ema-decay B         select and ship an exponential moving average of the weights, decay B\n"
    "                        per optimiser step (0 <= B < 1; default 0: the raw weights)\n"
    "  --work DIR            checkpoints and per-seed results (default BUNDLE.work); a rerun\n"
    "                        resumes killed seeds from their last checkpoint\n"
    "  --report DIR          report directory (default BUNDLE/report)\n"
    "  --data-label TEXT     how provenance and the report name the data (default: the --data path)\n"
    "  --show-config         print LibTorch's build configuration (BLAS in use) and exit\n";

struct Args {
  std::string data, data_label, out, work, report, preset = "paper", ablate;
  int64_t toy = 0;
  int seeds = -1, threads = 2, epochs = 0, worker = -1, select_every = -1;
  int64_t samples_per_epoch = 0;
  double dropout = -1, weight_decay = -1, mixup_alpha = -1, label_smoothing = -1;  // < 0: the preset's value
  double text_noise = -1;                  // < 0: the situational stream's --input-noise
  double feature_dropout = 0;
  double ema_decay = 0;
  double select_within_se = 0;
  double soft_target_weight = 1;
  std::string input_noise;  // empty: the preset's (none)
  std::map<std::string, double> feature_noise;
  bool progress = true, fit_bias = false, soft_targets = false;
};

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "curbside-train: %s (see --help)\n", msg.c_str());
  return 2;
}

bool parse_double(const char* s, double& v) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(s, &end);
  if (errno != 0 || end == s || *end != '\0' || !std::isfinite(x)) return false;
  v = x;
  return true;
}

// "S" -> {S, S, S, S}; "A,P,S,I" -> per stream; every value finite and >= 0.
std::optional<std::array<double, 4>> parse_noise(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    double x = 0;
    if (!parse_double(item.c_str(), x) || x < 0) return std::nullopt;
    v.push_back(x);
  }
  if (v.size() == 1) return std::array<double, 4>{v[0], v[0], v[0], v[0]};
  if (v.size() == 4) return std::array<double, 4>{v[0], v[1], v[2], v[3]};
  return std::nullopt;
}

// "height_px=0,bottom_y_px=0.5" -> {name: std}; each std finite and >= 0, each name once.
// The names are checked against the data's schema in main, once the data is loaded.
std::optional<std::map<std::string, double>> parse_feature_noise(const std::string& text, std::string& why) {
  std::map<std::string, double> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    const size_t eq = item.find('=');
    double x = 0;
    if (eq == std::string::npos || eq == 0) { why = "expected NAME=S, got '" + item + "'"; return std::nullopt; }
    const std::string name = item.substr(0, eq);
    if (!parse_double(item.c_str() + eq + 1, x) || x < 0) { why = name + ": expected a number >= 0, got '" + item.substr(eq + 1) + "'"; return std::nullopt; }
    if (!out.emplace(name, x).second) { why = name + ": given twice"; return std::nullopt; }
  }
  if (out.empty()) { why = "expected NAME=S[,NAME=S...]"; return std::nullopt; }
  return out;
}

bool parse_int(const char* s, int64_t& v) {
  char* end = nullptr;
  errno = 0;
  const long long x = std::strtoll(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0') return false;
  v = x;
  return true;
}

// Returns -1 on success, else the exit code.
int parse_args(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--help" || k == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (k == "--show-config") {
      std::fputs(at::show_config().c_str(), stdout);
      std::printf("intra-op threads: %d\n", at::get_num_threads());
      return 0;
    }
    if (k == "--no-progress") {
      a.progress = false;
      continue;
    }
    if (k == "--fit-bias") {
      a.fit_bias = true;
      continue;
    }
    if (k == "--soft-targets") {
      a.soft_targets = true;
      continue;
    }
    const bool known = k == "--data" || k == "--toy" || k == "--out" || k == "--seeds" || k == "--preset" ||
                       k == "--ablate" || k == "--threads" || k == "--epochs" || k == "--samples-per-epoch" ||
                       k == "--work" || k == "--report" || k == "--worker" || k == "--data-label" ||
                       k == "--dropout" || k == "--weight-decay" || k == "--input-noise" ||
                       k == "--mixup-alpha" || k == "--label-smoothing" ||
                       k == "--text-noise" || k == "--select-every" || k == "--feature-dropout" ||
                       k == "--ema-decay" || k == "--select-within-se" || k == "--feature-noise" ||
                       k == "--soft-target-weight";
    if (!known) return usage_error("unknown argument '" + k + "'");
    if (i + 1 >= argc) return usage_error(k + ": missing value");
    const char* v = argv[++i];
    int64_t n = 0;
    auto need_int = [&](int64_t lo) { return parse_int(v, n) && n >= lo; };
    // A number in [lo, hi) into out; the message names the flag and the range.
    auto need_number = [&](double lo, double hi, double& out) {
      double x = 0;
      if (!parse_double(v, x) || x < lo || x >= hi) return false;
      out = x;
      return true;
    };
    auto range_error = [&](const char* range) {
      return usage_error(k + ": expected a number " + range + ", got '" + std::string(v) + "'");
    };
    constexpr double kNoBound = std::numeric_limits<double>::infinity();
    if (k == "--data") a.data = v;
    else if (k == "--data-label") a.data_label = v;
    else if (k == "--out") a.out = v;
    else if (k == "--work") a.work = v;
    else if (k == "--report") a.report = v;
    else if (k == "--preset") a.preset = v;
    else if (k == "--ablate") a.ablate = v;
    else if (k == "--toy") { if (!need_int(10)) return usage_error("--toy: expected an integer >= 10, got '" + std::string(v) + "'"); a.toy = n; }
    else if (k == "--seeds") { if (!need_int(1)) return usage_error("--seeds: expected an integer >= 1, got '" + std::string(v) + "'"); a.seeds = static_cast<int>(n); }
    else if (k == "--threads") { if (!need_int(1)) return usage_error("--threads: expected an integer >= 1, got '" + std::string(v) + "'"); a.threads = static_cast<int>(n); }
    else if (k == "--epochs") { if (!need_int(1)) return usage_error("--epochs: expected an integer >= 1, got '" + std::string(v) + "'"); a.epochs = static_cast<int>(n); }
    else if (k == "--samples-per-epoch") { if (!need_int(1)) return usage_error("--samples-per-epoch: expected an integer >= 1, got '" + std::string(v) + "'"); a.samples_per_epoch = n; }
    else if (k == "--dropout") { if (!need_number(0, 1, a.dropout)) return range_error("in [0, 1)"); }
    else if (k == "--weight-decay") { if (!need_number(0, kNoBound, a.weight_decay)) return range_error(">= 0"); }
    else if (k == "--mixup-alpha") { if (!need_number(0, kNoBound, a.mixup_alpha)) return range_error(">= 0"); }
    else if (k == "--label-smoothing") { if (!need_number(0, 0.5, a.label_smoothing)) return range_error("in [0, 0.5)"); }
    else if (k == "--input-noise") { if (!parse_noise(v)) return usage_error("--input-noise: expected one number >= 0 or four separated by commas, got '" + std::string(v) + "'"); a.input_noise = v; }
    else if (k == "--feature-noise") {
      std::string why;
      auto parsed = parse_feature_noise(v, why);
      if (!parsed) return usage_error("--feature-noise: " + why);
      a.feature_noise = std::move(*parsed);
    }
    else if (k == "--text-noise") { if (!need_number(0, kNoBound, a.text_noise)) return range_error(">= 0"); }
    else if (k == "--feature-dropout") { if (!need_number(0, 1, a.feature_dropout)) return range_error("in [0, 1)"); }
    else if (k == "--soft-target-weight") { if (!need_number(0, kNoBound, a.soft_target_weight) || a.soft_target_weight > 1) return range_error("in [0, 1]"); }
    else if (k == "--ema-decay") { if (!need_number(0, 1, a.ema_decay)) return range_error("in [0, 1)"); }
    else if (k == "--select-every") { if (!need_int(0)) return usage_error("--select-every: expected an integer >= 0, got '" + std::string(v) + "'"); a.select_every = static_cast<int>(n); }
    else if (k == "--select-within-se") { if (!need_number(0, kNoBound, a.select_within_se)) return range_error(">= 0"); }
    else if (k == "--worker") { if (!need_int(0)) return usage_error("--worker: expected a seed index"); a.worker = static_cast<int>(n); }
  }
  if (a.data.empty() == (a.toy == 0)) return usage_error("exactly one of --data DIR or --toy N is required");
  if (a.out.empty()) return usage_error("--out: missing (the bundle directory to write)");
  if (a.preset != "paper" && a.preset != "quick") return usage_error("--preset: unknown preset '" + a.preset + "' (expected quick or paper)");
  if (auto s = parse_stream_name(a.ablate); !s) return usage_error(s.status().message());
  if (a.seeds < 0) a.seeds = a.preset == "quick" ? 2 : 5;
  if (a.work.empty()) a.work = a.out + ".work";
  if (a.report.empty()) a.report = (fs::path(a.out) / "report").string();
  return -1;
}

fs::path seed_dir(const Args& a, int k) { return fs::path(a.work) / ("seed_" + std::to_string(k)); }

// What a finished seed's result.json must have been trained with to be reused.
nlohmann::json run_identity(const TrainOptions& opt, const TrainingData& td) {
  nlohmann::json j = opt.to_json();
  for (const char* k : {"seed", "checkpoint_dir", "label", "progress"}) j.erase(k);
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
  if (ec) { std::fprintf(stderr, "curbside-train: %s: %s\n", (dir / "module.pt").c_str(), ec.message().c_str()); return 1; }
  nlohmann::json j = r->to_json();
  j["identity"] = run_identity(opt, td);
  const Status st = write_text_atomic(dir / "result.json", j.dump());
  if (!st.ok()) { std::fprintf(stderr, "curbside-train: %s\n", st.to_string().c_str()); return 1; }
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
        if (std::strncmp(*e, "OPENBLAS_NUM_THREADS=", 21) != 0 && std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0) env.emplace_back(*e);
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

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (const int rc = parse_args(argc, argv, a); rc >= 0) return rc;
  at::set_num_threads(1);
  const auto t0 = std::chrono::steady_clock::now();

  data::FeatureDataset ds;
  if (a.toy > 0) {
    ToyDatasetOptions o;
    o.n_train = a.toy;
    o.n_val = std::max<int64_t>(40, a.toy / 4);
    o.n_test = std::max<int64_t>(40, a.toy / 4);
    ds = make_toy_dataset(o);
  } else {
    auto r = data::load_feature_dataset(a.data);
    if (!r) { std::fprintf(stderr, "curbside-train: %s\n", r.status().to_string().c_str()); return 1; }
    ds = std::move(r.value());
  }
  auto td = prepare_training_data(ds, parse_stream_name(a.ablate).value());
  if (!td) { std::fprintf(stderr, "curbside-train: %s: %s\n", a.data.c_str(), td.status().to_string().c_str()); return 1; }
  TrainOptions opt = preset_options(a.preset).value();
  if (a.epochs > 0) {
    opt.warmup_epochs = std::max(1, static_cast<int>(std::lround(a.epochs * 15.0 / 220.0)));
    opt.epochs = a.epochs;
  }
  opt.samples_per_epoch = a.samples_per_epoch;
  if (a.dropout >= 0) opt.model.dropout = a.dropout;
  if (a.weight_decay >= 0) opt.weight_decay = a.weight_decay;
  if (a.mixup_alpha >= 0) opt.mixup_alpha = a.mixup_alpha;
  if (a.label_smoothing >= 0) opt.label_smoothing = a.label_smoothing;
  if (!a.input_noise.empty()) opt.input_noise = *parse_noise(a.input_noise);
  opt.text_noise = a.text_noise;
  opt.feature_noise = a.feature_noise;
  opt.feature_dropout = a.feature_dropout;
  opt.ema_decay = a.ema_decay;
  opt.fit_bias = a.fit_bias;
  opt.soft_targets = a.soft_targets;
  opt.soft_target_weight = a.soft_target_weight;
  if (a.soft_target_weight < 1 && !a.soft_targets) return usage_error("--soft-target-weight: needs --soft-targets");
  if (a.select_every >= 0) opt.select_every = a.select_every;
  opt.select_within_se = a.select_within_se;
  if (opt.select_within_se > 0 && opt.select_every <= 0) return usage_error("--select-within-se: needs --select-every E > 0");
  // Names need the schema, so they are checked here rather than in parse_args: once, before
  // any worker starts.
  if (auto aug = InputAugmentation::from(opt, td->schema); !aug) return usage_error(aug.status().message());
  if (a.worker >= 0) return run_worker(a, *td, opt);

  std::error_code ec;
  fs::create_directories(a.work, ec);
  if (ec) { std::fprintf(stderr, "curbside-train: %s: cannot create: %s\n", a.work.c_str(), ec.message().c_str()); return 1; }
  std::vector<int> pending;
  for (int k = 0; k < a.seeds; ++k) {
    if (!fs::exists(seed_dir(a, k) / "result.json")) pending.push_back(k);
  }
  std::fprintf(stderr, "curbside-train: %zu train / %zu val / %zu test samples, %d seed(s) (%zu to train), preset %s, %d worker(s)\n",
               static_cast<size_t>(td->train.n), static_cast<size_t>(td->val.n), static_cast<size_t>(td->test.n),
               a.seeds, pending.size(), a.preset.c_str(), a.threads);
  if (!pending.empty() && run_workers(a, argc, argv, pending) != 0) return 1;

  std::vector<SeedResult> results;
  for (int k = 0; k < a.seeds; ++k) {
    const fs::path p = seed_dir(a, k) / "result.json";
    std::ifstream in(p);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "curbside-train: %s: %s\n", p.c_str(), e.what());
      return 1;
    }
    if (!j.contains("identity") || j["identity"] != run_identity(opt, *td)) {
      std::fprintf(stderr, "curbside-train: %s: identity: this seed was trained with other options or data; "
                   "delete %s or use another --work\n", p.c_str(), a.work.c_str());
      return 1;
    }
    auto r = SeedResult::from_json(j);
    if (!r) { std::fprintf(stderr, "curbside-train: %s: %s\n", p.c_str(), r.status().to_string().c_str()); return 1; }
    results.push_back(std::move(r.value()));
  }
  size_t best = 0;
  for (size_t k = 1; k < results.size(); ++k) {
    const auto& b = results[best];
    const auto& c = results[k];
    if (c.val_f1 > b.val_f1 || (c.val_f1 == b.val_f1 && c.val_auc > b.val_auc)) best = k;
  }
  const SeedResult& br = results[best];
  IntentModule module(model_config(opt, *td));
  try {
    torch::load(module, (seed_dir(a, static_cast<int>(best)) / "module.pt").string());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "curbside-train: %s: %s\n", (seed_dir(a, static_cast<int>(best)) / "module.pt").c_str(), e.what());
    return 1;
  }
  ExportStats st;
  st.scalers = td->scalers;
  st.maha = br.maha;
  st.calibration.tau = static_cast<float>(br.tau);
  st.calibration.threshold = static_cast<float>(br.threshold);
  st.calibration.abstain_threshold = static_cast<float>(br.abstain_threshold);
  st.calibration.target_coverage = static_cast<float>(opt.target_coverage);
  st.calibration.maha_lambda = br.maha.lambda;
  st.calibration.maha_class_lambda = br.maha.class_lambda;
  auto bundle = make_bundle(module, td->schema, st);
  if (!bundle) { std::fprintf(stderr, "curbside-train: %s\n", bundle.status().to_string().c_str()); return 1; }

  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json seeds_info = nlohmann::json::array();
  for (const auto& r : results) {
    seeds_info.push_back({{"seed", r.seed}, {"val_f1", r.val_f1}, {"val_auc", r.val_auc}, {"tau", r.tau}, {"logit_bias", r.logit_bias},
                          {"best_epoch", r.best_epoch}, {"best_epoch_val_auc", r.best_epoch_val_auc}, {"selection", selection_json(r.selection)},
                          {"threshold", r.threshold}, {"train_seconds", r.train_seconds},
                          {"samples_per_s", r.samples_per_s}, {"samples_per_cpu_s", r.samples_per_cpu_s}});
  }
  nlohmann::json run = {{"tool", "curbside-train"}, {"preset", a.preset}, {"data", a.toy > 0 ? "toy:" + std::to_string(a.toy) : (a.data_label.empty() ? a.data : a.data_label)},
                        {"ablate", a.ablate.empty() ? "none" : a.ablate}, {"options", opt.to_json()},
                        {"seeds", seeds_info}, {"best_seed", br.seed}, {"wall_seconds_this_run", wall_s},
                        {"workers", a.threads}, {"n_train", td->train.n}, {"n_val", td->val.n}, {"n_test", td->test.n}};
  run["options"].erase("checkpoint_dir");
  run["options"].erase("label");
  run["options"].erase("progress");
  bundle->provenance = run;
  bundle->extractor_state = ds.extractor_state.is_null() ? nlohmann::json::object() : ds.extractor_state;
  nlohmann::json test_summary = summarise_seed(br, td->test);
  bundle->metrics = {{"validation", {{"f1", br.val_f1}, {"mcc", br.val_mcc}, {"auc", br.val_auc}}},
                     {"test_best_seed", test_summary}};
  std::string sha;
  if (Status s = save_bundle(*bundle, a.out, &sha); !s.ok()) {
    std::fprintf(stderr, "curbside-train: %s\n", s.to_string().c_str());
    return 1;
  }
  if (td->test.n > 0) {
    if (Status s = write_report(results, best, *td, run, a.report); !s.ok()) {
      std::fprintf(stderr, "curbside-train: %s\n", s.to_string().c_str());
      return 1;
    }
  }
  std::fprintf(stderr, "curbside-train: wrote %s (best seed %llu, val F1 %.4f, sha256 %s) and %s in %.1f s\n",
               a.out.c_str(), static_cast<unsigned long long>(br.seed), br.val_f1, sha.c_str(),
               a.report.c_str(), wall_s);
  return 0;
}
