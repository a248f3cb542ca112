// Intake checks on a frame's header that no schema can make: is its frame_seq plausible for its
// vehicle, and is its source stamp a time that could be now. A peer's claim is never trusted
// beyond these windows: a frame outside them is answered INVALID_ARGUMENT and moves no counter
// and no vehicle state (docs/idl.md, "Limits").
//   SequenceCheck c = check_sequence(vehicle, frame_seq, max_seq_jump);   // updates `vehicle`
//   StampCheck t = check_stamp(source_stamp_ns, now_ns, max_age_ns, max_skew_ns);
// Thread safety: the receive thread (it owns VehicleState's plain fields).
#pragma once

#include <cstdint>

#include "curbside/service/vehicle_table.hpp"

namespace curbside::service {

enum class SequenceVerdict : uint8_t {
  first,    // the vehicle's first frame: it sets the baseline
  next,     // within (last, last + max_jump]: `missing` frames were skipped
  late,     // within [last - max_jump, last]: a duplicate or a late frame, answered, state kept
  jump,     // beyond the window: refused, state kept
  rebased,  // the third consecutive frame beyond the window that agree: a restarted count
};

struct SequenceCheck {
  SequenceVerdict verdict = SequenceVerdict::first;
  uint64_t missing = 0;  // frames between the last accepted one and this one (next only)
};

// Frames needed, each within the window of the one before, to move a vehicle's baseline: one
// lying frame cannot, a vehicle that restarted its count is answered again from its third frame.
inline constexpr int kJumpsToRebase = 3;

[[nodiscard]] SequenceCheck check_sequence(VehicleState& vehicle, uint64_t frame_seq, uint64_t max_jump) noexcept;

enum class StampVerdict : uint8_t { ok, too_old, in_the_future };

// A stamp of 0 is too old: every frame must carry the time it was made.
[[nodiscard]] StampVerdict check_stamp(uint64_t stamp_ns, uint64_t now_ns, uint64_t max_age_ns,
                                       uint64_t max_skew_ns) noexcept;

}  // namespace curbside::service
