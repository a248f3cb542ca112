// The engine's input range (kMaxScaledInput) and its non-finite-output guard: a raw value more
// than K IQRs from its median is refused as out_of_range naming stream and index; a row whose
// outputs come out non-finite is answered internal / non_finite_output, never ok.
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "curbside/model/engine_test_util.hpp"
#include "curbside/model/model.hpp"
#include "curbside/model/random_bundle.hpp"
#include "curbside/model/reference_forward.hpp"
#include "curbside/model/sample_csv.hpp"

namespace curbside {
namespace {

const std::string kDefaultBundle = std::string(CURBSIDE_SOURCE_DIR) + "/model/default";
constexpr float K = kMaxScaledInput;

// Raw rows of a model, every value at its scaler's median; set(r, s, i, t) moves feature i of
// stream s of row r to median + t * iqr.
struct Rows {
  const Model& model;
  testing::RawRows raw;
  Rows(const Model& m, int n) : model(m) {
    for (int r = 0; r < n; ++r) {
      raw.att.emplace_back(m.scaler_median(Stream::attention), m.scaler_median(Stream::attention) + m.dims().in[0]);
      raw.pos.emplace_back(m.scaler_median(Stream::positional), m.scaler_median(Stream::positional) + m.dims().in[1]);
      raw.sit.emplace_back(m.scaler_median(Stream::situational), m.scaler_median(Stream::situational) + m.dims().in[2]);
    }
  }
  std::vector<float>& stream(int r, int s) { return s == 0 ? raw.att[r] : s == 1 ? raw.pos[r] : raw.sit[r]; }
  // |t| <= K stays in range: median + t * iqr is moved toward the median by the float ulps that
  // rounding may have put beyond K (the engine's test is |(x - median) / iqr| <= K, in float).
  void set(int r, int s, int i, float t) {
    const float m = model.scaler_median(static_cast<Stream>(s))[i];
    const float q = model.scaler_iqr(static_cast<Stream>(s))[i];
    float x = m + t * q;
    while (std::fabs(t) <= K && std::fabs((x - m) / q) > K) x = std::nextafter(x, m);
    stream(r, s)[i] = x;
  }
  std::vector<PedestrianOutput> infer() {
    const auto samples = raw.samples();
    const int n = static_cast<int>(samples.size());
    auto ws = Workspace::create(model, n);
    EXPECT_TRUE(ws.ok());
    std::vector<PedestrianOutput> out(samples.size());
    EXPECT_EQ(model.infer(samples.data(), n, *ws, out.data()), ErrorCode::ok);
    return out;
  }
};

::testing::AssertionResult all_outputs_finite(const PedestrianOutput& o) {
  const float v[8] = {o.logit, o.p_raw, o.p_cal, o.confidence, o.kl, o.kl_score, o.d2, o.d2_cc};
  for (int k = 0; k < 8; ++k) {
    if (!std::isfinite(v[k])) return ::testing::AssertionFailure() << kOutputNames[k] << " = " << v[k];
  }
  for (const auto& row : o.attention) {
    for (float a : row) {
      if (!std::isfinite(a)) return ::testing::AssertionFailure() << "attention = " << a;
    }
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult is_rejected_row(const PedestrianOutput& o) {
  if (!o.abstain || o.crossing) {
    return ::testing::AssertionFailure() << "abstain " << o.abstain << " crossing " << o.crossing;
  }
  const float v[8] = {o.logit, o.p_raw, o.p_cal, o.confidence, o.kl, o.kl_score, o.d2, o.d2_cc};
  for (int k = 0; k < 8; ++k) {
    if (!std::isnan(v[k])) return ::testing::AssertionFailure() << kOutputNames[k] << " = " << v[k] << ", not NaN";
  }
  for (const auto& row : o.attention) {
    for (float a : row) {
      if (!std::isnan(a)) return ::testing::AssertionFailure() << "attention = " << a << ", not NaN";
    }
  }
  return ::testing::AssertionSuccess();
}

// A tiny random bundle whose positional[0] scaler is exact in binary: median 0.5, iqr 0.25, so
// the bound is 0.5 ± 250 with no rounding anywhere.
Bundle exact_scaler_bundle() {
  Bundle b = make_random_bundle(RandomBundleOptions{});
  b.tensors.at("scaler.pos.median").data[0] = 0.5f;
  b.tensors.at("scaler.pos.iqr").data[0] = 0.25f;
  return b;
}

std::shared_ptr<const Model> model_of(const Bundle& b) {
  auto m = Model::from_bundle(b);
  EXPECT_TRUE(m.ok()) << m.status().to_string();
  return m.ok() ? *m : nullptr;
}

TEST(InputRange, AHugeFiniteValueIsRefusedNamingStreamAndIndex) {
  // Issue 23: positional[0] = 1e25 used to be answered ok with NaN outputs and NO_CROSS.
  auto model = Model::load(kDefaultBundle);
  ASSERT_TRUE(model.ok()) << model.status().to_string();
  Rows rows(**model, 2);
  rows.stream(1, 1)[0] = 1e25f;
  const auto out = rows.infer();

  EXPECT_EQ(out[0].status, ErrorCode::ok);
  EXPECT_TRUE(all_outputs_finite(out[0]));
  const PedestrianOutput& o = out[1];
  EXPECT_EQ(o.status, ErrorCode::invalid_argument);
  EXPECT_EQ(o.error.problem, InputProblem::out_of_range);
  EXPECT_EQ(o.error.stream, Stream::positional);
  EXPECT_EQ(o.error.index, 0);
  EXPECT_EQ(o.error.value, 1e25f);
  EXPECT_EQ(o.error.bound, K);
  const float iqr = (*model)->scaler_iqr(Stream::positional)[0];
  EXPECT_FLOAT_EQ(o.error.scaled, (1e25f - (*model)->scaler_median(Stream::positional)[0]) / iqr);
  EXPECT_TRUE(is_rejected_row(o));
  const std::string text = describe(o.error, (*model)->schema());
  EXPECT_EQ(text.rfind("midline_offset_px (positional[0]) = 1e+25 is out of range: |x - median| / iqr = ", 0), 0u)
      << text;
  EXPECT_NE(text.find(" > K = 1000"), std::string::npos) << text;
}

TEST(InputRange, TheMessageNamesStreamIndexScaledValueAndBound) {
  const Bundle b = exact_scaler_bundle();
  auto model = model_of(b);
  Rows rows(*model, 1);
  rows.stream(0, 1)[0] = 1e25f;
  const auto out = rows.infer();
  ASSERT_EQ(out[0].error.problem, InputProblem::out_of_range);
  EXPECT_EQ(out[0].error.scaled, 4e25f);  // (1e25 - 0.5) / 0.25 in float
  EXPECT_EQ(describe(out[0].error), "positional[0] = 1e+25 is out of range: |x - median| / iqr = 4e+25 > K = 1000");
  EXPECT_EQ(describe(out[0].error, b.schema),
            "pos_0 (positional[0]) = 1e+25 is out of range: |x - median| / iqr = 4e+25 > K = 1000");
}

TEST(InputRange, AValueAtExactlyTheBoundIsAcceptedWithFiniteOutputs) {
  const Bundle b = exact_scaler_bundle();
  auto model = model_of(b);
  Rows rows(*model, 2);
  rows.stream(0, 1)[0] = 250.5f;   // (250.5 - 0.5) / 0.25 = +1000 exactly
  rows.stream(1, 1)[0] = -249.5f;  // -1000 exactly
  const auto out = rows.infer();
  for (int r = 0; r < 2; ++r) {
    ASSERT_EQ(out[r].status, ErrorCode::ok) << r << ": " << describe(out[r].error);
    EXPECT_TRUE(all_outputs_finite(out[r])) << r;
    auto ref = reference_forward(b, rows.raw.att[r], rows.raw.pos[r], rows.raw.sit[r]);
    ASSERT_TRUE(ref.ok());
    testing::Tolerance tol;
    tol.logit = 1e-4 * std::max(1.0, std::abs(ref->logit));
    tol.d2_rel = 1e-3;
    testing::expect_matches_reference(out[r], *ref, b.config, "at the bound, row " + std::to_string(r), tol);
  }
}

TEST(InputRange, AValueJustOverTheBoundIsRefused) {
  const Bundle b = exact_scaler_bundle();
  auto model = model_of(b);
  Rows rows(*model, 2);
  rows.stream(0, 1)[0] = std::nextafter(250.5f, std::numeric_limits<float>::infinity());
  rows.stream(1, 1)[0] = std::nextafter(-249.5f, -std::numeric_limits<float>::infinity());
  const auto out = rows.infer();
  for (int r = 0; r < 2; ++r) {
    EXPECT_EQ(out[r].status, ErrorCode::invalid_argument) << r;
    EXPECT_EQ(out[r].error.problem, InputProblem::out_of_range) << r;
    EXPECT_EQ(out[r].error.stream, Stream::positional) << r;
    EXPECT_EQ(out[r].error.index, 0) << r;
    EXPECT_GT(std::fabs(out[r].error.scaled), K) << r;
    EXPECT_TRUE(is_rejected_row(out[r])) << r;
  }
  // The excess shows in the message even where four digits would round it away.
  EXPECT_EQ(describe(out[0].error),
            "positional[0] = 250.50002 is out of range: |x - median| / iqr = 1000.00006 > K = 1000");
}

TEST(InputRange, EveryRawStreamIsCheckedAndAZeroIqrReadsAsOne) {
  const Bundle b = make_random_bundle(RandomBundleOptions{});
  ASSERT_EQ(b.tensors.at("scaler.att.iqr").data[1], 0.0f);  // random bundles: iqr[1] = 0
  auto model = model_of(b);
  Rows rows(*model, 4);
  const float median = model->scaler_median(Stream::attention)[1];
  rows.stream(0, 0)[1] = median + 1000.0f;  // iqr 0 -> 1: exactly K
  rows.stream(1, 0)[1] = median - 1001.0f;
  rows.set(2, 2, 4, -2.0f * K);
  rows.set(3, 1, 1, 1.5f * K);
  const auto out = rows.infer();
  EXPECT_EQ(out[0].status, ErrorCode::ok) << describe(out[0].error);
  EXPECT_TRUE(all_outputs_finite(out[0]));
  const Stream streams[3] = {Stream::attention, Stream::situational, Stream::positional};
  const int index[3] = {1, 4, 1};
  for (int r = 1; r < 4; ++r) {
    EXPECT_EQ(out[r].status, ErrorCode::invalid_argument) << r;
    EXPECT_EQ(out[r].error.problem, InputProblem::out_of_range) << r;
    EXPECT_EQ(out[r].error.stream, streams[r - 1]) << r;
    EXPECT_EQ(out[r].error.index, index[r - 1]) << r;
  }
  EXPECT_NEAR(out[2].error.scaled, -2.0f * K, 1e-3f);
}

TEST(InputRange, ValuesAreCheckedInSchemaOrderEachForFinitenessThenRange) {
  const Bundle b = make_random_bundle(RandomBundleOptions{});
  auto model = model_of(b);
  Rows rows(*model, 2);
  rows.stream(0, 0)[0] = 1e25f;
  rows.stream(0, 0)[2] = std::numeric_limits<float>::quiet_NaN();
  rows.stream(1, 0)[0] = std::numeric_limits<float>::infinity();
  const auto out = rows.infer();
  EXPECT_EQ(out[0].error.problem, InputProblem::out_of_range);
  EXPECT_EQ(out[0].error.index, 0);
  EXPECT_EQ(out[1].error.problem, InputProblem::non_finite);
  EXPECT_EQ(describe(out[1].error), "attention[0] is infinite");
}

// Property tests on the shipped bundles, for which K was chosen (docs/model.md, "Input range"):
// model/default and the bundle for vehicles without annotators, model/perception-only.
class ShippedBundleRange : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    auto m = Model::load(std::string(CURBSIDE_SOURCE_DIR) + "/model/" + GetParam());
    ASSERT_TRUE(m.ok()) << m.status().to_string();
    model_ = *m;
  }
  std::shared_ptr<const Model> model_;
};
INSTANTIATE_TEST_SUITE_P(Shipped, ShippedBundleRange, ::testing::Values("default", "perception-only"),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                           return std::string(i.param) == "default" ? "Default" : "PerceptionOnly";
                         });

TEST_P(ShippedBundleRange, RandomRowsWithinTheBoundAreNeverOkWithANonFiniteOutput) {
  const int n = 4096;
  Rows rows(*model_, n);
  std::mt19937 gen(23);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int r = 0; r < n; ++r) {
    for (int s = 0; s < 3; ++s) {
      for (int i = 0; i < model_->dims().in[s]; ++i) {
        // Quarter by quarter: anywhere in the box, its corners, sparse corners, near the data.
        const int mode = r % 4;
        const float t = mode == 0   ? u(gen)
                        : mode == 1 ? (u(gen) < 0 ? -1.0f : 1.0f)
                        : mode == 2 ? (gen() % 8 == 0 ? (u(gen) < 0 ? -1.0f : 1.0f) : 0.0f)
                                    : 0.01f * u(gen);
        rows.set(r, s, i, t * K);
      }
    }
  }
  const auto out = rows.infer();
  int n_ok = 0, n_saturated = 0;
  for (int r = 0; r < n; ++r) {
    const PedestrianOutput& o = out[r];
    if (o.status == ErrorCode::ok) {
      ++n_ok;
      n_saturated += o.kl == std::numeric_limits<float>::max();
      ASSERT_TRUE(all_outputs_finite(o)) << "row " << r;
    } else {
      ASSERT_EQ(o.status, ErrorCode::internal) << "row " << r << ": " << describe(o.error);
      ASSERT_EQ(o.error.problem, InputProblem::non_finite_output) << "row " << r;
      ASSERT_TRUE(is_rejected_row(o)) << "row " << r;
    }
  }
  EXPECT_GE(n_ok, n / 4);     // at least the rows near the data
  EXPECT_GT(n_saturated, 0);  // the corners do overflow KL: it is published saturated
}

