#include "curbside/service/vehicle_table.hpp"

#include <algorithm>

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

VehicleTable::VehicleTable(const VehicleTableOptions& options) : options_(options) {
  options_.max_vehicles = std::max(1, options_.max_vehicles);
  options_.max_writers = std::max(1, options_.max_writers);
  const auto n = static_cast<size_t>(options_.max_vehicles);
  pool_ = std::make_unique<VehicleState[]>(n);
  used_.assign(n, 0);
  free_.reserve(n);
  for (int i = options_.max_vehicles - 1; i >= 0; --i) free_.push_back(i);
  uint32_t cap = 16;
  while (cap < n * 2) cap <<= 1;
  mask_ = cap - 1;
  index_.assign(cap, -1);
  writers_.resize(static_cast<size_t>(options_.max_writers));
}

uint32_t VehicleTable::home(uint32_t vehicle_id) const noexcept { return mix(vehicle_id) & mask_; }

int VehicleTable::find_writer(const WriterKey& key) const noexcept {
  for (size_t w = 0; w < writers_.size(); ++w) {
    if (writers_[w].used && writers_[w].key == key) return static_cast<int>(w);
  }
  return -1;
}

int VehicleTable::add_writer(const WriterKey& key) noexcept {
  for (size_t w = 0; w < writers_.size(); ++w) {
    if (!writers_[w].used) {
      writers_[w] = WriterEntry{key, 0, true, false};
      return static_cast<int>(w);
    }
  }
  return -1;
}

void VehicleTable::release_writer(int w) noexcept {
  WriterEntry& e = writers_[static_cast<size_t>(w)];
  if (--e.vehicles == 0) e.used = false;  // a writer is remembered while it holds vehicles
}

int VehicleTable::vehicles_of(const WriterKey& writer) const noexcept {
  const int w = find_writer(writer);
  return w < 0 ? 0 : writers_[static_cast<size_t>(w)].vehicles;
}

VehicleTable::Admission VehicleTable::admit(uint32_t vehicle_id, const WriterKey& writer, int64_t now_ns) noexcept {
  Admission a;
  uint32_t slot = home(vehicle_id);
  for (; index_[slot] >= 0; slot = (slot + 1) & mask_) {
    VehicleState& v = pool_[static_cast<size_t>(index_[slot])];
    if (v.vehicle_id != vehicle_id) continue;
    // Known vehicle. A frame from another writer moves it to that writer, within its quota.
    if (v.writer >= 0 && writers_[static_cast<size_t>(v.writer)].key == writer) {
      writers_[static_cast<size_t>(v.writer)].gone = false;  // matched again after a lost lease
    }
    if (v.writer < 0 || writers_[static_cast<size_t>(v.writer)].key != writer) {
      int w = find_writer(writer);
      if (w < 0) w = add_writer(writer);
      if (w < 0) return Admission{nullptr, VehicleRefusal::writers_full, false};
      if (writers_[static_cast<size_t>(w)].vehicles >= options_.max_vehicles_per_writer) {
        if (writers_[static_cast<size_t>(w)].vehicles == 0) writers_[static_cast<size_t>(w)].used = false;
        return Admission{nullptr, VehicleRefusal::writer_quota, false};
      }
      if (v.writer >= 0) release_writer(v.writer);
      v.writer = w;
      ++writers_[static_cast<size_t>(w)].vehicles;
    }
    v.last_frame_ns = now_ns;
    return Admission{&v, VehicleRefusal::none, false};
  }
  // New vehicle: `slot` is the empty slot that ends its probe sequence.
  if (size_ >= options_.max_vehicles) return Admission{nullptr, VehicleRefusal::table_full, false};
  int w = find_writer(writer);
  if (w >= 0 && writers_[static_cast<size_t>(w)].gone) writers_[static_cast<size_t>(w)].gone = false;  // it is back
  if (w < 0) w = add_writer(writer);
  if (w < 0) return Admission{nullptr, VehicleRefusal::writers_full, false};
  if (writers_[static_cast<size_t>(w)].vehicles >= options_.max_vehicles_per_writer) {
    if (writers_[static_cast<size_t>(w)].vehicles == 0) writers_[static_cast<size_t>(w)].used = false;
    return Admission{nullptr, VehicleRefusal::writer_quota, false};
  }
  const int i = free_.back();
  free_.pop_back();
  used_[static_cast<size_t>(i)] = 1;
  index_[slot] = i;
  ++size_;
  ++writers_[static_cast<size_t>(w)].vehicles;
  VehicleState& v = pool_[static_cast<size_t>(i)];
  v.vehicle_id = vehicle_id;
  v.writer = w;
  v.worker = -1;
  v.seen = false;
  v.last_seq = 0;
  v.last_frame_ns = now_ns;
  v.jump_seq = 0;
  v.jumps_in_a_row = 0;
  v.newest_seq.store(0, std::memory_order_relaxed);
  v.in_flight.store(0, std::memory_order_relaxed);
  a.vehicle = &v;
  a.is_new = true;
  return a;
}

void VehicleTable::writer_left(const WriterKey& writer) noexcept {
  const int w = find_writer(writer);
  if (w >= 0) writers_[static_cast<size_t>(w)].gone = true;
}

void VehicleTable::remove(int pool_index) noexcept {
  VehicleState& v = pool_[static_cast<size_t>(pool_index)];
  uint32_t slot = home(v.vehicle_id);
  while (index_[slot] != pool_index) slot = (slot + 1) & mask_;
  // Backward-shift deletion: pull later entries of the run into the hole, so probes stay short
  // and no tombstones pile up. Only indices move; the states keep their addresses.
  uint32_t hole = slot;
  for (uint32_t next = (hole + 1) & mask_; index_[next] >= 0; next = (next + 1) & mask_) {
    const uint32_t want = home(pool_[static_cast<size_t>(index_[next])].vehicle_id);
    // Move the entry if its home is not in (hole, next] (cyclically).
    const bool stays = hole <= next ? (want > hole && want <= next) : (want > hole || want <= next);
    if (stays) continue;
    index_[hole] = index_[next];
    hole = next;
  }
  index_[hole] = -1;
  v.observed.reset();  // its track history goes with the vehicle (a comeback starts afresh)
  if (v.writer >= 0) release_writer(v.writer);
  v.writer = -1;
  used_[static_cast<size_t>(pool_index)] = 0;
  free_.push_back(pool_index);
  --size_;
}

}  // namespace curbside::service
