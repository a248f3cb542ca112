/* answers: see answers.h. CSV columns: vehicle,frame_seq,status,track_id,p_cal,decision,reason,message
 * (status, decision and reason by their IDL names without the prefix; p_cal as %.9g, which
 * round-trips a float; message quoted, quotes doubled). */
#include "answers.h"

#include "../common/peer_endpoints.h"

#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

enum { TAKE_BATCH = 64, REPORT_FIRST = 10 };

static const char* const status_names[] = {"OK",      "INVALID_ARGUMENT", "NOT_FOUND", "UNAVAILABLE",
                                           "EXPIRED", "INTERNAL",         "OVERLOADED"};
static const char* const decision_names[] = {"NO_CROSS", "CROSS", "ABSTAIN"};
static const char* const reason_names[] = {"CONFIDENT", "OUT_OF_DISTRIBUTION", "AMBIGUOUS", "INSUFFICIENT_HISTORY"};
#define COUNT_OF(a) (sizeof(a) / sizeof((a)[0]))

dds_return_t answer_log_create(dds_entity_t participant, const obs_script* script, uint32_t warm_up_vehicle, FILE* csv,
                               answer_log* a) {
  memset(a, 0, sizeof *a);
  a->script = script;
  a->warm_up_vehicle = warm_up_vehicle;
  a->csv = csv;
  a->n.state = -1;
  a->answered = calloc(script->n_frames, sizeof *a->answered);
  if (a->answered == NULL) return DDS_RETCODE_OUT_OF_RESOURCES;
  /* intent KEEP_ALL: polled every frame period, nothing is replaced; status: the latest only. */
  dds_return_t rc =
      peer_reader_create(participant, &curbside_msg_IntentFrame_desc, "curbside/intent", false, 0, &a->intent);
  if (rc == 0)
    rc = peer_reader_create(participant, &curbside_msg_ServiceStatus_desc, "curbside/status", true, 1, &a->status);
  fprintf(csv, "vehicle,frame_seq,status,track_id,p_cal,decision,reason,message\n");
  return rc;
}

void answer_log_delete(answer_log* a) {
  free(a->answered);
  a->answered = NULL;
}

bool answer_log_matched(const answer_log* a) {
  return peer_reader_matched(a->intent) && peer_reader_matched(a->status);
}

/* The script frame (vehicle, frame_seq) answers, or -1. */
static long find_frame(answer_log* a, uint32_t vehicle, uint64_t seq) {
  const size_t n = a->script->n_frames;
  for (size_t k = 0; k < n; ++k) {
    const size_t i = (a->hint + k) % n;
    const curbside_msg_ObservationFrame* f = &a->script->frames[i];
    if (f->vehicle_id == vehicle && f->frame_seq == seq) {
      a->hint = i;
      return (long)i;
    }
  }
  return -1;
}

/* Writes the reason into `why` and returns true (the answer is malformed). */
__attribute__((format(printf, 3, 4))) static bool say(char* why, size_t cap, const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  vsnprintf(why, cap, fmt, args);
  va_end(args);
  return true;
}

static bool unit_interval(float v) { return isfinite(v) && v >= 0.0f && v <= 1.0f; }

/* What is wrong with answer `f` to script frame `i`, in `why`; false if nothing. */
static bool malformed(const answer_log* a, long i, const curbside_msg_IntentFrame* f, char* why, size_t cap) {
  if (i < 0) return say(why, cap, "answers a frame this script never sent");
  if (a->answered[i]) return say(why, cap, "a second answer to the same frame");
  if ((uint32_t)f->status >= COUNT_OF(status_names)) return say(why, cap, "status %d is no StatusCode", (int)f->status);
  if (memchr(f->status_message, '\0', sizeof f->status_message) == NULL)
    return say(why, cap, "status_message not terminated");
  if (f->status != curbside_msg_STATUS_OK) {
    if (f->pedestrians._length != 0)
      return say(why, cap, "%" PRIu32 " pedestrians in a refusal", f->pedestrians._length);
    if (f->status_message[0] == '\0') return say(why, cap, "a refusal without a message");
    return false;
  }
  const curbside_msg_ObservationFrame* sent = &a->script->frames[i];
  if (f->pedestrians._length != a->script->n_pedestrians[i])
    return say(why, cap, "%" PRIu32 " pedestrians, the frame had %" PRIu32, f->pedestrians._length,
               a->script->n_pedestrians[i]);
  uint32_t p = 0;
  for (uint32_t u = 0; u < sent->road_users._length; ++u) {
    const curbside_msg_ObservedRoadUser* user = &sent->road_users._buffer[u];
    if (user->object_class != curbside_msg_OBJECT_PEDESTRIAN) continue;
    const curbside_msg_PedestrianIntent* d = &f->pedestrians._buffer[p];
    if (d->track_id != user->track_id)
      return say(why, cap, "pedestrians[%" PRIu32 "].track_id %" PRIu32 ", the frame's is %" PRIu32, p, d->track_id,
                 user->track_id);
    if (!unit_interval(d->p_raw) || !unit_interval(d->p_cal) || !unit_interval(d->confidence))
      return say(why, cap, "pedestrians[%" PRIu32 "]: p_raw %g, p_cal %g, confidence %g not all in [0, 1]", p, d->p_raw,
                 d->p_cal, d->confidence);
    if ((uint32_t)d->decision >= COUNT_OF(decision_names) || (uint32_t)d->reason >= COUNT_OF(reason_names))
      return say(why, cap, "pedestrians[%" PRIu32 "]: decision %d, reason %d", p, (int)d->decision, (int)d->reason);
    if ((d->decision == curbside_msg_DECISION_ABSTAIN) != (d->reason != curbside_msg_REASON_CONFIDENT))
      return say(why, cap, "pedestrians[%" PRIu32 "]: decision %s with reason %s", p, decision_names[d->decision],
                 reason_names[d->reason]);
    if (d->reason == curbside_msg_REASON_INSUFFICIENT_HISTORY && d->p_cal != 0.5f)
      return say(why, cap, "pedestrians[%" PRIu32 "]: p_cal %g with INSUFFICIENT_HISTORY", p, d->p_cal);
    ++p;
  }
  return false;
}

