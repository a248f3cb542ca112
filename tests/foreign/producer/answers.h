/* answers: the producer's Cyclone DDS readers of curbside/intent and curbside/status (idlc types,
 * XCDR1). Every IntentFrame is checked against the frame it answers before it is logged; one that
 * fails a check is counted as malformed, printed (the first few) and not logged, never a crash.
 * An answer is well-formed when:
 *   - it answers a script frame (vehicle and frame_seq) that has not been answered before;
 *   - its status is a StatusCode; a status other than OK carries no pedestrians and a message;
 *   - an OK answer has one pedestrian per OBJECT_PEDESTRIAN road user of that frame, with their
 *     track ids in their order; p_raw, p_cal, confidence finite in [0, 1]; decision a Decision and
 *     reason a DecisionReason, ABSTAIN exactly when the reason is not CONFIDENT; p_cal 0.5 when
 *     the reason is INSUFFICIENT_HISTORY (docs/idl.md, "Short history").
 * Answers to the warm-up vehicle are only counted. The CSV (header in answers.c) has one row per
 * pedestrian of an OK answer, and one row with empty pedestrian fields per answer without any.
 *   answer_log a;  answer_log_create(pp, &script, 4000000000u, csv, &a);
 *   answer_log_poll(&a);              // non-blocking: takes, checks and logs what has arrived
 *   answer_log_delete(&a);
 * QoS requested: intent RELIABLE VOLATILE KEEP_ALL with the default AUTOMATIC liveliness and no
 * deadline (the service's MANUAL_BY_TOPIC 1 s and deadline 100 ms offer satisfies both); status
 * RELIABLE TRANSIENT_LOCAL, as offered.
 * Thread safety: one thread polls. */
#ifndef CURBSIDE_FOREIGN_PRODUCER_ANSWERS_H
#define CURBSIDE_FOREIGN_PRODUCER_ANSWERS_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "curbside.h"
#include "dds/dds.h"
#include "script.h"

typedef struct answer_counts {
  uint64_t intents;                 /* IntentFrames taken, every vehicle */
  uint64_t warm_up;                 /* ... answering the warm-up vehicle */
  uint64_t answered;                /* script frames answered (well-formed answers) */
  uint64_t malformed;               /* answers failing a check (not logged) */
  uint64_t ok;                      /* well-formed answers with STATUS_OK */
  uint64_t invalid;                 /* ... STATUS_INVALID_ARGUMENT */
  uint64_t other;                   /* ... any other status */
  uint64_t pedestrians;             /* pedestrian rows of OK answers */
  uint64_t short_history;           /* ... of which REASON_INSUFFICIENT_HISTORY */
  uint64_t statuses;                /* ServiceStatus samples taken */
  uint32_t observations_publishers; /* the latest status's count (0 before any) */
  int32_t state;                    /* the latest status's ServiceState, -1 before any */
} answer_counts;

typedef struct answer_log {
  const obs_script* script;
  uint32_t warm_up_vehicle;
  FILE* csv;
  bool* answered; /* per script frame */
  size_t hint;    /* where the last answered frame was: answers come in send order, mostly */
  dds_entity_t intent;
  dds_entity_t status;
  answer_counts n;
} answer_log;

/* 0 on success, else a DDS return code (negative). Writes the CSV header. */
dds_return_t answer_log_create(dds_entity_t participant, const obs_script* script, uint32_t warm_up_vehicle, FILE* csv,
                               answer_log* a);
void answer_log_poll(answer_log* a);
/* Both readers have matched a writer. */
bool answer_log_matched(const answer_log* a);
void answer_log_delete(answer_log* a);

#endif
