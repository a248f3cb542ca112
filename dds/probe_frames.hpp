// Probe frames: deterministic FeatureFrame contents and a per-vehicle ledger of what arrived, shared by
// curbside-dds-probe and the DDS round-trip test so both sides agree on what "intact" means.
//   FeatureFrame f = make_probe_frame(vehicle, seq, 4);   // values are a function of (vehicle, seq)
//   bool ok = probe_frame_is_intact(f, 4);
// Thread safety: pure functions; FrameLedger is single-threaded.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "curbside/base/status.hpp"
#include "curbside/dds/stamp_clock.hpp"
#include "curbside/idl/curbside.h"

namespace curbside::dds {

inline constexpr const char* kProbeFramesTopic = "curbside/probe/frames";
inline constexpr const char* kProbeEchoTopic = "curbside/probe/echo";

msg::FeatureFrame make_probe_frame(uint32_t vehicle_id, uint64_t frame_seq, int n_pedestrians);
bool probe_frame_is_intact(const msg::FeatureFrame& frame, int n_pedestrians);

// Books every (vehicle, frame) that arrives: a repeat is an error at once; a frame older than the
// newest of its vehicle is counted as reordered (Fast DDS 2.9.1 was seen delivering a repaired
// sample after newer ones of the same instance under ThreadSanitizer, nothing lost: docs/idl.md);
// missing() says how many of frames 0..n-1 never came.
class FrameLedger {
 public:
  [[nodiscard]] Status observe(uint32_t vehicle_id, uint64_t frame_seq);
  size_t vehicles() const noexcept { return seen_.size(); }
  long reordered() const noexcept { return reordered_; }
  long missing(uint32_t vehicles, uint64_t frames_per_vehicle) const;

 private:
  std::unordered_map<uint32_t, std::vector<bool>> seen_;
  std::unordered_map<uint32_t, uint64_t> newest_;
  long reordered_ = 0;
};

}  // namespace curbside::dds
