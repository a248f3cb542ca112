#include "curbside/service/intake_checks.hpp"

namespace curbside::service {
namespace {

bool within(uint64_t a, uint64_t b, uint64_t window) noexcept { return (a > b ? a - b : b - a) <= window; }

}  // namespace

SequenceCheck check_sequence(VehicleState& v, uint64_t seq, uint64_t max_jump) noexcept {
  SequenceCheck c;
  if (!v.seen) {
    v.seen = true;
    v.last_seq = seq;
    v.jumps_in_a_row = 0;
    c.verdict = SequenceVerdict::first;
    return c;
  }
  if (seq > v.last_seq && seq - v.last_seq <= max_jump) {
    c.verdict = SequenceVerdict::next;
    c.missing = seq - v.last_seq - 1;
    v.last_seq = seq;
    v.jumps_in_a_row = 0;
    return c;
  }
  if (seq <= v.last_seq && v.last_seq - seq <= max_jump) {
    c.verdict = SequenceVerdict::late;
    return c;
  }
  // Beyond the window: count agreeing jumps; the kJumpsToRebase-th moves the baseline.
  v.jumps_in_a_row = v.jumps_in_a_row > 0 && within(seq, v.jump_seq, max_jump) ? v.jumps_in_a_row + 1 : 1;
  v.jump_seq = seq;
  if (v.jumps_in_a_row < kJumpsToRebase) {
    c.verdict = SequenceVerdict::jump;
    return c;
  }
  v.last_seq = seq;
  v.jumps_in_a_row = 0;
  c.verdict = SequenceVerdict::rebased;
  return c;
}

StampVerdict check_stamp(uint64_t stamp_ns, uint64_t now_ns, uint64_t max_age_ns, uint64_t max_skew_ns) noexcept {
  if (stamp_ns > now_ns) return stamp_ns - now_ns > max_skew_ns ? StampVerdict::in_the_future : StampVerdict::ok;
  return now_ns - stamp_ns > max_age_ns ? StampVerdict::too_old : StampVerdict::ok;
}

}  // namespace curbside::service
