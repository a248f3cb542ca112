/* script: the producer's input, a plain-text list of ObservationFrames (format in
 * tests/foreign/README.md, "The observation script"), parsed into idlc samples. The parser checks
 * the format and the IDL's bounds only; values the service must judge (a NaN box, an unknown
 * object class, a frame_index going backwards) pass through as written.
 *   obs_script s;  if (!obs_script_load("run.obs", &s)) return 1;
 *   for (size_t i = 0; i < s.n_frames; ++i) dds_write(w, &s.frames[i]);
 *   obs_script_free(&s);
 * Thread safety: plain data; one thread. */
#ifndef CURBSIDE_FOREIGN_PRODUCER_SCRIPT_H
#define CURBSIDE_FOREIGN_PRODUCER_SCRIPT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "curbside.h"

typedef struct obs_script {
  curbside_msg_ObservationFrame* frames; /* in send order; source_stamp_ns 0 (stamped when sent) */
  size_t n_frames;
  uint32_t* n_pedestrians; /* per frame: its OBJECT_PEDESTRIAN road users (an OK answer's length) */
} obs_script;

/* false (with "path:line: what" on stderr) on any format error; `s` is then empty. */
bool obs_script_load(const char* path, obs_script* s);
void obs_script_free(obs_script* s);

#endif
