// Test helpers shared by the engine's tests: random raw inputs and an engine-vs-reference
// comparison with the MODEL.md parity tolerances.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "curbside/model/inference_types.hpp"
#include "curbside/model/reference_forward.hpp"

namespace curbside::testing {

struct RawRows {
  std::vector<std::vector<float>> att, pos, sit;
  std::vector<RawSample> samples() const {
    std::vector<RawSample> s(att.size());
    for (size_t i = 0; i < att.size(); ++i) {
      s[i] = {att[i].data(), static_cast<int>(att[i].size()), pos[i].data(), static_cast<int>(pos[i].size()),
              sit[i].data(), static_cast<int>(sit[i].size())};
    }
    return s;
  }
};

inline RawRows random_rows(const ModelDims& dims, int n, unsigned seed, float scale = 2.0f) {
  std::mt19937 gen(seed);
  std::normal_distribution<float> g(0.0f, scale);
  RawRows r;
  for (int i = 0; i < n; ++i) {
    std::vector<float> a(dims.in[0]), p(dims.in[1]), s(dims.in[2]);
    for (auto& v : a) v = g(gen);
    for (auto& v : p) v = g(gen);
    for (auto& v : s) v = g(gen);
    r.att.push_back(a);
    r.pos.push_back(p);
    r.sit.push_back(s);
  }
  return r;
}

struct Tolerance {
  double logit = 1e-4, p = 1e-5, attention = 1e-5, d2_rel = 1e-4;
};

// A reference D² beyond float's range cannot be an engine output: the engine answers such a row
// internal / non_finite_output (MODEL.md is exact; float overflows). A KL beyond it is
// published saturated at the largest float.
inline bool overflows_float(const ReferenceOutput& ref) {
  const double fmax = 3.4028234663852886e38;
  return std::abs(ref.d2) > fmax || std::abs(ref.d2_cc) > fmax;
}

inline void expect_matches_reference(const PedestrianOutput& o, const ReferenceOutput& ref, const ModelConfig& config,
                                     const std::string& where, Tolerance tol = Tolerance()) {
  const double fmax = 3.4028234663852886e38;
  const Calibration& cal = config.calibration;
  const UncertaintyReference& unc = config.uncertainty;
  if (overflows_float(ref)) {
    EXPECT_EQ(o.status, ErrorCode::internal) << where << ": " << describe(o.error);
    EXPECT_EQ(o.error.problem, InputProblem::non_finite_output) << where;
    EXPECT_TRUE(o.abstain && std::isnan(o.kl)) << where;
    return;
  }
  ASSERT_EQ(o.status, ErrorCode::ok) << where << ": " << describe(o.error);
  EXPECT_NEAR(o.logit, ref.logit, tol.logit) << where;
  EXPECT_NEAR(o.p_raw, ref.p_raw, tol.p) << where;
  EXPECT_NEAR(o.p_cal, ref.p_cal, tol.p) << where;
  EXPECT_NEAR(o.confidence, ref.confidence, tol.p) << where;
  if (std::abs(ref.p_cal - cal.threshold) > 1e-5) {
    EXPECT_EQ(o.crossing, ref.crossing) << where;
  }
  if (ref.kl > fmax) {
    EXPECT_EQ(o.kl, std::numeric_limits<float>::max()) << where << " kl saturates";
  } else {
    EXPECT_NEAR(o.kl, ref.kl, tol.d2_rel * std::max(1.0, std::abs(ref.kl))) << where << " kl";
  }
  EXPECT_NEAR(o.kl_score, ref.kl_score, tol.p) << where;
  EXPECT_NEAR(o.d2, ref.d2, tol.d2_rel * std::max(1.0, std::abs(ref.d2))) << where << " d2";
  EXPECT_NEAR(o.d2_cc, ref.d2_cc, tol.d2_rel * std::max(1.0, std::abs(ref.d2_cc))) << where << " d2_cc";
  // Percentiles: the engine's lies between the reference's at the score minus and plus its
  // tolerance (the map is monotone), so a steep table stretches the bound with it.
  auto expect_bracketed = [&](const QuantileTable& t, float got, double x, const char* name) {
    const double delta = tol.d2_rel * std::max(1.0, std::abs(x));
    const float lo = t.percentile(static_cast<float>(x - delta)), hi = t.percentile(static_cast<float>(x + delta));
    EXPECT_GE(got, lo - 1e-6f) << where << " " << name;
    EXPECT_LE(got, hi + 1e-6f) << where << " " << name;
  };
  expect_bracketed(unc.kl, o.kl_percentile, ref.kl, "kl_percentile");
  expect_bracketed(unc.d2, o.d2_percentile, ref.d2, "d2_percentile");
  expect_bracketed(unc.d2_cc, o.d2_cc_percentile, ref.d2_cc, "d2_cc_percentile");
  if (std::abs(ref.d2_cc - cal.abstain_threshold) > 1e-3 * std::max(1.0, ref.d2_cc) &&
      std::abs(std::abs(ref.p_cal - cal.threshold) - unc.ambiguity_margin) > tol.p) {
    EXPECT_EQ(o.abstain, ref.abstain) << where;
    EXPECT_EQ(o.reason, ref.reason) << where;
  }
  for (int t = 0; t < 4; ++t) {
    double row = 0;
    for (int u = 0; u < 4; ++u) {
      EXPECT_NEAR(o.attention[t][u], ref.attention[t][u], tol.attention) << where << " A[" << t << "][" << u << "]";
      row += o.attention[t][u];
    }
    EXPECT_NEAR(row, 1.0, 1e-5) << where << " attention row " << t;
  }
}

}  // namespace curbside::testing