TEST_P(ShippedBundleRange, OneFeatureAnywhereWithinTheBoundGivesFiniteOutputs) {
  // The others near the median (within one IQR); the first overflow with the others exactly at
  // the median is at 1458 IQRs (KL, positional toward_path_velocity_h).
  const int n = 4096;
  Rows rows(*model_, n);
  std::mt19937 gen(1458);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const int dims[3] = {model_->dims().in[0], model_->dims().in[1], model_->dims().in[2]};
  for (int r = 0; r < n; ++r) {
    for (int s = 0; s < 3; ++s) {
      for (int i = 0; i < dims[s]; ++i) rows.set(r, s, i, 0.25f * u(gen));
    }
    const int f = static_cast<int>(gen() % static_cast<unsigned>(dims[0] + dims[1] + dims[2]));
    const int s = f < dims[0] ? 0 : f < dims[0] + dims[1] ? 1 : 2;
    const int i = f - (s > 0 ? dims[0] : 0) - (s > 1 ? dims[1] : 0);
    const float t = r % 2 ? u(gen) : (u(gen) < 0 ? -1.0f : 1.0f);  // half of them at ±K exactly
    rows.set(r, s, i, t * K);
  }
  const auto out = rows.infer();
  for (int r = 0; r < n; ++r) {
    ASSERT_EQ(out[r].status, ErrorCode::ok) << "row " << r << ": " << describe(out[r].error);
    ASSERT_TRUE(all_outputs_finite(out[r])) << "row " << r;
  }
}

