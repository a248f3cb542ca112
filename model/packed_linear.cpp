#include "curbside/model/packed_linear.hpp"

#include <algorithm>

#include "curbside/model/aligned_buffer.hpp"

namespace curbside {
namespace {

// One native SIMD register (GCC vector extension, no intrinsics, so the same code builds for every
// CURBSIDE_ARCH). It must be the native width: a 64-byte vector type on AVX2 is lowered through
// the stack and made the x86-64-v3 build 13× slower.
#if defined(__AVX512F__)
typedef float vn __attribute__((vector_size(64)));
#elif defined(__AVX__)
typedef float vn __attribute__((vector_size(32)));
#else
typedef float vn __attribute__((vector_size(16)));
#endif
constexpr int kLanes = static_cast<int>(sizeof(vn) / sizeof(float));
static_assert(16 % kLanes == 0, "a 16-float block is a whole number of registers");

constexpr int kPanel = kPanelVecs * 16;

inline int panel_width(int out_pad, int p) noexcept { return std::min(kPanel, out_pad - p * kPanel); }

// One R × (16·NB) tile of y over the full k range: R·NV accumulators stay in registers; each k
// step loads NV weight registers and broadcasts R inputs.
template <int R, int NB>
inline void tile(const float* __restrict x, int ldx, int in, const float* __restrict wp, int width,
                 const float* __restrict b, float* __restrict y, int ldy, Epilogue epilogue) noexcept {
  constexpr int NV = NB * 16 / kLanes;
  vn acc[R][NV];
  for (int v = 0; v < NV; ++v) {
    const vn bv = *reinterpret_cast<const vn*>(b + kLanes * v);
    for (int r = 0; r < R; ++r) {
      acc[r][v] = bv;
      if (epilogue == Epilogue::accumulate) acc[r][v] += *reinterpret_cast<const vn*>(y + r * ldy + kLanes * v);
    }
  }
  for (int k = 0; k < in; ++k) {
    const float* wk = wp + static_cast<std::ptrdiff_t>(k) * width;
    vn w[NV];
    for (int v = 0; v < NV; ++v) w[v] = *reinterpret_cast<const vn*>(wk + kLanes * v);
    for (int r = 0; r < R; ++r) {
      const float xs = x[r * ldx + k];
      for (int v = 0; v < NV; ++v) acc[r][v] += xs * w[v];
    }
  }
  for (int r = 0; r < R; ++r) {
    for (int v = 0; v < NV; ++v) *reinterpret_cast<vn*>(y + r * ldy + kLanes * v) = acc[r][v];
  }
}

template <int NV>
void panel_rows(const float* x, int ldx, int in, int rows, const float* wp, int width, const float* b, float* y,
                int ldy, Epilogue e) noexcept {
  int r = 0;
  for (; r + kTileRows <= rows; r += kTileRows) {
    tile<kTileRows, NV>(x + r * ldx, ldx, in, wp, width, b, y + r * ldy, ldy, e);
  }
  const float* xr = x + r * ldx;
  float* yr = y + r * ldy;
  switch (rows - r) {  // the remainder, < kTileRows
    case 0:
      break;
    case 1:
      tile<1, NV>(xr, ldx, in, wp, width, b, yr, ldy, e);
      break;
    case 2:
      tile<2, NV>(xr, ldx, in, wp, width, b, yr, ldy, e);
      break;
    case 3:
      tile<3, NV>(xr, ldx, in, wp, width, b, yr, ldy, e);
      break;
    case 4:
      tile<4, NV>(xr, ldx, in, wp, width, b, yr, ldy, e);
      break;
    case 5:
      tile<5, NV>(xr, ldx, in, wp, width, b, yr, ldy, e);
      break;
    default:
      break;  // unreachable: rows - r < kTileRows
  }
}

void panel_any(int nv, const float* x, int ldx, int in, int rows, const float* wp, int width, const float* b, float* y,
               int ldy, Epilogue e) noexcept {
  switch (nv) {
    case 1:
      panel_rows<1>(x, ldx, in, rows, wp, width, b, y, ldy, e);
      break;
#if defined(__AVX512F__)
    case 2:
      panel_rows<2>(x, ldx, in, rows, wp, width, b, y, ldy, e);
      break;
    case 3:
      panel_rows<3>(x, ldx, in, rows, wp, width, b, y, ldy, e);
      break;
    case 4:
      panel_rows<4>(x, ldx, in, rows, wp, width, b, y, ldy, e);
      break;
#endif
    default:
      break;
  }
}

}  // namespace

std::size_t packed_weight_floats(int in, int out) noexcept {
  return static_cast<std::size_t>(pad16(out)) * static_cast<std::size_t>(in);
}

void pack_linear(const float* w, const float* bias, int out, int in, float* dst_w, float* dst_b) noexcept {
  const int out_pad = pad16(out);
  const int n_panels = (out_pad + kPanel - 1) / kPanel;
  for (int p = 0; p < n_panels; ++p) {
    const int width = panel_width(out_pad, p);
    float* panel = dst_w + static_cast<std::size_t>(p) * kPanel * in;
    for (int k = 0; k < in; ++k) {
      for (int j = 0; j < width; ++j) {
        const int o = p * kPanel + j;
        panel[static_cast<std::size_t>(k) * width + j] = o < out ? w[static_cast<std::size_t>(o) * in + k] : 0.0f;
      }
    }
  }
  for (int o = 0; o < out_pad; ++o) dst_b[o] = (bias && o < out) ? bias[o] : 0.0f;
}

void linear_forward(const PackedLinear& L, const float* x, int ldx, int rows, float* y, int ldy,
                    Epilogue epilogue) noexcept {
  // Rows are processed in blocks so a block of x stays in L1/L2 while every panel of W passes
  // over it once.
  constexpr int kRowBlock = 8 * kTileRows;
  const int n_panels = (L.out_pad + kPanel - 1) / kPanel;
  for (int r0 = 0; r0 < rows; r0 += kRowBlock) {
    const int nr = std::min(kRowBlock, rows - r0);
    for (int p = 0; p < n_panels; ++p) {
      const int width = panel_width(L.out_pad, p);
      panel_any(width / 16, x + static_cast<std::ptrdiff_t>(r0) * ldx, ldx, L.in, nr,
                L.w + static_cast<std::size_t>(p) * kPanel * L.in, width, L.b + p * kPanel,
                y + static_cast<std::ptrdiff_t>(r0) * ldy + p * kPanel, ldy, epilogue);
    }
  }
}

}  // namespace curbside
