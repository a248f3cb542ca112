/* fuzz_ctx: the state every generator shares — the seeded random stream, the model's schema, the
 * frame workspace, and the fuzz vehicles (a cycle of ids with their next frame_seq, plus the
 * seq-jump vehicles). The test's well-behaved vehicle is never among them.
 *   fuzz_ctx c;  fuzz_ctx_init(&c, seed, &schema, 1, 1000, 10000);   // vehicles 1000..10999
 * Thread safety: a context belongs to one thread. */
#ifndef CURBSIDE_FOREIGN_FUZZ_CTX_H
#define CURBSIDE_FOREIGN_FUZZ_CTX_H

#include <stdbool.h>
#include <stdint.h>

#include "frame_gen.h"
#include "rng.h"

#define FUZZ_JUMP_VEHICLES 16 /* vehicles whose frame_seq jumps, just past the cycling ones */

typedef struct fuzz_ctx {
  fuzz_rng rng;
  fuzz_schema schema;
  frame_workspace* ws;
  uint32_t protected_vehicle; /* the test's vehicle: never sent */
  uint32_t first_vehicle;     /* cycling fuzz vehicles: first_vehicle .. first_vehicle + vehicles - 1 */
  uint32_t vehicles;
  uint32_t cursor; /* next cycling vehicle */
  uint64_t* seqs;  /* next frame_seq per cycling vehicle */
  uint32_t jump_turn;
  uint64_t jump_seqs[FUZZ_JUMP_VEHICLES];
  uint64_t now_ns; /* CLOCK_REALTIME, refreshed by the caller */
} fuzz_ctx;

bool fuzz_ctx_init(fuzz_ctx* c, uint64_t seed, const fuzz_schema* s, uint32_t protected_vehicle, uint32_t first_vehicle,
                   uint32_t vehicles);
void fuzz_ctx_fini(fuzz_ctx* c);
/* The next cycling vehicle and its next frame_seq. */
void fuzz_next_vehicle(fuzz_ctx* c, uint32_t* vehicle, uint64_t* seq);
/* Seq-jump vehicle number j (0..FUZZ_JUMP_VEHICLES-1). */
uint32_t fuzz_jump_vehicle(const fuzz_ctx* c, uint32_t j);

#endif
