// Per-thread scratch memory of the engine: every activation buffer of one forward pass, carved
// out of ONE 64-byte aligned arena sized at start-up. infer() never allocates.
// The batch is processed in chunks of kChunkSamples pedestrians (activations of a chunk stay in
// L2), so the arena size depends on min(max_batch, kChunkSamples), plus d_z floats per
// pedestrian of max_batch for mu.
//   auto ws = Workspace::create(*model, 256);   // Result<Workspace>; log ws->bytes() once
//   model->infer(samples, n, *ws, outputs);
// Thread safety: one Workspace per thread; never share one between concurrent infer() calls.
#pragma once

#include <cstddef>

#include "curbside/base/status.hpp"
#include "curbside/model/aligned_buffer.hpp"
#include "curbside/model/model_config.hpp"

namespace curbside {

class Model;

inline constexpr int kChunkSamples = 32;

class Workspace {
 public:
  // invalid_argument if max_batch < 1.
  static Result<Workspace> create(const Model& model, int max_batch);

  int max_batch() const noexcept { return max_batch_; }
  std::size_t bytes() const noexcept { return arena_.bytes(); }
  // mu of pedestrian b of the last infer() called with want_mu (d_z floats).
  const float* mu(int b) const noexcept { return mu_ + static_cast<std::ptrdiff_t>(b) * dims_.d_z; }

 private:
  friend class Model;
  Workspace() = default;

  ModelDims dims_;
  int max_batch_ = 0;
  int chunk_ = 0;  // rows of every per-sample buffer; tokens = 4·chunk_
  AlignedBuffer arena_;

  // Leading dimensions (floats, multiples of 16) and buffers. Names follow MODEL.md.
  int ld_in_[4] = {};
  float* xin_[4] = {};  // scaled streams a, p, s, i
  int ld_tpg_ = 0;
  float* tpg_ = nullptr;  // encoder [t1 | p | g]
  int ld_t_ = 0;
  float* t_ = nullptr;  // encoder T(x)
  int ld_tok_ = 0;
  float* x_ = nullptr;  // token states X, 4 rows per sample
  float* y_ = nullptr;  // LN output; later Z = MHA_x output
  float* o_ = nullptr;  // attention heads before out_proj
  int ld_qkv_ = 0;
  float* qkv_ = nullptr;
  int ld_f_ = 0;
  float* f_ = nullptr;  // feed-forward hidden
  int ld_z_ = 0;
  float* z_ = nullptr;  // flatten(Z), 4d per sample
  int ld_zp_ = 0;
  float* zp_ = nullptr;  // [l0 z | mu | logvar]
  int ld_h_[3] = {};
  float* h_[3] = {};  // head blocks [r_k | q_k]
  int ld_c1_ = 0;
  float* c1_ = nullptr;
  int ld_c2_ = 0;
  float* c2_ = nullptr;
  float* logit_ = nullptr;
  float* kl_ = nullptr;
  float* d2_ = nullptr;
  float* d2cc_ = nullptr;
  float* attn_ = nullptr;  // 16 per sample
  float* diff_ = nullptr;  // d_z
  float* mu_ = nullptr;    // max_batch × d_z
};

}  // namespace curbside
