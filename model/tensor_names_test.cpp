#include "curbside/model/tensor_names.hpp"

#include <map>

#include <gtest/gtest.h>

#include "curbside/base/sha256.hpp"

namespace curbside {
namespace {

TEST(TensorNames, DefaultDimsGiveTheSpecShapes) {
  const auto dims = default_dims(12, 10, 48, 12);
  std::map<std::string, std::vector<int64_t>> by_name;
  for (const auto& t : expected_tensors(dims)) {
    EXPECT_TRUE(by_name.emplace(t.name, t.shape).second) << "duplicate " << t.name;
  }
  using S = std::vector<int64_t>;
  EXPECT_EQ(by_name.at("enc.att.t1.weight"), (S{128, 12}));
  EXPECT_EQ(by_name.at("enc.sit.g.weight"), (S{128, 48}));
  EXPECT_EQ(by_name.at("enc.int.p.weight"), (S{128, 12}));
  EXPECT_EQ(by_name.at("stream_emb"), (S{4, 128}));
  EXPECT_EQ(by_name.at("layers.1.attn.in_proj_weight"), (S{384, 128}));
  EXPECT_EQ(by_name.at("layers.1.ff1.weight"), (S{512, 128}));
  EXPECT_EQ(by_name.at("layers.0.ff2.weight"), (S{128, 512}));
  EXPECT_EQ(by_name.at("xattn.in_proj_bias"), (S{384}));
  EXPECT_EQ(by_name.at("head.l0.weight"), (S{384, 512}));
  EXPECT_EQ(by_name.at("head.q3.weight"), (S{64, 128}));
  EXPECT_EQ(by_name.at("head.c1.weight"), (S{32, 64}));
  EXPECT_EQ(by_name.at("head.c2.weight"), (S{1, 32}));
  EXPECT_EQ(by_name.at("vae.lv.weight"), (S{32, 512}));
  EXPECT_EQ(by_name.at("maha.class_means"), (S{2, 32}));
  EXPECT_EQ(by_name.at("scaler.int.iqr"), (S{12}));
  EXPECT_EQ(by_name.count("head.q1.bias"), 0u);  // q-branches have no bias
  EXPECT_EQ(by_name.count("layers.2.ln1.weight"), 0u);
  // 4 encoders x 10 + stream_emb + 2 x 12 + 4 + 23 head + 4 vae + 4 maha + 8 scaler
  EXPECT_EQ(by_name.size(), 40u + 1 + 24 + 4 + 23 + 4 + 4 + 8);
}

TEST(TensorNames, ParameterCountMatchesHandCount) {
  const auto m = default_dims(12, 10, 48, 12);
  const int64_t d = 128, ff = 512, dz = 32;
  int64_t enc = 0;
  for (int in : {12, 10, 48, 12}) enc += 3 * (d * in + d) + 2 * d + d * d + d;
  const int64_t layer = 4 * d + (3 * d * d + 3 * d) + (d * d + d) + (ff * d + ff) + (d * ff + d);
  const int64_t xattn = 3 * d * d + 3 * d + d * d + d;
  const int64_t head = (12 * d * d + 3 * d) + 6 * d + (6 * d * d + 2 * d) + 4 * d + 6 * d * d + (2 * d * d + d) +
                       2 * d + 2 * d * d + (d * d / 2 + d / 2) + d + d * d / 2 + (d / 2 * d / 4 + d / 4) + (d / 4 + 1);
  const int64_t vae = 2 * (dz * 4 * d + dz);
  EXPECT_EQ(parameter_count(m), enc + 4 * d + 2 * layer + xattn + head + vae);
}

TEST(ModelConfig, ValidateNamesTheField) {
  auto m = default_dims(3, 2, 5, 2);
  EXPECT_TRUE(validate(m).ok());
  m.heads = 3;
  EXPECT_EQ(validate(m).message(), "dims.heads: 3 does not divide d = 128");
  m = default_dims(3, 0, 5, 2);
  EXPECT_EQ(validate(m).message(), "dims.in.pos: 0 must be positive");
  Calibration c;
  c.tau = 0.0f;
  EXPECT_EQ(validate(c).code(), ErrorCode::invalid_argument);
  EXPECT_NE(validate(c).message().find("calibration.tau"), std::string::npos);
}

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

}  // namespace
}  // namespace curbside
