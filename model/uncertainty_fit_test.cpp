#include "curbside/model/uncertainty_fit.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "curbside/model/engine_test_util.hpp"
#include "curbside/model/model.hpp"
#include "curbside/model/random_bundle.hpp"

namespace curbside {
namespace {

using testing::random_rows;

// The engine's outputs for n random rows of the tiny bundle b.
std::vector<PedestrianOutput> run(const Bundle& b, const testing::RawRows& rows) {
  auto model = Model::from_bundle(b);
  EXPECT_TRUE(model.ok()) << model.status().to_string();
  const auto samples = rows.samples();
  const int n = static_cast<int>(samples.size());
  auto ws = Workspace::create(**model, n);
  std::vector<PedestrianOutput> out(samples.size());
  EXPECT_EQ((*model)->infer(samples.data(), n, *ws, out.data()), ErrorCode::ok);
  return out;
}

// One row of the tiny bundle under thresholds set around its own outputs.
PedestrianOutput answer_with(Bundle b, const testing::RawRows& row, float abstain_threshold, float margin) {
  b.config.calibration.abstain_threshold = abstain_threshold;
  b.config.uncertainty.ambiguity_margin = margin;
  return run(b, row)[0];
}

TEST(AbstainReason, OutOfDistributionAmbiguousBothAndNeither) {
  const Bundle b = make_random_bundle(RandomBundleOptions{});
  const auto row = random_rows(b.config.dims, 1, 77);
  const PedestrianOutput o = run(b, row)[0];
  ASSERT_EQ(o.status, ErrorCode::ok);
  const float d2_cc = o.d2_cc, margin = std::fabs(o.p_cal - b.config.calibration.threshold);
  ASSERT_LT(margin, 0.99f);  // room above it for an ambiguity margin

  // d2_cc above the abstain threshold, p_cal beyond the ambiguity margin.
  const PedestrianOutput ood = answer_with(b, row, d2_cc * 0.5f, 0.0f);
  EXPECT_TRUE(ood.abstain);
  EXPECT_EQ(ood.reason, AbstainReason::out_of_distribution);
  // In distribution, p_cal within the ambiguity margin of the decision threshold.
  const PedestrianOutput amb = answer_with(b, row, d2_cc * 2.0f, margin + 0.005f);
  EXPECT_TRUE(amb.abstain);
  EXPECT_EQ(amb.reason, AbstainReason::ambiguous);
  // Both hold: out of distribution wins.
  const PedestrianOutput both = answer_with(b, row, d2_cc * 0.5f, margin + 0.005f);
  EXPECT_TRUE(both.abstain);
  EXPECT_EQ(both.reason, AbstainReason::out_of_distribution);
  // Neither: decided. A distance equal to the margin is not within it.
  const PedestrianOutput decided = answer_with(b, row, d2_cc * 2.0f, margin);
  EXPECT_FALSE(decided.abstain);
  EXPECT_EQ(decided.reason, AbstainReason::none);
  // d2_cc equal to the abstain threshold is not above it (MODEL.md §6: D2_cc > threshold).
  EXPECT_EQ(answer_with(b, row, d2_cc, 0.0f).reason, AbstainReason::none);
  // The thresholds change only the decision, never a score or percentile.
  EXPECT_EQ(both.d2_cc_percentile, decided.d2_cc_percentile);
  EXPECT_EQ(both.p_cal, decided.p_cal);
}

TEST(AbstainReason, PercentilesFollowTheBundleTables) {
  Bundle b = make_random_bundle(RandomBundleOptions{});
  const auto rows = random_rows(b.config.dims, 16, 5);
  const auto out = run(b, rows);
  const UncertaintyReference& u = b.config.uncertainty;
  for (const auto& o : out) {
    ASSERT_EQ(o.status, ErrorCode::ok);
    EXPECT_EQ(o.kl_percentile, u.kl.percentile(o.kl));
    EXPECT_EQ(o.d2_percentile, u.d2.percentile(o.d2));
    EXPECT_EQ(o.d2_cc_percentile, u.d2_cc.percentile(o.d2_cc));
  }
}

TEST(UncertaintyFit, FitsTablesAndTheAmbiguityThresholdOnTheEnginesOutputs) {
  Bundle b = make_random_bundle(RandomBundleOptions{});
  auto rows = random_rows(b.config.dims, 400, 11);
  rows.sit[3][0] = 1e25f;  // refused: in no table
  const auto samples = rows.samples();
  // An abstain threshold at about the median d2_cc puts about half the windows out of distribution.
  auto first = run(b, rows);
  std::vector<float> d2cc;
  for (const auto& o : first) {
    if (o.status == ErrorCode::ok) d2cc.push_back(o.d2_cc);
  }
  std::sort(d2cc.begin(), d2cc.end());
  b.config.calibration.abstain_threshold = d2cc[d2cc.size() / 2];
  b.config.uncertainty = UncertaintyReference();  // the fit needs no section of its own

  // Both reasons together leave 40 % decided: of the 200 in distribution, the 40 (20 %) of lowest
  // confidence are ambiguous.
  UncertaintyFitOptions o;
  o.decided_coverage = 0.4f;
  o.batch = 7;  // chunks of 7: the result does not depend on it
  auto fit = fit_uncertainty(b, samples.data(), static_cast<int64_t>(samples.size()), o);
  ASSERT_TRUE(fit.ok()) << fit.status().to_string();
  const UncertaintyReference& u = fit->reference;
  EXPECT_EQ(fit->rows, 400);
  EXPECT_EQ(fit->refused, 1);
  EXPECT_EQ(u.n, 399);
  EXPECT_EQ(u.split, "val");
  EXPECT_EQ(u.kl.knots.size(), static_cast<size_t>(kQuantileKnots));
  EXPECT_TRUE(validate(u).ok());
  EXPECT_EQ(fit->out_of_distribution, 399 - 200);  // strictly above the median: 199 of 399
  // About 20 % of the in-distribution windows are within the ambiguity margin.
  const double in_dist = static_cast<double>(u.n - fit->out_of_distribution);
  EXPECT_NEAR(static_cast<double>(fit->ambiguous) / in_dist, 0.2, 0.01);
  EXPECT_NEAR(static_cast<double>(u.n - fit->out_of_distribution - fit->ambiguous) / static_cast<double>(u.n), 0.4,
              0.01);
  EXPECT_FLOAT_EQ(u.d2_cc.knots[50], d2cc[d2cc.size() / 2]);  // the median of the 399

  // The fitted bundle serves: its own windows' percentiles are spread over [0, 1].
  b.config.uncertainty = u;
  const auto out = run(b, rows);
  int low = 0, high = 0, ambiguous = 0;
  for (const auto& p : out) {
    if (p.status != ErrorCode::ok) continue;
    low += p.d2_percentile < 0.25f;
    high += p.d2_percentile > 0.75f;
    ambiguous += p.reason == AbstainReason::ambiguous;
  }
  EXPECT_NEAR(low, 100, 2);
  EXPECT_NEAR(high, 100, 2);
  EXPECT_EQ(ambiguous, fit->ambiguous);

  // Same result whatever the batch.
  o.batch = 256;
  auto again = fit_uncertainty(b, samples.data(), static_cast<int64_t>(samples.size()), o);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->reference.d2.knots, u.d2.knots);
  EXPECT_EQ(again->reference.ambiguity_margin, u.ambiguity_margin);
}

TEST(UncertaintyFit, NoWindowIsAmbiguousWhenTheOutOfDistributionGateLeavesTooFewDecided) {
  Bundle b = make_random_bundle(RandomBundleOptions{});
  const auto rows = random_rows(b.config.dims, 100, 3);
  const auto samples = rows.samples();
  std::vector<float> d2cc;
  for (const auto& o : run(b, rows)) d2cc.push_back(o.d2_cc);
  std::sort(d2cc.begin(), d2cc.end());
  b.config.calibration.abstain_threshold = d2cc[49];  // half out of distribution
  UncertaintyFitOptions o;
  o.decided_coverage = 0.8f;  // more than the 50 % the gate leaves
  auto fit = fit_uncertainty(b, samples.data(), static_cast<int64_t>(samples.size()), o);
  ASSERT_TRUE(fit.ok()) << fit.status().to_string();
  EXPECT_EQ(fit->out_of_distribution, 50);
  EXPECT_EQ(fit->ambiguous, 0);
  EXPECT_EQ(fit->reference.ambiguity_margin, 0.0f);
}

TEST(UncertaintyFit, RefusesBadOptionsAndEmptyInputNamingThem) {
  const Bundle b = make_random_bundle(RandomBundleOptions{});
  const auto rows = random_rows(b.config.dims, 4, 1);
  const auto s = rows.samples();
  UncertaintyFitOptions o;
  o.decided_coverage = 0.0f;
  EXPECT_EQ(fit_uncertainty(b, s.data(), 4, o).status().message(),
            "fit_uncertainty: decided_coverage 0.000000 must be in (0, 1]");
  o = UncertaintyFitOptions();
  o.knots = 1;
  EXPECT_EQ(fit_uncertainty(b, s.data(), 4, o).status().message(), "fit_uncertainty: knots 1 must be in 2..4097");
  o = UncertaintyFitOptions();
  auto none = fit_uncertainty(b, s.data(), 0, o);
  EXPECT_EQ(none.status().code(), ErrorCode::invalid_argument);
  EXPECT_EQ(none.status().message(), "fit_uncertainty: none of the 0 val windows was answered ok: nothing to fit on");
}

}  // namespace
}  // namespace curbside