TEST_P(ShippedBundleRange, EveryFeatureWithinTwentyIqrsGivesFiniteOutputs) {
  // 20 IQRs: beyond every window of the training data (max 17.07, docs/model.md), corners included.
  const int n = 4096;
  Rows rows(*model_, n);
  std::mt19937 gen(20);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int r = 0; r < n; ++r) {
    for (int s = 0; s < 3; ++s) {
      for (int i = 0; i < model_->dims().in[s]; ++i) {
        rows.set(r, s, i, 20.0f * (r % 2 ? u(gen) : (u(gen) < 0 ? -1.0f : 1.0f)));
      }
    }
  }
  const auto out = rows.infer();
  for (int r = 0; r < n; ++r) {
    ASSERT_EQ(out[r].status, ErrorCode::ok) << "row " << r << ": " << describe(out[r].error);
    ASSERT_TRUE(all_outputs_finite(out[r])) << "row " << r;
  }
}

TEST_P(ShippedBundleRange, EveryFeatureAtTheBoundSaturatesKlInsteadOfOverflowing) {
  // A legal but absurd row (every feature K IQRs above its median): exp(logvar) overflows float,
  // so KL is +inf inside the engine. It is published saturated: the largest float, kl_score 1.
  Rows rows(*model_, 1);
  for (int s = 0; s < 3; ++s) {
    for (int i = 0; i < model_->dims().in[s]; ++i) rows.set(0, s, i, K);
  }
  const auto out = rows.infer();
  ASSERT_EQ(out[0].status, ErrorCode::ok) << describe(out[0].error);
  EXPECT_EQ(out[0].kl, std::numeric_limits<float>::max());
  EXPECT_EQ(out[0].kl_score, 1.0f);
  EXPECT_TRUE(all_outputs_finite(out[0]));
}

