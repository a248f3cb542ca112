#include "curbside/train/intent_module.hpp"

#include <cmath>

#include "curbside/model/feature_schema.hpp"

namespace curbside::train {
namespace {

namespace F = torch::nn::functional;

torch::Tensor gelu_erf(const torch::Tensor& x) {
  return F::gelu(x, F::GELUFuncOptions().approximate("none"));  // exact erf form
}

torch::nn::LayerNorm layer_norm(int n) {
  return torch::nn::LayerNorm(torch::nn::LayerNormOptions({n}).eps(1e-5).elementwise_affine(true));
}

torch::nn::Linear linear(int in, int out, bool bias = true) {
  return torch::nn::Linear(torch::nn::LinearOptions(in, out).bias(bias));
}

}  // namespace

SelfAttentionImpl::SelfAttentionImpl(int d, int heads) : d_(d), heads_(heads) {
  TORCH_CHECK(d % heads == 0, "d must be divisible by heads");
  // Initialisation as torch.nn.MultiheadAttention: xavier-uniform in_proj, zero biases.
  in_proj_weight = register_parameter("in_proj_weight", torch::empty({3 * d, d}));
  in_proj_bias = register_parameter("in_proj_bias", torch::zeros({3 * d}));
  out_proj = register_module("out_proj", linear(d, d));
  torch::nn::init::xavier_uniform_(in_proj_weight);
  torch::nn::init::zeros_(out_proj->bias);
}

std::pair<torch::Tensor, torch::Tensor> SelfAttentionImpl::forward(const torch::Tensor& x) {
  const int64_t b = x.size(0), t = x.size(1), dk = d_ / heads_;
  const auto qkv = F::linear(x, in_proj_weight, in_proj_bias).chunk(3, /*dim=*/-1);
  auto split = [&](const torch::Tensor& y) { return y.reshape({b, t, heads_, dk}).transpose(1, 2); };
  const torch::Tensor q = split(qkv[0]), k = split(qkv[1]), v = split(qkv[2]);  // [B, h, T, dk]
  const torch::Tensor scores = torch::matmul(q, k.transpose(-2, -1)) / std::sqrt(static_cast<double>(dk));
  const torch::Tensor w = torch::softmax(scores, /*dim=*/-1);  // [B, h, T, T]
  const torch::Tensor o = torch::matmul(w, v).transpose(1, 2).reshape({b, t, d_});
  return {out_proj(o), w.mean(/*dim=*/1)};
}

HighwayEncoderImpl::HighwayEncoderImpl(int in, int d) {
  t1 = register_module("t1", linear(in, d));
  ln = register_module("ln", layer_norm(d));
  t2 = register_module("t2", linear(d, d));
  p = register_module("p", linear(in, d));
  g = register_module("g", linear(in, d));
}

torch::Tensor HighwayEncoderImpl::forward(const torch::Tensor& x) {
  const torch::Tensor t = t2(gelu_erf(ln(t1(x))));
  const torch::Tensor gate = torch::sigmoid(g(x));
  return gate * t + (1 - gate) * p(x);
}

EncoderLayerImpl::EncoderLayerImpl(int d, int heads, int ff, double dropout) {
  ln1 = register_module("ln1", layer_norm(d));
  attn = register_module("attn", SelfAttention(d, heads));
  ln2 = register_module("ln2", layer_norm(d));
  ff1 = register_module("ff1", linear(d, ff));
  ff2 = register_module("ff2", linear(ff, d));
  drop = register_module("drop", torch::nn::Dropout(dropout));
}

torch::Tensor EncoderLayerImpl::forward(const torch::Tensor& x) {
  torch::Tensor y = x + drop(attn(ln1(x)).first);
  return y + drop(ff2(drop(gelu_erf(ff1(ln2(y))))));
}

HeadImpl::HeadImpl(int d, double dropout) {
  l0 = register_module("l0", linear(4 * d, 3 * d));
  ln0 = register_module("ln0", layer_norm(3 * d));
  r1 = register_module("r1", linear(3 * d, 2 * d));
  ln1 = register_module("ln1", layer_norm(2 * d));
  q1 = register_module("q1", linear(3 * d, 2 * d, /*bias=*/false));
  r2 = register_module("r2", linear(2 * d, d));
  ln2 = register_module("ln2", layer_norm(d));
  q2 = register_module("q2", linear(2 * d, d, /*bias=*/false));
  r3 = register_module("r3", linear(d, d / 2));
  ln3 = register_module("ln3", layer_norm(d / 2));
  q3 = register_module("q3", linear(d, d / 2, /*bias=*/false));
  c1 = register_module("c1", linear(d / 2, d / 4));
  c2 = register_module("c2", linear(d / 4, 1));
  drop = register_module("drop", torch::nn::Dropout(dropout));
}

std::pair<torch::Tensor, torch::Tensor> HeadImpl::forward(const torch::Tensor& z) {
  const torch::Tensor z0 = gelu_erf(ln0(l0(z)));
  const torch::Tensor a0 = drop(z0);
  const torch::Tensor z1 = drop(gelu_erf(ln1(r1(a0))) + q1(a0));
  const torch::Tensor z2 = drop(gelu_erf(ln2(r2(z1))) + q2(z1));
  const torch::Tensor z3 = drop(gelu_erf(ln3(r3(z2))) + q3(z2));
  const torch::Tensor logit = c2(gelu_erf(c1(z3))).squeeze(-1);
  return {logit, z0};
}

IntentModuleImpl::IntentModuleImpl(const IntentConfig& config) : config_(config) {
  TORCH_CHECK(config.d % 4 == 0, "d must be divisible by 4");
  enc = register_module("enc", torch::nn::ModuleDict());
  for (int j = 0; j < kNumStreams; ++j) {
    TORCH_CHECK(config.in_dim[j] > 0, "in_dim of every stream must be positive");
    enc->update({{short_name(static_cast<Stream>(j)), HighwayEncoder(config.in_dim[j], config.d).ptr()}});
  }
  stream_emb = register_parameter("stream_emb", torch::randn({4, config.d}) * 0.02);
  layers = register_module("layers", torch::nn::ModuleList());
  for (int l = 0; l < config.layers; ++l) {
    layers->push_back(EncoderLayer(config.d, config.heads, config.ff, config.dropout));
  }
  xattn = register_module("xattn", SelfAttention(config.d, config.heads));
  head = register_module("head", Head(config.d, config.dropout));
  vae = register_module("vae", torch::nn::ModuleDict());
  vae->update({{"mu", linear(4 * config.d, config.d_z).ptr()}, {"lv", linear(4 * config.d, config.d_z).ptr()}});
}

IntentOutput IntentModuleImpl::forward(const std::array<torch::Tensor, 4>& streams) {
  std::vector<torch::Tensor> tokens;
  tokens.reserve(kNumStreams);
  for (int j = 0; j < kNumStreams; ++j) {
    auto* e = enc[short_name(static_cast<Stream>(j))]->as<HighwayEncoderImpl>();
    tokens.push_back(e->forward(streams[j]) + stream_emb[j]);
  }
  torch::Tensor x = torch::stack(tokens, /*dim=*/1);  // [B, 4, d]
  for (const auto& layer : *layers) x = layer->as<EncoderLayerImpl>()->forward(x);
  auto [zx, a] = xattn(x);
  const torch::Tensor z = zx.reshape({zx.size(0), 4 * config_.d});  // token-major flatten
  auto [logit, z0] = head(z);
  IntentOutput out;
  out.logit = logit;
  out.z0 = z0;
  out.attn = a;
  out.mu = vae["mu"]->as<torch::nn::LinearImpl>()->forward(z);
  out.logvar = vae["lv"]->as<torch::nn::LinearImpl>()->forward(z);
  return out;
}

torch::Tensor kl_divergence(const torch::Tensor& mu, const torch::Tensor& logvar) {
  return -0.5 * (1 + logvar - mu.pow(2) - logvar.exp()).sum(-1);
}

}  // namespace curbside::train
