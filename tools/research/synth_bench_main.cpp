// curbside-synth-bench: reads a (synthetic) PSI tree, extracts the feature streams, times both,
// and fits the logistic sanity baseline with every stream and with each stream left out, next to
// the Bayes posterior's AUC from the sidecar, overall and per role (docs/data.md).
//   curbside-synth-bench ROOT [--threads N] [--l2 X]
// Exit codes: 0 done, 1 unreadable tree, 2 bad command line.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "curbside/baselines/logistic_regression.hpp"
#include "curbside/data/feature_extraction.hpp"
#include "curbside/data/psi_reader.hpp"
#include "curbside/eval/calibration.hpp"
#include "curbside/eval/classification.hpp"
#include "curbside/synth/synth_tree.hpp"

using namespace curbside;
using namespace curbside::data;

namespace {

// An empty path counts as a missing one.
std::string non_empty(const std::string& value) { return value.empty() ? "must not be empty" : ""; }

// The rows of a split that keep(i) selects.
template <class Keep>
std::vector<size_t> rows_where(const FeatureSplit& s, Keep keep) {
  std::vector<size_t> rows;
  for (size_t i = 0; i < s.label.size(); ++i) {
    if (keep(i)) rows.push_back(i);
  }
  return rows;
}

bool normal_family(const FeatureSplit& s, size_t i) { return s.shifted.empty() || !s.shifted[i]; }

std::vector<int> labels_at(const FeatureSplit& s, const std::vector<size_t>& rows) {
  std::vector<int> y;
  for (size_t i : rows) y.push_back(s.label[i] > 0.5f ? 1 : 0);
  return y;
}

template <class T>
std::vector<double> values_at(const std::vector<T>& v, const std::vector<size_t>& rows) {
  std::vector<double> out;
  for (size_t i : rows) out.push_back(v[i]);
  return out;
}

// The rows `keep` of a split (streams, labels, keys), for fitting on one role's windows.
FeatureSplit rows_of(const FeatureSplit& s, const FeatureSchema& schema, const std::vector<size_t>& keep) {
  FeatureSplit out;
  out.name = s.name;
  out.n = static_cast<int64_t>(keep.size());
  auto copy_rows = [&](const std::vector<float>& from, std::vector<float>& to, int dim) {
    for (size_t i : keep)
      to.insert(to.end(), from.begin() + static_cast<long>(i * dim), from.begin() + static_cast<long>((i + 1) * dim));
  };
  copy_rows(s.attention, out.attention, schema.dim(Stream::attention));
  copy_rows(s.positional, out.positional, schema.dim(Stream::positional));
  copy_rows(s.situational, out.situational, schema.dim(Stream::situational));
  for (size_t i : keep) {
    out.label.push_back(s.label[i]);
    out.soft_label.push_back(s.soft_label[i]);
    out.disagreement.push_back(s.disagreement[i]);
    out.keys.push_back(s.keys[i]);
  }
  return out;
}

// Per role, on the normal family: the Bayes posterior, then the regression on some streams,
// fitted on all of train and on that role's train windows only. A regression that gains from
// being fitted per role shows information the pooled fit cannot use; one that stays far below
// Bayes on every stream set points at what the features lose.
void print_roles(const FeatureDataset& fd, const FeatureSplit& s, double l2) {
  const FeatureSplit& train = fd.split("train");
  if (s.bystander.empty() || train.bystander.empty()) {
    std::printf("  (no roles in the sidecar: regenerate the tree to get them)\n");
    return;
  }
  const struct {
    const char* name;
    baselines::StreamSelection use;
  } configs[] = {{"all streams", {true, true, true, true}},
                 {"attention only", {true, false, false, false}},
                 {"positional only", {false, true, false, false}},
                 {"situational only", {false, false, true, false}},
                 {"attention + situational", {true, false, true, false}}};
  std::vector<std::vector<double>> pooled;  // per config, fitted on all of train, for every row of s
  for (const auto& c : configs)
    pooled.push_back(baselines::fit_logistic(train, fd.schema, c.use, l2).predict(s, fd.schema));
  for (int role = 0; role < 2; ++role) {
    const auto train_rows = rows_where(train, [&](size_t i) { return train.bystander[i] == role; });
    const auto rows = rows_where(s, [&](size_t i) { return s.bystander[i] == role && normal_family(s, i); });
    const FeatureSplit role_train = rows_of(train, fd.schema, train_rows);
    const std::vector<int> y = labels_at(s, rows);
    double rate = 0;
    for (int v : y) rate += v;
    std::printf("  %s, n=%zu (train n=%zu): crossing rate %.3f, ", role ? "bystanders" : "ego-relevant", rows.size(),
                train_rows.size(), y.empty() ? 0.0 : rate / static_cast<double>(y.size()));
    if (s.bayes_posterior.empty()) {
      std::printf("no Bayes posterior\n");
    } else {
      // The posterior's mean and class-1 ECE: how far this draw's windows stray from the law,
      // which no model's calibration can undo.
      const std::vector<double> b = values_at(s.bayes_posterior, rows);
      double mean_b = 0;
      for (double v : b) mean_b += v;
      std::printf("Bayes posterior AUC %.4f, mean %.3f, ECE %.4f\n", eval::auc_roc(b, y),
                  b.empty() ? 0.0 : mean_b / static_cast<double>(b.size()), eval::ece_class1(b, y));
    }
    for (size_t k = 0; k < std::size(configs); ++k) {
      const auto own = baselines::fit_logistic(role_train, fd.schema, configs[k].use, l2).predict(s, fd.schema);
      std::printf("    logistic %-24s AUC %.4f (all train), %.4f (this role's train)\n", configs[k].name,
                  eval::auc_roc(values_at(pooled[k], rows), y), eval::auc_roc(values_at(own, rows), y));
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "curbside-synth-bench: reads a (synthetic) PSI tree, extracts the feature streams, times both,\n"
      "and fits the logistic sanity baseline with every stream and with each stream left out, next\n"
      "to the Bayes posterior's AUC from the sidecar, overall and per role.\n"
      "CURBSIDE_BENCH_FEATURE_AUC=1 also prints each raw feature's AUC on train and val.",
      "curbside-synth-bench"};
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // a repeated option: the last wins
  app.footer("Exit codes: 0 done, 1 unreadable tree, 2 bad command line.");
  std::string root;
  int threads = 2;
  double l2 = 10.0;
  app.add_option("ROOT", root, "PSI-format tree (curbside-synth output)")->required()->check(non_empty);
  app.add_option("--threads", threads, "reader and extraction threads (default 2)")
      ->type_name("N")
      ->check(CLI::Range(1, 64));
  app.add_option("--l2", l2, "L2 penalty of the logistic regressions (default 10)")->type_name("X");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "curbside-synth-bench: %s (see --help)\n", e.what());
    return 2;
  }
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  ReaderOptions ropt;
  ropt.threads = threads;
  auto ds = read_psi_tree(root, ropt);
  if (!ds) {
    std::fprintf(stderr, "curbside-synth-bench: %s\n", ds.status().to_string().c_str());
    return 1;
  }
  const auto t1 = clock::now();
  auto truth = read_synthetic_truth(root);
  if (!truth) {
    std::fprintf(stderr, "curbside-synth-bench: %s\n", truth.status().to_string().c_str());
    return 1;
  }
  ExtractionOptions opt;
  opt.threads = threads;
  opt.synthetic_truth = truth->has_value() ? &**truth : nullptr;
  auto fd = extract_feature_dataset(*ds, opt);
  if (!fd) {
    std::fprintf(stderr, "curbside-synth-bench: %s\n", fd.status().to_string().c_str());
    return 1;
  }
  const auto t2 = clock::now();
  std::printf("read %.2f s, extract %.2f s (threads %d), windows %zu\n", std::chrono::duration<double>(t1 - t0).count(),
              std::chrono::duration<double>(t2 - t1).count(), threads, ds->windows.size());
  const FeatureSplit& train = fd->split("train");
  if (std::getenv("CURBSIDE_BENCH_FEATURE_AUC")) {
    // Diagnostic: AUC of each raw feature on train and val.
    for (Stream st : {Stream::attention, Stream::positional, Stream::situational}) {
      const int d = fd->schema.dim(st);
      for (int j = 0; j < d; ++j) {
        std::printf("%-28s", fd->schema.feature(st, j).name.c_str());
        for (const char* sn : {"train", "val"}) {
          const FeatureSplit& s = fd->split(sn);
          std::vector<double> x;
          for (int64_t i = 0; i < s.n; ++i) x.push_back(s.stream(st)[static_cast<size_t>(i * d + j)]);
          std::printf(" %s %.3f", sn, eval::auc_roc(x, labels_at(s, rows_where(s, [](size_t) { return true; }))));
        }
        std::printf("\n");
      }
    }
  }
  const struct {
    const char* name;
    baselines::StreamSelection use;
  } configs[] = {{"all streams", {true, true, true, true}},        {"-attention", {false, true, true, true}},
                 {"-positional", {true, false, true, true}},       {"-situational", {true, true, false, true}},
                 {"-interaction", {true, true, true, false}},      {"attention only", {true, false, false, false}},
                 {"positional only", {false, true, false, false}}, {"situational only", {false, false, true, false}}};
  for (const char* split_name : {"val", "test"}) {
    const FeatureSplit& s = fd->split(split_name);
    if (s.n == 0) continue;
    const auto keep = rows_where(s, [&](size_t i) { return normal_family(s, i); });
    const std::vector<int> y = labels_at(s, keep);
    if (!s.bayes_posterior.empty()) {
      std::printf("%s (normal family, n=%zu): Bayes posterior AUC %.4f\n", split_name, keep.size(),
                  eval::auc_roc(values_at(s.bayes_posterior, keep), y));
    }
    for (const auto& c : configs) {
      const auto p = baselines::fit_logistic(train, fd->schema, c.use, l2).predict(s, fd->schema);
      std::printf("  logistic %-17s AUC %.4f\n", c.name, eval::auc_roc(values_at(p, keep), y));
    }
    std::printf("%s by role (normal family):\n", split_name);
    print_roles(*fd, s, l2);
  }
  return 0;
}
