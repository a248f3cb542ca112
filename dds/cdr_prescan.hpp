// cdr_prescan: walks a serialized FeatureFrame, ObservationFrame or ControlRequest (XCDR1 / PLAIN_CDR, either byte
// order) without allocating, and says whether it is well-formed within the IDL bounds — before
// Fast CDR, which sizes a sequence from its length field and checks it only against the bytes
// left (shared/dds/NOTES.md), is allowed to decode it.
//   FeatureFrameHeader h;
//   CdrVerdict v = prescan_feature_frame(bytes, length, max_length, &h);
//   if (v.problem != CdrProblem::none && !v.header_ok) drop();   // nothing in it can be trusted
// Thread safety: pure functions.
#pragma once

#include <cstddef>
#include <cstdint>

namespace curbside::dds {

enum class CdrProblem : uint8_t {
  none = 0,
  too_large,      // got = bytes, bound = the largest well-formed sample
  encapsulation,  // got = the encapsulation id (XCDR2, parameter lists, garbage)
  truncated,      // the sample ends inside `field` (got = bytes, bound = bytes needed)
  pedestrians,    // got = the sequence length, bound = MAX_PEDESTRIANS
  stream,         // pedestrian, stream: got = the sequence length, bound = MAX_STREAM_FEATURES
  string_length,  // field: got = characters claimed, bound = the string's IDL bound
  elements,       // field (an ObservationFrame sequence): got = the sequence length, bound = its IDL bound
};

// Which part of the sample a problem is in (names match the IDL).
enum class CdrField : uint8_t {
  sample = 0,
  vehicle_id,
  frame_seq,
  source_stamp_ns,
  schema_hash,
  pedestrians,
  track_id,
  stream,  // attention / positional / situational of `pedestrian`
  instance_id,
  command,
  model_path,
  frame_index,  // ObservationFrame from here on
  ego_speed,    // has_ego_speed, ego_speed_kmh
  decisions,
  road_users,    // pedestrian = the road user
  descriptions,  // pedestrian = the description
  description_text,
};

struct CdrVerdict {
  CdrProblem problem = CdrProblem::none;
  CdrField field = CdrField::sample;
  bool header_ok = false;  // FeatureFrame: vehicle_id .. schema_hash were read
  int pedestrian = -1;     // FeatureFrame: the pedestrian; ObservationFrame: the road user or description
  int stream = -1;         // 0 attention, 1 positional, 2 situational
  uint64_t got = 0;
  uint64_t bound = 0;
};

struct FeatureFrameHeader {
  uint32_t vehicle_id = 0;
  uint64_t frame_seq = 0;
  uint64_t source_stamp_ns = 0;
  uint64_t schema_hash = 0;
};

struct ObservationFrameHeader {
  uint32_t vehicle_id = 0;
  uint64_t frame_seq = 0;
  uint64_t source_stamp_ns = 0;
};

// `length` bytes at `data`, the 4-byte encapsulation header included. Fills `header` whenever
// verdict.header_ok, even if something after the header is wrong.
[[nodiscard]] CdrVerdict prescan_feature_frame(const uint8_t* data, size_t length, size_t max_length,
                                               FeatureFrameHeader* header) noexcept;
// header_ok once vehicle_id .. source_stamp_ns were read.
[[nodiscard]] CdrVerdict prescan_observation_frame(const uint8_t* data, size_t length, size_t max_length,
                                                   ObservationFrameHeader* header) noexcept;
[[nodiscard]] CdrVerdict prescan_control_request(const uint8_t* data, size_t length, size_t max_length) noexcept;

// "pedestrians[3].positional: 1000 values, more than MAX_STREAM_FEATURES = 96" into `out`
// (NUL-terminated, truncated to `capacity`). No allocation.
void describe_cdr_verdict(const CdrVerdict& v, char* out, size_t capacity) noexcept;

}  // namespace curbside::dds
