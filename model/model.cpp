#include "curbside/model/model.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace curbside {
namespace {

// One linear made of several stacked [out_k, in] parts read by the same input (with optional
// biases; a part without bias contributes zeros).
struct Part {
  const Tensor* w;
  const Tensor* b;  // may be null
};

class Packer {
 public:
  explicit Packer(const TensorMap& t) : t_(t) {}
  const Tensor* get(const std::string& name) const { return &t_.at(name); }

  // Layout pass and fill pass share this code: with base == nullptr only offsets are reserved.
  PackedLinear linear(const std::vector<Part>& parts) {
    const int in = static_cast<int>(parts[0].w->shape[1]);
    int out = 0;
    for (const auto& p : parts) out += static_cast<int>(p.w->shape[0]);
    const auto off_w = layout_.reserve(packed_weight_floats(in, out));
    const auto off_b = layout_.reserve(static_cast<std::size_t>(pad16(out)));
    PackedLinear L;
    L.in = in;
    L.out = out;
    L.out_pad = pad16(out);
    if (base_) {
      std::vector<float> w(static_cast<std::size_t>(out) * in), b(static_cast<std::size_t>(out), 0.0f);
      std::size_t row = 0;
      for (const auto& p : parts) {
        std::memcpy(w.data() + row * in, p.w->data.data(), p.w->data.size() * sizeof(float));
        if (p.b) std::memcpy(b.data() + row, p.b->data.data(), p.b->data.size() * sizeof(float));
        row += static_cast<std::size_t>(p.w->shape[0]);
      }
      pack_linear(w.data(), b.data(), out, in, base_ + off_w, base_ + off_b);
      L.w = base_ + off_w;
      L.b = base_ + off_b;
    }
    return L;
  }
  PackedLinear linear(const std::string& prefix) { return linear({{get(prefix + ".weight"), get(prefix + ".bias")}}); }

  // A plain copy of a tensor (LayerNorm parameters, statistics), optionally from a row offset.
  const float* vec(const std::string& name, std::size_t offset = 0, std::size_t n = 0) {
    const Tensor* t = get(name);
    if (n == 0) n = t->data.size() - offset;
    const auto off = layout_.reserve(n);
    if (!base_) return nullptr;
    std::memcpy(base_ + off, t->data.data() + offset, n * sizeof(float));
    return base_ + off;
  }

  void start_fill(float* base) {
    base_ = base;
    layout_ = ArenaLayout();
  }
  std::size_t size() const { return layout_.size(); }

 private:
  const TensorMap& t_;
  ArenaLayout layout_;
  float* base_ = nullptr;
};

}  // namespace

