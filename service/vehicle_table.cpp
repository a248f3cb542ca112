#include "service/vehicle_table.hpp"

namespace curbside::service {
namespace {

uint32_t mix(uint32_t x) noexcept {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

}  // namespace

VehicleTable::VehicleTable(int max_vehicles) : max_vehicles_(max_vehicles) {
  uint32_t cap = 16;
  while (cap < static_cast<uint32_t>(max_vehicles) * 2) cap <<= 1;
  mask_ = cap - 1;
  entries_ = std::make_unique<VehicleState[]>(cap);
}

VehicleState* VehicleTable::find_or_insert(uint32_t vehicle_id) noexcept {
  for (uint32_t i = mix(vehicle_id) & mask_;; i = (i + 1) & mask_) {
    VehicleState& e = entries_[i];
    if (e.used && e.vehicle_id == vehicle_id) return &e;
    if (!e.used) {
      if (size_ >= max_vehicles_) return nullptr;
      e.used = true;
      e.vehicle_id = vehicle_id;
      ++size_;
      return &e;
    }
  }
}

}  // namespace curbside::service
