/* malformed: the byte-level attacks the fuzz program sends with dds_writecdr, one generator per
 * category (names as on the command line). Every generated FeatureFrame keeps its vehicle_id off
 * the test's well-behaved vehicle, and no ControlRequest can address a service instance.
 *   size_t n = malformed_make(&c, MK_XCDR2, buf, cap);      // bytes to send on curbside/features
 * Thread safety: a context belongs to one thread. */
#ifndef CURBSIDE_FOREIGN_MALFORMED_H
#define CURBSIDE_FOREIGN_MALFORMED_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "fuzz_ctx.h"

enum malformed_kind {
  MK_XCDR2,       /* otherwise valid frames under a 0x0006 / 0x0007 header (XCDR2 or XCDR1 body) */
  MK_ENCAP,       /* other encapsulation ids, and a header that lies about the byte order */
  MK_OVERSIZE,    /* consistent CDR with 65..100 pedestrians or 97..256 values in a stream */
  MK_HUGE_LENGTH, /* length fields of 0x7fffffff, 0xffffffff, or the bytes left */
  MK_TRUNCATED,   /* valid frames cut short (RTPS pads the cut to 4 bytes with zeros) */
  MK_RANDOM,      /* random bytes, half of them behind a valid CDR_LE header */
  MK_MUTATED,     /* valid frames with flipped bits, swapped / duplicated / deleted ranges */
  MK_CONTROL,     /* ControlRequest garbage on curbside/control */
  MK_COUNT
};
extern const char* const malformed_names[MK_COUNT];

/* Largest sample malformed_make_large() builds. */
#define MALFORMED_LARGE_MAX (1024u * 1024u)

/* One sample of `kind` (not MK_COUNT) in buf; returns its size in bytes (>= 1). */
size_t malformed_make(fuzz_ctx* c, int kind, uint8_t* buf, size_t cap);
/* One large FeatureFrame (64 KiB .. MALFORMED_LARGE_MAX; three sizes in five under the 74,795
 * bytes Fast DDS lets through to the decoder) whose lengths claim far more than the IDL allows: a
 * stream or a pedestrian count filling the sample, or 0x7fffffff. */
size_t malformed_make_large(fuzz_ctx* c, uint8_t* buf, size_t cap);

#endif
