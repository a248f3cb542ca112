/* script: see script.h. The grammar, one record a line ('#' lines and blank lines are skipped):
 *   curbside-observations 1                                   (first line: the format and its version)
 *   F vehicle frame_seq frame_index ego_speed|- n_votes n_users n_descriptions
 *   V speed direction                                         (n_votes of them, then)
 *   U track_id object_class x1 y1 x2 y2                       (n_users of them, then)
 *   D track_id describer_id cues|- text_hex|-                 (n_descriptions of them)
 * cues is 10 stated digits, '/', 10 negated digits (each 0 or 1). Floats are anything strtof
 * reads (the driver writes %.9g, which round-trips a float; "nan" and "inf" included). */
#include "script.h"

#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../common/parse_number.h"

enum { MAX_TOKENS = 10 };

typedef struct parser {
  const char* path;
  FILE* f;
  char* line;
  size_t cap;
  unsigned line_no;
  char* tok[MAX_TOKENS];
  int n_tok;
} parser;

static bool fail(const parser* p, const char* what) {
  fprintf(stderr, "curbside-foreign-producer: %s:%u: %s\n", p->path, p->line_no, what);
  return false;
}

/* The next record's tokens; false at the end of the file. */
static bool next_record(parser* p) {
  while (getline(&p->line, &p->cap, p->f) >= 0) {
    ++p->line_no;
    p->n_tok = 0;
    char* save = NULL;
    for (char* t = strtok_r(p->line, " \t\r\n", &save); t != NULL; t = strtok_r(NULL, " \t\r\n", &save)) {
      if (p->n_tok == MAX_TOKENS) {
        fail(p, "too many fields");
        p->n_tok = -1; /* a record no parser accepts */
        return true;
      }
      p->tok[p->n_tok++] = t;
    }
    if (p->n_tok > 0 && p->tok[0][0] != '#') return true;
  }
  return false;
}

static bool parse_float(const char* s, float* out) {
  char* end = NULL;
  *out = strtof(s, &end);
  return end != s && *end == '\0';
}

static bool parse_cues(const char* s, uint8_t* stated, uint8_t* negated) {
  const size_t n = curbside_msg_DESCRIPTION_CUES;
  if (strlen(s) != 2 * n + 1 || s[n] != '/') return false;
  for (size_t c = 0; c < n; ++c) {
    if ((s[c] != '0' && s[c] != '1') || (s[n + 1 + c] != '0' && s[n + 1 + c] != '1')) return false;
    stated[c] = (uint8_t)(s[c] - '0');
    negated[c] = (uint8_t)(s[n + 1 + c] - '0');
  }
  return true;
}

static int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

/* Hex of the text's bytes into `out` (its bound MAX_DESCRIPTION_CHARS plus the NUL). */
static bool parse_text(const char* s, char* out) {
  out[0] = '\0';
  if (strcmp(s, "-") == 0) return true;
  const size_t n = strlen(s);
  if (n % 2 != 0 || n / 2 > curbside_msg_MAX_DESCRIPTION_CHARS) return false;
  for (size_t i = 0; i < n / 2; ++i) {
    const int hi = hex_digit(s[2 * i]), lo = hex_digit(s[2 * i + 1]);
    if (hi < 0 || lo < 0 || (hi == 0 && lo == 0)) return false; /* no NUL inside a string */
    out[i] = (char)(hi * 16 + lo);
  }
  out[n / 2] = '\0';
  return true;
}

static bool record_is(const parser* p, const char* kind, int n_tok) {
  return p->n_tok == n_tok && strcmp(p->tok[0], kind) == 0;
}

static bool parse_vote(parser* p, curbside_msg_DecisionVote* v) {
  uint32_t speed, direction;
  if (!next_record(p) || !record_is(p, "V", 3)) return fail(p, "expected 'V speed direction'");
  if (!parse_u32(p->tok[1], &speed) || !parse_u32(p->tok[2], &direction))
    return fail(p, "a vote's speed and direction are enum values (unsigned integers)");
  v->speed = (curbside_msg_SpeedVote)speed;
  v->direction = (curbside_msg_DirectionVote)direction;
  return true;
}

static bool parse_user(parser* p, curbside_msg_ObservedRoadUser* u) {
  uint32_t cls;
  if (!next_record(p) || !record_is(p, "U", 7)) return fail(p, "expected 'U track_id object_class x1 y1 x2 y2'");
  if (!parse_u32(p->tok[1], &u->track_id) || !parse_u32(p->tok[2], &cls) || !parse_float(p->tok[3], &u->box.x1) ||
      !parse_float(p->tok[4], &u->box.y1) || !parse_float(p->tok[5], &u->box.x2) || !parse_float(p->tok[6], &u->box.y2))
    return fail(p, "a road user needs two unsigned integers and four floats");
  u->object_class = (curbside_msg_ObjectClass)cls;
  return true;
}

