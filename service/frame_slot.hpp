// FrameSlot: one preallocated, fixed-size copy of a received FeatureFrame or ObservationFrame
// plus the intake verdict. An observation's pedestrians get their streams on the worker
// (Worker featurises it with the vehicle's StreamingExtractor before batching its rows).
// Slots are created once per worker at start-up and cycle receive thread -> worker -> receive
// thread through lock-free queues, so taking a frame never allocates.
//   FrameSlot* s = worker.acquire();  translate_frame(sample, *generation, now_ns, *s);  worker.submit(s);
// Thread safety: owned by exactly one thread at a time (the queue hand-off orders the accesses).
#pragma once

#include <atomic>
#include <cstdint>

#include "curbside/idl/curbside.h"
#include "curbside/service/fixed_text.hpp"
#include "curbside/service/observation_translation.hpp"
#include "curbside/service/vehicle_table.hpp"

namespace curbside::service {

inline constexpr int kMaxPedestrians = static_cast<int>(msg::MAX_PEDESTRIANS);
inline constexpr int kMaxStreamFeatures = static_cast<int>(msg::MAX_STREAM_FEATURES);
inline constexpr int kPedestrianFloats = 3 * kMaxStreamFeatures;  // att | pos | sit, each padded

// Which field of a FeatureFrame was wrong (intake or inference). Turned into text by
// describe_frame_error() without heap allocation.
enum class FrameField : uint8_t {
  none = 0,
  schema_hash,           // got / expected hold the two hashes
  pedestrians,           // got = count (0 = empty frame, > MAX_PEDESTRIANS = oversize)
  stream_size,           // pedestrian, stream, got = size, expected = model dim
  non_finite,            // pedestrian, stream, index; value_bits = the float's bits
  duplicate_track,       // pedestrian (the repeat), index = the first pedestrian with that id, got = track id
  decode,                // the sample broke an IDL bound (dds::CdrVerdict): pedestrian, stream, got, expected = the
                         // bound, index = CdrProblem << 8 | CdrField
  frame_seq,             // got = frame_seq, expected = the vehicle's last accepted, index = max_seq_jump
  source_stamp,          // got = source_stamp_ns, expected = now; stream 0 too old (index = max age ms),
                         // 1 in the future (index = max skew ms)
  out_of_range,          // pedestrian, stream, index; value = the raw value, bound = K (engine, |x - median| / iqr)
  non_finite_output,     // pedestrian: the engine produced a non-finite output (answered INTERNAL)
  observation,           // translate_observation() refused the sample: FrameSlot::observation_error says why
  observation_rejected,  // the vehicle's StreamingExtractor refused it: FrameSlot::message says why
  no_extractor,          // the model has no feature extractor for observations (answered UNAVAILABLE)
};

struct FrameError {
  FrameField field = FrameField::none;
  int pedestrian = -1;
  int stream = 0;  // 0 attention, 1 positional, 2 situational, 3 interaction (computed)
  int index = -1;
  uint64_t got = 0;
  uint64_t expected = 0;
  float value = 0.0f;
  float bound = 0.0f;
};

struct FrameSlot {
  uint32_t vehicle_id = 0;
  uint64_t frame_seq = 0;
  uint64_t source_stamp_ns = 0;
  uint64_t receive_stamp_ns = 0;
  uint64_t schema_hash = 0;
  VehicleState* vehicle = nullptr;  // for shedding and its in-flight count; null for a test's bare slot
  std::atomic<int>* writer_slots =
      nullptr;       // its writer's slot count on this worker (Dispatcher); released with the slot
  FrameError error;  // field != none: answer INVALID_ARGUMENT, no inference
  int n_pedestrians = 0;
  int dims[3] = {0, 0, 0};  // values per stream (equal to the model's when valid)
  uint32_t track_id[kMaxPedestrians] = {};
  float values[kMaxPedestrians * kPedestrianFloats] = {};  // [row][stream][feature]
  // Engine rows in `values`: n_pedestrians for a FeatureFrame; for an observation, its
  // pedestrians that have a window, in road-user order (has_window).
  int n_rows = 0;

  // Observations only.
  bool is_observation = false;
  bool has_window[kMaxPedestrians] = {};      // pedestrian p (road-user order) has a 15-frame window
  ObservationError observation_error;         // FrameField::observation
  FixedText<msg::MAX_MESSAGE_CHARS> message;  // FrameField::observation_rejected / no_extractor
  ObservationRecord observation;

  const float* stream(int ped, int s) const noexcept {
    return values + ped * kPedestrianFloats + s * kMaxStreamFeatures;
  }
  float* stream(int ped, int s) noexcept { return values + ped * kPedestrianFloats + s * kMaxStreamFeatures; }
};

// ShedNotice: the reserved path of a frame shed at intake because every FrameSlot of its
// vehicle's worker was in use. It carries only what the answer needs (a few dozen bytes, no
// pedestrians), travels the same queue as the worker's FrameSlots (so the OVERLOADED answer keeps
// its vehicle's order) and comes from a second preallocated pool of the worker.
struct ShedNotice {
  uint32_t vehicle_id = 0;
  uint64_t frame_seq = 0;
  uint64_t source_stamp_ns = 0;
  uint64_t receive_stamp_ns = 0;
  VehicleState* vehicle = nullptr;  // its in-flight count; null for a test's bare notice
  FrameError error;                 // a header check failed (frame_seq, source_stamp): INVALID_ARGUMENT, not OVERLOADED
};

// One entry of a worker's queue: exactly one of the two is set.
struct WorkItem {
  FrameSlot* slot = nullptr;
  ShedNotice* notice = nullptr;
};

}  // namespace curbside::service
