/* malformed: see malformed.h. Body offsets below are those of the XCDR1 layout of FeatureFrame
 * (idl/curbside.idl): vehicle_id 0, frame_seq 8, source_stamp_ns 16, schema_hash 24,
 * pedestrians length 32, first pedestrian at 36 (track_id, then attention length at 40). */
#include "malformed.h"

#include <stdlib.h>
#include <string.h>

#include "cdr_writer.h"

const char* const malformed_names[MK_COUNT] = {"xcdr2",     "encap",  "oversize", "huge_length",
                                               "truncated", "random", "mutated",  "control"};

enum { OFF_PEDESTRIANS = 32, OFF_FIRST_STREAM = 40 };

static uint32_t rd32(const uint8_t* p, bool little) {
  return little ? (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24
                : (uint32_t)p[3] | (uint32_t)p[2] << 8 | (uint32_t)p[1] << 16 | (uint32_t)p[0] << 24;
}

/* Whatever the bytes are, a decoder reading vehicle_id (body offset 0) in either byte order must
 * not find the well-behaved vehicle. */
static void guard_vehicle(const fuzz_ctx* c, uint8_t* buf, size_t n) {
  if (n < 8) return;
  while (rd32(buf + 4, true) == c->protected_vehicle || rd32(buf + 4, false) == c->protected_vehicle) buf[5] ^= 0x5a;
}

/* Patches a u32 at a body offset, in the body's byte order. */
static void patch32(uint8_t* buf, size_t n, size_t body_off, uint32_t v, bool little) {
  if (4 + body_off + 4 > n) return;
  for (int i = 0; i < 4; ++i) buf[4 + body_off + (size_t)i] = (uint8_t)(v >> (8 * (little ? i : 3 - i)));
}

static curbside_msg_FeatureFrame* base_frame(fuzz_ctx* c, uint32_t n_peds) {
  uint32_t vehicle;
  uint64_t seq;
  fuzz_next_vehicle(c, &vehicle, &seq);
  return frame_valid(c->ws, &c->rng, &c->schema, vehicle, seq, c->now_ns, n_peds);
}

static uint32_t small_count(fuzz_ctx* c) { return 1 + fuzz_rng_below(&c->rng, 4); }

static size_t make_xcdr2(fuzz_ctx* c, uint8_t* buf, size_t cap) {
  curbside_msg_FeatureFrame* f = base_frame(c, small_count(c));
  switch (fuzz_rng_below(&c->rng, 4)) {
    case 0:
      return frame_encode(f, buf, cap, CDR_ENCAP_CDR2_LE, CDR_LITTLE, true);
    case 1:
      return frame_encode(f, buf, cap, CDR_ENCAP_CDR2_BE, CDR_BIG, true);
    case 2:
      return frame_encode(f, buf, cap, CDR_ENCAP_CDR2_LE, CDR_LITTLE, false);
    default:
      return frame_encode(f, buf, cap, CDR_ENCAP_CDR2_BE, CDR_BIG, false);
  }
}

static size_t make_encap(fuzz_ctx* c, uint8_t* buf, size_t cap) {
  static const uint16_t ids[] = {CDR_ENCAP_PL_CDR_BE,
                                 CDR_ENCAP_PL_CDR_LE,
                                 CDR_ENCAP_XML,
                                 0x0005,
                                 CDR_ENCAP_D_CDR2_BE,
                                 CDR_ENCAP_D_CDR2_LE,
                                 CDR_ENCAP_PL_CDR2_BE,
                                 CDR_ENCAP_PL_CDR2_LE,
                                 0x000c,
                                 0x0010,
                                 0x0100,
                                 0x8001,
                                 0xffff};
  curbside_msg_FeatureFrame* f = base_frame(c, small_count(c));
  const uint32_t pick = fuzz_rng_below(&c->rng, (uint32_t)(sizeof ids / sizeof ids[0]) + 3);
  if (pick < sizeof ids / sizeof ids[0]) return frame_encode(f, buf, cap, ids[pick], CDR_LITTLE, false);
  if (pick == sizeof ids / sizeof ids[0]) return frame_encode(f, buf, cap, CDR_ENCAP_CDR_BE, CDR_LITTLE, false);
  if (pick == sizeof ids / sizeof ids[0] + 1) return frame_encode(f, buf, cap, CDR_ENCAP_CDR_LE, CDR_BIG, false);
  uint16_t id = (uint16_t)fuzz_rng_next(&c->rng);
  if (id <= CDR_ENCAP_CDR_LE) id |= 0x0200; /* a random id that is not one of the two we accept */
  return frame_encode(f, buf, cap, id, CDR_LITTLE, false);
}

/* Sizes kept modest (a few KiB on average): the large samples are malformed_make_large's job. */
static size_t make_oversize(fuzz_ctx* c, uint8_t* buf, size_t cap) {
  fuzz_rng* r = &c->rng;
  const uint32_t pick = fuzz_rng_below(r, 20);
  if (pick < 9) { /* 65..100 pedestrians */
    base_frame(c, 65 + fuzz_rng_below(r, 36));
  } else if (pick < 18) { /* 1..4 pedestrians, one stream of 97..256 values */
    base_frame(c, small_count(c));
    frame_resize_stream(c->ws, r, (int)fuzz_rng_below(r, 3), 97 + fuzz_rng_below(r, 160));
  } else { /* both, just past the bounds */
    base_frame(c, 65 + fuzz_rng_below(r, 4));
    frame_resize_stream(c->ws, r, (int)fuzz_rng_below(r, 3), 97 + fuzz_rng_below(r, 8));
  }
  return frame_encode(&c->ws->frame, buf, cap, CDR_ENCAP_CDR_LE, CDR_LITTLE, false);
}

static size_t make_huge_length(fuzz_ctx* c, uint8_t* buf, size_t cap) {
  const bool little = fuzz_rng_below(&c->rng, 4) != 0;
  curbside_msg_FeatureFrame* f = base_frame(c, small_count(c));
  const size_t n =
      frame_encode(f, buf, cap, little ? CDR_ENCAP_CDR_LE : CDR_ENCAP_CDR_BE, little ? CDR_LITTLE : CDR_BIG, false);
  const uint32_t left_after_peds = (uint32_t)(n - 4 - OFF_PEDESTRIANS - 4);
  const uint32_t left_after_stream = (uint32_t)(n - 4 - OFF_FIRST_STREAM - 4);
  static const uint32_t huge[] = {0x7fffffffu, 0xffffffffu, 0x10000000u, 0x00100000u};
  switch (fuzz_rng_below(&c->rng, 6)) {
    case 0:
      patch32(buf, n, OFF_PEDESTRIANS, huge[fuzz_rng_below(&c->rng, 4)], little);
      break;
    case 1:
      patch32(buf, n, OFF_PEDESTRIANS, left_after_peds, little);
      break; /* = bytes left */
    case 2:
      patch32(buf, n, OFF_PEDESTRIANS, left_after_peds / 16 + 1, little);
      break; /* one too many */
    case 3:
      patch32(buf, n, OFF_FIRST_STREAM, huge[fuzz_rng_below(&c->rng, 4)] / 4, little);
      break;
    case 4:
      patch32(buf, n, OFF_FIRST_STREAM, left_after_stream, little);
      break; /* = bytes left */
    default:
      patch32(buf, n, OFF_FIRST_STREAM, left_after_stream / 4 + 1, little);
      break;
  }
  return n;
}

static size_t make_truncated(fuzz_ctx* c, uint8_t* buf, size_t cap) {
  curbside_msg_FeatureFrame* f = base_frame(c, small_count(c));
  const size_t n = frame_encode(f, buf, cap, CDR_ENCAP_CDR_LE, CDR_LITTLE, false);
  /* Half the cuts inside the fixed header fields, where the key is. */
  const size_t limit = fuzz_rng_below(&c->rng, 2) == 0 && n > 44 ? 44 : n;
  return 1 + fuzz_rng_below(&c->rng, (uint32_t)(limit - 1));
}

static size_t make_random(fuzz_ctx* c, uint8_t* buf, size_t cap) {
  size_t n = 1 + fuzz_rng_below(&c->rng, 1u << (2 + fuzz_rng_below(&c->rng, 10))); /* mostly short */
  if (n > cap) n = cap;
  for (size_t i = 0; i < n; ++i) buf[i] = (uint8_t)fuzz_rng_next(&c->rng);
  if (n >= 4 && fuzz_rng_below(&c->rng, 2) == 0) {
    const uint8_t header[4] = {0, CDR_ENCAP_CDR_LE, 0, 0};
    memcpy(buf, header, 4);
  }
  return n;
}

static void mutate_once(fuzz_ctx* c, uint8_t* buf, size_t* n, size_t cap) {
  fuzz_rng* r = &c->rng;
  const size_t from = fuzz_rng_below(r, 10) == 0 ? 0 : 4; /* the header, one time in ten */
  if (*n <= from + 8) return;
  const uint32_t span = (uint32_t)(*n - from);
  switch (fuzz_rng_below(r, 5)) {
    case 0: { /* flip 1..16 bits */
      const uint32_t k = 1 + fuzz_rng_below(r, 16);
      for (uint32_t i = 0; i < k; ++i) buf[from + fuzz_rng_below(r, span)] ^= (uint8_t)(1u << fuzz_rng_below(r, 8));
      break;
    }
    case 1: { /* swap two ranges of equal length */
      const uint32_t len = 1 + fuzz_rng_below(r, span / 2);
      const size_t a = from + fuzz_rng_below(r, span - len + 1), b = from + fuzz_rng_below(r, span - len + 1);
      for (uint32_t i = 0; i < len; ++i) {
        const uint8_t t = buf[a + i];
        buf[a + i] = buf[b + i];
        buf[b + i] = t;
      }
      break;
    }
    case 2: { /* an interesting value over an aligned u32 */
      static const uint32_t values[] = {0, 1, 0xffffffffu, 0x80000000u, 0x7fffffffu, 64, 65, 96, 97, 0x40000000u};
      const size_t at = from + (fuzz_rng_below(r, span - 4) & ~3u);
      const uint32_t v = values[fuzz_rng_below(r, (uint32_t)(sizeof values / sizeof values[0]))];
      memcpy(buf + at, &v, 4);
      break;
    }
    case 3: { /* duplicate a range (the sample grows) */
      const uint32_t len = 1 + fuzz_rng_below(r, span / 2);
      if (*n + len > cap) break;
      const size_t at = from + fuzz_rng_below(r, span - len + 1);
      memmove(buf + at + len, buf + at, *n - at);
      *n += len;
      break;
    }
    default: { /* delete a range (the sample shrinks) */
      const uint32_t len = 1 + fuzz_rng_below(r, span / 2);
      const size_t at = from + fuzz_rng_below(r, span - len + 1);
      memmove(buf + at, buf + at + len, *n - at - len);
      *n -= len;
      break;
    }
  }
}

static size_t make_mutated(fuzz_ctx* c, uint8_t* buf, size_t cap) {
  const bool little = fuzz_rng_below(&c->rng, 4) != 0;
  curbside_msg_FeatureFrame* f = base_frame(c, small_count(c));
  size_t n =
      frame_encode(f, buf, cap, little ? CDR_ENCAP_CDR_LE : CDR_ENCAP_CDR_BE, little ? CDR_LITTLE : CDR_BIG, false);
  const uint32_t k = 1 + fuzz_rng_below(&c->rng, 3);
  for (uint32_t i = 0; i < k; ++i) mutate_once(c, buf, &n, cap);
  return n > 0 ? n : 1;
}

/* ---- ControlRequest {string<63> instance_id; ControlCommand command; string<255> model_path} -- */

static void put_string(cdr_writer* w, fuzz_rng* r, uint32_t chars, uint32_t claimed, bool terminate) {
  cdr_u32(w, claimed);
  for (uint32_t i = 0; i < chars; ++i) {
    const uint8_t ch = (uint8_t)('a' + fuzz_rng_below(r, 26)); /* never "svc...": addresses no one */
    cdr_bytes(w, &ch, 1);
  }
  if (terminate) cdr_bytes(w, "", 1);
}

static size_t make_control(fuzz_ctx* c, uint8_t* buf, size_t cap) {
  fuzz_rng* r = &c->rng;
  cdr_writer w;
  const uint32_t variant = fuzz_rng_below(r, 9);
  uint16_t encap = CDR_ENCAP_CDR_LE;
  if (variant == 6) encap = fuzz_rng_below(r, 2) ? CDR_ENCAP_CDR2_LE : (uint16_t)(0x0100 | fuzz_rng_below(r, 0xff00));
  cdr_begin(&w, buf, cap, encap, CDR_LITTLE, 8);
  const uint32_t id_chars = variant == 0 ? 64 + fuzz_rng_below(r, 4937) : 1 + fuzz_rng_below(r, 20);
  const uint32_t path_chars = variant == 1 ? 256 + fuzz_rng_below(r, 4745) : fuzz_rng_below(r, 40);
  switch (variant) {
    case 2: /* the first length claims megabytes */
      put_string(&w, r, id_chars, fuzz_rng_below(r, 2) ? 0x7fffffffu : 0xffffffffu, true);
      break;
    case 3: /* a string without its terminating NUL */
      put_string(&w, r, id_chars, id_chars, false);
      break;
    case 4: { /* bytes 0x80..0xff (not UTF-8) and a NUL inside */
      cdr_u32(&w, id_chars + 1);
      for (uint32_t i = 0; i < id_chars; ++i) {
        const uint8_t ch = i > 0 && i == id_chars / 2 ? 0 : (uint8_t)(0x80 + fuzz_rng_below(r, 128));
        cdr_bytes(&w, &ch, 1);
      }
      cdr_bytes(&w, "", 1);
      break;
    }
    default:
      put_string(&w, r, id_chars, id_chars + 1, true);
      break;
  }
  cdr_u32(&w, variant == 5 ? 1 + (uint32_t)fuzz_rng_below(r, 0xfffffffeu) : 0); /* 5: no such command */
  put_string(&w, r, path_chars, variant == 2 ? path_chars + 1 : (fuzz_rng_below(r, 8) ? path_chars + 1 : 0x7fffffffu),
             true);
  size_t n = w.overflow ? cap : w.size;
  if (variant == 7) n = 1 + fuzz_rng_below(r, (uint32_t)(n - 1)); /* truncated */
  if (variant == 8) {                                             /* random bytes behind a valid header */
    n = 4 + fuzz_rng_below(r, 300);
    for (size_t i = 4; i < n; ++i) buf[i] = (uint8_t)fuzz_rng_next(r);
    buf[4] = 'z'; /* a non-empty first string whatever the length field says: addresses no one */
    buf[8] = buf[9] = 'z';
  }
  return n;
}

size_t malformed_make(fuzz_ctx* c, int kind, uint8_t* buf, size_t cap) {
  size_t n = 0;
  switch (kind) {
    case MK_XCDR2:
      n = make_xcdr2(c, buf, cap);
      break;
    case MK_ENCAP:
      n = make_encap(c, buf, cap);
      break;
    case MK_OVERSIZE:
      n = make_oversize(c, buf, cap);
      break;
    case MK_HUGE_LENGTH:
      n = make_huge_length(c, buf, cap);
      break;
    case MK_TRUNCATED:
      n = make_truncated(c, buf, cap);
      break;
    case MK_RANDOM:
      n = make_random(c, buf, cap);
      break;
    case MK_MUTATED:
      n = make_mutated(c, buf, cap);
      break;
    default:
      return make_control(c, buf, cap);
  }
  if (n == 0) { /* did not fit: send the prefix that did */
    n = cap;
  }
  guard_vehicle(c, buf, n);
  return n;
}

size_t malformed_make_large(fuzz_ctx* c, uint8_t* buf, size_t cap) {
  fuzz_rng* r = &c->rng;
  /* Fast DDS 2.9's reader history refuses, before any decoding, a payload larger than the type's
   * bound + 3 (74,795 bytes for FeatureFrame): the sizes below it reach the decoder, the others
   * test that gate. */
  static const size_t sizes[] = {64u * 1024u, 72u * 1024u, 74700u, 256u * 1024u, MALFORMED_LARGE_MAX - 64u};
  size_t n = sizes[fuzz_rng_below(r, (uint32_t)(sizeof sizes / sizeof sizes[0]))];
  if (n > cap) n = cap;
  uint32_t vehicle;
  uint64_t seq;
  fuzz_next_vehicle(c, &vehicle, &seq);
  cdr_writer w;
  cdr_begin(&w, buf, cap, CDR_ENCAP_CDR_LE, CDR_LITTLE, 8);
  cdr_u32(&w, vehicle);
  cdr_u64(&w, seq);
  cdr_u64(&w, c->now_ns);
  cdr_u64(&w, c->schema.hash);
  const size_t after_length = 4 + 36; /* header + fixed fields + pedestrians length */
  switch (fuzz_rng_below(r, 4)) {
    case 0: { /* one pedestrian whose attention stream fills the sample: consistent, 10^4 x the bound */
      cdr_u32(&w, 1);
      cdr_u32(&w, 1000);
      const uint32_t values = (uint32_t)((n - after_length - 16) / 4);
      cdr_u32(&w, values);
      for (uint32_t i = 0; i < values; ++i) cdr_f32(&w, fuzz_rng_float(r, -1.0f, 1.0f));
      cdr_u32(&w, 0);
      cdr_u32(&w, 0);
      break;
    }
    case 1: { /* as many 16-byte pedestrians (empty streams) as fit: consistent, 10^3 x the bound */
      const uint32_t peds = (uint32_t)((n - after_length) / 16);
      cdr_u32(&w, peds);
      for (uint32_t p = 0; p < peds; ++p) {
        cdr_u32(&w, p);
        cdr_u32(&w, 0);
        cdr_u32(&w, 0);
        cdr_u32(&w, 0);
      }
      break;
    }
    case 2: /* 0x7fffffff pedestrians claimed, random bytes after */
      cdr_u32(&w, 0x7fffffffu);
      while (w.size < n) {
        const uint8_t b = (uint8_t)fuzz_rng_next(r);
        cdr_bytes(&w, &b, 1);
      }
      break;
    default: /* random bytes behind a valid header */
      while (w.size < n) {
        const uint8_t b = (uint8_t)fuzz_rng_next(r);
        cdr_bytes(&w, &b, 1);
      }
      break;
  }
  n = w.size;
  guard_vehicle(c, buf, n);
  return n;
}
