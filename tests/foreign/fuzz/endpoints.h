/* endpoints: the fuzz program's Cyclone DDS entities — one participant on the test's domain
 * (loopback-only by CYCLONEDDS_URI), the raw and the typed writer of curbside/features, the raw
 * writer of curbside/control, and the answer readers.
 *   fuzz_endpoints e;  if (endpoints_create(domain, 1, &e) != 0) ...;  endpoints_delete(&e);
 * Writers: RELIABLE VOLATILE (the service's curbside_features_reader / curbside_control_reader are
 * RELIABLE VOLATILE KEEP_LAST), XCDR1 announced; raw ones KEEP_ALL so nothing is replaced before
 * it is acknowledged (the writer blocks, up to 5 s, when its history is full of unacknowledged
 * samples), the typed one KEEP_LAST 1 per vehicle.
 * Thread safety: one thread. */
#ifndef CURBSIDE_FOREIGN_ENDPOINTS_H
#define CURBSIDE_FOREIGN_ENDPOINTS_H

#include <stdint.h>

#include "answer_check.h"
#include "dds/dds.h"

typedef struct fuzz_endpoints {
  dds_entity_t participant;
  dds_entity_t features_topic; /* idlc curbside::msg::FeatureFrame */
  dds_entity_t raw_features;   /* writer, raw_sertype "curbside::msg::FeatureFrame" */
  dds_entity_t typed_features; /* writer, idlc type */
  dds_entity_t raw_control;    /* writer, raw_sertype "curbside::msg::ControlRequest" (keyless) */
  const struct ddsi_sertype* raw_features_type;
  const struct ddsi_sertype* raw_control_type;
  answer_readers answers;
} fuzz_endpoints;

/* 0 on success; else prints what failed and returns a DDS return code. */
dds_return_t endpoints_create(int32_t domain, uint32_t watch_vehicle, fuzz_endpoints* e);
void endpoints_delete(fuzz_endpoints* e);
/* Every writer and reader has matched the service; then, if expect_publishers > 0, the service's
 * status counts that many features writers (its reader's half of discovery). */
bool endpoints_wait_matched(fuzz_endpoints* e, uint32_t expect_publishers, uint32_t timeout_ms);

#endif
