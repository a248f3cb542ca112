// curbside-demo-bundle: a bundle with RANDOM weights but the real feature schema
// (curbside-features-3) and a feature extractor fitted on a PSI tree's training split. It lets
// the clients, tests and the demo run end to end before a trained bundle exists; its predictions
// mean nothing, and model.json's provenance says so.
//   curbside-demo-bundle --data SYNTH_TREE --out DIR [--seed 1] [--d 32 --heads 2 --layers 1]
//   (--d 128 --heads 4 --layers 2: the MODEL.md default dims, for benchmarks)
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "curbside/data/feature_extractor.hpp"
#include "curbside/data/psi_reader.hpp"
#include "curbside/model/bundle.hpp"
#include "curbside/model/model.hpp"
#include "curbside/model/random_bundle.hpp"
#include "curbside/model/uncertainty_fit.hpp"
#include "curbside/model/workspace.hpp"

namespace {

// Linear-interpolated quantile (MODEL.md §1's convention) of v (sorted in place).
float quantile(std::vector<float>& v, double q) {
  if (v.empty()) return 0.0f;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double frac = pos - static_cast<double>(i);
  const double hi = i + 1 < v.size() ? v[i + 1] : v[i];
  return static_cast<float>(v[i] + frac * (hi - v[i]));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"curbside-demo-bundle: random-weights bundle with the real feature schema and a fitted extractor"};
  std::string data, out;
  uint32_t seed = 1;
  int d = 32, heads = 2, layers = 1;
  app.add_option("--data", data, "PSI-format tree whose training split fits the text embedding")->required();
  app.add_option("--out", out, "output bundle directory")->required();
  app.add_option("--seed", seed, "weight seed");
  app.add_option("--d", d, "hidden size (multiple of 4)")->check(CLI::Range(8, 256));
  app.add_option("--heads", heads, "attention heads (divide d)")->check(CLI::Range(1, 16));
  app.add_option("--layers", layers, "transformer layers")->check(CLI::Range(0, 8));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "curbside-demo-bundle: %s (see --help)\n", e.what());
    return 2;
  }
  auto ds = curbside::data::read_psi_tree(data);
  if (!ds) return std::fprintf(stderr, "curbside-demo-bundle: %s\n", ds.status().to_string().c_str()), 1;
  auto fx = curbside::data::FeatureExtractor::fit(*ds, curbside::data::Split::train, {});
  if (!fx) return std::fprintf(stderr, "curbside-demo-bundle: %s\n", fx.status().to_string().c_str()), 1;
  const curbside::FeatureSchema& schema = fx->schema();
  curbside::RandomBundleOptions o;
  o.d = d;
  o.heads = heads;
  o.layers = layers;
  o.ff = d == 128 ? 4 * d : 2 * d;  // --d 128 --heads 4 --layers 2 gives MODEL.md's default dims
  o.d_z = d == 128 ? 32 : 8;
  o.n_att = schema.dim(curbside::Stream::attention);
  o.n_pos = schema.dim(curbside::Stream::positional);
  o.n_sit = schema.dim(curbside::Stream::situational);
  o.n_int = static_cast<int>(schema.pairs().size());
  o.seed = seed;
  curbside::Bundle b = curbside::make_random_bundle(o);
  b.schema = schema;
  b.extractor_state = fx->state();
  // Post-hoc fits on the training windows so the demo exercises every policy path: the
  // RobustScaler statistics of the real features (MODEL.md §1), then the decision threshold at
  // the training split's positive rate and the abstain threshold at 90 % coverage (§6).
  std::vector<int> train;
  for (size_t i = 0; i < ds->windows.size(); ++i) {
    if (ds->windows[i].split == curbside::data::Split::train) train.push_back(static_cast<int>(i));
  }
  if (train.empty()) return std::fprintf(stderr, "curbside-demo-bundle: %s: no training windows\n", data.c_str()), 1;
  const int dims[3] = {o.n_att, o.n_pos, o.n_sit};
  std::vector<float> rows[3];
  for (int k = 0; k < 3; ++k) rows[k].resize(train.size() * static_cast<size_t>(dims[k]));
  std::vector<curbside::data::FeatureExtractor::VideoCache> caches;
  for (const auto& v : ds->videos) caches.push_back(fx->prepare(v));
  double positives = 0;
  for (size_t r = 0; r < train.size(); ++r) {
    const auto& w = ds->windows[static_cast<size_t>(train[r])];
    fx->extract(curbside::data::WindowView(*ds, w), caches[static_cast<size_t>(w.video)], &rows[0][r * dims[0]],
                &rows[1][r * dims[1]], &rows[2][r * dims[2]]);
    positives += w.label;
  }
  auto fit_scaler = [&](const char* name, int n, auto value) {
    auto& med = b.tensors.at(std::string("scaler.") + name + ".median").data;
    auto& iqr = b.tensors.at(std::string("scaler.") + name + ".iqr").data;
    std::vector<float> col(train.size());
    for (int i = 0; i < n; ++i) {
      for (size_t r = 0; r < train.size(); ++r) col[r] = value(r, i);
      med[static_cast<size_t>(i)] = quantile(col, 0.5);
      iqr[static_cast<size_t>(i)] = quantile(col, 0.75) - quantile(col, 0.25);
    }
  };
  const char* names[3] = {"att", "pos", "sit"};
  for (int k = 0; k < 3; ++k) {
    fit_scaler(names[k], dims[k], [&](size_t r, int i) { return rows[k][r * dims[k] + static_cast<size_t>(i)]; });
  }
  fit_scaler("int", o.n_int, [&](size_t r, int i) {
    const auto& pr = schema.pairs()[static_cast<size_t>(i)];
    const int u = static_cast<int>(pr.u_stream), v = static_cast<int>(pr.v_stream);
    return rows[u][r * dims[u] + static_cast<size_t>(pr.u_index)] *
           rows[v][r * dims[v] + static_cast<size_t>(pr.v_index)];
  });
  {
    auto m = curbside::Model::from_bundle(b);
    if (!m) return std::fprintf(stderr, "curbside-demo-bundle: %s\n", m.status().to_string().c_str()), 1;
    auto ws = curbside::Workspace::create(**m, 64);
    if (!ws) return std::fprintf(stderr, "curbside-demo-bundle: %s\n", ws.status().to_string().c_str()), 1;
    std::vector<float> p_cal, d2cc;
    std::vector<curbside::RawSample> batch;
    std::vector<curbside::PedestrianOutput> out(64);
    for (size_t r0 = 0; r0 < train.size(); r0 += 64) {
      batch.clear();
      for (size_t r = r0; r < std::min(train.size(), r0 + 64); ++r) {
        batch.push_back(
            {&rows[0][r * dims[0]], dims[0], &rows[1][r * dims[1]], dims[1], &rows[2][r * dims[2]], dims[2]});
      }
      if ((*m)->infer(batch.data(), static_cast<int>(batch.size()), *ws, out.data()) != curbside::ErrorCode::ok) {
        return std::fprintf(stderr, "curbside-demo-bundle: engine refused a batch\n"), 1;
      }
      for (size_t k = 0; k < batch.size(); ++k) {
        if (out[k].status != curbside::ErrorCode::ok) continue;
        p_cal.push_back(out[k].p_cal);
        d2cc.push_back(out[k].d2_cc);
      }
    }
    auto& cal = b.config.calibration;
    cal.threshold = quantile(p_cal, 1.0 - positives / static_cast<double>(train.size()));
    cal.abstain_threshold = quantile(d2cc, 0.9);
    cal.target_coverage = 0.9f;
    // The uncertainty reference (percentile tables, ambiguity margin) on the same windows.
    std::vector<curbside::RawSample> all;
    for (size_t r = 0; r < train.size(); ++r) {
      all.push_back({&rows[0][r * dims[0]], dims[0], &rows[1][r * dims[1]], dims[1], &rows[2][r * dims[2]], dims[2]});
    }
    curbside::UncertaintyFitOptions fo;
    fo.split = "train";
    auto fit = curbside::fit_uncertainty(b, all.data(), static_cast<int64_t>(all.size()), fo);
    if (!fit) return std::fprintf(stderr, "curbside-demo-bundle: %s\n", fit.status().to_string().c_str()), 1;
    b.config.uncertainty = fit->reference;
  }
  b.provenance = {{"kind", "RANDOM WEIGHTS (curbside-demo-bundle): predictions are meaningless"},
                  {"post_hoc",
                   "scaler, decision threshold (training positive rate), abstain threshold (90% coverage) and "
                   "uncertainty reference fitted on the training windows"},
                  {"extractor_fitted_on", data},
                  {"seed", seed}};
  std::string sha;
  if (auto s = curbside::save_bundle(b, out, &sha); !s.ok()) {
    std::fprintf(stderr, "curbside-demo-bundle: %s\n", s.to_string().c_str());
    return 1;
  }
  std::printf("wrote %s: RANDOM weights, schema %s hash %llu, extractor fitted on %zu videos, sha256 %s\n", out.c_str(),
              schema.version().c_str(), static_cast<unsigned long long>(schema.hash()), ds->videos.size(), sha.c_str());
  return 0;
}
