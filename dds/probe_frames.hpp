// Probe frames: deterministic FeatureFrame contents and a per-vehicle order check, shared by
// curbside-dds-probe and the DDS round-trip test so both sides agree on what "intact" means.
//   FeatureFrame f = make_probe_frame(vehicle, seq, 4);   // values are a function of (vehicle, seq)
//   bool ok = probe_frame_is_intact(f, 4);
// Thread safety: pure functions; OrderChecker is single-threaded.
#pragma once

#include <cstdint>
#include <unordered_map>

#include "idl/curbside.h"
#include "model/status.hpp"

namespace curbside::dds {

inline constexpr const char* kProbeFramesTopic = "curbside/probe/frames";
inline constexpr const char* kProbeEchoTopic = "curbside/probe/echo";

uint64_t now_ns();
msg::FeatureFrame make_probe_frame(uint32_t vehicle_id, uint64_t frame_seq, int n_pedestrians);
bool probe_frame_is_intact(const msg::FeatureFrame& frame, int n_pedestrians);

// Checks that each vehicle's frames arrive as 0, 1, 2, ... with nothing missing or repeated.
class OrderChecker {
 public:
  [[nodiscard]] Status observe(uint32_t vehicle_id, uint64_t frame_seq);
  size_t vehicles() const noexcept { return next_.size(); }

 private:
  std::unordered_map<uint32_t, uint64_t> next_;
};

}  // namespace curbside::dds
