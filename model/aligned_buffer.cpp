#include "curbside/model/aligned_buffer.hpp"

#include <cstdlib>
#include <cstring>
#include <new>

namespace curbside {

AlignedBuffer::AlignedBuffer(std::size_t n_floats) : size_(n_floats) {
  const std::size_t bytes = (n_floats * sizeof(float) + 63) / 64 * 64;
  void* p = std::aligned_alloc(64, bytes == 0 ? 64 : bytes);
  if (!p) throw std::bad_alloc();
  std::memset(p, 0, bytes == 0 ? 64 : bytes);
  data_.reset(static_cast<float*>(p));
}

void AlignedBuffer::Free::operator()(float* p) const noexcept { std::free(p); }

}  // namespace curbside
