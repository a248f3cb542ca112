// FixedText: a bounded character buffer with append helpers for integers and hex, used to write
// error messages on the hot path without heap allocation or printf. Text past the capacity is
// cut off (never overflows).
//   FixedText<255> t;  t.append("pedestrians[").append_uint(3).append("]");
// Thread safety: a plain value.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>

namespace curbside::service {

template <size_t N>
class FixedText {
 public:
  FixedText& append(const char* s) noexcept {
    while (*s && len_ < N) buf_[len_++] = *s++;
    buf_[len_] = '\0';
    return *this;
  }
  FixedText& append_uint(uint64_t v) noexcept {
    char tmp[24];
    auto r = std::to_chars(tmp, tmp + sizeof(tmp), v);
    *r.ptr = '\0';
    return append(tmp);
  }
  FixedText& append_int(int64_t v) noexcept {
    char tmp[24];
    auto r = std::to_chars(tmp, tmp + sizeof(tmp), v);
    *r.ptr = '\0';
    return append(tmp);
  }
  // Shortest text that reads back as the same float ("1e+25", "0.5").
  FixedText& append_float(float v) noexcept {
    char tmp[32];
    auto r = std::to_chars(tmp, tmp + sizeof(tmp) - 1, v);
    *r.ptr = '\0';
    return append(tmp);
  }
  FixedText& append_hex(uint64_t v) noexcept {
    char tmp[24] = "0x";
    auto r = std::to_chars(tmp + 2, tmp + sizeof(tmp), v, 16);
    *r.ptr = '\0';
    return append(tmp);
  }
  const char* c_str() const noexcept { return buf_; }
  size_t size() const noexcept { return len_; }
  void clear() noexcept {
    len_ = 0;
    buf_[0] = '\0';
  }

 private:
  char buf_[N + 1] = {};
  size_t len_ = 0;
};

}  // namespace curbside::service
