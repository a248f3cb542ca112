// The crossing-intent model of MODEL.md §2–§6 as a LibTorch module (training side). Parameter
// names are the §8 tensor names: named_parameters() yields "enc.att.t1.weight",
// "layers.0.attn.in_proj_weight", "xattn.in_proj_weight", "head.l0.weight", "vae.mu.weight", ...
//   IntentConfig c; c.in_dim = {12, 20, 40, 8};
//   IntentModule m(c);
//   IntentOutput o = m->forward({att, pos, sit, inter});   // scaled streams, each [B, n_s]
// Thread safety: a module is used by one thread at a time (training mutates it); forward in
// eval mode on a const-shared module from several threads is safe as in LibTorch generally.
#pragma once

#include <array>
#include <string>

#include <torch/torch.h>

namespace curbside::train {

struct IntentConfig {
  int d = 128;     // hidden size
  int heads = 4;   // attention heads (d % heads == 0)
  int layers = 2;  // pre-norm encoder layers
  int ff = 512;    // feed-forward width (4d by default)
  int d_z = 32;    // latent size of the uncertainty head
  double dropout = 0.1;
  std::array<int, 4> in_dim = {0, 0, 0, 0};  // widths of the a, p, s, i streams
};

// Outputs of one forward pass (MODEL.md §4–§6).
struct IntentOutput {
  torch::Tensor logit;   // [B]
  torch::Tensor mu;      // [B, d_z]
  torch::Tensor logvar;  // [B, d_z]
  torch::Tensor z0;      // [B, 3d] pre-classification features (for L_div)
  torch::Tensor attn;    // [B, 4, 4] cross-stream attention averaged over heads
};

// Standard scaled dot-product multi-head self-attention with PyTorch's parameter layout:
// in_proj_weight [3d, d] (rows q, k, v), in_proj_bias [3d], out_proj Linear(d -> d).
class SelfAttentionImpl : public torch::nn::Module {
 public:
  SelfAttentionImpl(int d, int heads);
  // x [B, T, d] -> (out [B, T, d], weights averaged over heads [B, T, T]).
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& x);

  torch::Tensor in_proj_weight, in_proj_bias;
  torch::nn::Linear out_proj{nullptr};

 private:
  int d_, heads_;
};
TORCH_MODULE(SelfAttention);

// Highway encoder of one stream (MODEL.md §2), without the stream embedding.
class HighwayEncoderImpl : public torch::nn::Module {
 public:
  HighwayEncoderImpl(int in, int d);
  torch::Tensor forward(const torch::Tensor& x);

  torch::nn::Linear t1{nullptr}, t2{nullptr}, p{nullptr}, g{nullptr};
  torch::nn::LayerNorm ln{nullptr};
};
TORCH_MODULE(HighwayEncoder);

// One pre-norm transformer layer (MODEL.md §3).
class EncoderLayerImpl : public torch::nn::Module {
 public:
  EncoderLayerImpl(int d, int heads, int ff, double dropout);
  torch::Tensor forward(const torch::Tensor& x);

  torch::nn::LayerNorm ln1{nullptr}, ln2{nullptr};
  SelfAttention attn{nullptr};
  torch::nn::Linear ff1{nullptr}, ff2{nullptr};
  torch::nn::Dropout drop{nullptr};
};
TORCH_MODULE(EncoderLayer);

// Residual classification head (MODEL.md §5).
class HeadImpl : public torch::nn::Module {
 public:
  HeadImpl(int d, double dropout);
  // Returns (logit [B], z0 [B, 3d]).
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& z);

  torch::nn::Linear l0{nullptr}, r1{nullptr}, q1{nullptr}, r2{nullptr}, q2{nullptr};
  torch::nn::Linear r3{nullptr}, q3{nullptr}, c1{nullptr}, c2{nullptr};
  torch::nn::LayerNorm ln0{nullptr}, ln1{nullptr}, ln2{nullptr}, ln3{nullptr};
  torch::nn::Dropout drop{nullptr};
};
TORCH_MODULE(Head);

class IntentModuleImpl : public torch::nn::Module {
 public:
  explicit IntentModuleImpl(const IntentConfig& config);
  // streams: scaled a, p, s, i, each [B, in_dim[j]] float32.
  IntentOutput forward(const std::array<torch::Tensor, 4>& streams);
  const IntentConfig& config() const noexcept { return config_; }

  torch::nn::ModuleDict enc{nullptr};  // "att", "pos", "sit", "int" -> HighwayEncoder
  torch::Tensor stream_emb;            // [4, d], rows a, p, s, i
  torch::nn::ModuleList layers{nullptr};
  SelfAttention xattn{nullptr};
  Head head{nullptr};
  torch::nn::ModuleDict vae{nullptr};  // "mu", "lv" -> Linear(4d -> d_z)

 private:
  IntentConfig config_;
};
TORCH_MODULE(IntentModule);

// KL(N(mu, exp(logvar)) || N(0, I)) per sample (MODEL.md §6), [B].
torch::Tensor kl_divergence(const torch::Tensor& mu, const torch::Tensor& logvar);

}  // namespace curbside::train