static void csv_quoted(FILE* csv, const char* s) {
  fputc('"', csv);
  for (; *s; ++s) {
    if (*s == '"') fputc('"', csv);
    fputc(*s, csv);
  }
  fputc('"', csv);
}

static void log_answer(answer_log* a, const curbside_msg_IntentFrame* f) {
  answer_counts* n = &a->n;
  ++n->answered;
  if (f->status == curbside_msg_STATUS_OK) {
    ++n->ok;
  } else if (f->status == curbside_msg_STATUS_INVALID_ARGUMENT) {
    ++n->invalid;
  } else {
    ++n->other;
  }
  const char* status = status_names[f->status];
  if (f->pedestrians._length == 0) {
    fprintf(a->csv, "%" PRIu32 ",%" PRIu64 ",%s,,,,,", f->vehicle_id, f->frame_seq, status);
    csv_quoted(a->csv, f->status_message);
    fputc('\n', a->csv);
  }
  for (uint32_t p = 0; p < f->pedestrians._length; ++p) {
    const curbside_msg_PedestrianIntent* d = &f->pedestrians._buffer[p];
    ++n->pedestrians;
    if (d->reason == curbside_msg_REASON_INSUFFICIENT_HISTORY) ++n->short_history;
    fprintf(a->csv, "%" PRIu32 ",%" PRIu64 ",%s,%" PRIu32 ",%.9g,%s,%s,", f->vehicle_id, f->frame_seq, status,
            d->track_id, (double)d->p_cal, decision_names[d->decision], reason_names[d->reason]);
    csv_quoted(a->csv, f->status_message);
    fputc('\n', a->csv);
  }
}

static void take_intents(answer_log* a) {
  void* samples[TAKE_BATCH];
  dds_sample_info_t infos[TAKE_BATCH];
  char why[200];
  dds_return_t n;
  do {
    samples[0] = NULL;
    n = dds_take(a->intent, samples, infos, TAKE_BATCH, TAKE_BATCH);
    for (dds_return_t k = 0; k < n; ++k) {
      if (!infos[k].valid_data) continue;
      const curbside_msg_IntentFrame* f = samples[k];
      ++a->n.intents;
      if (f->vehicle_id == a->warm_up_vehicle) {
        ++a->n.warm_up;
        continue;
      }
      const long i = find_frame(a, f->vehicle_id, f->frame_seq);
      if (malformed(a, i, f, why, sizeof why)) {
        if (a->n.malformed++ < REPORT_FIRST)
          printf("foreign-producer: MALFORMED answer to vehicle %" PRIu32 " frame_seq %" PRIu64 ": %s\n", f->vehicle_id,
                 f->frame_seq, why);
        continue;
      }
      a->answered[i] = true;
      log_answer(a, f);
    }
    if (n > 0) dds_return_loan(a->intent, samples, n);
  } while (n == TAKE_BATCH);
}

static void take_statuses(answer_log* a) {
  void* samples[TAKE_BATCH];
  dds_sample_info_t infos[TAKE_BATCH];
  dds_return_t n;
  do {
    samples[0] = NULL;
    n = dds_take(a->status, samples, infos, TAKE_BATCH, TAKE_BATCH);
    for (dds_return_t k = 0; k < n; ++k) {
      if (!infos[k].valid_data) continue;
      const curbside_msg_ServiceStatus* s = samples[k];
      ++a->n.statuses;
      a->n.observations_publishers = s->observations_publishers;
      a->n.state = (int32_t)s->state;
    }
    if (n > 0) dds_return_loan(a->status, samples, n);
  } while (n == TAKE_BATCH);
}

void answer_log_poll(answer_log* a) {
  take_intents(a);
  take_statuses(a);
}
