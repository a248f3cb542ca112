#include "curbside/train/intent_module.hpp"

#include <set>

#include <gtest/gtest.h>

namespace curbside::train {
namespace {

IntentConfig small_config() {
  IntentConfig c;
  c.d = 16;
  c.heads = 4;
  c.layers = 2;
  c.ff = 64;
  c.d_z = 8;
  c.in_dim = {3, 5, 7, 2};
  return c;
}

std::array<torch::Tensor, 4> random_streams(const IntentConfig& c, int64_t b) {
  return {torch::randn({b, c.in_dim[0]}), torch::randn({b, c.in_dim[1]}), torch::randn({b, c.in_dim[2]}),
          torch::randn({b, c.in_dim[3]})};
}

TEST(IntentModule, ParameterNamesAndShapesFollowModelSpecSection8) {
  const IntentConfig c = small_config();
  IntentModule m(c);
  std::map<std::string, std::vector<int64_t>> got;
  for (const auto& kv : m->named_parameters()) got[kv.key()] = kv.value().sizes().vec();
  const int64_t d = c.d;
  EXPECT_EQ(got.at("enc.att.t1.weight"), (std::vector<int64_t>{d, 3}));
  EXPECT_EQ(got.at("enc.int.g.weight"), (std::vector<int64_t>{d, 2}));
  EXPECT_EQ(got.at("enc.sit.ln.bias"), (std::vector<int64_t>{d}));
  EXPECT_EQ(got.at("stream_emb"), (std::vector<int64_t>{4, d}));
  EXPECT_EQ(got.at("layers.1.attn.in_proj_weight"), (std::vector<int64_t>{3 * d, d}));
  EXPECT_EQ(got.at("layers.0.attn.out_proj.bias"), (std::vector<int64_t>{d}));
  EXPECT_EQ(got.at("layers.0.ff1.weight"), (std::vector<int64_t>{c.ff, d}));
  EXPECT_EQ(got.at("xattn.in_proj_bias"), (std::vector<int64_t>{3 * d}));
  EXPECT_EQ(got.at("head.l0.weight"), (std::vector<int64_t>{3 * d, 4 * d}));
  EXPECT_EQ(got.at("head.q3.weight"), (std::vector<int64_t>{d / 2, d}));
  EXPECT_EQ(got.at("head.c2.bias"), (std::vector<int64_t>{1}));
  EXPECT_EQ(got.at("vae.lv.weight"), (std::vector<int64_t>{c.d_z, 4 * d}));
  // q1..q3 have no bias.
  EXPECT_EQ(got.count("head.q1.bias"), 0u);
  // 4 encoders × 10 + stream_emb + L × 12 + xattn 4 + head (l0,ln0: 4; 3 × (r,ln: 4 + q: 1); c1,c2: 4 = 23) + vae 4.
  EXPECT_EQ(got.size(), static_cast<size_t>(40 + 1 + 12 * c.layers + 4 + 23 + 4));
}

TEST(IntentModule, SelfAttentionMatchesTorchMultiheadAttention) {
  torch::manual_seed(1);
  SelfAttention mine(16, 4);
  torch::nn::MultiheadAttention ref(torch::nn::MultiheadAttentionOptions(16, 4));
  torch::NoGradGuard ng;
  ref->in_proj_weight.copy_(mine->in_proj_weight);
  ref->in_proj_bias.copy_(torch::randn({48}));
  mine->in_proj_bias.copy_(ref->in_proj_bias);
  ref->out_proj->weight.copy_(mine->out_proj->weight);
  ref->out_proj->bias.copy_(torch::randn({16}));
  mine->out_proj->bias.copy_(ref->out_proj->bias);
  const torch::Tensor x = torch::randn({5, 4, 16});  // [B, T, d]
  auto [o, w] = mine(x);
  const torch::Tensor xt = x.transpose(0, 1);  // torch wants [T, B, d]
  auto [ro, rw] = ref(xt, xt, xt);
  EXPECT_LT((o - ro.transpose(0, 1)).abs().max().item<float>(), 1e-5);
  EXPECT_LT((w - rw).abs().max().item<float>(), 1e-6);
}

TEST(IntentModule, ForwardShapesAndAttentionRowsSumToOne) {
  torch::manual_seed(2);
  const IntentConfig c = small_config();
  IntentModule m(c);
  m->eval();
  torch::NoGradGuard ng;
  const IntentOutput o = m->forward(random_streams(c, 7));
  EXPECT_EQ(o.logit.sizes().vec(), (std::vector<int64_t>{7}));
  EXPECT_EQ(o.mu.sizes().vec(), (std::vector<int64_t>{7, c.d_z}));
  EXPECT_EQ(o.logvar.sizes().vec(), (std::vector<int64_t>{7, c.d_z}));
  EXPECT_EQ(o.z0.sizes().vec(), (std::vector<int64_t>{7, 3 * c.d}));
  EXPECT_EQ(o.attn.sizes().vec(), (std::vector<int64_t>{7, 4, 4}));
  EXPECT_LT((o.attn.sum(-1) - 1).abs().max().item<float>(), 1e-6);
}

TEST(IntentModule, EvalModeIsDeterministicAndBatchIndependent) {
  torch::manual_seed(3);
  const IntentConfig c = small_config();
  IntentModule m(c);
  m->eval();
  torch::NoGradGuard ng;
  const auto s = random_streams(c, 6);
  const IntentOutput all = m->forward(s);
  const IntentOutput one =
      m->forward({s[0].slice(0, 2, 3), s[1].slice(0, 2, 3), s[2].slice(0, 2, 3), s[3].slice(0, 2, 3)});
  EXPECT_LT((all.logit[2] - one.logit[0]).abs().item<float>(), 1e-5);
  EXPECT_LT((all.attn[2] - one.attn[0]).abs().max().item<float>(), 1e-6);
}

TEST(IntentModule, KlMatchesClosedFormForAKnownGaussian) {
  // mu = (1, 0), logvar = (0, log 2): KL = 0.5 * [(1 + 1 - 0 - 1) + (2 - 1 - log 2)].
  const torch::Tensor mu = torch::tensor({{1.0f, 0.0f}});
  const torch::Tensor lv = torch::tensor({{0.0f, static_cast<float>(std::log(2.0))}});
  const double expect = 0.5 * (1.0 + (2.0 - 1.0 - std::log(2.0)));
  EXPECT_NEAR(kl_divergence(mu, lv)[0].item<float>(), expect, 1e-6);
}

}  // namespace
}  // namespace curbside::train
