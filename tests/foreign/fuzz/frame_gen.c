/* frame_gen: see frame_gen.h. */
#include "frame_gen.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

#include "cdr_writer.h"

frame_workspace* frame_workspace_new(void) {
  frame_workspace* ws = calloc(1, sizeof *ws);
  if (ws == NULL) return NULL;
  for (int p = 0; p < FRAME_MAX_PEDESTRIANS; ++p) {
    dds_sequence_float* seqs[3] = {&ws->pedestrians[p].attention, &ws->pedestrians[p].positional,
                                   &ws->pedestrians[p].situational};
    for (int s = 0; s < 3; ++s) {
      seqs[s]->_buffer = ws->values[p][s];
      seqs[s]->_maximum = FRAME_MAX_VALUES;
      seqs[s]->_release = false; /* storage belongs to the workspace, never to Cyclone */
    }
  }
  ws->frame.pedestrians._buffer = ws->pedestrians;
  ws->frame.pedestrians._maximum = FRAME_MAX_PEDESTRIANS;
  ws->frame.pedestrians._release = false;
  return ws;
}

void frame_workspace_free(frame_workspace* ws) { free(ws); }

static dds_sequence_float* stream_of(curbside_msg_PedestrianFeatures* p, int stream) {
  return stream == 0 ? &p->attention : stream == 1 ? &p->positional : &p->situational;
}

curbside_msg_FeatureFrame* frame_valid(frame_workspace* ws, fuzz_rng* r, const fuzz_schema* s, uint32_t vehicle,
                                       uint64_t seq, uint64_t stamp_ns, uint32_t n) {
  if (n > FRAME_MAX_PEDESTRIANS) n = FRAME_MAX_PEDESTRIANS;
  curbside_msg_FeatureFrame* f = &ws->frame;
  f->vehicle_id = vehicle;
  f->frame_seq = seq;
  f->source_stamp_ns = stamp_ns;
  f->schema_hash = s->hash;
  f->pedestrians._length = n;
  for (uint32_t p = 0; p < n; ++p) {
    ws->pedestrians[p].track_id = 1000u + p;
    for (int k = 0; k < 3; ++k) {
      dds_sequence_float* q = stream_of(&ws->pedestrians[p], k);
      q->_length = s->dims[k] <= FRAME_MAX_VALUES ? s->dims[k] : FRAME_MAX_VALUES;
      for (uint32_t i = 0; i < q->_length; ++i) q->_buffer[i] = fuzz_rng_float(r, -1.0f, 1.0f);
    }
  }
  return f;
}

void frame_resize_stream(frame_workspace* ws, fuzz_rng* r, int stream, uint32_t n) {
  if (n > FRAME_MAX_VALUES) n = FRAME_MAX_VALUES;
  for (uint32_t p = 0; p < ws->frame.pedestrians._length; ++p) {
    dds_sequence_float* q = stream_of(&ws->pedestrians[p], stream);
    for (uint32_t i = q->_length; i < n; ++i) q->_buffer[i] = fuzz_rng_float(r, -1.0f, 1.0f);
    q->_length = n;
  }
}

void frame_put_extremes(frame_workspace* ws, fuzz_rng* r) {
  static const float extremes[] = {1e25f, -1e30f, FLT_MAX, -FLT_MAX, FLT_MIN / 4.0f, -FLT_TRUE_MIN, 1e-38f,
                                   -0.0f, NAN,    -NAN,    INFINITY, -INFINITY,      3e38f,         1e20f};
  const uint32_t n_extremes = (uint32_t)(sizeof extremes / sizeof extremes[0]);
  const uint32_t n_peds = ws->frame.pedestrians._length;
  if (n_peds == 0) return;
  /* Either a few values anywhere, or one whole stream of one pedestrian (overflowing products). */
  if (fuzz_rng_below(r, 4) == 0) {
    dds_sequence_float* q = stream_of(&ws->pedestrians[fuzz_rng_below(r, n_peds)], (int)fuzz_rng_below(r, 3));
    const float x = extremes[fuzz_rng_below(r, n_extremes)];
    for (uint32_t i = 0; i < q->_length; ++i) q->_buffer[i] = x;
    return;
  }
  const uint32_t k = 1 + fuzz_rng_below(r, 4);
  for (uint32_t j = 0; j < k; ++j) {
    dds_sequence_float* q = stream_of(&ws->pedestrians[fuzz_rng_below(r, n_peds)], (int)fuzz_rng_below(r, 3));
    if (q->_length > 0) q->_buffer[fuzz_rng_below(r, q->_length)] = extremes[fuzz_rng_below(r, n_extremes)];
  }
}

size_t frame_encode(const curbside_msg_FeatureFrame* f, uint8_t* buf, size_t cap, uint16_t encap_id, int order,
                    bool xcdr2) {
  cdr_writer w;
  cdr_begin(&w, buf, cap, encap_id, order, xcdr2 ? 4 : 8);
  cdr_u32(&w, f->vehicle_id);
  cdr_u64(&w, f->frame_seq);
  cdr_u64(&w, f->source_stamp_ns);
  cdr_u64(&w, f->schema_hash);
  size_t dheader_at = 0;
  if (xcdr2) {
    cdr_u32(&w, 0); /* DHEADER: bytes that follow, patched below */
    dheader_at = cdr_body_offset(&w) - 4;
  }
  cdr_u32(&w, f->pedestrians._length);
  for (uint32_t p = 0; p < f->pedestrians._length; ++p) {
    const curbside_msg_PedestrianFeatures* ped = &f->pedestrians._buffer[p];
    cdr_u32(&w, ped->track_id);
    const dds_sequence_float* seqs[3] = {&ped->attention, &ped->positional, &ped->situational};
    for (int s = 0; s < 3; ++s) {
      cdr_u32(&w, seqs[s]->_length);
      for (uint32_t i = 0; i < seqs[s]->_length; ++i) cdr_f32(&w, seqs[s]->_buffer[i]);
    }
  }
  if (xcdr2) cdr_patch_u32(&w, dheader_at, (uint32_t)(cdr_body_offset(&w) - dheader_at - 4));
  return w.overflow ? 0 : w.size;
}
