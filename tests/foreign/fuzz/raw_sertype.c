/* raw_sertype: see raw_sertype.h. Implements the Cyclone 0.10 ddsi_sertype_ops and
 * ddsi_serdata_ops that a writer needs (size, serialise, key, free, print); the reader-side
 * operations (to_sample, from_ser) are never reached and refuse. */
#include "raw_sertype.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/ddsi/ddsi_keyhash.h"

/* A sample of this type, as far as Cyclone's generic sample functions are concerned. */
typedef struct raw_sample {
  uint8_t* bytes;
  uint32_t size;
} raw_sample;

typedef struct raw_serdata {
  struct ddsi_serdata c;
  uint32_t key;
  uint32_t size;  /* bytes, encapsulation header included */
  uint8_t* bytes; /* size rounded up to 4, zero-padded: Cyclone may read the padding */
} raw_serdata;

static const struct ddsi_serdata_ops raw_serdata_ops;

static uint32_t key_hash(uint32_t key, uint32_t basehash) { return (key * 0x9e3779b1u) ^ basehash; }

static raw_serdata* serdata_new(const struct ddsi_sertype* type, enum ddsi_serdata_kind kind, size_t size,
                                uint32_t key) {
  raw_serdata* d = calloc(1, sizeof *d);
  if (d == NULL) return NULL;
  ddsi_serdata_init(&d->c, type, kind);
  d->key = key;
  d->size = (uint32_t)size;
  if (size > 0) {
    d->bytes = calloc(1, (size + 3) & ~(size_t)3);
    if (d->bytes == NULL) {
      free(d);
      return NULL;
    }
  }
  d->c.hash = key_hash(key, type != NULL ? type->serdata_basehash : 0);
  return d;
}

struct ddsi_serdata* raw_serdata_make(const struct ddsi_sertype* type, const ddsrt_iovec_t* iov, size_t size,
                                      uint32_t key) {
  if (size > UINT32_MAX / 2) return NULL;
  raw_serdata* d = serdata_new(type, SDK_DATA, size, key);
  if (d == NULL) return NULL;
  memcpy(d->bytes, iov->iov_base, size < iov->iov_len ? size : iov->iov_len);
  return &d->c;
}

/* ---- serdata ops ------------------------------------------------------------------------- */

static bool sd_eqkey(const struct ddsi_serdata* a, const struct ddsi_serdata* b) {
  return ((const raw_serdata*)a)->key == ((const raw_serdata*)b)->key;
}

static uint32_t sd_get_size(const struct ddsi_serdata* d) { return ((const raw_serdata*)d)->size; }

/* Received data never reaches this type: nothing reads with it. */
static struct ddsi_serdata* sd_from_ser(const struct ddsi_sertype* type, enum ddsi_serdata_kind kind,
                                        const struct nn_rdata* fragchain, size_t size) {
  (void)type, (void)kind, (void)fragchain, (void)size;
  return NULL;
}

/* Takes the bytes as they are; the Cyclone-side key is 0 (raw_serdata_make sets a real one). */
static struct ddsi_serdata* sd_from_ser_iov(const struct ddsi_sertype* type, enum ddsi_serdata_kind kind,
                                            ddsrt_msg_iovlen_t niov, const ddsrt_iovec_t* iov, size_t size) {
  raw_serdata* d = serdata_new(type, kind, size, 0);
  if (d == NULL) return NULL;
  size_t off = 0;
  for (ddsrt_msg_iovlen_t i = 0; i < niov && off < size; ++i) {
    const size_t n = iov[i].iov_len < size - off ? iov[i].iov_len : size - off;
    memcpy(d->bytes + off, iov[i].iov_base, n);
    off += n;
  }
  return &d->c;
}

static struct ddsi_serdata* sd_from_keyhash(const struct ddsi_sertype* type, const struct ddsi_keyhash* keyhash) {
  (void)type, (void)keyhash;
  return NULL;
}

static struct ddsi_serdata* sd_from_sample(const struct ddsi_sertype* type, enum ddsi_serdata_kind kind,
                                           const void* sample) {
  const raw_sample* s = sample;
  ddsrt_iovec_t iov = {.iov_base = s->bytes, .iov_len = s->size};
  return sd_from_ser_iov(type, kind, 1, &iov, s->size);
}

static void sd_to_ser(const struct ddsi_serdata* dcmn, size_t off, size_t sz, void* buf) {
  const raw_serdata* d = (const raw_serdata*)dcmn;
  memcpy(buf, d->bytes + off, sz);
}

static struct ddsi_serdata* sd_to_ser_ref(const struct ddsi_serdata* dcmn, size_t off, size_t sz, ddsrt_iovec_t* ref) {
  const raw_serdata* d = (const raw_serdata*)dcmn;
  ref->iov_base = d->bytes + off;
  ref->iov_len = (ddsrt_iov_len_t)sz;
  return ddsi_serdata_ref(dcmn);
}

static void sd_to_ser_unref(struct ddsi_serdata* d, const ddsrt_iovec_t* ref) {
  (void)ref;
  ddsi_serdata_unref(d);
}

static bool sd_to_sample(const struct ddsi_serdata* d, void* sample, void** bufptr, void* buflim) {
  (void)d, (void)sample, (void)bufptr, (void)buflim;
  return false;
}

/* The key-only copy Cyclone keeps in its instance map. */
static struct ddsi_serdata* sd_to_untyped(const struct ddsi_serdata* dcmn) {
  const raw_serdata* d = (const raw_serdata*)dcmn;
  raw_serdata* u = serdata_new(d->c.type, SDK_KEY, 0, d->key);
  if (u == NULL) return NULL;
  u->c.hash = d->c.hash;
  u->c.type = NULL;
  return &u->c;
}