Result<std::shared_ptr<const Model>> Model::from_bundle(const Bundle& bundle) {
  CURBSIDE_RETURN_IF_ERROR(check_bundle(bundle));
  std::shared_ptr<Model> m(new Model());
  m->config_ = bundle.config;
  m->schema_ = bundle.schema;
  m->pairs_ = bundle.schema.pairs();
  const ModelDims& dm = m->config_.dims;
  const int d = dm.d;

  Packer pk(bundle.tensors);
  auto build = [&]() {
    for (int s = 0; s < kNumStreams; ++s) {
      const std::string sn = short_name(static_cast<Stream>(s));
      const std::string p = "enc." + sn + ".";
      HighwayEncoder& e = m->enc_[s];
      e.d = d;
      e.tpg = pk.linear({{pk.get(p + "t1.weight"), pk.get(p + "t1.bias")},
                         {pk.get(p + "p.weight"), pk.get(p + "p.bias")},
                         {pk.get(p + "g.weight"), pk.get(p + "g.bias")}});
      e.ln_w = pk.vec(p + "ln.weight");
      e.ln_b = pk.vec(p + "ln.bias");
      e.t2 = pk.linear(p + "t2");
      e.emb = pk.vec("stream_emb", static_cast<std::size_t>(s) * d, d);
      m->median_[s] = pk.vec("scaler." + sn + ".median");
      m->iqr_[s] = pk.vec("scaler." + sn + ".iqr");
    }
    m->layers_.assign(static_cast<std::size_t>(dm.layers), TransformerLayer());
    for (int l = 0; l < dm.layers; ++l) {
      const std::string p = "layers." + std::to_string(l) + ".";
      TransformerLayer& L = m->layers_[l];
      L.d = d;
      L.ln1_w = pk.vec(p + "ln1.weight");
      L.ln1_b = pk.vec(p + "ln1.bias");
      L.attn.d = d;
      L.attn.heads = dm.heads;
      L.attn.in_proj = pk.linear({{pk.get(p + "attn.in_proj_weight"), pk.get(p + "attn.in_proj_bias")}});
      L.attn.out_proj = pk.linear(p + "attn.out_proj");
      L.ln2_w = pk.vec(p + "ln2.weight");
      L.ln2_b = pk.vec(p + "ln2.bias");
      L.ff1 = pk.linear(p + "ff1");
      L.ff2 = pk.linear(p + "ff2");
    }
    m->xattn_.d = d;
    m->xattn_.heads = dm.heads;
    m->xattn_.in_proj = pk.linear({{pk.get("xattn.in_proj_weight"), pk.get("xattn.in_proj_bias")}});
    m->xattn_.out_proj = pk.linear("xattn.out_proj");
    m->z_proj_ = pk.linear({{pk.get("head.l0.weight"), pk.get("head.l0.bias")},
                            {pk.get("vae.mu.weight"), pk.get("vae.mu.bias")},
                            {pk.get("vae.lv.weight"), pk.get("vae.lv.bias")}});
    ClassificationHead& h = m->head_;
    h.d = d;
    h.ln0_w = pk.vec("head.ln0.weight");
    h.ln0_b = pk.vec("head.ln0.bias");
    for (int k = 0; k < 3; ++k) {
      const std::string i = std::to_string(k + 1);
      h.rq[k] = pk.linear({{pk.get("head.r" + i + ".weight"), pk.get("head.r" + i + ".bias")},
                           {pk.get("head.q" + i + ".weight"), nullptr}});
      h.ln_w[k] = pk.vec("head.ln" + i + ".weight");
      h.ln_b[k] = pk.vec("head.ln" + i + ".bias");
    }
    h.c1 = pk.linear("head.c1");
    h.c2 = pk.linear("head.c2");
    UncertaintyHead& u = m->uncertainty_;
    u.d_z = dm.d_z;
    u.mean = pk.vec("maha.mean");
    u.precision = pk.vec("maha.precision");
    u.class_means = pk.vec("maha.class_means");
    u.class_precision = pk.vec("maha.class_precision");
  };
  build();  // layout pass
  m->arena_ = AlignedBuffer(pk.size());
  pk.start_fill(m->arena_.data());
  build();  // fill pass
  for (int s = 0; s < kNumStreams; ++s) {
    float* iqr = const_cast<float*>(m->iqr_[s]);  // our own arena, still under construction
    for (int i = 0; i < dm.in[s]; ++i) {
      if (iqr[i] == 0.0f) iqr[i] = 1.0f;
    }
  }
  return std::shared_ptr<const Model>(std::move(m));
}

Result<std::shared_ptr<const Model>> Model::load(const std::string& bundle_dir) {
  auto b = load_bundle(bundle_dir);
  if (!b) return b.status();
  return from_bundle(*b);
}

