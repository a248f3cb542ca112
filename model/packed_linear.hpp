// A Linear layer y = x Wᵀ + b whose weights are packed once, at load time, into 64-byte aligned
// column panels, and the register-tiled kernel that runs it over a block of rows. This replaces
// Eigen's GEMM on the hot path: Eigen repacks W on every call and, above
// EIGEN_STACK_ALLOCATION_LIMIT, mallocs its blocking buffers; this kernel reads the pre-packed
// panels directly and needs no scratch memory at all. docs/model.md "Engine" explains the layout.
//   PackedLinear L = ...;                          // views into the Model's arena
//   linear_forward(L, x, ldx, rows, y, ldy, Epilogue::store);
// Thread safety: a PackedLinear is immutable; linear_forward is reentrant.
#pragma once

#include <cstddef>

namespace curbside {

// Panel width in 16-float blocks and rows per register tile. AVX-512: 4 zmm wide × 6 rows
// (24 accumulators of 32 registers). AVX2: 16 floats = 2 ymm × 6 rows (12 of 16). Baseline x86-64
// (SSE2): 16 floats = 4 xmm × 2 rows (8 of 16).
#if defined(__AVX512F__)
inline constexpr int kPanelVecs = 4;
inline constexpr int kTileRows = 6;
#elif defined(__AVX__)
inline constexpr int kPanelVecs = 1;
inline constexpr int kTileRows = 6;
#else
inline constexpr int kPanelVecs = 1;
inline constexpr int kTileRows = 2;
#endif

struct PackedLinear {
  int in = 0;                // columns of x read (x[r*ldx + k], k < in)
  int out = 0;               // true output width
  int out_pad = 0;           // out rounded up to 16; y columns [out, out_pad) are written as 0
  const float* w = nullptr;  // packed panels, packed_weight_floats(in, out) floats, 64-byte aligned
  const float* b = nullptr;  // out_pad floats (zero padded), 64-byte aligned
};

[[nodiscard]] std::size_t packed_weight_floats(int in, int out) noexcept;

// Packs W (row-major [out, in], PyTorch layout) and bias (out values, or nullptr = no bias)
// into dst_w (packed_weight_floats floats) and dst_b (pad16(out) floats).
void pack_linear(const float* w, const float* bias, int out, int in, float* dst_w, float* dst_b) noexcept;

enum class Epilogue {
  store,       // y = x Wᵀ + b
  accumulate,  // y += x Wᵀ + b   (residual connections)
};

// x: rows × ldx floats; y: rows × ldy floats, 64-byte aligned with ldy a multiple of 16 and
// ldy >= out_pad. Writes y columns [0, out_pad). No allocation, no exceptions.
void linear_forward(const PackedLinear& L, const float* x, int ldx, int rows, float* y, int ldy,
                    Epilogue epilogue) noexcept;

}  // namespace curbside
