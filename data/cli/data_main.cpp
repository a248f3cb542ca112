// curbside-data: PSI trees and feature datasets from the command line.
//   curbside-data scan ROOT [--split FILE] [--splits LIST] [--skip-bad] [--threads N] [--gt-out DIR]
//   curbside-data extract ROOT --out DIR [--split FILE] [--splits LIST] [--skip-bad] [--threads N]
//   curbside-data inspect DIR
// Exit codes: 0 done, 1 unreadable/corrupt input (named on stderr), 2 bad command line.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "curbside/data/dataset_report.hpp"
#include "curbside/data/feature_dataset.hpp"
#include "curbside/data/feature_extraction.hpp"
#include "curbside/data/prediction_json.hpp"
#include "curbside/data/progress_bar.hpp"
#include "curbside/data/psi_reader.hpp"
#include "curbside/data/synthetic_truth.hpp"

namespace {

using namespace curbside;
using namespace curbside::data;

constexpr const char* kUsage =
    "usage: curbside-data <command> ...\n"
    "  scan ROOT [--split FILE] [--splits LIST] [--skip-bad] [--from-key-frames] [--threads N]\n"
    "       [--gt-out DIR]\n"
    "      Read a PSI 1.0/2.0 tree (key-frame files are extended as the official scripts do) and\n"
    "      print videos, segments, samples and class balance per split. --skip-bad skips damaged\n"
    "      videos and lists them; --splits train,val reads only those split lists (e.g. when the test\n"
    "      release has no cognitive annotations); --gt-out writes DIR/<split>_intent_gt.json in the\n"
    "      official format. --from-key-frames re-runs the official extension from\n"
    "      cognitive_annotation_key_frame even where extended files exist (to check one against the\n"
    "      other). --threads defaults to 2.\n"
    "  extract ROOT --out DIR [--split FILE] [--splits LIST] [--skip-bad] [--from-key-frames]\n"
    "          [--threads N]\n"
    "      Read the tree as scan does, fit the feature extractor (text embedding) on the train\n"
    "      split, compute the feature streams of every window of every split and write the\n"
    "      feature dataset to DIR (docs/data.md). A synthetic tree's ROOT/synthetic_truth.json adds\n"
    "      the Bayes posterior and shifted flag per sample.\n"
    "  inspect DIR\n"
    "      Print a feature dataset's counts, class balance and per-feature statistics.\n";

int usage_error(const std::string& message) {
  std::cerr << "curbside-data: " << message << " (see --help)\n";
  return 2;
}

int fail(const Status& s) {
  std::cerr << "curbside-data: " << s.to_string() << "\n";
  return 1;
}

struct TreeArgs {
  std::string root, split_file, out;
  std::vector<Split> splits = {Split::train, Split::val, Split::test};
  bool skip_bad = false;
  bool from_key_frames = false;
  int threads = 2;
};

// Parses ROOT and the shared tree options; `extra` handles command-specific flags.
int parse_tree_args(int argc, char** argv, int first, TreeArgs& a, const char* out_flag) {
  for (int i = first; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* what) -> const char* {
      if (i + 1 >= argc) return nullptr;
      (void)what;
      return argv[++i];
    };
    if (arg == "--skip-bad") {
      a.skip_bad = true;
    } else if (arg == "--from-key-frames") {
      a.from_key_frames = true;
    } else if (arg == "--split") {
      const char* v = value("FILE");
      if (v == nullptr) return usage_error("--split needs a file");
      a.split_file = v;
    } else if (arg == "--splits") {
      const char* v = value("LIST");
      if (v == nullptr) return usage_error("--splits needs a list such as train,val");
      a.splits.clear();
      std::string list = v;
      for (size_t b = 0; b <= list.size();) {
        const size_t e = std::min(list.find(',', b), list.size());
        const std::string name = list.substr(b, e - b);
        if (name == "train") a.splits.push_back(Split::train);
        else if (name == "val") a.splits.push_back(Split::val);
        else if (name == "test") a.splits.push_back(Split::test);
        else return usage_error("--splits: unknown split '" + name + "' (train, val, test)");
        b = e + 1;
      }
    } else if (arg == "--threads") {
      const char* v = value("N");
      char* end = nullptr;
      const long n = v == nullptr ? 0 : std::strtol(v, &end, 10);
      if (v == nullptr || *end != '\0' || n < 1 || n > 64) return usage_error("--threads needs a number 1..64");
      a.threads = static_cast<int>(n);
    } else if (out_flag != nullptr && arg == out_flag) {
      const char* v = value("DIR");
      if (v == nullptr) return usage_error(std::string(out_flag) + " needs a directory");
      a.out = v;
    } else if (!arg.empty() && arg[0] == '-') {
      return usage_error("unknown option '" + arg + "'");
    } else if (a.root.empty()) {
      a.root = arg;
    } else {
      return usage_error("unexpected argument '" + arg + "'");
    }
  }
  if (a.root.empty()) return usage_error("missing ROOT");
  return 0;
}