bool Model::prepare_row(const RawSample& s, Workspace& ws, int r, InputError* error) const noexcept {
  const float* raw[3] = {s.attention, s.positional, s.situational};
  const int n[3] = {s.n_attention, s.n_positional, s.n_situational};
  const ModelDims& dm = config_.dims;
  // Per raw stream: size, then each value finite and within kMaxScaledInput IQRs of the median;
  // the RobustScaler's output (MODEL.md §1) is written as it is checked.
  for (int st = 0; st < kNumRawStreams; ++st) {
    if (n[st] != dm.in[st] || raw[st] == nullptr) {
      error->problem = InputProblem::wrong_size;
      error->stream = static_cast<Stream>(st);
      error->got = raw[st] == nullptr ? 0 : n[st];
      error->expected = dm.in[st];
      return false;
    }
    float* x = ws.xin_[st] + static_cast<std::ptrdiff_t>(r) * ws.ld_in_[st];
    for (int i = 0; i < n[st]; ++i) {
      const float v = raw[st][i];
      if (!std::isfinite(v)) {
        error->problem = InputProblem::non_finite;
        error->stream = static_cast<Stream>(st);
        error->index = i;
        error->value = v;
        return false;
      }
      const float scaled = (v - median_[st][i]) / iqr_[st][i];
      if (!(std::fabs(scaled) <= kMaxScaledInput)) {
        error->problem = InputProblem::out_of_range;
        error->stream = static_cast<Stream>(st);
        error->index = i;
        error->value = v;
        error->scaled = scaled;
        error->bound = kMaxScaledInput;
        return false;
      }
      x[i] = scaled;
    }
  }
  // Interactions on raw values (MODEL.md §1), then their own RobustScaler. Not range-checked:
  // with every factor within K IQRs a product can overflow only for a scaler iqr beyond ~1e16,
  // and a non-finite output is caught after the forward pass (reject_non_finite_output).
  float* xi = ws.xin_[3] + static_cast<std::ptrdiff_t>(r) * ws.ld_in_[3];
  for (int k = 0; k < dm.in[3]; ++k) {
    const FeaturePair& p = pairs_[k];
    const float v = raw[static_cast<int>(p.u_stream)][p.u_index] * raw[static_cast<int>(p.v_stream)][p.v_index];
    if (!std::isfinite(v)) {
      error->problem = InputProblem::non_finite;
      error->stream = Stream::interaction;
      error->index = k;
      error->value = v;
      return false;
    }
    xi[k] = (v - median_[3][k]) / iqr_[3][k];
  }
  return true;
}

