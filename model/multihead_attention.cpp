#include "curbside/model/multihead_attention.hpp"

#include <cmath>

namespace curbside {

void attention_core(const float* qkv, int ld_qkv, int n_samples, int d, int heads, float* o, int ld_o,
                    float* a_avg) noexcept {
  const int dk = d / heads;
  const float scale = 1.0f / std::sqrt(static_cast<float>(dk));
  const float inv_heads = 1.0f / static_cast<float>(heads);
  for (int b = 0; b < n_samples; ++b) {
    const float* base = qkv + static_cast<std::ptrdiff_t>(b) * kTokens * ld_qkv;
    float* ob = o + static_cast<std::ptrdiff_t>(b) * kTokens * ld_o;
    float* ab = a_avg ? a_avg + b * kTokens * kTokens : nullptr;
    if (ab) {
      for (int i = 0; i < kTokens * kTokens; ++i) ab[i] = 0.0f;
    }
    for (int h = 0; h < heads; ++h) {
      const int c0 = h * dk;
      float p[kTokens][kTokens];
      for (int t = 0; t < kTokens; ++t) {
        const float* q = base + t * ld_qkv + c0;
        float mx = -INFINITY;
        for (int u = 0; u < kTokens; ++u) {
          const float* k = base + u * ld_qkv + d + c0;
          float s = 0.0f;
          for (int c = 0; c < dk; ++c) s += q[c] * k[c];
          p[t][u] = s * scale;
          mx = p[t][u] > mx ? p[t][u] : mx;
        }
        float sum = 0.0f;
        for (int u = 0; u < kTokens; ++u) {
          p[t][u] = std::exp(p[t][u] - mx);
          sum += p[t][u];
        }
        const float inv = 1.0f / sum;
        for (int u = 0; u < kTokens; ++u) p[t][u] *= inv;
      }
      for (int t = 0; t < kTokens; ++t) {
        float* out = ob + t * ld_o + c0;
        for (int c = 0; c < dk; ++c) out[c] = 0.0f;
        for (int u = 0; u < kTokens; ++u) {
          const float* v = base + u * ld_qkv + 2 * d + c0;
          const float w = p[t][u];
          for (int c = 0; c < dk; ++c) out[c] += w * v[c];
        }
        if (ab) {
          for (int u = 0; u < kTokens; ++u) ab[t * kTokens + u] += p[t][u] * inv_heads;
        }
      }
    }
  }
}

void multihead_attention_forward(const MultiheadAttention& m, const float* x, int ld, int n_samples, float* qkv,
                                 int ld_qkv, float* o, float* y, Epilogue epilogue, float* a_avg) noexcept {
  const int rows = n_samples * kTokens;
  linear_forward(m.in_proj, x, ld, rows, qkv, ld_qkv, Epilogue::store);
  attention_core(qkv, ld_qkv, n_samples, m.d, m.heads, o, ld, a_avg);
  linear_forward(m.out_proj, o, ld, rows, y, ld, epilogue);
}

}  // namespace curbside
