/* selfcheck: before fuzzing, proves the encoder right against Cyclone's own CDR decoder, on a topic
 * of its own (SELFCHECK_TOPIC: nothing reaches the service). A local reader of the idlc
 * FeatureFrame type takes what a raw writer sends (Cyclone converts between the two sertypes on
 * local delivery, validating as it would data from the network): the valid XCDR1 (both byte
 * orders) and XCDR2 encodings must arrive with every value intact, and the oversize, huge-length
 * and random ones must be refused — which also shows why the raw sertype is needed (Cyclone's own
 * type never lets them out).
 *   if (!selfcheck_run(participant, &ctx, buf, cap)) return 1;
 * Thread safety: one thread. */
#ifndef CURBSIDE_FOREIGN_SELFCHECK_H
#define CURBSIDE_FOREIGN_SELFCHECK_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "dds/dds.h"
#include "fuzz_ctx.h"

#define SELFCHECK_PROBES 7
#define SELFCHECK_TOPIC "curbside/foreign_fuzz_selfcheck" /* Cyclone refuses "-" in a topic name */

bool selfcheck_run(dds_entity_t participant, fuzz_ctx* c, uint8_t* buf, size_t cap);

#endif
