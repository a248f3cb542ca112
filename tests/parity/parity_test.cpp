// Parity: the LibTorch training module and the Eigen serving engine, loading the same exported
// bundle, give the same numbers (MODEL.md: logit within 1e-4 absolute in float32).
#include <cmath>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "curbside/model/bundle.hpp"
#include "curbside/model/model.hpp"
#include "curbside/model/workspace.hpp"
#include "curbside/train/bundle_export.hpp"
#include "curbside/train/intent_module.hpp"
#include "curbside/train/toy_dataset.hpp"
#include "curbside/train/trainer.hpp"
#include "curbside/train/training_data.hpp"

namespace curbside::train {
namespace {

namespace fs = std::filesystem;

// Randomises every parameter so that zero biases / unit LayerNorm gains of the default init
// cannot hide a transposed or swapped tensor.
void randomise(IntentModule& m, uint64_t seed) {
  torch::manual_seed(seed);
  torch::NoGradGuard ng;
  for (auto& kv : m->named_parameters()) {
    const std::string& n = kv.key();
    torch::Tensor p = kv.value();
    const bool ln = n.find(".ln") != std::string::npos;
    if (ln && n.size() > 6 && n.compare(n.size() - 6, 6, "weight") == 0) {
      p.uniform_(0.5, 1.5);
    } else if (n.size() > 4 && n.compare(n.size() - 4, 4, "bias") == 0) {
      p.uniform_(-0.3, 0.3);
    } else if (n == "stream_emb") {
      p.normal_(0.0, 0.5);
    } else {
      const double fan_in = static_cast<double>(p.size(p.dim() - 1));
      p.uniform_(-1.5 / std::sqrt(fan_in), 1.5 / std::sqrt(fan_in));
    }
  }
}

struct Case {
  IntentConfig config;
  TrainingData data;  // train: fits scalers and Mahalanobis statistics; test: inputs compared
  data::FeatureDataset raw;
};

Case make_case(int d, int heads, int layers, int d_z, int64_t n_test, double input_scale, uint64_t seed) {
  Case c;
  ToyDatasetOptions o;
  o.n_train = 300;
  o.n_val = 10;
  o.n_test = n_test;
  o.seed = seed;
  o.shifted_fraction = 0.25;  // part of the inputs far from the training distribution
  c.raw = make_toy_dataset(o);
  for (auto* v : {&c.raw.splits[2].attention, &c.raw.splits[2].positional, &c.raw.splits[2].situational}) {
    for (float& x : *v) x = static_cast<float>(x * input_scale);
  }
  c.data = prepare_training_data(c.raw, -1).value();
  c.config.d = d;
  c.config.heads = heads;
  c.config.layers = layers;
  c.config.ff = 4 * d;
  c.config.d_z = d_z;
  c.config.in_dim = c.data.train.dim;
  return c;
}

void expect_parity(Case& c, uint64_t seed, const fs::path* via_disk = nullptr) {
  IntentModule m(c.config);
  randomise(m, seed);
  m->eval();
  // Torch side: outputs and statistics.
  Predictions tr = predict(m, c.data.train);
  auto maha = eval::fit_mahalanobis(tr.mu, c.data.train.label);
  ASSERT_TRUE(maha.ok()) << maha.status().to_string();
  Predictions te = predict(m, c.data.test);
  const double tau = 1.7;
  apply_fits(te, tau, *maha, 10.0);

  ExportStats st;
  st.scalers = c.data.scalers;
  st.maha = *maha;
  st.calibration.tau = static_cast<float>(tau);
  st.calibration.threshold = 0.5f;
  st.calibration.abstain_threshold = 10.0f;
  st.calibration.maha_lambda = maha->lambda;
  st.calibration.maha_class_lambda = maha->class_lambda;
  auto bundle = make_bundle(m, c.data.schema, st);
  ASSERT_TRUE(bundle.ok()) << bundle.status().to_string();
  Result<std::shared_ptr<const Model>> model = Status(ErrorCode::internal, "unset");
  if (via_disk != nullptr) {
    ASSERT_TRUE(save_bundle(*bundle, via_disk->string()).ok());
    model = Model::load(via_disk->string());
  } else {
    model = Model::from_bundle(*bundle);
  }
  ASSERT_TRUE(model.ok()) << model.status().to_string();

  const auto& split = c.raw.splits[2];
  const int n = static_cast<int>(split.n);
  std::vector<RawSample> samples(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    samples[static_cast<size_t>(i)] = {split.attention.data() + i * 6,    6, split.positional.data() + i * 10, 10,
                                       split.situational.data() + i * 24, 24};
  }
  auto ws = Workspace::create(**model, n);
  ASSERT_TRUE(ws.ok());
  std::vector<PedestrianOutput> out(static_cast<size_t>(n));
  ASSERT_EQ((*model)->infer(samples.data(), n, *ws, out.data()), ErrorCode::ok);

  double max_dl = 0, max_dp = 0, max_da = 0, max_rd2 = 0;
  for (int i = 0; i < n; ++i) {
    const auto& o = out[static_cast<size_t>(i)];
    const size_t k = static_cast<size_t>(i);
    ASSERT_EQ(o.status, ErrorCode::ok) << describe(o.error);
    max_dl = std::max(max_dl, std::abs(o.logit - te.logit[k]));
    max_dp = std::max({max_dp, std::abs(o.p_raw - te.p_raw[k]), std::abs(o.p_cal - te.p_cal[k])});
    for (int r = 0; r < 4; ++r) {
      for (int q = 0; q < 4; ++q)
        max_da = std::max(max_da, std::abs(static_cast<double>(o.attention[r][q]) - te.attn[k * 16 + r * 4 + q]));
    }
    max_rd2 = std::max({max_rd2, std::abs(o.d2 - te.d2[k]) / std::max(1e-6, std::abs(te.d2[k])),
                        std::abs(o.d2_cc - te.d2_cc[k]) / std::max(1e-6, std::abs(te.d2_cc[k]))});
  }
  EXPECT_LE(max_dl, 1e-4);
  EXPECT_LE(max_dp, 1e-5);
  EXPECT_LE(max_da, 1e-5);
  EXPECT_LE(max_rd2, 1e-4);
  std::printf("n=%d d=%d: max |dlogit| %.3g |dp| %.3g |dA| %.3g rel dD2 %.3g\n", n, c.config.d, max_dl, max_dp, max_da,
              max_rd2);
}

TEST(Parity, DefaultDimsBatchesOneToTwoHundredFiftySix) {
  for (int64_t n : {1, 7, 64, 256}) {
    Case c = make_case(128, 4, 2, 32, n, 1.0, 10 + static_cast<uint64_t>(n));
    expect_parity(c, 100 + static_cast<uint64_t>(n));
  }
}

TEST(Parity, SmallDimsSeveralLayersAndHeads) {
  Case c = make_case(16, 2, 3, 4, 50, 1.0, 3);
  expect_parity(c, 4);
  Case c1 = make_case(32, 8, 1, 8, 50, 1.0, 5);
  expect_parity(c1, 6);
}

TEST(Parity, ExtremeInputsTimesOneHundred) {
  Case c = make_case(128, 4, 2, 32, 64, 100.0, 7);
  expect_parity(c, 8);
}

TEST(Parity, ThroughSavedAndReloadedBundle) {
  const fs::path dir = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" / "parity_bundle";
  fs::remove_all(dir);
  Case c = make_case(64, 4, 2, 16, 32, 1.0, 9);
  expect_parity(c, 10, &dir);
}

}  // namespace
}  // namespace curbside::train
