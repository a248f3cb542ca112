#include "curbside/model/transformer_layer.hpp"

#include "curbside/model/gelu.hpp"
#include "curbside/model/layer_norm.hpp"

namespace curbside {

void transformer_layer_forward(const TransformerLayer& l, float* x, int ld, int n_samples,
                               const TransformerScratch& s) noexcept {
  const int rows = n_samples * kTokens;
  const int d = l.d;
  for (int r = 0; r < rows; ++r) {
    layer_norm(x + static_cast<std::ptrdiff_t>(r) * ld, d, l.ln1_w, l.ln1_b, s.y + static_cast<std::ptrdiff_t>(r) * ld);
  }
  multihead_attention_forward(l.attn, s.y, ld, n_samples, s.qkv, s.ld_qkv, s.o, x, Epilogue::accumulate, nullptr);
  for (int r = 0; r < rows; ++r) {
    layer_norm(x + static_cast<std::ptrdiff_t>(r) * ld, d, l.ln2_w, l.ln2_b, s.y + static_cast<std::ptrdiff_t>(r) * ld);
  }
  linear_forward(l.ff1, s.y, ld, rows, s.f, s.ld_f, Epilogue::store);
  for (int r = 0; r < rows; ++r) gelu_inplace(s.f + static_cast<std::ptrdiff_t>(r) * s.ld_f, l.ff1.out);
  linear_forward(l.ff2, s.f, s.ld_f, rows, x, ld, Epilogue::accumulate);
}

}  // namespace curbside
