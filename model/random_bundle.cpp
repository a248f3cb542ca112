#include "curbside/model/random_bundle.hpp"

#include <cmath>
#include <random>

#include "curbside/base/sha256.hpp"
#include "curbside/model/tensor_names.hpp"

namespace curbside {
namespace {

class Rng {
 public:
  explicit Rng(uint32_t seed) : gen_(seed) {}
  float uniform() { return static_cast<float>(gen_() >> 8) * (1.0f / 16777216.0f); }  // [0, 1)
  float symmetric(float a) { return (2.0f * uniform() - 1.0f) * a; }

 private:
  std::mt19937 gen_;
};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Symmetric positive definite: M Mᵀ / n + 0.5 I.
void fill_spd(Rng& rng, Tensor& t) {
  const int n = static_cast<int>(t.shape[0]);
  std::vector<float> m(static_cast<size_t>(n) * n);
  for (auto& v : m) v = rng.symmetric(1.0f);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      double acc = (i == j) ? 0.5 : 0.0;
      for (int k = 0; k < n; ++k) acc += static_cast<double>(m[i * n + k]) * m[j * n + k] / n;
      t.data[i * n + j] = static_cast<float>(acc);
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < i; ++j) t.data[i * n + j] = t.data[j * n + i];  // exactly symmetric
  }
}

}  // namespace

FeatureSchema make_random_schema(int n_att, int n_pos, int n_sit, int n_int) {
  std::vector<FeatureSpec> f;
  const int n[] = {n_att, n_pos, n_sit};
  for (int s = 0; s < kNumRawStreams; ++s) {
    for (int i = 0; i < n[s]; ++i) {
      f.push_back({std::string(short_name(static_cast<Stream>(s))) + "_" + std::to_string(i), static_cast<Stream>(s),
                   "1", "random test feature"});
    }
  }
  std::vector<FeaturePair> pairs;
  const Stream us[] = {Stream::attention, Stream::attention, Stream::positional};
  const Stream vs[] = {Stream::positional, Stream::situational, Stream::situational};
  for (int k = 0; k < n_int; ++k) {
    const int c = k % 3;
    const int ui = (k / 3) % n[static_cast<int>(us[c])];
    const int vi = (k / 3 + k) % n[static_cast<int>(vs[c])];
    pairs.push_back({us[c], ui, vs[c], vi});
  }
  auto s = FeatureSchema::create("random-1", std::move(f), std::move(pairs));
  return s.ok() ? *s : FeatureSchema();
}

Bundle make_random_bundle(const RandomBundleOptions& o) {
  Bundle b;
  b.config.dims.d = o.d;
  b.config.dims.heads = o.heads;
  b.config.dims.layers = o.layers;
  b.config.dims.ff = o.ff;
  b.config.dims.d_z = o.d_z;
  b.config.dims.in = {o.n_att, o.n_pos, o.n_sit, o.n_int};
  b.schema = make_random_schema(o.n_att, o.n_pos, o.n_sit, o.n_int);
  auto& c = b.config.calibration;
  c.tau = 1.25f;
  c.threshold = 0.45f;
  c.abstain_threshold = 2.0f * static_cast<float>(o.d_z);
  c.target_coverage = 0.9f;
  c.maha_lambda = 1e-6;
  c.maha_class_lambda = 1e-6;
  // A synthetic uncertainty reference (no engine run, so the bytes do not depend on the ISA):
  // 101 knots spanning the scores a tiny random model gives, KL's curved, and an ambiguity
  // margin some random rows fall within (their p_cal lies near the 0.45 threshold).
  auto& u = b.config.uncertainty;
  u.split = "synthetic";
  u.n = 1000;
  u.ambiguity_margin = 0.02f;
  u.decided_coverage = 0.9f;
  for (int k = 0; k < kQuantileKnots; ++k) {
    const float q = static_cast<float>(k) / static_cast<float>(kQuantileKnots - 1);
    u.kl.knots.push_back(0.5f * q * q);
    u.d2.knots.push_back(0.6f * static_cast<float>(o.d_z) * q);
    u.d2_cc.knots.push_back(0.5f * static_cast<float>(o.d_z) * q);
  }
  b.provenance = {{"generator", "make_random_bundle"}, {"seed", o.seed}, {"weight_scale", o.weight_scale}};
  b.metrics = nlohmann::json::object();
  b.extractor_state = {{"note", "random test bundle: no extractor"}};

  Rng rng(o.seed);
  for (const auto& spec : expected_tensors(b.config.dims)) {
    Tensor t;
    t.shape = spec.shape;
    t.data.assign(static_cast<size_t>(spec.numel()), 0.0f);
    const std::string& n = spec.name;
    if (n == "maha.precision" || n == "maha.class_precision") {
      fill_spd(rng, t);
    } else if (ends_with(n, ".iqr")) {
      for (size_t i = 0; i < t.data.size(); ++i) t.data[i] = (i == 1) ? 0.0f : 0.25f + 2.0f * rng.uniform();
    } else if (ends_with(n, ".median") || n.rfind("maha.", 0) == 0 || n == "stream_emb") {
      for (auto& v : t.data) v = rng.symmetric(1.0f);
    } else if (n.find("ln") != std::string::npos && ends_with(n, ".weight")) {
      for (auto& v : t.data) v = 1.0f + rng.symmetric(0.2f);
    } else if (ends_with(n, "weight")) {  // Linear weights, incl. in_proj_weight
      const float a = o.weight_scale / std::sqrt(static_cast<float>(spec.shape[1]));
      for (auto& v : t.data) v = rng.symmetric(a);
    } else {  // biases
      for (auto& v : t.data) v = rng.symmetric(0.1f);
    }
    b.tensors.emplace(spec.name, std::move(t));
  }
  return b;
}

}  // namespace curbside
