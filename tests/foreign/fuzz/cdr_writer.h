/* cdr_writer: appends CDR primitives to a byte buffer with the alignment rules of XCDR1 (8-byte
 * values on 8) or XCDR2 (at most 4), in either byte order, after a 4-byte encapsulation header.
 * It writes whatever it is told: lengths are not checked against any IDL bound, which is the point.
 *   cdr_writer w;  cdr_begin(&w, buf, cap, 0x0001, CDR_LITTLE, 8);
 *   cdr_u32(&w, vehicle_id);  cdr_u64(&w, frame_seq);  size_t n = w.size;
 * Thread safety: one writer per buffer; no allocation (the caller owns the buffer). */
#ifndef CURBSIDE_FOREIGN_CDR_WRITER_H
#define CURBSIDE_FOREIGN_CDR_WRITER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

enum cdr_byte_order { CDR_BIG = 0, CDR_LITTLE = 1 };

/* Encapsulation identifiers (RTPS 2.5 / DDS-XTypes 1.3, 7.6.3.1.2): first two bytes, big-endian. */
enum {
  CDR_ENCAP_CDR_BE = 0x0000,
  CDR_ENCAP_CDR_LE = 0x0001,
  CDR_ENCAP_PL_CDR_BE = 0x0002,
  CDR_ENCAP_PL_CDR_LE = 0x0003,
  CDR_ENCAP_XML = 0x0004,
  CDR_ENCAP_CDR2_BE = 0x0006,
  CDR_ENCAP_CDR2_LE = 0x0007,
  CDR_ENCAP_D_CDR2_BE = 0x0008,
  CDR_ENCAP_D_CDR2_LE = 0x0009,
  CDR_ENCAP_PL_CDR2_BE = 0x000a,
  CDR_ENCAP_PL_CDR2_LE = 0x000b
};

typedef struct cdr_writer {
  uint8_t* data;
  size_t capacity;
  size_t size;        /* bytes written, header included */
  int order;          /* enum cdr_byte_order of the body */
  unsigned max_align; /* 8 for XCDR1, 4 for XCDR2 */
  bool overflow;      /* a write did not fit: the buffer holds a prefix */
} cdr_writer;

/* Starts a sample: the header {id >> 8, id & 0xff, 0, 0}. `order` is the body's byte order; it
 * need not agree with `encap_id` (a lie about the byte order is one of the malformations). */
void cdr_begin(cdr_writer* w, uint8_t* buf, size_t capacity, uint16_t encap_id, int order, unsigned max_align);
void cdr_u32(cdr_writer* w, uint32_t v);
void cdr_u64(cdr_writer* w, uint64_t v);
void cdr_f32(cdr_writer* w, float v);
void cdr_bytes(cdr_writer* w, const void* bytes, size_t n); /* no alignment */
/* Patches a u32 already written at body-relative offset `at` (for a length known only later). */
void cdr_patch_u32(cdr_writer* w, size_t at, uint32_t v);
static inline size_t cdr_body_offset(const cdr_writer* w) { return w->size - 4; }

#endif
