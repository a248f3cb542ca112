/* answer_check: see answer_check.h. The first REPORT_FIRST non-finite numbers are printed with their field. */
#include "answer_check.h"

#include "../common/peer_endpoints.h"

#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

enum { TAKE_BATCH = 64, REPORT_FIRST = 10 };

dds_return_t answer_readers_create(dds_entity_t participant, uint32_t watch_vehicle, answer_readers* a) {
  memset(a, 0, sizeof *a);
  a->watch_vehicle = watch_vehicle;
  dds_return_t rc =
      peer_reader_create(participant, &curbside_msg_IntentFrame_desc, "curbside/intent", false, 32, &a->intent);
  if (rc == 0)
    rc = peer_reader_create(participant, &curbside_msg_ServiceStatus_desc, "curbside/status", true, 32, &a->status);
  return rc;
}

bool answer_readers_matched(const answer_readers* a) {
  return peer_reader_matched(a->intent) && peer_reader_matched(a->status);
}

/* Prints one non-finite number (the first REPORT_FIRST of them): `field` is the IDL path. */
static bool report(answer_stats* st, const char* field, double v) {
  if (st->reported++ < REPORT_FIRST) printf("foreign-fuzz: NON-FINITE %s = %g\n", field, v);
  return true;
}

static bool intent_nonfinite(answer_stats* st, const curbside_msg_IntentFrame* f) {
  bool bad = false;
  char field[160];
  for (uint32_t p = 0; p < f->pedestrians._length; ++p) {
    const curbside_msg_PedestrianIntent* d = &f->pedestrians._buffer[p];
    const struct {
      const char* name;
      float v;
    } fields[] = {{"p_raw", d->p_raw},
                  {"p_cal", d->p_cal},
                  {"confidence", d->confidence},
                  {"kl_score", d->kl_score},
                  {"d2", d->d2},
                  {"d2_class", d->d2_class},
                  {"kl_percentile", d->kl_percentile},
                  {"d2_percentile", d->d2_percentile},
                  {"d2_class_percentile", d->d2_class_percentile}};
    for (size_t k = 0; k < sizeof fields / sizeof fields[0]; ++k) {
      if (isfinite(fields[k].v)) continue;
      snprintf(field, sizeof field,
               "IntentFrame{vehicle %" PRIu32 ", frame_seq %" PRIu64 "}.pedestrians[%" PRIu32 "].%s", f->vehicle_id,
               f->frame_seq, p, fields[k].name);
      bad = report(st, field, fields[k].v);
    }
    for (int c = 0; c < 16; ++c) {
      if (isfinite(d->attention[c])) continue;
      snprintf(field, sizeof field,
               "IntentFrame{vehicle %" PRIu32 ", frame_seq %" PRIu64 "}.pedestrians[%" PRIu32 "].attention[%d]",
               f->vehicle_id, f->frame_seq, p, c);
      bad = report(st, field, d->attention[c]);
    }
  }
  return bad;
}

/* Percentiles in [0, 1]; reason one of the three; ABSTAIN exactly when the reason is not CONFIDENT
 * (docs/idl.md, "Answer semantics"). Counts each pedestrian's reason. */
static bool intent_inconsistent(answer_stats* st, const curbside_msg_IntentFrame* f) {
  bool bad = false;
  for (uint32_t p = 0; p < f->pedestrians._length; ++p) {
    const curbside_msg_PedestrianIntent* d = &f->pedestrians._buffer[p];
    const float pct[3] = {d->kl_percentile, d->d2_percentile, d->d2_class_percentile};
    bool ok = d->reason == curbside_msg_REASON_CONFIDENT || d->reason == curbside_msg_REASON_OUT_OF_DISTRIBUTION ||
              d->reason == curbside_msg_REASON_AMBIGUOUS;
    if (ok) ++st->reasons[d->reason];
    for (int k = 0; k < 3; ++k) ok = ok && pct[k] >= 0.0f && pct[k] <= 1.0f;
    ok = ok && ((d->decision == curbside_msg_DECISION_ABSTAIN) == (d->reason != curbside_msg_REASON_CONFIDENT));
    if (!ok && st->reported++ < REPORT_FIRST) {
      printf("foreign-fuzz: INCONSISTENT IntentFrame{vehicle %" PRIu32 ", frame_seq %" PRIu64 "}.pedestrians[%" PRIu32
             "]: decision %d reason %d percentiles %g %g %g\n",
             f->vehicle_id, f->frame_seq, p, (int)d->decision, (int)d->reason, pct[0], pct[1], pct[2]);
    }
    bad = bad || !ok;
  }
  return bad;
}

