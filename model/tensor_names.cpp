#include "curbside/model/tensor_names.hpp"

namespace curbside {

int64_t TensorSpec::numel() const noexcept {
  int64_t n = 1;
  for (int64_t s : shape) n *= s;
  return n;
}

std::vector<TensorSpec> expected_tensors(const ModelDims& m) {
  const int64_t d = m.d, ff = m.ff, dz = m.d_z;
  std::vector<TensorSpec> t;
  auto add = [&t](std::string name, std::vector<int64_t> shape) { t.push_back({std::move(name), std::move(shape)}); };

  // §2 highway encoders.
  for (int s = 0; s < kNumStreams; ++s) {
    const std::string p = std::string("enc.") + short_name(static_cast<Stream>(s)) + ".";
    const int64_t in = m.in[s];
    add(p + "t1.weight", {d, in});
    add(p + "t1.bias", {d});
    add(p + "ln.weight", {d});
    add(p + "ln.bias", {d});
    add(p + "t2.weight", {d, d});
    add(p + "t2.bias", {d});
    add(p + "p.weight", {d, in});
    add(p + "p.bias", {d});
    add(p + "g.weight", {d, in});
    add(p + "g.bias", {d});
  }
  add("stream_emb", {kNumStreams, d});

  // §3 transformer layers.
  for (int l = 0; l < m.layers; ++l) {
    const std::string p = "layers." + std::to_string(l) + ".";
    add(p + "ln1.weight", {d});
    add(p + "ln1.bias", {d});
    add(p + "attn.in_proj_weight", {3 * d, d});
    add(p + "attn.in_proj_bias", {3 * d});
    add(p + "attn.out_proj.weight", {d, d});
    add(p + "attn.out_proj.bias", {d});
    add(p + "ln2.weight", {d});
    add(p + "ln2.bias", {d});
    add(p + "ff1.weight", {ff, d});
    add(p + "ff1.bias", {ff});
    add(p + "ff2.weight", {d, ff});
    add(p + "ff2.bias", {d});
  }

  // §4 cross-stream attention.
  add("xattn.in_proj_weight", {3 * d, d});
  add("xattn.in_proj_bias", {3 * d});
  add("xattn.out_proj.weight", {d, d});
  add("xattn.out_proj.bias", {d});

  // §5 classification head.
  add("head.l0.weight", {3 * d, 4 * d});
  add("head.l0.bias", {3 * d});
  add("head.ln0.weight", {3 * d});
  add("head.ln0.bias", {3 * d});
  add("head.r1.weight", {2 * d, 3 * d});
  add("head.r1.bias", {2 * d});
  add("head.ln1.weight", {2 * d});
  add("head.ln1.bias", {2 * d});
  add("head.q1.weight", {2 * d, 3 * d});
  add("head.r2.weight", {d, 2 * d});
  add("head.r2.bias", {d});
  add("head.ln2.weight", {d});
  add("head.ln2.bias", {d});
  add("head.q2.weight", {d, 2 * d});
  add("head.r3.weight", {d / 2, d});
  add("head.r3.bias", {d / 2});
  add("head.ln3.weight", {d / 2});
  add("head.ln3.bias", {d / 2});
  add("head.q3.weight", {d / 2, d});
  add("head.c1.weight", {d / 4, d / 2});
  add("head.c1.bias", {d / 4});
  add("head.c2.weight", {1, d / 4});
  add("head.c2.bias", {1});

  // §6 uncertainty heads and Mahalanobis statistics.
  add("vae.mu.weight", {dz, 4 * d});
  add("vae.mu.bias", {dz});
  add("vae.lv.weight", {dz, 4 * d});
  add("vae.lv.bias", {dz});
  add("maha.mean", {dz});
  add("maha.precision", {dz, dz});
  add("maha.class_means", {2, dz});
  add("maha.class_precision", {dz, dz});

  // §1 RobustScaler statistics, one per stream (interaction included).
  for (int s = 0; s < kNumStreams; ++s) {
    const std::string p = std::string("scaler.") + short_name(static_cast<Stream>(s)) + ".";
    add(p + "median", {m.in[s]});
    add(p + "iqr", {m.in[s]});
  }
  return t;
}

int64_t parameter_count(const ModelDims& dims) {
  int64_t n = 0;
  for (const auto& t : expected_tensors(dims)) {
    if (t.name.rfind("maha.", 0) == 0 || t.name.rfind("scaler.", 0) == 0) continue;
    n += t.numel();
  }
  return n;
}

}  // namespace curbside
