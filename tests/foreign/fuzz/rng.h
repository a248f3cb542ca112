/* rng: a deterministic pseudo-random stream (splitmix64), so a fuzz run is reproducible from its
 * seed on any machine.
 *   fuzz_rng r = fuzz_rng_make(42);  uint32_t n = fuzz_rng_below(&r, 65);  // 0..64
 * Thread safety: one stream per thread (the fuzz program has one). */
#ifndef CURBSIDE_FOREIGN_RNG_H
#define CURBSIDE_FOREIGN_RNG_H

#include <stdint.h>

typedef struct fuzz_rng {
  uint64_t state;
} fuzz_rng;

static inline fuzz_rng fuzz_rng_make(uint64_t seed) {
  fuzz_rng r = {seed};
  return r;
}

static inline uint64_t fuzz_rng_next(fuzz_rng* r) {
  uint64_t z = (r->state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/* Uniform in 0..n-1 (n > 0); the modulo bias is irrelevant for fuzzing. */
static inline uint32_t fuzz_rng_below(fuzz_rng* r, uint32_t n) { return (uint32_t)(fuzz_rng_next(r) % n); }

/* Uniform in [lo, hi]. */
static inline float fuzz_rng_float(fuzz_rng* r, float lo, float hi) {
  return lo + (hi - lo) * (float)((fuzz_rng_next(r) >> 40) * (1.0 / 16777216.0));
}

#endif
