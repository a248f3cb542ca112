/* selfcheck: see selfcheck.h. */
#include "selfcheck.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cdr_writer.h"
#include "malformed.h"
#include "raw_sertype.h"

typedef struct probe {
  const char* name;
  bool valid; /* Cyclone must deliver it intact; else it must refuse it */
  size_t size;
  curbside_msg_FeatureFrame* expected; /* a deep copy of what was encoded (valid probes) */
} probe;

static bool same_stream(const dds_sequence_float* a, const dds_sequence_float* b) {
  return a->_length == b->_length && memcmp(a->_buffer, b->_buffer, a->_length * sizeof(float)) == 0;
}

static bool same_frame(const curbside_msg_FeatureFrame* a, const curbside_msg_FeatureFrame* b) {
  if (a->vehicle_id != b->vehicle_id || a->frame_seq != b->frame_seq || a->source_stamp_ns != b->source_stamp_ns ||
      a->schema_hash != b->schema_hash || a->pedestrians._length != b->pedestrians._length) {
    return false;
  }
  for (uint32_t p = 0; p < a->pedestrians._length; ++p) {
    const curbside_msg_PedestrianFeatures *x = &a->pedestrians._buffer[p], *y = &b->pedestrians._buffer[p];
    if (x->track_id != y->track_id || !same_stream(&x->attention, &y->attention) ||
        !same_stream(&x->positional, &y->positional) || !same_stream(&x->situational, &y->situational)) {
      return false;
    }
  }
  return true;
}

/* A deep copy of the workspace frame (the workspace is reused by the next probe). */
static curbside_msg_FeatureFrame* copy_frame(const curbside_msg_FeatureFrame* f) {
  curbside_msg_FeatureFrame* out = calloc(1, sizeof *out);
  *out = *f;
  out->pedestrians._buffer = calloc(f->pedestrians._length, sizeof *out->pedestrians._buffer);
  out->pedestrians._release = true;
  out->pedestrians._maximum = f->pedestrians._length; /* dds_sample_free walks _maximum elements */
  for (uint32_t p = 0; p < f->pedestrians._length; ++p) {
    const curbside_msg_PedestrianFeatures* src = &f->pedestrians._buffer[p];
    curbside_msg_PedestrianFeatures* dst = &out->pedestrians._buffer[p];
    *dst = *src;
    const dds_sequence_float* from[3] = {&src->attention, &src->positional, &src->situational};
    dds_sequence_float* to[3] = {&dst->attention, &dst->positional, &dst->situational};
    for (int s = 0; s < 3; ++s) {
      to[s]->_buffer = calloc(from[s]->_length + 1, sizeof(float));
      memcpy(to[s]->_buffer, from[s]->_buffer, from[s]->_length * sizeof(float));
      to[s]->_release = true;
      to[s]->_maximum = from[s]->_length;
    }
  }
  return out;
}

static void send_probe(dds_entity_t writer, const struct ddsi_sertype* type, const uint8_t* buf, size_t n) {
  ddsrt_iovec_t iov = {.iov_base = (void*)buf, .iov_len = (ddsrt_iov_len_t)n};
  struct ddsi_serdata* d = raw_serdata_make(type, &iov, n, 0);
  if (d != NULL) (void)dds_writecdr(writer, d);
}

