// A zero-initialised, 64-byte aligned float buffer: the one arena behind a Model's packed weights
// and behind a Workspace. Allocates once in the constructor, never again.
//   AlignedBuffer buf(n_floats);  float* p = buf.data();
// Thread safety: like a std::vector<float> (const access from many threads is fine).
#pragma once

#include <cstddef>
#include <memory>

namespace curbside {

inline constexpr std::size_t kAlignFloats = 16;  // 64 bytes: one AVX-512 register, one cache line

// Rounds n up to a multiple of 16 floats (64 bytes).
constexpr int pad16(int n) noexcept { return (n + 15) / 16 * 16; }

class AlignedBuffer {
 public:
  AlignedBuffer() = default;
  explicit AlignedBuffer(std::size_t n_floats);
  float* data() noexcept { return data_.get(); }
  const float* data() const noexcept { return data_.get(); }
  std::size_t size() const noexcept { return size_; }
  std::size_t bytes() const noexcept { return size_ * sizeof(float); }

 private:
  struct Free {
    void operator()(float* p) const noexcept;
  };
  std::unique_ptr<float, Free> data_;
  std::size_t size_ = 0;
};

// Hands out 64-byte aligned slices of one future AlignedBuffer: first reserve() every slice
// (offsets), then allocate once and turn offsets into pointers.
class ArenaLayout {
 public:
  std::size_t reserve(std::size_t n_floats) noexcept {
    const std::size_t at = size_;
    size_ += (n_floats + kAlignFloats - 1) / kAlignFloats * kAlignFloats;
    return at;
  }
  std::size_t size() const noexcept { return size_; }

 private:
  std::size_t size_ = 0;
};

}  // namespace curbside
