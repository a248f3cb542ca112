/* raw_sertype: a Cyclone DDS sertype whose samples are opaque bytes, so dds_writecdr() puts on the
 * wire exactly the bytes we built (encapsulation header included), valid or not.
 *
 * Why not the idlc type's own sertype: Cyclone 0.10's default serdata (ddsi_serdata_default.c)
 * runs dds_stream_normalize() in from_ser_iov and returns NULL for anything that is not a valid
 * sample of the type (oversize sequences, truncation, garbage), and 0.10 has no public call that
 * returns a writer's sertype anyway. This sertype validates nothing.
 *
 *   struct ddsi_sertype* st = raw_sertype_new("curbside::msg::FeatureFrame", true);
 *   dds_entity_t t = dds_create_topic_sertype(pp, "curbside/features", &st, NULL, NULL, NULL);
 *   ddsrt_iovec_t iov = {.iov_base = bytes, .iov_len = n};
 *   struct ddsi_serdata* d = raw_serdata_make(st, &iov, n, key);   // then dds_writecdr(wr, d)
 *
 * The instance key Cyclone uses for its own bookkeeping is the `key` given here (a small
 * number: the fuzz program cycles through a few); no key hash goes on the wire, so the receiver
 * computes the key from the payload. Thread safety: as any Cyclone sertype (immutable). */
#ifndef CURBSIDE_FOREIGN_RAW_SERTYPE_H
#define CURBSIDE_FOREIGN_RAW_SERTYPE_H

#include <stdbool.h>
#include <stdint.h>

#include "dds/dds.h"
#include "dds/ddsi/ddsi_serdata.h"
#include "dds/ddsi/ddsi_sertype.h"

/* A new sertype named `type_name` (the IDL's scoped name, which is what DDS matches on). */
struct ddsi_sertype* raw_sertype_new(const char* type_name, bool keyed);

/* A DATA serdata holding a copy of `size` bytes, with Cyclone-side instance key `key`. NULL on
 * allocation failure. dds_writecdr() consumes the reference. */
struct ddsi_serdata* raw_serdata_make(const struct ddsi_sertype* type, const ddsrt_iovec_t* iov, size_t size,
                                      uint32_t key);

#endif
