/* cdr_writer: see cdr_writer.h. */
#include "cdr_writer.h"

#include <string.h>

void cdr_begin(cdr_writer* w, uint8_t* buf, size_t capacity, uint16_t encap_id, int order, unsigned max_align) {
  w->data = buf;
  w->capacity = capacity;
  w->size = 0;
  w->order = order;
  w->max_align = max_align;
  w->overflow = false;
  const uint8_t header[4] = {(uint8_t)(encap_id >> 8), (uint8_t)(encap_id & 0xff), 0, 0};
  cdr_bytes(w, header, sizeof header);
}

void cdr_bytes(cdr_writer* w, const void* bytes, size_t n) {
  if (w->overflow || n > w->capacity - w->size) {
    w->overflow = true;
    return;
  }
  memcpy(w->data + w->size, bytes, n);
  w->size += n;
}

/* Alignment is relative to the body, which starts after the 4-byte header. */
static void align(cdr_writer* w, unsigned n) {
  if (n > w->max_align) n = w->max_align;
  static const uint8_t zeros[8] = {0};
  const size_t pad = (n - cdr_body_offset(w) % n) % n;
  cdr_bytes(w, zeros, pad);
}

static void put(cdr_writer* w, uint64_t v, unsigned n) {
  uint8_t b[8];
  for (unsigned i = 0; i < n; ++i) {
    const unsigned shift = 8 * (w->order == CDR_LITTLE ? i : n - 1 - i);
    b[i] = (uint8_t)(v >> shift);
  }
  align(w, n);
  cdr_bytes(w, b, n);
}

void cdr_u32(cdr_writer* w, uint32_t v) { put(w, v, 4); }
void cdr_u64(cdr_writer* w, uint64_t v) { put(w, v, 8); }
void cdr_f32(cdr_writer* w, float v) {
  uint32_t bits;
  memcpy(&bits, &v, sizeof bits);
  put(w, bits, 4);
}

void cdr_patch_u32(cdr_writer* w, size_t at, uint32_t v) {
  if (at + 8 > w->size) return;
  for (unsigned i = 0; i < 4; ++i) {
    w->data[4 + at + i] = (uint8_t)(v >> (8 * (w->order == CDR_LITTLE ? i : 3 - i)));
  }
}