static bool sd_untyped_to_sample(const struct ddsi_sertype* type, const struct ddsi_serdata* d, void* sample,
                                 void** bufptr, void* buflim) {
  (void)type, (void)d, (void)sample, (void)bufptr, (void)buflim;
  return false;
}

static void sd_free(struct ddsi_serdata* dcmn) {
  raw_serdata* d = (raw_serdata*)dcmn;
  free(d->bytes);
  free(d);
}

static size_t sd_print(const struct ddsi_sertype* type, const struct ddsi_serdata* dcmn, char* buf, size_t size) {
  (void)type;
  const raw_serdata* d = (const raw_serdata*)dcmn;
  return (size_t)snprintf(buf, size, "raw{key=%u, %u bytes}", d->key, d->size);
}

/* The key as an XTypes key hash would carry it: a big-endian uint32, zero-padded to 16 bytes. */
static void sd_get_keyhash(const struct ddsi_serdata* dcmn, struct ddsi_keyhash* buf, bool force_md5) {
  (void)force_md5;
  const raw_serdata* d = (const raw_serdata*)dcmn;
  memset(buf->value, 0, sizeof buf->value);
  if (d->c.type != NULL && d->c.type->typekind_no_key) return;
  for (int i = 0; i < 4; ++i) buf->value[i] = (unsigned char)(d->key >> (24 - 8 * i));
}

static const struct ddsi_serdata_ops raw_serdata_ops = {
    .eqkey = sd_eqkey,
    .get_size = sd_get_size,
    .from_ser = sd_from_ser,
    .from_ser_iov = sd_from_ser_iov,
    .from_keyhash = sd_from_keyhash,
    .from_sample = sd_from_sample,
    .to_ser = sd_to_ser,
    .to_ser_ref = sd_to_ser_ref,
    .to_ser_unref = sd_to_ser_unref,
    .to_sample = sd_to_sample,
    .to_untyped = sd_to_untyped,
    .untyped_to_sample = sd_untyped_to_sample,
    .free = sd_free,
    .print = sd_print,
    .get_keyhash = sd_get_keyhash,
};

/* ---- sertype ops ------------------------------------------------------------------------- */

static void st_free(struct ddsi_sertype* tp) {
  ddsi_sertype_fini(tp);
  free(tp);
}

static void st_zero_samples(const struct ddsi_sertype* tp, void* samples, size_t count) {
  (void)tp;
  memset(samples, 0, count * sizeof(raw_sample));
}

static void st_realloc_samples(void** ptrs, const struct ddsi_sertype* tp, void* old, size_t oldcount, size_t count) {
  (void)tp;
  raw_sample* s = realloc(old, count * sizeof(raw_sample));
  if (s != NULL && count > oldcount) memset(s + oldcount, 0, (count - oldcount) * sizeof(raw_sample));
  for (size_t i = 0; i < count; ++i) ptrs[i] = s != NULL ? &s[i] : NULL;
}

static void st_free_samples(const struct ddsi_sertype* tp, void** ptrs, size_t count, dds_free_op_t op) {
  (void)tp;
  if (count == 0) return;
  raw_sample* s = ptrs[0];
  if (op & DDS_FREE_CONTENTS_BIT) {
    for (size_t i = 0; i < count; ++i) free(((raw_sample*)ptrs[i])->bytes);
  }
  if (op & DDS_FREE_ALL_BIT) free(s);
}

/* Interning compares type name, key kind and ops first; nothing else distinguishes two. */
static bool st_equal(const struct ddsi_sertype* a, const struct ddsi_sertype* b) {
  (void)a, (void)b;
  return true;
}

static uint32_t st_hash(const struct ddsi_sertype* tp) {
  (void)tp;
  return 0x5241u; /* "RA" */
}

static size_t st_get_serialized_size(const struct ddsi_sertype* tp, const void* sample) {
  (void)tp;
  return ((const raw_sample*)sample)->size;
}

static bool st_serialize_into(const struct ddsi_sertype* tp, const void* sample, void* dst, size_t dst_size) {
  (void)tp;
  const raw_sample* s = sample;
  if (dst_size < s->size) return false;
  memcpy(dst, s->bytes, s->size);
  return true;
}

static const struct ddsi_sertype_ops raw_sertype_ops = {
    .version = ddsi_sertype_v0,
    .arg = NULL,
    .free = st_free,
    .zero_samples = st_zero_samples,
    .realloc_samples = st_realloc_samples,
    .free_samples = st_free_samples,
    .equal = st_equal,
    .hash = st_hash,
    .type_id = NULL,
    .type_map = NULL,
    .type_info = NULL,
    .derive_sertype = NULL,
    .get_serialized_size = st_get_serialized_size,
    .serialize_into = st_serialize_into,
};

struct ddsi_sertype* raw_sertype_new(const char* type_name, bool keyed) {
  struct ddsi_sertype* st = calloc(1, sizeof *st);
  if (st == NULL) return NULL;
  ddsi_sertype_init_flags(st, type_name, &raw_sertype_ops, &raw_serdata_ops,
                          keyed ? 0u : DDSI_SERTYPE_FLAG_TOPICKIND_NO_KEY);
  /* allowed_data_representation stays Cyclone's default (XCDR1 and XCDR2, like the idlc type's):
   * both topics of one name must have equal QoS, or the second is refused (INCONSISTENT_POLICY).
   * The writers ask for XCDR1, the only representation Fast DDS 2.9 accepts (shared/dds/NOTES.md). */
  return st;
}
