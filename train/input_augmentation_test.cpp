#include "curbside/train/input_augmentation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "curbside/train/trainer.hpp"

namespace curbside::train {
namespace {

// a: 2 columns, p: 2, s: 1 scalar + 2 text columns, i: 1 pair.
FeatureSchema small_schema() {
  std::vector<FeatureSpec> f{{"a0", Stream::attention, "1", "x"},       {"a1", Stream::attention, "1", "x"},
                             {"p0", Stream::positional, "1", "x"},      {"p1", Stream::positional, "1", "x"},
                             {"ego_speed_kmh", Stream::situational, "km/h", "x"},
                             {"text_lsa_00", Stream::situational, "1", "x"},
                             {"text_lsa_01", Stream::situational, "1", "x"}};
  return FeatureSchema::create("aug-test", std::move(f), {{Stream::attention, 0, Stream::positional, 0}}).value();
}

std::array<torch::Tensor, 4> ones_batch(int64_t n) {
  return {torch::ones({n, 2}), torch::ones({n, 2}), torch::ones({n, 3}), torch::ones({n, 1})};
}

TEST(InputAugmentation, TextNoiseOverridesOnlyTheTextColumns) {
  TrainOptions o;
  o.input_noise = {0.0, 1.0, 2.0, 0.0};
  o.text_noise = 0.5;
  const InputAugmentation aug = InputAugmentation::from(o, small_schema()).value();
  EXPECT_FALSE(aug.noise_sd(0).defined());  // no noise: the stream is left as it is
  EXPECT_FALSE(aug.noise_sd(3).defined());
  ASSERT_TRUE(aug.noise_sd(2).defined());
  const auto s = aug.noise_sd(2);
  EXPECT_FLOAT_EQ(s[0].item<float>(), 2.0f);  // the scalar situational feature keeps its stream's
  EXPECT_FLOAT_EQ(s[1].item<float>(), 0.5f);
  EXPECT_FLOAT_EQ(s[2].item<float>(), 0.5f);
  o.text_noise = -1;  // default: the stream's noise everywhere
  EXPECT_FLOAT_EQ(InputAugmentation::from(o, small_schema())->noise_sd(2)[1].item<float>(), 2.0f);
}

TEST(InputAugmentation, FeatureNoiseOverridesItsColumnOnly) {
  TrainOptions o;
  o.input_noise = {1.0, 2.0, 2.0, 0.0};
  o.text_noise = 0.5;
  o.feature_noise = {{"p1", 0.0}, {"text_lsa_01", 3.0}, {"a0", 0.25}, {"a0*p0", 0.75}};
  const InputAugmentation aug = InputAugmentation::from(o, small_schema()).value();
  EXPECT_FLOAT_EQ(aug.noise_sd(0)[0].item<float>(), 0.25f);
  EXPECT_FLOAT_EQ(aug.noise_sd(0)[1].item<float>(), 1.0f);
  EXPECT_FLOAT_EQ(aug.noise_sd(1)[0].item<float>(), 2.0f);
  EXPECT_FLOAT_EQ(aug.noise_sd(1)[1].item<float>(), 0.0f);  // spared
  EXPECT_FLOAT_EQ(aug.noise_sd(2)[0].item<float>(), 2.0f);
  EXPECT_FLOAT_EQ(aug.noise_sd(2)[1].item<float>(), 0.5f);  // text_noise where not named
  EXPECT_FLOAT_EQ(aug.noise_sd(2)[2].item<float>(), 3.0f);  // the name wins over text_noise
  EXPECT_FLOAT_EQ(aug.noise_sd(3)[0].item<float>(), 0.75f);  // an interaction, by its generated name
  // A spared column stays exact in a batch while its neighbour gets noise.
  torch::manual_seed(3);
  auto xb = ones_batch(1000);
  aug.apply(xb);
  EXPECT_TRUE(torch::equal(xb[1].select(1, 1), torch::ones({1000})));
  EXPECT_GT((xb[1].select(1, 0) - 1).abs().max().item<float>(), 1.0f);
  // Noise on a single feature of an otherwise quiet stream defines that stream's noise.
  TrainOptions only;
  only.feature_noise = {{"p0", 1.5}};
  const auto one = InputAugmentation::from(only, small_schema()).value();
  EXPECT_FALSE(one.noise_sd(0).defined());
  ASSERT_TRUE(one.noise_sd(1).defined());
  EXPECT_FLOAT_EQ(one.noise_sd(1)[0].item<float>(), 1.5f);
  EXPECT_FLOAT_EQ(one.noise_sd(1)[1].item<float>(), 0.0f);
}

TEST(InputAugmentation, FeatureNoiseRefusesUnknownNamesAndBadStds) {
  TrainOptions o;
  o.feature_noise = {{"height_px", 0.0}};
  auto r = InputAugmentation::from(o, small_schema());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("'height_px'"), std::string::npos) << r.status().to_string();
  EXPECT_NE(r.status().message().find("--feature-noise"), std::string::npos);
  o.feature_noise = {{"p0", -1.0}};
  r = InputAugmentation::from(o, small_schema());
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("p0"), std::string::npos);
  o.feature_noise = {{"p0", std::nan("")}};
  EXPECT_FALSE(InputAugmentation::from(o, small_schema()).ok());
}

TEST(InputAugmentation, NoiseHasTheRequestedStdPerColumn) {
  TrainOptions o;
  o.input_noise = {0.0, 0.0, 2.0, 0.0};
  o.text_noise = 0.5;
  torch::manual_seed(7);
  auto xb = ones_batch(20000);
  InputAugmentation::from(o, small_schema())->apply(xb);
  EXPECT_TRUE(torch::equal(xb[0], torch::ones({20000, 2})));
  const auto sd = (xb[2] - 1).std(0);
  EXPECT_NEAR(sd[0].item<float>(), 2.0, 0.05);
  EXPECT_NEAR(sd[1].item<float>(), 0.5, 0.02);
  EXPECT_NEAR(sd[2].item<float>(), 0.5, 0.02);
}

TEST(InputAugmentation, DropoutZeroesTheRequestedShareAndKeepsTheRestExact) {
  TrainOptions o;
  o.feature_dropout = 0.3;
  torch::manual_seed(7);
  auto xb = ones_batch(10000);
  InputAugmentation::from(o, small_schema())->apply(xb);
  for (const auto& t : xb) {
    const double zero_share = (t == 0).to(torch::kDouble).mean().item<double>();
    EXPECT_NEAR(zero_share, 0.3, 0.02);
    EXPECT_TRUE(torch::all((t == 0) | (t == 1)).item<bool>());  // kept values are untouched
  }
  // Deterministic for torch's seed, as training must be.
  torch::manual_seed(7);
  auto again = ones_batch(10000);
  InputAugmentation::from(o, small_schema())->apply(again);
  for (size_t j = 0; j < 4; ++j) EXPECT_TRUE(torch::equal(xb[j], again[j]));
}

}  // namespace
}  // namespace curbside::train