Result<PsiDataset> read_tree(const TreeArgs& a) {
  ReaderOptions opt;
  opt.split_file = a.split_file;
  opt.skip_bad = a.skip_bad;
  opt.threads = a.threads;
  opt.splits = a.splits;
  opt.force_key_frame_extension = a.from_key_frames;
  std::unique_ptr<ProgressBar> bar;
  opt.progress = [&](size_t done, size_t total, const std::string& video) {
    if (!bar) bar = std::make_unique<ProgressBar>("reading", total);
    bar->update(done, video);
  };
  auto ds = read_psi_tree(a.root, opt);
  if (bar) bar->finish();
  return ds;
}

int scan(int argc, char** argv) {
  TreeArgs a;
  if (int rc = parse_tree_args(argc, argv, 2, a, "--gt-out")) return rc;
  auto ds = read_tree(a);
  if (!ds) return fail(ds.status());
  std::cout << format_psi_report(*ds);
  if (!a.out.empty()) {
    for (Split s : {Split::train, Split::val, Split::test}) {
      const IntentTable gt = ground_truth_table(*ds, s);
      if (gt.empty()) continue;
      const std::string path = a.out + "/" + to_string(s) + "_intent_gt.json";
      const Status st = write_intent_json(gt, path);
      if (!st.ok()) return fail(st);
      std::cout << "wrote " << path << "\n";
    }
  }
  return 0;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int extract(int argc, char** argv) {
  TreeArgs a;
  if (int rc = parse_tree_args(argc, argv, 2, a, "--out")) return rc;
  if (a.out.empty()) return usage_error("extract needs --out DIR");
  if (std::find(a.splits.begin(), a.splits.end(), Split::train) == a.splits.end()) {
    return usage_error("extract needs the train split in --splits (the text embedding is fitted on it)");
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto ds = read_tree(a);
  if (!ds) return fail(ds.status());
  const double t_read_s = seconds_since(t0);
  std::cout << format_psi_report(*ds);

  auto truth = read_synthetic_truth(a.root);  // nullopt for real PSI
  if (!truth) return fail(truth.status());
  ExtractionOptions opt;
  opt.threads = a.threads;
  opt.synthetic_truth = truth->has_value() ? &**truth : nullptr;
  std::unique_ptr<ProgressBar> bar;
  opt.progress = [&](size_t done, size_t total) {
    if (!bar) bar = std::make_unique<ProgressBar>("extracting", total);
    bar->update(done);
  };
  const auto t1 = std::chrono::steady_clock::now();
  auto features = extract_feature_dataset(*ds, opt);
  if (bar) bar->finish();
  if (!features) return fail(features.status());
  const double t_extract_s = seconds_since(t1);
  const auto t2 = std::chrono::steady_clock::now();
  const Status saved = save_feature_dataset(*features, a.out);
  if (!saved.ok()) return fail(saved);
  const double t_write_s = seconds_since(t2);

  for (const FeatureSplit& s : features->splits) {
    std::cout << "wrote " << s.name << ": " << s.n << " samples"
              << (s.bayes_posterior.empty() ? "" : " with Bayes posterior") << "\n";
  }
  char line[160];
  std::snprintf(line, sizeof line, "time: read %.2f s, extract %.2f s, write %.2f s, total %.2f s (%d threads)\n",
                t_read_s, t_extract_s, t_write_s, seconds_since(t0), a.threads);
  std::cout << line << "feature dataset: " << a.out << "\n";
  return 0;
}

int inspect(int argc, char** argv) {
  if (argc < 3) return usage_error("inspect needs a feature dataset directory");
  if (argc > 3) return usage_error("unexpected argument '" + std::string(argv[3]) + "'");
  auto ds = load_feature_dataset(argv[2]);
  if (!ds) return fail(ds.status());
  std::cout << format_dataset_report(*ds);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage_error("missing command");
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    std::cout << kUsage;
    return 0;
  }
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--help") {
      std::cout << kUsage;
      return 0;
    }
  }
  if (cmd == "scan") return scan(argc, argv);
  if (cmd == "extract") return extract(argc, argv);
  if (cmd == "inspect") return inspect(argc, argv);
  return usage_error("unknown command '" + cmd + "'");
}
