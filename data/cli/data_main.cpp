// curbside-data: PSI trees and feature datasets from the command line.
//   curbside-data scan ROOT [--split FILE] [--skip-bad] [--threads N] [--gt-out DIR]
//   curbside-data inspect DIR
// Exit codes: 0 done, 1 unreadable/corrupt input (named on stderr), 2 bad command line.
#include <cstdlib>
#include <memory>
#include <iostream>
#include <string>
#include <vector>

#include "data/dataset_report.hpp"
#include "data/feature_dataset.hpp"
#include "data/prediction_json.hpp"
#include "data/progress_bar.hpp"
#include "data/psi_reader.hpp"

namespace {

using namespace curbside;
using namespace curbside::data;

constexpr const char* kUsage =
    "usage: curbside-data <command> ...\n"
    "  scan ROOT [--split FILE] [--skip-bad] [--threads N] [--gt-out DIR]\n"
    "      Read a PSI 1.0/2.0 tree (key-frame files are extended as the official scripts do) and\n"
    "      print videos, segments, samples and class balance per split. --skip-bad skips damaged\n"
    "      videos and lists them; --gt-out writes DIR/<split>_intent_gt.json in the official format.\n"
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
  bool skip_bad = false;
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
    } else if (arg == "--split") {
      const char* v = value("FILE");
      if (v == nullptr) return usage_error("--split needs a file");
      a.split_file = v;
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
  if (cmd == "inspect") return inspect(argc, argv);
  return usage_error("unknown command '" + cmd + "'");
}