static bool parse_description(parser* p, curbside_msg_PedestrianDescription* d) {
  if (!next_record(p) || !record_is(p, "D", 5)) return fail(p, "expected 'D track_id describer_id cues|- text_hex|-'");
  if (!parse_u32(p->tok[1], &d->track_id) || !parse_u32(p->tok[2], &d->describer_id))
    return fail(p, "a description's track_id and describer_id are unsigned integers");
  d->has_cues = strcmp(p->tok[3], "-") != 0;
  if (d->has_cues && !parse_cues(p->tok[3], d->cues_stated, d->cues_negated))
    return fail(p, "cues: 10 digits 0/1, '/', 10 digits 0/1");
  if (!parse_text(p->tok[4], d->text)) return fail(p, "text: '-' or the hex of at most 511 non-NUL bytes");
  return true;
}

static bool parse_frame(parser* p, curbside_msg_ObservationFrame* f, uint32_t* n_pedestrians) {
  uint32_t n_votes, n_users, n_desc;
  memset(f, 0, sizeof *f);
  if (!record_is(p, "F", 8))
    return fail(p, "expected 'F vehicle frame_seq frame_index ego_speed|- n_votes n_users n_descriptions'");
  if (!parse_u32(p->tok[1], &f->vehicle_id) || !parse_unsigned(p->tok[2], 10, UINT64_MAX, &f->frame_seq) ||
      !parse_unsigned(p->tok[3], 10, UINT64_MAX, &f->frame_index))
    return fail(p, "vehicle, frame_seq and frame_index are unsigned integers");
  f->has_ego_speed = strcmp(p->tok[4], "-") != 0;
  if (f->has_ego_speed && !parse_float(p->tok[4], &f->ego_speed_kmh)) return fail(p, "ego_speed: '-' or a float");
  if (!parse_u32_max(p->tok[5], curbside_msg_MAX_DECISION_VOTES, &n_votes) ||
      !parse_u32_max(p->tok[6], curbside_msg_MAX_ROAD_USERS, &n_users) ||
      !parse_u32_max(p->tok[7], curbside_msg_MAX_DESCRIPTIONS, &n_desc))
    return fail(p, "counts over the IDL's bounds (MAX_DECISION_VOTES 8, MAX_ROAD_USERS 128, MAX_DESCRIPTIONS 64)");
  /* calloc(0) may return NULL: allocate at least one entry, length 0. */
  f->decisions._buffer = calloc(n_votes + 1u, sizeof *f->decisions._buffer);
  f->road_users._buffer = calloc(n_users + 1u, sizeof *f->road_users._buffer);
  f->descriptions._buffer = calloc(n_desc + 1u, sizeof *f->descriptions._buffer);
  if (!f->decisions._buffer || !f->road_users._buffer || !f->descriptions._buffer) return fail(p, "out of memory");
  f->decisions._maximum = f->decisions._length = n_votes;
  f->road_users._maximum = f->road_users._length = n_users;
  f->descriptions._maximum = f->descriptions._length = n_desc;
  for (uint32_t i = 0; i < n_votes; ++i)
    if (!parse_vote(p, &f->decisions._buffer[i])) return false;
  *n_pedestrians = 0;
  for (uint32_t i = 0; i < n_users; ++i) {
    if (!parse_user(p, &f->road_users._buffer[i])) return false;
    if (f->road_users._buffer[i].object_class == curbside_msg_OBJECT_PEDESTRIAN) ++*n_pedestrians;
  }
  for (uint32_t i = 0; i < n_desc; ++i)
    if (!parse_description(p, &f->descriptions._buffer[i])) return false;
  return true;
}

static void frame_free(curbside_msg_ObservationFrame* f) {
  free(f->decisions._buffer);
  free(f->road_users._buffer);
  free(f->descriptions._buffer);
}

bool obs_script_load(const char* path, obs_script* s) {
  memset(s, 0, sizeof *s);
  parser p = {.path = path};
  p.f = fopen(path, "r");
  if (p.f == NULL) {
    fprintf(stderr, "curbside-foreign-producer: %s: %s\n", path, strerror(errno));
    return false;
  }
  bool ok = next_record(&p) && record_is(&p, "curbside-observations", 2) && strcmp(p.tok[1], "1") == 0;
  if (!ok) fail(&p, "the first record must be 'curbside-observations 1'");
  size_t cap = 0;
  while (ok && next_record(&p)) {
    if (p.n_tok < 0) {
      ok = false;
      break;
    }
    if (s->n_frames == cap) {
      cap = cap ? 2 * cap : 256;
      curbside_msg_ObservationFrame* frames = realloc(s->frames, cap * sizeof *frames);
      uint32_t* n_ped = realloc(s->n_pedestrians, cap * sizeof *n_ped);
      if (frames) s->frames = frames;
      if (n_ped) s->n_pedestrians = n_ped;
      if (!frames || !n_ped) {
        ok = fail(&p, "out of memory");
        break;
      }
    }
    ok = parse_frame(&p, &s->frames[s->n_frames], &s->n_pedestrians[s->n_frames]);
    ++s->n_frames; /* freed with the rest, parsed or not */
  }
  free(p.line);
  fclose(p.f);
  if (ok && s->n_frames == 0) ok = fail(&p, "no frame");
  if (!ok) obs_script_free(s);
  return ok;
}

void obs_script_free(obs_script* s) {
  for (size_t i = 0; i < s->n_frames; ++i) frame_free(&s->frames[i]);
  free(s->frames);
  free(s->n_pedestrians);
  memset(s, 0, sizeof *s);
}
