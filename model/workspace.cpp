#include "curbside/model/workspace.hpp"

#include <algorithm>

#include "curbside/model/model.hpp"

namespace curbside {

Result<Workspace> Workspace::create(const Model& model, int max_batch) {
  if (max_batch < 1) return invalid_argument("workspace: max_batch " + std::to_string(max_batch) + " must be >= 1");
  Workspace w;
  const ModelDims& m = model.dims();
  w.dims_ = m;
  w.max_batch_ = max_batch;
  w.chunk_ = std::min(max_batch, kChunkSamples);
  const std::size_t rows = static_cast<std::size_t>(w.chunk_);
  const std::size_t tokens = rows * 4;

  ArenaLayout a;
  std::size_t off_in[4];
  for (int s = 0; s < 4; ++s) {
    w.ld_in_[s] = pad16(m.in[s]);
    off_in[s] = a.reserve(rows * w.ld_in_[s]);
  }
  w.ld_tpg_ = pad16(3 * m.d);
  const auto off_tpg = a.reserve(rows * w.ld_tpg_);
  w.ld_t_ = pad16(m.d);
  const auto off_t = a.reserve(rows * w.ld_t_);
  w.ld_tok_ = pad16(m.d);
  const auto off_x = a.reserve(tokens * w.ld_tok_);
  const auto off_y = a.reserve(tokens * w.ld_tok_);
  const auto off_o = a.reserve(tokens * w.ld_tok_);
  w.ld_qkv_ = pad16(3 * m.d);
  const auto off_qkv = a.reserve(tokens * w.ld_qkv_);
  w.ld_f_ = pad16(m.ff);
  const auto off_f = a.reserve(tokens * w.ld_f_);
  w.ld_z_ = pad16(4 * m.d);
  const auto off_z = a.reserve(rows * w.ld_z_);
  w.ld_zp_ = pad16(3 * m.d + 2 * m.d_z);
  const auto off_zp = a.reserve(rows * w.ld_zp_);
  const int hw[3] = {4 * m.d, 2 * m.d, m.d};
  std::size_t off_h[3];
  for (int k = 0; k < 3; ++k) {
    w.ld_h_[k] = pad16(hw[k]);
    off_h[k] = a.reserve(rows * w.ld_h_[k]);
  }
  w.ld_c1_ = pad16(m.d / 4);
  const auto off_c1 = a.reserve(rows * w.ld_c1_);
  w.ld_c2_ = 16;
  const auto off_c2 = a.reserve(rows * w.ld_c2_);
  const auto off_logit = a.reserve(rows);
  const auto off_kl = a.reserve(rows);
  const auto off_d2 = a.reserve(rows);
  const auto off_d2cc = a.reserve(rows);
  const auto off_attn = a.reserve(rows * 16);
  const auto off_diff = a.reserve(m.d_z);
  const auto off_mu = a.reserve(static_cast<std::size_t>(max_batch) * m.d_z);

  w.arena_ = AlignedBuffer(a.size());
  float* base = w.arena_.data();
  for (int s = 0; s < 4; ++s) w.xin_[s] = base + off_in[s];
  w.tpg_ = base + off_tpg;
  w.t_ = base + off_t;
  w.x_ = base + off_x;
  w.y_ = base + off_y;
  w.o_ = base + off_o;
  w.qkv_ = base + off_qkv;
  w.f_ = base + off_f;
  w.z_ = base + off_z;
  w.zp_ = base + off_zp;
  for (int k = 0; k < 3; ++k) w.h_[k] = base + off_h[k];
  w.c1_ = base + off_c1;
  w.c2_ = base + off_c2;
  w.logit_ = base + off_logit;
  w.kl_ = base + off_kl;
  w.d2_ = base + off_d2;
  w.d2cc_ = base + off_d2cc;
  w.attn_ = base + off_attn;
  w.diff_ = base + off_diff;
  w.mu_ = base + off_mu;
  return w;
}

}  // namespace curbside
