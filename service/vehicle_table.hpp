// VehicleTable: fixed-capacity open-addressing map vehicle_id -> VehicleState, sized once at
// start-up (2 x max_vehicles), so intake never allocates. Entries are never removed.
//   VehicleTable t(2048);  VehicleState* v = t.find_or_insert(17);   // nullptr when full
// Thread safety: find_or_insert() from the receive thread only; workers read
// VehicleState::newest_seq through the pointer kept in the FrameSlot.
#pragma once

#include <cstdint>
#include <memory>

#include "service/frame_slot.hpp"

namespace curbside::service {

class VehicleTable {
 public:
  explicit VehicleTable(int max_vehicles);
  VehicleState* find_or_insert(uint32_t vehicle_id) noexcept;
  int size() const noexcept { return size_; }
  int max_vehicles() const noexcept { return max_vehicles_; }

 private:
  int max_vehicles_ = 0;
  int size_ = 0;
  uint32_t mask_ = 0;
  std::unique_ptr<VehicleState[]> entries_;
};

}  // namespace curbside::service
