/* wellformed: see wellformed.h. */
#include "wellformed.h"

const char* const wellformed_names[WK_COUNT] = {"valid", "extreme", "seq_jump", "stamps"};

static curbside_msg_FeatureFrame* cycling_frame(fuzz_ctx* c) {
  uint32_t vehicle;
  uint64_t seq;
  fuzz_next_vehicle(c, &vehicle, &seq);
  const uint32_t n = fuzz_rng_below(&c->rng, 50) == 0 ? 64 : 1 + fuzz_rng_below(&c->rng, 8);
  return frame_valid(c->ws, &c->rng, &c->schema, vehicle, seq, c->now_ns, n);
}

static curbside_msg_FeatureFrame* jump_frame(fuzz_ctx* c) {
  const uint32_t j = c->jump_turn % FUZZ_JUMP_VEHICLES;
  const uint32_t round = c->jump_turn++ / FUZZ_JUMP_VEHICLES;
  uint64_t* next = &c->jump_seqs[j];
  static const uint64_t far[] = {1ull << 62, 1ull << 63, UINT64_MAX, 0};
  uint64_t seq = (*next)++;
  switch (round % 6) {
    case 1:
      seq = far[fuzz_rng_below(&c->rng, 4)];
      break; /* far ahead, or back to 0 */
    case 3:
      seq = *next + 1001;
      break; /* just past max_seq_jump = 1000 */
    case 5:
      seq = *next > 5000 ? *next - 5000 : 1ull << 62;
      break; /* backwards */
    default:
      break; /* in order */
  }
  return frame_valid(c->ws, &c->rng, &c->schema, fuzz_jump_vehicle(c, j), seq, c->now_ns,
                     1 + fuzz_rng_below(&c->rng, 3));
}

const curbside_msg_FeatureFrame* wellformed_make(fuzz_ctx* c, int kind) {
  switch (kind) {
    case WK_VALID: {
      curbside_msg_FeatureFrame* f = cycling_frame(c);
      if (fuzz_rng_below(&c->rng, 10) == 0) {
        const int stream = (int)fuzz_rng_below(&c->rng, 3);
        frame_resize_stream(c->ws, &c->rng, stream, fuzz_rng_below(&c->rng, 97)); /* 0..96: within the bound */
      }
      return f;
    }
    case WK_EXTREME: {
      curbside_msg_FeatureFrame* f = cycling_frame(c);
      frame_put_extremes(c->ws, &c->rng);
      return f;
    }
    case WK_SEQ_JUMP:
      return jump_frame(c);
    default: {
      curbside_msg_FeatureFrame* f = cycling_frame(c);
      const uint64_t hour = 3600ull * 1000000000ull;
      const uint64_t stamps[] = {0, 1, c->now_ns + hour, c->now_ns - 24 * hour, UINT64_MAX};
      f->source_stamp_ns = stamps[fuzz_rng_below(&c->rng, 5)];
      return f;
    }
  }
}
