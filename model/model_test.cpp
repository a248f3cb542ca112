#include "curbside/model/model.hpp"

#include <limits>

#include <gtest/gtest.h>

#include "curbside/model/engine_test_util.hpp"
#include "curbside/model/random_bundle.hpp"
#include "curbside/model/reference_forward.hpp"

namespace curbside {
namespace {

using testing::expect_matches_reference;
using testing::random_rows;

std::shared_ptr<const Model> make_model(const Bundle& b) {
  auto m = Model::from_bundle(b);
  EXPECT_TRUE(m.ok()) << m.status().to_string();
  return m.ok() ? *m : nullptr;
}

void check_batch(const Bundle& b, const Model& model, Workspace& ws, int n, unsigned seed, float scale,
                 testing::Tolerance tol = testing::Tolerance()) {
  const auto rows = random_rows(b.config.dims, n, seed, scale);
  const auto samples = rows.samples();
  std::vector<PedestrianOutput> out(n);
  ASSERT_EQ(model.infer(samples.data(), n, ws, out.data()), ErrorCode::ok);
  for (int i = 0; i < n; ++i) {
    auto ref = reference_forward(b, rows.att[i], rows.pos[i], rows.sit[i]);
    ASSERT_TRUE(ref.ok()) << ref.status().to_string();
    expect_matches_reference(out[i], *ref, b.config, "batch " + std::to_string(n) + " row " + std::to_string(i), tol);
  }
}

TEST(Engine, TinyModelMatchesReferenceForEveryBatchSize1To64) {
  const Bundle b = make_random_bundle(RandomBundleOptions{});
  auto model = make_model(b);
  auto ws = Workspace::create(*model, 64);
  ASSERT_TRUE(ws.ok());
  for (int n = 1; n <= 64; ++n) check_batch(b, *model, *ws, n, 100 + n, 2.0f);
}

TEST(Engine, MidSizeModelMatchesReferenceForEveryBatchSize1To64) {
  RandomBundleOptions o;
  o.d = 32;
  o.heads = 4;
  o.layers = 2;
  o.ff = 128;
  o.d_z = 8;
  o.n_att = 7;
  o.n_pos = 5;
  o.n_sit = 20;
  o.n_int = 6;
  o.seed = 7;
  const Bundle b = make_random_bundle(o);
  auto model = make_model(b);
  auto ws = Workspace::create(*model, 64);
  ASSERT_TRUE(ws.ok());
  for (int n = 1; n <= 64; ++n) check_batch(b, *model, *ws, n, 200 + n, 2.0f);
}

TEST(Engine, DefaultDimsMatchReference) {
  RandomBundleOptions o;
  o.d = 128;
  o.heads = 4;
  o.layers = 2;
  o.ff = 512;
  o.d_z = 32;
  o.n_att = 12;
  o.n_pos = 10;
  o.n_sit = 48;
  o.n_int = 12;
  o.seed = 3;
  const Bundle b = make_random_bundle(o);
  auto model = make_model(b);
  auto ws = Workspace::create(*model, 64);
  ASSERT_TRUE(ws.ok());
  for (int n : {1, 5, 33}) check_batch(b, *model, *ws, n, 300 + n, 2.0f);
}

TEST(Engine, ExtremeInputsAndLargeWeightsStillMatchReference) {
  RandomBundleOptions o;
  o.d = 32;
  o.heads = 2;
  o.layers = 2;
  o.ff = 64;
  o.d_z = 8;
  o.seed = 11;
  const Bundle b = make_random_bundle(o);
  auto model = make_model(b);
  auto ws = Workspace::create(*model, 16);
  ASSERT_TRUE(ws.ok());
  // Raw values of tens, products of thousands: logvar reaches ~35, and KL = ... - exp(logvar)
  // turns float's ~1e-6 relative error of logvar into ~1e-4 relative error of KL, so KL/D² get
  // a 1e-3 relative tolerance here (1e-4 everywhere else). Rows whose exact KL exceeds float's
  // range are answered internal / non_finite_output (expect_matches_reference checks that).
  testing::Tolerance loose;
  loose.d2_rel = 1e-3;
  check_batch(b, *model, *ws, 16, 400, 50.0f, loose);
  // Hand-picked extremes: the largest legal values (kMaxScaledInput IQRs above / below the
  // median, just inside), tiny, zero, negative zero.
  testing::RawRows r = random_rows(b.config.dims, 4, 401, 1.0f);
  auto at_bound = [&](Stream s, std::vector<float>& v, float sign) {
    for (size_t i = 0; i < v.size(); ++i) {
      const float m = model->scaler_median(s)[i], q = model->scaler_iqr(s)[i];
      v[i] = m + sign * kMaxScaledInput * q;
      while (std::fabs((v[i] - m) / q) > kMaxScaledInput) v[i] = std::nextafter(v[i], m);
    }
  };
  at_bound(Stream::attention, r.att[0], 1.0f);
  at_bound(Stream::positional, r.pos[1], -1.0f);
  for (auto& v : r.sit[2]) v = 1e-30f;
  for (auto& v : r.att[3]) v = -0.0f;
  const auto samples = r.samples();
  std::vector<PedestrianOutput> out(4);
  ASSERT_EQ(model->infer(samples.data(), 4, *ws, out.data()), ErrorCode::ok);
  for (int i = 0; i < 4; ++i) {
    auto ref = reference_forward(b, r.att[i], r.pos[i], r.sit[i]);
    ASSERT_TRUE(ref.ok());
    // Saturated inputs give logits of large magnitude: compare the logit relatively.
    testing::Tolerance tol = loose;
    tol.logit = 1e-4 * std::max(1.0, std::abs(ref->logit));
    expect_matches_reference(out[i], *ref, b.config, "extreme row " + std::to_string(i), tol);
  }
}

TEST(Engine, BadRowsAreRejectedIndividuallyAndTheRestAnswered) {
  Bundle b = make_random_bundle(RandomBundleOptions{});
  // Pair 0 is att_0 * pos_0. With IQRs of 1e28 the raw values 1e30 are 100 IQRs from the
  // median (in range: kMaxScaledInput) and their product overflows float.
  b.tensors.at("scaler.att.iqr").data[0] = 1e28f;
  b.tensors.at("scaler.pos.iqr").data[0] = 1e28f;
  auto model = make_model(b);
  auto ws = Workspace::create(*model, 8);
  ASSERT_TRUE(ws.ok());
  testing::RawRows r = random_rows(b.config.dims, 6, 500);
  r.sit[1][3] = std::numeric_limits<float>::quiet_NaN();
  r.pos[2].push_back(0.0f);  // 3 values, expected 2
  r.att[3][0] = 1e30f;
  r.pos[3][0] = 1e30f;
  r.att[4][2] = -std::numeric_limits<float>::infinity();
  r.sit[5][1] = 1e25f;  // finite, but ~1e25 IQRs from the median
  const auto samples = r.samples();
  std::vector<PedestrianOutput> out(6);
  ASSERT_EQ(model->infer(samples.data(), 6, *ws, out.data()), ErrorCode::ok);

  EXPECT_EQ(out[1].status, ErrorCode::invalid_argument);
  EXPECT_EQ(describe(out[1].error), "situational[3] is NaN");
  EXPECT_TRUE(std::isnan(out[1].logit));
  EXPECT_TRUE(out[1].abstain);
  EXPECT_FALSE(out[1].crossing);
  EXPECT_EQ(describe(out[2].error), "positional has 3 values, expected 2");
  EXPECT_EQ(out[3].error.stream, Stream::interaction);
  EXPECT_EQ(describe(out[3].error), "interaction[0] is infinite");
  EXPECT_EQ(describe(out[4].error), "attention[2] is infinite");
  EXPECT_EQ(out[5].status, ErrorCode::invalid_argument);
  EXPECT_EQ(out[5].error.problem, InputProblem::out_of_range);
  EXPECT_EQ(out[5].error.stream, Stream::situational);
  EXPECT_EQ(out[5].error.index, 1);
  EXPECT_TRUE(std::isnan(out[5].d2_cc));
  EXPECT_TRUE(out[5].abstain);
  auto ref = reference_forward(b, r.att[0], r.pos[0], r.sit[0]);
  ASSERT_TRUE(ref.ok());
  expect_matches_reference(out[0], *ref, b.config, "good row");
}

TEST(Engine, MuOnRequestMatchesReference) {
  const Bundle b = make_random_bundle(RandomBundleOptions{});
  auto model = make_model(b);
  auto ws = Workspace::create(*model, 40);
  ASSERT_TRUE(ws.ok());
  const auto r = random_rows(b.config.dims, 40, 600);
  const auto samples = r.samples();
  std::vector<PedestrianOutput> out(40);
  InferOptions opt;
  opt.want_mu = true;
  ASSERT_EQ(model->infer(samples.data(), 40, *ws, out.data(), opt), ErrorCode::ok);
  for (int i : {0, 31, 32, 39}) {  // both sides of the chunk boundary
    auto ref = reference_forward(b, r.att[i], r.pos[i], r.sit[i]);
    ASSERT_TRUE(ref.ok());
    for (int k = 0; k < b.config.dims.d_z; ++k) EXPECT_NEAR(ws->mu(i)[k], ref->mu[k], 1e-4) << i << "," << k;
  }
}

TEST(Engine, BatchLevelMisuseIsRejectedWithoutWriting) {
  const Bundle b = make_random_bundle(RandomBundleOptions{});
  auto model = make_model(b);
  auto ws = Workspace::create(*model, 4);
  ASSERT_TRUE(ws.ok());
  const auto r = random_rows(b.config.dims, 5, 700);
  const auto samples = r.samples();
  std::vector<PedestrianOutput> out(5);
  out[0].logit = 42.0f;
  EXPECT_EQ(model->infer(samples.data(), 5, *ws, out.data()), ErrorCode::invalid_argument);  // > max_batch
  EXPECT_EQ(out[0].logit, 42.0f);
  EXPECT_EQ(model->infer(samples.data(), -1, *ws, out.data()), ErrorCode::invalid_argument);
  EXPECT_EQ(model->infer(samples.data(), 0, *ws, out.data()), ErrorCode::ok);

  RandomBundleOptions other;
  other.d = 16;
  auto model2 = make_model(make_random_bundle(other));
  EXPECT_EQ(model2->infer(samples.data(), 1, *ws, out.data()), ErrorCode::invalid_argument);  // ws for d = 8
  auto bad = Workspace::create(*model, 0);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(), "workspace: max_batch 0 must be >= 1");
}

TEST(Engine, FromBundleRejectsAnInvalidBundle) {
  Bundle b = make_random_bundle(RandomBundleOptions{});
  b.tensors.erase("xattn.out_proj.bias");
  auto m = Model::from_bundle(b);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().message(), "bundle: tensor xattn.out_proj.bias is missing");
}

TEST(Engine, ZeroIqrIsTreatedAsOne) {
  // random bundles set scaler.<s>.iqr[1] = 0; the reference applies the rule independently, so
  // agreement on inputs that vary feature 1 checks it. Here: a direct check on a stream value.
  const Bundle b = make_random_bundle(RandomBundleOptions{});
  ASSERT_EQ(b.tensors.at("scaler.att.iqr").data[1], 0.0f);
  auto model = make_model(b);
  auto ws = Workspace::create(*model, 2);
  testing::RawRows r = random_rows(b.config.dims, 2, 800);
  r.att[1] = r.att[0];
  r.att[1][1] += 1.0f;  // changes the output only if feature 1 is not divided by 0
  const auto samples = r.samples();
  std::vector<PedestrianOutput> out(2);
  ASSERT_EQ(model->infer(samples.data(), 2, *ws, out.data()), ErrorCode::ok);
  EXPECT_TRUE(std::isfinite(out[1].logit));
  EXPECT_NE(out[0].logit, out[1].logit);
}

}  // namespace
}  // namespace curbside
