// curbside-synth-bench: reads a (synthetic) PSI tree, extracts the feature streams, times both,
// and fits the logistic sanity baseline with every stream and with each stream left out, next to
// the Bayes posterior's AUC from the sidecar, overall and per role (docs/data.md).
//   curbside-synth-bench ROOT [--threads N] [--l2 X]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <string>
#include <vector>

#include "data/feature_extraction.hpp"
#include "data/psi_reader.hpp"
#include "data/synth/logistic_baseline.hpp"
#include "data/synth/synth_tree.hpp"
#include "model/metrics/calibration.hpp"

using namespace curbside;
using namespace curbside::data;

namespace {

std::vector<int> labels_of(const FeatureSplit& s, bool skip_shifted, std::vector<size_t>* keep) {
  std::vector<int> y;
  for (size_t i = 0; i < s.label.size(); ++i) {
    if (skip_shifted && !s.shifted.empty() && s.shifted[i]) continue;
    y.push_back(s.label[i] > 0.5f ? 1 : 0);
    if (keep) keep->push_back(i);
  }
  return y;
}

// The rows `keep` of a split (streams, labels, keys), for fitting on one role.
FeatureSplit rows_of(const FeatureSplit& s, const FeatureSchema& schema, const std::vector<size_t>& keep) {
  FeatureSplit out;
  out.name = s.name;
  out.n = static_cast<int64_t>(keep.size());
  auto copy_rows = [&](const std::vector<float>& from, std::vector<float>& to, int dim) {
    for (size_t i : keep) to.insert(to.end(), from.begin() + static_cast<long>(i * dim), from.begin() + static_cast<long>((i + 1) * dim));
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
    data::synth::StreamSelection use;
  } configs[] = {{"all streams", {true, true, true, true}},
                 {"attention only", {true, false, false, false}},
                 {"positional only", {false, true, false, false}},
                 {"situational only", {false, false, true, false}},
                 {"attention + situational", {true, false, true, false}}};
  std::vector<std::vector<double>> pooled;  // per config, fitted on all of train, for every row of s
  for (const auto& c : configs) pooled.push_back(data::synth::fit_logistic(train, fd.schema, c.use, l2).predict(s, fd.schema));
  for (int role = 0; role < 2; ++role) {
    std::vector<size_t> train_rows, rows;
    for (size_t i = 0; i < train.label.size(); ++i) {
      if (train.bystander[i] == role) train_rows.push_back(i);
    }
    for (size_t i = 0; i < s.label.size(); ++i) {
      if (s.bystander[i] == role && !(!s.shifted.empty() && s.shifted[i])) rows.push_back(i);
    }
    const FeatureSplit part = rows_of(s, fd.schema, rows), role_train = rows_of(train, fd.schema, train_rows);
    std::vector<int> y;
    std::vector<double> b;
    for (size_t i : rows) {
      y.push_back(s.label[i] > 0.5f ? 1 : 0);
      if (!s.bayes_posterior.empty()) b.push_back(s.bayes_posterior[i]);
    }
    std::printf("  %s, n=%zu (train n=%zu): ", role ? "bystanders" : "ego-relevant", rows.size(), train_rows.size());
    double rate = 0, mean_b = 0;
    for (int v : y) rate += v;
    for (double v : b) mean_b += v;
    std::printf("crossing rate %.3f, ", y.empty() ? 0.0 : rate / static_cast<double>(y.size()));
    if (b.empty()) {
      std::printf("no Bayes posterior\n");
    } else {
      // The posterior's mean and class-1 ECE: how far this draw's windows stray from the law,
      // which no model's calibration can undo.
      std::printf("Bayes posterior AUC %.4f, mean %.3f, ECE %.4f\n", data::synth::roc_auc(b, y),
                  mean_b / static_cast<double>(b.size()), metrics::ece_class1(b, y));
    }
    for (size_t k = 0; k < std::size(configs); ++k) {
      std::vector<double> p;
      for (size_t i : rows) p.push_back(pooled[k][i]);
      const auto own = data::synth::fit_logistic(role_train, fd.schema, configs[k].use, l2).predict(part, fd.schema);
      std::printf("    logistic %-24s AUC %.4f (all train), %.4f (this role's train)\n", configs[k].name, data::synth::roc_auc(p, y),
                  data::synth::roc_auc(own, y));
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string root;
  int threads = 2;
  double l2 = 10.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf("usage: curbside-synth-bench ROOT [--threads N] [--l2 X]\n");
      return 0;
    } else if (a == "--threads" && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
      if (threads < 1 || threads > 64) {
        std::fprintf(stderr, "curbside-synth-bench: --threads: expected 1..64\n");
        return 2;
      }
    } else if (a == "--l2" && i + 1 < argc) {
      l2 = std::atof(argv[++i]);
    } else if (!a.empty() && a[0] != '-' && root.empty()) {
      root = a;
    } else {
      std::fprintf(stderr, "curbside-synth-bench: unknown argument '%s'\n", a.c_str());
      return 2;
    }
  }
  if (root.empty()) {
    std::fprintf(stderr, "curbside-synth-bench: missing ROOT\n");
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
          std::printf(" %s %.3f", sn, data::synth::roc_auc(x, labels_of(s, false, nullptr)));
        }
        std::printf("\n");
      }
    }
  }
  const struct {
    const char* name;
    data::synth::StreamSelection use;
  } configs[] = {{"all streams", {true, true, true, true}},   {"-attention", {false, true, true, true}},
                 {"-positional", {true, false, true, true}},  {"-situational", {true, true, false, true}},
                 {"-interaction", {true, true, true, false}}, {"attention only", {true, false, false, false}},
                 {"positional only", {false, true, false, false}}, {"situational only", {false, false, true, false}}};
  for (const char* split_name : {"val", "test"}) {
    const FeatureSplit& s = fd->split(split_name);
    if (s.n == 0) continue;
    std::vector<size_t> keep;
    const std::vector<int> y = labels_of(s, true, &keep);
    if (!s.bayes_posterior.empty()) {
      std::vector<double> b;
      for (size_t i : keep) b.push_back(s.bayes_posterior[i]);
      std::printf("%s (normal family, n=%zu): Bayes posterior AUC %.4f\n", split_name, keep.size(), data::synth::roc_auc(b, y));
    }
    for (const auto& c : configs) {
      const auto lr = data::synth::fit_logistic(train, fd->schema, c.use, l2);
      const auto p = lr.predict(s, fd->schema);
      std::vector<double> q;
      for (size_t i : keep) q.push_back(p[i]);
      std::printf("  logistic %-17s AUC %.4f\n", c.name, data::synth::roc_auc(q, y));
    }
    std::printf("%s by role (normal family):\n", split_name);
    print_roles(*fd, s, l2);
  }
  return 0;
}