void Model::forward_chunk(const RawSample* samples, int rows, Workspace& ws, PedestrianOutput* out,
                          float* mu_out) const noexcept {
  const ModelDims& dm = config_.dims;
  const int d = dm.d;
  const Calibration& cal = config_.calibration;
  const UncertaintyReference& unc = config_.uncertainty;

  // §1 inputs. A rejected row is computed on zeros (keeps the batch dense) and overwritten below.
  for (int r = 0; r < rows; ++r) {
    out[r].error = InputError();
    if (prepare_row(samples[r], ws, r, &out[r].error)) {
      out[r].status = ErrorCode::ok;
    } else {
      out[r].status = ErrorCode::invalid_argument;
      for (int s = 0; s < kNumStreams; ++s) {
        std::memset(ws.xin_[s] + static_cast<std::ptrdiff_t>(r) * ws.ld_in_[s], 0, sizeof(float) * ws.ld_in_[s]);
      }
    }
  }
  // §2 encoders: stream s writes token s of every sample (row 4b + s of X).
  for (int s = 0; s < kNumStreams; ++s) {
    highway_encoder_forward(enc_[s], ws.xin_[s], ws.ld_in_[s], rows, ws.tpg_, ws.ld_tpg_, ws.t_, ws.ld_t_,
                            ws.x_ + static_cast<std::ptrdiff_t>(s) * ws.ld_tok_, kTokens * ws.ld_tok_);
  }
  // §3 transformer layers.
  const TransformerScratch scratch{ws.y_, ws.qkv_, ws.ld_qkv_, ws.o_, ws.f_, ws.ld_f_};
  for (const TransformerLayer& layer : layers_) transformer_layer_forward(layer, ws.x_, ws.ld_tok_, rows, scratch);
  // §4 cross-stream attention (no residual, no LN): Z into y_, then z = flatten(Z).
  multihead_attention_forward(xattn_, ws.x_, ws.ld_tok_, rows, ws.qkv_, ws.ld_qkv_, ws.o_, ws.y_, Epilogue::store,
                              ws.attn_);
  for (int r = 0; r < rows; ++r) {
    float* z = ws.z_ + static_cast<std::ptrdiff_t>(r) * ws.ld_z_;
    for (int t = 0; t < kTokens; ++t) {
      std::memcpy(z + t * d, ws.y_ + static_cast<std::ptrdiff_t>(kTokens * r + t) * ws.ld_tok_, sizeof(float) * d);
    }
  }
  // §5, §6: [l0 z | mu | logvar] in one product, then the two heads.
  linear_forward(z_proj_, ws.z_, ws.ld_z_, rows, ws.zp_, ws.ld_zp_, Epilogue::store);
  HeadScratch hs;
  for (int k = 0; k < 3; ++k) {
    hs.h[k] = ws.h_[k];
    hs.ld_h[k] = ws.ld_h_[k];
  }
  hs.c1 = ws.c1_;
  hs.ld_c1 = ws.ld_c1_;
  hs.c2 = ws.c2_;
  hs.ld_c2 = ws.ld_c2_;
  const float* mu = ws.zp_ + 3 * d;
  const float* logvar = mu + dm.d_z;
  // The uncertainty head first: the classification head overwrites columns [0,3d) only, but
  // reading mu before is the simpler invariant.
  uncertainty_head_forward(uncertainty_, mu, logvar, ws.ld_zp_, rows, ws.diff_, ws.kl_, ws.d2_, ws.d2cc_);
  if (mu_out) {
    for (int r = 0; r < rows; ++r) {
      std::memcpy(mu_out + static_cast<std::ptrdiff_t>(r) * dm.d_z, mu + static_cast<std::ptrdiff_t>(r) * ws.ld_zp_,
                  sizeof(float) * dm.d_z);
    }
  }
  classification_head_forward(head_, ws.zp_, ws.ld_zp_, rows, hs, ws.logit_);

  for (int r = 0; r < rows; ++r) {
    PedestrianOutput& o = out[r];
    if (o.status != ErrorCode::ok) {
      set_rejected_outputs(o);
      continue;
    }
    const float logit = ws.logit_[r];
    o.logit = logit;
    o.p_raw = 1.0f / (1.0f + std::exp(-logit));
    o.p_cal = 1.0f / (1.0f + std::exp(-logit / cal.tau));
    o.crossing = o.p_cal >= cal.threshold;
    o.confidence = o.p_cal > 1.0f - o.p_cal ? o.p_cal : 1.0f - o.p_cal;
    // KL saturates: far out of distribution exp(logvar) overflows float and KL is +inf, which
    // says "as uncertain as it gets"; the largest float says the same and stays finite
    // (kl_score is 1 either way, as LibTorch's sigmoid(inf)).
    o.kl = ws.kl_[r] > std::numeric_limits<float>::max() ? std::numeric_limits<float>::max() : ws.kl_[r];
    o.kl_score = 1.0f / (1.0f + std::exp(-o.kl));
    o.d2 = ws.d2_[r];
    o.d2_cc = ws.d2cc_[r];
    // Percentiles of the reference distributions, then the two abstain reasons (docs/model.md,
    // "Uncertainty"): out of distribution (MODEL.md §6) wins over ambiguous.
    o.kl_percentile = unc.kl.percentile(o.kl);
    o.d2_percentile = unc.d2.percentile(o.d2);
    o.d2_cc_percentile = unc.d2_cc.percentile(o.d2_cc);
    if (o.d2_cc > cal.abstain_threshold) {
      o.reason = AbstainReason::out_of_distribution;
    } else if (std::fabs(o.p_cal - cal.threshold) < unc.ambiguity_margin) {
      o.reason = AbstainReason::ambiguous;
    } else {
      o.reason = AbstainReason::none;
    }
    o.abstain = o.reason != AbstainReason::none;
    std::memcpy(o.attention, ws.attn_ + r * 16, sizeof(o.attention));
    // Never ok with a NaN or an infinity (an input far out of distribution can still overflow
    // float elsewhere): such a row is answered internal / non_finite_output.
    (void)reject_non_finite_output(o);
  }
}

ErrorCode Model::infer(const RawSample* samples, int n, Workspace& ws, PedestrianOutput* out,
                       const InferOptions& options) const noexcept {
  if (n < 0 || n > ws.max_batch_ || !(ws.dims_ == config_.dims)) return ErrorCode::invalid_argument;
  if (n > 0 && (samples == nullptr || out == nullptr)) return ErrorCode::invalid_argument;
  for (int c0 = 0; c0 < n; c0 += ws.chunk_) {
    const int rows = n - c0 < ws.chunk_ ? n - c0 : ws.chunk_;
    float* mu_out = options.want_mu ? ws.mu_ + static_cast<std::ptrdiff_t>(c0) * config_.dims.d_z : nullptr;
    forward_chunk(samples + c0, rows, ws, out + c0, mu_out);
  }
  return ErrorCode::ok;
}

}  // namespace curbside
