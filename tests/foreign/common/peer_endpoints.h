/* peer_endpoints: the Cyclone DDS endpoints both foreign programs (fuzz/, producer/) open towards
 * curbsided the same way: readers of its topics (RELIABLE, XCDR1, the durability and history
 * given) and "is this endpoint matched" checks.
 *   dds_entity_t intent;
 *   if (peer_reader_create(pp, &curbside_msg_IntentFrame_desc, "curbside/intent", false, 32, &intent) != 0) ...
 *   while (!peer_reader_matched(intent)) ...
 * Thread safety: as Cyclone's own calls (any thread). */
#ifndef CURBSIDE_FOREIGN_PEER_ENDPOINTS_H
#define CURBSIDE_FOREIGN_PEER_ENDPOINTS_H

#include <stdbool.h>
#include <stdint.h>

#include <dds/dds.h>

/* A reader of `topic`: TRANSIENT_LOCAL or VOLATILE, KEEP_LAST `depth` (0: KEEP_ALL). 0 or the
 * Cyclone error of the failing call. */
dds_return_t peer_reader_create(dds_entity_t participant, const dds_topic_descriptor_t* desc, const char* topic,
                                bool transient_local, int32_t depth, dds_entity_t* out);

/* True once the reader (writer) has matched at least one peer endpoint. */
bool peer_reader_matched(dds_entity_t reader);
bool peer_writer_matched(dds_entity_t writer);

#endif
