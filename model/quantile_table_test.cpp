#include "curbside/model/quantile_table.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace curbside {
namespace {

QuantileTable table(std::vector<float> knots) {
  QuantileTable t;
  t.knots = std::move(knots);
  return t;
}

TEST(QuantileTable, IsZeroBelowTheFirstKnotAndOneFromTheLastOn) {
  const QuantileTable t = table({1.0f, 2.0f, 4.0f, 8.0f, 16.0f});
  EXPECT_EQ(t.percentile(0.5f), 0.0f);
  EXPECT_EQ(t.percentile(-std::numeric_limits<float>::infinity()), 0.0f);
  EXPECT_EQ(t.percentile(16.0f), 1.0f);
  EXPECT_EQ(t.percentile(1e30f), 1.0f);
  EXPECT_EQ(t.percentile(std::numeric_limits<float>::max()), 1.0f);
  EXPECT_EQ(t.percentile(std::numeric_limits<float>::infinity()), 1.0f);
}

TEST(QuantileTable, IsExactAtEveryDistinctKnot) {
  const QuantileTable t = table({1.0f, 2.0f, 4.0f, 8.0f, 16.0f});
  EXPECT_EQ(t.percentile(1.0f), 0.0f);
  EXPECT_EQ(t.percentile(2.0f), 0.25f);
  EXPECT_EQ(t.percentile(4.0f), 0.5f);
  EXPECT_EQ(t.percentile(8.0f), 0.75f);
}

TEST(QuantileTable, InterpolatesLinearlyBetweenKnots) {
  const QuantileTable t = table({1.0f, 2.0f, 4.0f, 8.0f, 16.0f});
  EXPECT_FLOAT_EQ(t.percentile(1.5f), 0.125f);
  EXPECT_FLOAT_EQ(t.percentile(3.0f), 0.375f);
  EXPECT_FLOAT_EQ(t.percentile(12.0f), 0.875f);
}

TEST(QuantileTable, NaNMapsToNaN) {
  const QuantileTable t = table({0.0f, 1.0f});
  EXPECT_TRUE(std::isnan(t.percentile(std::numeric_limits<float>::quiet_NaN())));
}

TEST(QuantileTable, TiedKnotsGiveTheHighestProbabilityOfTheTie) {
  // Knots 1..3 share 5: a score of 5 is at or above 3/4 of the reference (the CDF's value).
  const QuantileTable t = table({0.0f, 5.0f, 5.0f, 5.0f, 10.0f});
  EXPECT_EQ(t.percentile(5.0f), 0.75f);
  EXPECT_FLOAT_EQ(t.percentile(4.0f), 0.2f);
  EXPECT_FLOAT_EQ(t.percentile(7.5f), 0.875f);
  const QuantileTable flat = table({3.0f, 3.0f});
  EXPECT_EQ(flat.percentile(2.9f), 0.0f);
  EXPECT_EQ(flat.percentile(3.0f), 1.0f);
}

TEST(QuantileTable, IsMonotoneOverADenseSweep) {
  const QuantileTable t = table({-2.0f, -1.0f, -1.0f, 0.0f, 0.001f, 3.0f, 3.0f, 3.0f, 100.0f});
  float last = -1.0f;
  for (float x = -5.0f; x <= 120.0f; x += 0.0625f) {
    const float p = t.percentile(x);
    ASSERT_GE(p, last) << "x " << x;
    ASSERT_GE(p, 0.0f);
    ASSERT_LE(p, 1.0f);
    last = p;
  }
}

TEST(QuantileTable, FromValuesTakesNumpyLinearQuantilesAndSkipsNonFinite) {
  // 0..100: the k/100 quantile is k. NaN and infinities are not part of the reference.
  std::vector<double> v;
  for (int k = 100; k >= 0; --k) v.push_back(k);
  v.push_back(std::nan(""));
  v.push_back(std::numeric_limits<double>::infinity());
  const QuantileTable t = QuantileTable::from_values(v, kQuantileKnots);
  ASSERT_EQ(t.knots.size(), 101u);
  for (int k = 0; k <= 100; ++k) EXPECT_EQ(t.knots[static_cast<size_t>(k)], static_cast<float>(k));
  // Five knots of {0, 10}: 0, 2.5, 5, 7.5, 10.
  const QuantileTable two = QuantileTable::from_values({10.0, 0.0}, 5);
  EXPECT_EQ(two.knots, (std::vector<float>{0.0f, 2.5f, 5.0f, 7.5f, 10.0f}));
  EXPECT_TRUE(QuantileTable::from_values({std::nan("")}, 5).empty());
  EXPECT_TRUE(validate(t, "t").ok());
}

TEST(QuantileTable, ValidateNamesTheFieldAndTheKnot) {
  EXPECT_EQ(validate(table({1.0f}), "uncertainty.quantiles.kl").message(),
            "uncertainty.quantiles.kl: 1 knots, expected 2..4097");
  EXPECT_EQ(validate(table({0.0f, 2.0f, 1.0f}), "uncertainty.quantiles.d2").message(),
            "uncertainty.quantiles.d2: knot 2 = 1.000000 is below knot 1 = 2.000000 (knots must be non-decreasing)");
  EXPECT_EQ(validate(table({0.0f, std::numeric_limits<float>::infinity()}), "q").message(), "q: knot 1 is not finite");
  EXPECT_EQ(validate(table({0.0f, 1.0f}), "q").code(), ErrorCode::ok);
}

}  // namespace
}  // namespace curbside