static bool status_nonfinite(answer_stats* st, const curbside_msg_ServiceStatus* s) {
  bool bad = false;
  char field[160];
  for (uint32_t w = 0; w < s->workers._length; ++w) {
    const float u = s->workers._buffer[w].utilisation;
    if (isfinite(u)) continue;
    snprintf(field, sizeof field, "ServiceStatus{%s}.workers[%" PRIu32 "].utilisation", s->instance_id, w);
    bad = report(st, field, u);
  }
  static const char* const names[3] = {"queue_latency", "inference_latency", "end_to_end_latency"};
  static const char* const quantiles[5] = {"p50_us", "p90_us", "p99_us", "p999_us", "max_us"};
  const curbside_msg_LatencyQuantiles* q[3] = {&s->queue_latency, &s->inference_latency, &s->end_to_end_latency};
  for (int i = 0; i < 3; ++i) {
    const float v[5] = {q[i]->p50_us, q[i]->p90_us, q[i]->p99_us, q[i]->p999_us, q[i]->max_us};
    for (int k = 0; k < 5; ++k) {
      if (isfinite(v[k])) continue;
      snprintf(field, sizeof field, "ServiceStatus{%s}.%s.%s", s->instance_id, names[i], quantiles[k]);
      bad = report(st, field, v[k]);
    }
  }
  return bad;
}

void answer_readers_poll(answer_readers* a) {
  void* samples[TAKE_BATCH];
  dds_sample_info_t infos[TAKE_BATCH];
  answer_stats* st = &a->stats;
  dds_return_t n;
  do {
    samples[0] = NULL;
    n = dds_take(a->intent, samples, infos, TAKE_BATCH, TAKE_BATCH);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const curbside_msg_IntentFrame* f = samples[i];
      ++st->intents;
      if (f->status == curbside_msg_STATUS_OK) ++st->intents_ok;
      if (f->vehicle_id == a->watch_vehicle) {
        ++st->watched;
        if (f->status == curbside_msg_STATUS_OK) {
          ++st->watched_ok;
        } else if (st->watched - st->watched_ok <= REPORT_FIRST) {
          printf("foreign-fuzz: NOT OK for the watched vehicle %" PRIu32 ", frame_seq %" PRIu64 ": status %d, \"%s\"\n",
                 f->vehicle_id, f->frame_seq, (int)f->status, f->status_message);
        }
      }
      if (intent_nonfinite(st, f)) ++st->nonfinite_intents;
      if (intent_inconsistent(st, f)) ++st->inconsistent_intents;
    }
    if (n > 0) dds_return_loan(a->intent, samples, n);
  } while (n == TAKE_BATCH);
  do {
    samples[0] = NULL;
    n = dds_take(a->status, samples, infos, TAKE_BATCH, TAKE_BATCH);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const curbside_msg_ServiceStatus* s = samples[i];
      ++st->statuses;
      if (status_nonfinite(st, s)) ++st->nonfinite_statuses;
      st->last_status = *s;
      st->last_status.workers._buffer = NULL; /* the loan's storage is not ours to keep */
      st->last_status.workers._length = st->last_status.workers._maximum = 0;
      st->have_status = true;
    }
    if (n > 0) dds_return_loan(a->status, samples, n);
  } while (n == TAKE_BATCH);
}
