/* options: the fuzz program's command line (every count, rate and bound is a flag, so the ASan
 * run can send the same samples more slowly). `--help` lists them with their defaults.
 *   fuzz_options o;  if (!fuzz_options_parse(argc, argv, &o)) return 1;
 * Thread safety: call once from main. */
#ifndef CURBSIDE_FOREIGN_OPTIONS_H
#define CURBSIDE_FOREIGN_OPTIONS_H

#include <stdbool.h>
#include <stdint.h>

#include "frame_gen.h"
#include "malformed.h"
#include "wellformed.h"

typedef struct fuzz_options {
  int32_t domain;             /* --domain, default $CURBSIDE_DDS_DOMAIN */
  fuzz_schema schema;         /* --schema-hash, --dims (required) */
  uint64_t count;             /* --count: malformed samples */
  double rate_hz;             /* --rate: samples per second, every kind */
  uint64_t seed;              /* --seed */
  bool only[MK_COUNT];        /* --only: malformed categories sent */
  uint32_t wellformed_every;  /* --wellformed-every: one dds_write after every K malformed; 0 none */
  bool wellformed[WK_COUNT];  /* --wellformed: well-formed kinds sent */
  uint32_t large;             /* --large: samples of 64 KiB .. 1 MiB among the malformed */
  uint32_t vehicles;          /* --vehicles: distinct cycling fuzz vehicle ids */
  uint32_t first_vehicle;     /* --first-vehicle */
  uint32_t protect_vehicle;   /* --protect-vehicle: never sent (the test's well-behaved one) */
  uint32_t expect_publishers; /* --expect-publishers: wait for the service's status to count them */
  uint32_t match_timeout_ms;  /* --match-timeout-ms */
  uint32_t settle_ms;         /* --settle-ms: keep reading answers after the last write */
  uint32_t max_seconds;       /* --max-seconds: hard bound on the sending phase */
  uint32_t progress_s;        /* --progress-s: print progress and the service's counters this often; 0 never */
} fuzz_options;

bool fuzz_options_parse(int argc, char** argv, fuzz_options* o);

#endif
