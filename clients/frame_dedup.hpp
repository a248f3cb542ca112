// FrameDedup: accepts each (vehicle, frame_seq) once and only if newer than the vehicle's last
// accepted frame, so a duplicate (a second service instance, a DDS resend) or an old answer that
// arrives late never changes the planner's view.
//   FrameDedup d;  if (d.accept(f.vehicle_id(), f.frame_seq())) use(f);
// Thread safety: not thread-safe; one owner.
#pragma once

#include <cstdint>
#include <unordered_map>

namespace curbside::client {

class FrameDedup {
 public:
  // True the first time a (vehicle, seq) newer than the vehicle's last accepted seq is seen.
  bool accept(uint32_t vehicle_id, uint64_t frame_seq) {
    auto [it, inserted] = last_.try_emplace(vehicle_id, frame_seq);
    if (inserted) return true;
    if (frame_seq <= it->second) {
      ++rejected_;
      return false;
    }
    it->second = frame_seq;
    return true;
  }
  uint64_t rejected() const noexcept { return rejected_; }
  size_t vehicles() const noexcept { return last_.size(); }

 private:
  std::unordered_map<uint32_t, uint64_t> last_;
  uint64_t rejected_ = 0;
};

}  // namespace curbside::client
