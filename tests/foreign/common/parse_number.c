#include "parse_number.h"

#include <errno.h>
#include <stdlib.h>

bool parse_unsigned(const char* s, int base, uint64_t max, uint64_t* out) {
  char* end = NULL;
  errno = 0;
  const unsigned long long v = strtoull(s, &end, base);
  if (errno != 0 || end == s || *end != '\0' || s[0] == '-' || v > max) return false;
  *out = v;
  return true;
}

bool parse_u32_max(const char* s, uint32_t max, uint32_t* out) {
  uint64_t v;
  if (!parse_unsigned(s, 10, max, &v)) return false;
  *out = (uint32_t)v;
  return true;
}

bool parse_u32(const char* s, uint32_t* out) { return parse_u32_max(s, UINT32_MAX, out); }
