/* fuzz_ctx: see fuzz_ctx.h. */
#include "fuzz_ctx.h"

#include <stdlib.h>
#include <string.h>

bool fuzz_ctx_init(fuzz_ctx* c, uint64_t seed, const fuzz_schema* s, uint32_t protected_vehicle, uint32_t first_vehicle,
                   uint32_t vehicles) {
  memset(c, 0, sizeof *c);
  c->rng = fuzz_rng_make(seed);
  c->schema = *s;
  c->protected_vehicle = protected_vehicle;
  c->first_vehicle = first_vehicle;
  c->vehicles = vehicles > 0 ? vehicles : 1;
  c->ws = frame_workspace_new();
  c->seqs = calloc(c->vehicles, sizeof *c->seqs);
  return c->ws != NULL && c->seqs != NULL;
}

void fuzz_ctx_fini(fuzz_ctx* c) {
  frame_workspace_free(c->ws);
  free(c->seqs);
  c->ws = NULL;
  c->seqs = NULL;
}

/* Ids at or past the end of the cycle skip the protected vehicle by moving one further. */
static uint32_t avoid(const fuzz_ctx* c, uint32_t id) { return id == c->protected_vehicle ? id + 0x10000u : id; }

void fuzz_next_vehicle(fuzz_ctx* c, uint32_t* vehicle, uint64_t* seq) {
  const uint32_t i = c->cursor++ % c->vehicles;
  *vehicle = avoid(c, c->first_vehicle + i);
  *seq = c->seqs[i]++;
}

uint32_t fuzz_jump_vehicle(const fuzz_ctx* c, uint32_t j) { return avoid(c, c->first_vehicle + c->vehicles + j); }
