/* answer_check: Cyclone DDS readers on curbside/intent and curbside/status (idlc types, XCDR1),
 * proving a foreign participant can consume the service's answers, and flagging any answer that
 * carries a non-finite number (p_raw, p_cal, confidence, kl_score, d2, d2_class, the three
 * percentiles, attention; in a status: worker utilisation and latency quantiles) or an
 * inconsistent one (a percentile outside [0, 1], an unknown reason, ABSTAIN without an abstain
 * reason or a reason without ABSTAIN).
 *   answer_readers a;  answer_readers_create(pp, 1, &a);
 *   answer_readers_poll(&a);            // non-blocking: takes what has arrived
 *   a.stats.intents, a.stats.nonfinite_intents, a.stats.inconsistent_intents, a.stats.last_status
 * QoS requested (RxO against deploy/profiles/qos.xml): intent RELIABLE VOLATILE with the default
 * AUTOMATIC liveliness of infinite lease and no deadline — an offered MANUAL_BY_TOPIC 1 s and
 * deadline 100 ms satisfy that (offered kind >= requested, offered lease and period <= requested);
 * status RELIABLE TRANSIENT_LOCAL, as offered.
 * Thread safety: one thread polls. */
#ifndef CURBSIDE_FOREIGN_ANSWER_CHECK_H
#define CURBSIDE_FOREIGN_ANSWER_CHECK_H

#include <stdbool.h>
#include <stdint.h>

#include "curbside.h"
#include "dds/dds.h"

typedef struct answer_stats {
  uint64_t intents;    /* IntentFrames taken */
  uint64_t intents_ok; /* ... with STATUS_OK */
  uint64_t watched;    /* ... for the watched vehicle (the test's well-behaved one) */
  uint64_t watched_ok;
  uint64_t nonfinite_intents;    /* ... with a non-finite number anywhere */
  uint64_t inconsistent_intents; /* ... with a percentile, reason or decision out of its contract */
  uint64_t reasons[3];           /* pedestrians per DecisionReason (CONFIDENT, OUT_OF_DISTRIBUTION, AMBIGUOUS) */
  uint64_t statuses;             /* ServiceStatus samples taken */
  uint64_t nonfinite_statuses;
  uint32_t reported; /* non-finite numbers printed so far (the first few are) */
  bool have_status;
  curbside_msg_ServiceStatus last_status; /* counters only: strings and sequences not kept */
} answer_stats;

typedef struct answer_readers {
  uint32_t watch_vehicle;
  dds_entity_t intent;
  dds_entity_t status;
  answer_stats stats;
} answer_readers;

/* 0 on success, else a DDS return code (negative). Answers for `watch_vehicle` are counted apart. */
dds_return_t answer_readers_create(dds_entity_t participant, uint32_t watch_vehicle, answer_readers* a);
void answer_readers_poll(answer_readers* a);
/* Both readers have matched a writer. */
bool answer_readers_matched(const answer_readers* a);

#endif
