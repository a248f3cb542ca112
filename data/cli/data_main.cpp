// curbside-data: PSI trees and feature datasets from the command line.
//   curbside-data scan ROOT [--split FILE] [--splits LIST] [--skip-bad] [--threads N] [--gt-out DIR]
//   curbside-data extract ROOT --out DIR [--split FILE] [--splits LIST] [--skip-bad] [--threads N] [--state DIR]
//                        [--perception-only] [--observed-rate-hz R [--full-rate-features]]
//   curbside-data inspect DIR
// Exit codes: 0 done, 1 unreadable/corrupt input (named on stderr), 2 bad command line.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "curbside/data/dataset_report.hpp"
#include "curbside/data/feature_dataset.hpp"
#include "curbside/data/feature_extraction.hpp"
#include "curbside/data/json_file.hpp"
#include "curbside/data/observed_rate.hpp"
#include "curbside/data/perception_only.hpp"
#include "curbside/data/prediction_json.hpp"
#include "curbside/data/progress_bar.hpp"
#include "curbside/data/psi_reader.hpp"
#include "curbside/data/synthetic_truth.hpp"

namespace {

using namespace curbside;
using namespace curbside::data;

int usage_error(const std::string& message) {
  std::cerr << "curbside-data: " << message << " (see --help)\n";
  return 2;
}

int fail(const Status& s) {
  std::cerr << "curbside-data: " << s.to_string() << "\n";
  return 1;
}

// An empty path counts as a missing one (it would name the current or the root directory).
std::string non_empty(const std::string& value) { return value.empty() ? "must not be empty" : ""; }

struct TreeArgs {
  std::string root, split_file, out;
  std::string state;                // extract --state: a feature dataset or bundle whose extractor state is reused
  bool perception_only = false;     // extract --perception-only: no descriptions, no driving decisions
  int observed_rate_hz = 0;         // extract --observed-rate-hz: windows as a vehicle at this rate sends them (0: off)
  bool full_rate_features = false;  // extract --full-rate-features: those windows with their 30 Hz features
  std::vector<Split> splits = {Split::train, Split::val, Split::test};
  bool skip_bad = false;
  bool from_key_frames = false;
  int threads = 2;
};

// --splits LIST: comma-separated split names; an unknown one is a usage error naming it.
std::vector<Split> parse_split_list(const std::string& list) {
  std::vector<Split> splits;
  for (size_t b = 0; b <= list.size();) {
    const size_t e = std::min(list.find(',', b), list.size());
    const std::string name = list.substr(b, e - b);
    if (name == "train")
      splits.push_back(Split::train);
    else if (name == "val")
      splits.push_back(Split::val);
    else if (name == "test")
      splits.push_back(Split::test);
    else
      throw CLI::ValidationError("--splits", "unknown split '" + name + "' (train, val, test)");
    b = e + 1;
  }
  return splits;
}

// ROOT and the options scan and extract share.
void add_tree_options(CLI::App& cmd, TreeArgs& a) {
  cmd.add_option("ROOT", a.root, "PSI 1.0/2.0 tree (real PSI or curbside-synth output)")->required()->check(non_empty);
  cmd.add_option("--split", a.split_file, "split file (default: the tree's splits/PSI2_split.json or PSI1_split.json)")
      ->type_name("FILE");
  cmd.add_option_function<std::string>(
         "--splits", [&a](const std::string& list) { a.splits = parse_split_list(list); },
         "read only these split lists, e.g. train,val (default train,val,test)")
      ->type_name("LIST");
  cmd.add_flag("--skip-bad", a.skip_bad, "skip damaged videos and list them (default: a damaged video is an error)");
  cmd.add_flag("--from-key-frames", a.from_key_frames,
               "extend cognitive_annotation_key_frame even where extended files exist (to compare them)");
  cmd.add_option("--threads", a.threads, "reader (and extraction) threads (default 2)")
      ->type_name("N")
      ->check(CLI::Range(1, 64));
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

int scan(const TreeArgs& a) {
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

// --state DIR: the extractor state of a feature dataset (DIR/manifest.json) or of a bundle
// (DIR/model.json), restored; errors name the file and field.
Result<FeatureExtractor> extractor_from(const std::string& dir) {
  const bool features = std::ifstream(dir + "/manifest.json").good();
  const std::string file = dir + (features ? "/manifest.json" : "/model.json");
  auto j = read_json_file(file);
  if (!j) return Status(j.status().code(), "--state: " + j.status().message());
  if (!j->contains("extractor_state")) return invalid_argument(file + ": extractor_state: missing");
  auto fx = FeatureExtractor::from_state((*j)["extractor_state"]);
  if (!fx) return Status(fx.status().code(), file + ": " + fx.status().message());
  return fx;
}

int extract(const TreeArgs& a) {
  if (a.state.empty() && std::find(a.splits.begin(), a.splits.end(), Split::train) == a.splits.end()) {
    return usage_error("extract needs the train split in --splits (the text embedding is fitted on it), or --state");
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<FeatureExtractor> fitted;
  if (!a.state.empty()) {
    auto fx = extractor_from(a.state);
    if (!fx) return fail(fx.status());
    fitted = std::move(fx.value());
  }
  auto ds = read_tree(a);
  if (!ds) return fail(ds.status());
  const double t_read_s = seconds_since(t0);
  std::cout << format_psi_report(*ds);
  if (a.perception_only) {
    // The text embedding is the one the annotated tree fits, so these features feed the same
    // bundles; only then are the annotators' inputs dropped.
    if (!fitted) {
      auto fx = FeatureExtractor::fit(*ds, Split::train, ExtractionOptions{}.extractor);
      if (!fx) return fail(fx.status());
      fitted = std::move(fx.value());
    }
    drop_annotator_inputs(*ds);
    std::cout << "perception only: descriptions and driving decisions dropped\n";
  }

  if (a.observed_rate_hz != 0 && !fitted) {
    // The streams need the extractor the dataset is made with: fit it here, as extract would.
    auto fx = FeatureExtractor::fit(*ds, Split::train, ExtractionOptions{}.extractor);
    if (!fx) return fail(fx.status());
    fitted = std::move(fx.value());
  }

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
  auto features = fitted ? extract_feature_dataset(*ds, opt, *fitted) : extract_feature_dataset(*ds, opt);
  if (bar) bar->finish();
  if (!features) return fail(features.status());
  if (a.observed_rate_hz != 0) {
    auto n = observe_at_rate(*ds, *fitted, a.observed_rate_hz, a.full_rate_features, *features);
    if (!n) return fail(n.status());
    std::cout << "observed at " << a.observed_rate_hz << " Hz: " << n->reproduced << " of " << n->windows
              << " windows produced by the stream (the others dropped), with "
              << (a.full_rate_features ? "their 30 Hz features" : "the resampled features") << "\n";
  }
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

int inspect(const std::string& dir) {
  auto ds = load_feature_dataset(dir);
  if (!ds) return fail(ds.status());
  std::cout << format_dataset_report(*ds);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"curbside-data: PSI trees and feature datasets from the command line.", "curbside-data"};
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // a repeated option: the last wins
  app.require_subcommand(0, 1);  // none is reported below as "missing command"

  const std::string exit_codes =
      "Exit codes: 0 done, 1 unreadable/corrupt input (named on stderr), 2 bad command line.";
  TreeArgs scan_args;
  CLI::App* scan_cmd =
      app.add_subcommand("scan", "Read a PSI tree and print videos, segments, samples and class balance per split.");
  scan_cmd->footer(
      "Key-frame cognitive annotations are extended as the official scripts do. --skip-bad lists the\n"
      "videos it skips; --splits train,val reads a tree whose test release has no cognitive annotations.\n" +
      exit_codes);
  add_tree_options(*scan_cmd, scan_args);
  scan_cmd->add_option("--gt-out", scan_args.out, "also write DIR/<split>_intent_gt.json in the official format")
      ->type_name("DIR");

  TreeArgs extract_args;
  CLI::App* extract_cmd =
      app.add_subcommand("extract", "Read a PSI tree as scan does and write the feature dataset of every window.");
  extract_cmd->footer(
      "The feature extractor (text embedding) is fitted on the train split, then the feature streams of\n"
      "every window of every split are written to DIR (docs/data.md). A synthetic tree's\n"
      "ROOT/synthetic_truth.json adds the Bayes posterior and shifted flag per sample. --state DIR\n"
      "reuses DIR's extractor state (DIR/manifest.json, or a bundle's DIR/model.json) instead.\n"
      "--perception-only writes what a vehicle without human annotators sends: every description and\n"
      "driving decision is dropped before extraction (the embedding is still fitted on annotated train).\n" +
      exit_codes);
  add_tree_options(*extract_cmd, extract_args);
  extract_cmd->add_option("--out", extract_args.out, "directory the feature dataset is written to")
      ->type_name("DIR")
      ->required()
      ->check(non_empty);
  extract_cmd
      ->add_option("--state", extract_args.state,
                   "reuse the extractor state of this feature dataset or bundle instead of fitting one on train "
                   "(a held-out tree featurised as the training tree was)")
      ->type_name("DIR")
      ->check(non_empty);
  extract_cmd
      ->add_option("--observed-rate-hz", extract_args.observed_rate_hz,
                   "write the windows as a vehicle observing at this rate gets them: every 30/R-th frame streamed "
                   "through the streaming extractor, the frames between resampled (10, 15 or 30)")
      ->type_name("R")
      ->check(CLI::IsMember({10, 15, 30}));
  extract_cmd
      ->add_flag("--full-rate-features", extract_args.full_rate_features,
                 "with --observed-rate-hz: the same windows, with their 30 Hz (offline) features")
      ->needs("--observed-rate-hz");
  extract_cmd->add_flag("--perception-only", extract_args.perception_only,
                        "drop every description and driving decision: the features of a vehicle without annotators");

  std::string inspect_dir;
  CLI::App* inspect_cmd =
      app.add_subcommand("inspect", "Print a feature dataset's counts, class balance and per-feature statistics.");
  inspect_cmd->footer(exit_codes);
  inspect_cmd->add_option("DIR", inspect_dir, "feature dataset directory (curbside-data extract)")->required();

  app.footer(exit_codes);
  // Extras are allowed at the top only, so that an unknown command is reported as one.
  for (CLI::App* cmd : {scan_cmd, extract_cmd, inspect_cmd}) cmd->allow_extras(false);
  app.allow_extras();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    return usage_error(e.what());
  }
  const std::vector<std::string> unknown = app.remaining();
  if (!unknown.empty()) {
    if (unknown[0] == "help") {  // `curbside-data help`, as --help
      std::cout << app.help();
      return 0;
    }
    if (unknown[0].rfind('-', 0) == 0) return usage_error("unknown option '" + unknown[0] + "'");
    return usage_error("unknown command '" + unknown[0] + "'");
  }
  if (*scan_cmd) return scan(scan_args);
  if (*extract_cmd) return extract(extract_args);
  if (*inspect_cmd) return inspect(inspect_dir);
  return usage_error("missing command (scan, extract or inspect)");
}