bool selfcheck_run(dds_entity_t participant, fuzz_ctx* c, uint8_t* buf, size_t cap) {
  /* The typed topic first: the raw one then joins its QoS (the other way round is refused). */
  const dds_entity_t typed_topic =
      dds_create_topic(participant, &curbside_msg_FeatureFrame_desc, SELFCHECK_TOPIC, NULL, NULL);
  struct ddsi_sertype* st = raw_sertype_new("curbside::msg::FeatureFrame", true);
  const dds_entity_t raw_topic = dds_create_topic_sertype(participant, SELFCHECK_TOPIC, &st, NULL, NULL, NULL);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  const dds_entity_t writer = raw_topic < 0 ? raw_topic : dds_create_writer(participant, raw_topic, q, NULL);
  const dds_entity_t reader = typed_topic < 0 ? typed_topic : dds_create_reader(participant, typed_topic, q, NULL);
  dds_delete_qos(q);
  if (writer < 0 || reader < 0) {
    fprintf(stderr, "curbside-foreign-fuzz: selfcheck entities: %s\n", dds_strretcode(writer < 0 ? writer : reader));
    return false;
  }
  printf(
      "foreign-fuzz: selfcheck: Cyclone now logs 3 'deserialization ... failed in type conversion'"
      " for the probes it must refuse\n");
  probe probes[SELFCHECK_PROBES] = {{"xcdr1-le", true, 0, NULL},  {"xcdr1-be", true, 0, NULL},
                                    {"xcdr2-le", true, 0, NULL},  {"xcdr2-be", true, 0, NULL},
                                    {"oversize", false, 0, NULL}, {"huge_length", false, 0, NULL},
                                    {"random", false, 0, NULL}};
  for (int i = 0; i < SELFCHECK_PROBES; ++i) {
    uint32_t vehicle;
    uint64_t seq;
    fuzz_next_vehicle(c, &vehicle, &seq);
    curbside_msg_FeatureFrame* f = frame_valid(c->ws, &c->rng, &c->schema, vehicle, seq, c->now_ns, 2 + (uint32_t)i);
    size_t n = 0;
    switch (i) {
      case 0:
        n = frame_encode(f, buf, cap, CDR_ENCAP_CDR_LE, CDR_LITTLE, false);
        break;
      case 1:
        n = frame_encode(f, buf, cap, CDR_ENCAP_CDR_BE, CDR_BIG, false);
        break;
      case 2:
        n = frame_encode(f, buf, cap, CDR_ENCAP_CDR2_LE, CDR_LITTLE, true);
        break;
      case 3:
        n = frame_encode(f, buf, cap, CDR_ENCAP_CDR2_BE, CDR_BIG, true);
        break;
      case 4:
        n = malformed_make(c, MK_OVERSIZE, buf, cap);
        break;
      case 5:
        n = malformed_make(c, MK_HUGE_LENGTH, buf, cap);
        break;
      default:
        n = malformed_make(c, MK_RANDOM, buf, cap);
        break;
    }
    if (probes[i].valid) probes[i].expected = copy_frame(f);
    probes[i].size = n;
    send_probe(writer, st, buf, n);
  }
  /* Local delivery is synchronous, but leave a moment for anything asynchronous. */
  dds_sleepfor(DDS_MSECS(200));
  bool arrived[SELFCHECK_PROBES] = {false}, intact[SELFCHECK_PROBES] = {false};
  int unexpected = 0;
  void* samples[16] = {NULL};
  dds_sample_info_t infos[16];
  const dds_return_t n = dds_take(reader, samples, infos, 16, 16);
  for (dds_return_t k = 0; k < n; ++k) {
    if (!infos[k].valid_data) continue;
    const curbside_msg_FeatureFrame* got = samples[k];
    int match = -1;
    for (int i = 0; i < SELFCHECK_PROBES && match < 0; ++i) {
      if (probes[i].expected != NULL && probes[i].expected->vehicle_id == got->vehicle_id) match = i;
    }
    if (match < 0) {
      ++unexpected; /* a refused probe got through (its vehicle id is not among the valid ones) */
      continue;
    }
    arrived[match] = true;
    intact[match] = same_frame(probes[match].expected, got);
  }
  if (n > 0) dds_return_loan(reader, samples, n);
  dds_delete(reader);
  dds_delete(writer);
  dds_delete(typed_topic);
  dds_delete(raw_topic);
  bool ok = unexpected == 0;
  printf("foreign-fuzz: selfcheck (Cyclone's decoder on our encodings):");
  for (int i = 0; i < SELFCHECK_PROBES; ++i) {
    const bool good = probes[i].valid ? arrived[i] && intact[i] : true;
    ok = ok && good;
    printf(" %s=%s", probes[i].name,
           probes[i].valid ? (arrived[i] ? (intact[i] ? "intact" : "ALTERED") : "REFUSED") : "refused");
    if (probes[i].expected != NULL) curbside_msg_FeatureFrame_free(probes[i].expected, DDS_FREE_ALL);
  }
  printf("%s\n", unexpected ? " (AN INVALID PROBE WAS DELIVERED)" : "");
  return ok;
}
