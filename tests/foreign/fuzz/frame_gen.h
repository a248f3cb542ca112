/* frame_gen: FeatureFrames built in the idlc-generated C type (curbside.h from idl/curbside.idl),
 * well-formed for the model's schema or deliberately not, and their CDR encoding (XCDR1 or XCDR2
 * layout, either byte order, any encapsulation id) without Cyclone's bound checks.
 *   frame_workspace* ws = frame_workspace_new();
 *   curbside_msg_FeatureFrame* f = frame_valid(ws, &rng, &schema, 1234, 7, now_ns, 3);
 *   size_t n = frame_encode(f, buf, cap, CDR_ENCAP_CDR_LE, CDR_LITTLE, false);
 * Thread safety: a workspace belongs to one thread; storage is allocated once, for the largest
 * frame any generator builds (FRAME_MAX_PEDESTRIANS x 3 x FRAME_MAX_VALUES floats). */
#ifndef CURBSIDE_FOREIGN_FRAME_GEN_H
#define CURBSIDE_FOREIGN_FRAME_GEN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "curbside.h"
#include "rng.h"

#define FRAME_MAX_PEDESTRIANS 256 /* > MAX_PEDESTRIANS = 64: room for oversize frames */
#define FRAME_MAX_VALUES 256      /* > MAX_STREAM_FEATURES = 96: room for oversize streams */

/* What the service's model expects: FeatureSchema::hash() and the three raw stream sizes. */
typedef struct fuzz_schema {
  uint64_t hash;
  uint32_t dims[3]; /* attention, positional, situational */
} fuzz_schema;

typedef struct frame_workspace {
  curbside_msg_FeatureFrame frame;
  curbside_msg_PedestrianFeatures pedestrians[FRAME_MAX_PEDESTRIANS];
  float values[FRAME_MAX_PEDESTRIANS][3][FRAME_MAX_VALUES];
} frame_workspace;

frame_workspace* frame_workspace_new(void);
void frame_workspace_free(frame_workspace* ws);

/* A frame the model accepts: `n` (1..64) pedestrians with distinct track ids, streams of the
 * schema's sizes, values in [-1, 1]. */
curbside_msg_FeatureFrame* frame_valid(frame_workspace* ws, fuzz_rng* r, const fuzz_schema* s, uint32_t vehicle,
                                       uint64_t seq, uint64_t stamp_ns, uint32_t n);

/* Sets stream `stream` of every pedestrian to `n` values (n <= FRAME_MAX_VALUES). */
void frame_resize_stream(frame_workspace* ws, fuzz_rng* r, int stream, uint32_t n);

/* Overwrites some feature values with extremes (1e25, -1e30, FLT_MAX, denormals, NaN, Inf, -0). */
void frame_put_extremes(frame_workspace* ws, fuzz_rng* r);

/* The CDR encoding of `f` into buf (at most cap bytes; returns the size, or 0 if it did not fit).
 * xcdr2: the PLAIN_CDR2 layout of this @final type (8-byte values aligned on 4, a DHEADER before
 * the sequence of structs); otherwise XCDR1. Sequence lengths are written as they are, bound or not. */
size_t frame_encode(const curbside_msg_FeatureFrame* f, uint8_t* buf, size_t cap, uint16_t encap_id, int order,
                    bool xcdr2);

#endif