TEST(NonFiniteOutputGuard, AFiniteRowIsLeftAsItIs) {
  PedestrianOutput o;
  o.logit = 1.0f;
  o.kl = 3.0f;
  o.crossing = true;
  EXPECT_FALSE(reject_non_finite_output(o));
  EXPECT_EQ(o.status, ErrorCode::ok);
  EXPECT_EQ(o.error.problem, InputProblem::none);
  EXPECT_EQ(o.logit, 1.0f);
  EXPECT_TRUE(o.crossing);
}

TEST(NonFiniteOutputGuard, TheFirstNonFiniteOutputIsNamedAndTheRowRejected) {
  PedestrianOutput o;
  o.crossing = true;
  o.d2 = std::numeric_limits<float>::infinity();
  o.d2_cc = std::numeric_limits<float>::quiet_NaN();  // NaN D² never exceeds the abstain threshold
  ASSERT_TRUE(reject_non_finite_output(o));
  EXPECT_EQ(o.status, ErrorCode::internal);
  EXPECT_EQ(o.error.problem, InputProblem::non_finite_output);
  EXPECT_EQ(o.error.index, 6);
  EXPECT_EQ(describe(o.error), "output d2 is infinite (inputs finite and in range)");
  EXPECT_TRUE(is_rejected_row(o));

  PedestrianOutput a;
  a.attention[1][2] = std::numeric_limits<float>::quiet_NaN();
  ASSERT_TRUE(reject_non_finite_output(a));
  EXPECT_EQ(a.error.index, 8 + 4 * 1 + 2);
  EXPECT_EQ(describe(a.error), "output attention[1][2] is NaN (inputs finite and in range)");
  EXPECT_TRUE(is_rejected_row(a));
}

TEST(NonFiniteOutputGuard, ARowRefusedForItsInputKeepsItsError) {
  PedestrianOutput o;
  o.status = ErrorCode::invalid_argument;
  o.error.problem = InputProblem::non_finite;
  set_rejected_outputs(o);
  EXPECT_FALSE(reject_non_finite_output(o));
  EXPECT_EQ(o.status, ErrorCode::invalid_argument);
  EXPECT_EQ(o.error.problem, InputProblem::non_finite);
}

}  // namespace
}  // namespace curbside
