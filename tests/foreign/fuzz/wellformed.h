/* wellformed: FeatureFrames that are valid CDR within every IDL bound — Cyclone's own dds_write
 * sends them — but carry what a careless or hostile peer might: extreme feature values, frame_seq
 * jumps, odd source stamps, stream sizes the model does not expect, and many vehicles.
 *   const curbside_msg_FeatureFrame* f = wellformed_make(&ctx, WK_EXTREME);   // dds_write(wr, f)
 * Thread safety: as the fuzz_ctx it uses (one thread). */
#ifndef CURBSIDE_FOREIGN_WELLFORMED_H
#define CURBSIDE_FOREIGN_WELLFORMED_H

#include "fuzz_ctx.h"

enum wellformed_kind {
  WK_VALID,    /* valid frames of 1..8 (sometimes 64) pedestrians; one in ten with a wrong stream size */
  WK_EXTREME,  /* 1e25, -1e30, FLT_MAX, denormals, NaN, Inf, -0 among the features */
  WK_SEQ_JUMP, /* 16 vehicles whose frame_seq jumps to 2^62, 2^63, UINT64_MAX, back, past max_seq_jump */
  WK_STAMPS,   /* source_stamp_ns 0, 1, an hour ahead, a day old, UINT64_MAX */
  WK_COUNT
};
extern const char* const wellformed_names[WK_COUNT];

const curbside_msg_FeatureFrame* wellformed_make(fuzz_ctx* c, int kind);

#endif
