// VehicleTable: the service's intake state per vehicle and per features writer, in fixed
// capacity sized once at start-up, so intake never allocates. A vehicle is admitted on its first
// frame unless the table is full or its writer already holds max_vehicles_per_writer vehicles
// (so one writer inventing ids cannot take the table from everyone else); it is evicted when it
// has been silent for the idle time or its writer has left, once no frame of it is in flight.
//   VehicleTable t({2048, 256, 256});
//   auto a = t.admit(17, writer, now_ns);           // a.vehicle == nullptr: refused (a.refusal says why)
//   t.writer_left(writer);                          // on the reader's unmatch notice
//   t.evict([&](const VehicleState& v) { return now_ns - v.last_frame_ns > idle_ns; },
//           [&](const VehicleState& v) { unregister(v.vehicle_id); });
// Thread safety: every member function from the receive thread only; workers touch only the
// atomics of a VehicleState through the pointer kept in a FrameSlot.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "curbside/data/streaming_extractor.hpp"

namespace curbside::service {

struct ModelGeneration;

// The track history of a vehicle that sends observations: created by its worker on its first
// observation (and again after a model reload: the history is then restarted), used only by that
// worker, destroyed with the vehicle's table entry (eviction), when nothing of it is in flight.
struct ObservedVehicle {
  std::shared_ptr<const ModelGeneration> generation;  // keeps the extractor's FeatureExtractor alive
  data::StreamingExtractor extractor;
};

// Which DataWriter sent a frame: the 16 bytes of its SampleInfo::publication_handle.
struct WriterKey {
  uint8_t bytes[16] = {};
  bool operator==(const WriterKey& o) const noexcept { return std::memcmp(bytes, o.bytes, 16) == 0; }
  bool operator!=(const WriterKey& o) const noexcept { return !(*this == o); }
};

struct VehicleState {
  uint32_t vehicle_id = 0;
  int writer = -1;                      // index in the writer table of the writer of its latest frame
  int worker = -1;                      // its worker, fixed while it is in the table (answers keep their order)
  bool seen = false;                    // a frame of it was accepted into a queue
  uint64_t last_seq = 0;                // newest frame_seq accepted (receive thread)
  int64_t last_frame_ns = 0;            // steady clock of its latest frame (receive thread)
  uint64_t jump_seq = 0;                // frame_seq of its latest frame beyond the sequence window
  int jumps_in_a_row = 0;               // consecutive frames beyond the window that agree with each other
  std::atomic<uint64_t> newest_seq{0};  // newest frame_seq queued (workers read it to shed)
  std::atomic<int> in_flight{0};        // frames queued or being answered (workers decrement)
  // Its worker's only (see ObservedVehicle); the table destroys it on removal (in_flight == 0,
  // acquire: the worker's last use happened before).
  std::unique_ptr<ObservedVehicle> observed;
};

struct VehicleTableOptions {
  int max_vehicles = 2048;
  int max_vehicles_per_writer = 256;
  int max_writers = 256;
};

enum class VehicleRefusal : uint8_t {
  none = 0,
  table_full,    // max_vehicles vehicles are in the table
  writer_quota,  // its writer holds max_vehicles_per_writer vehicles
  writers_full,  // max_writers writers hold vehicles
};

class VehicleTable {
 public:
  explicit VehicleTable(const VehicleTableOptions& options);

  struct Admission {
    VehicleState* vehicle = nullptr;  // nullptr: refused
    VehicleRefusal refusal = VehicleRefusal::none;
    bool is_new = false;
  };
  // Finds or admits the vehicle and records the frame's writer and time.
  Admission admit(uint32_t vehicle_id, const WriterKey& writer, int64_t now_ns) noexcept;

  // The writer left the domain (or its match was lost): its vehicles are evicted by evict().
  void writer_left(const WriterKey& writer) noexcept;

  // Removes every vehicle with nothing in flight whose writer left or for which idle(v) holds,
  // calling on_evict(v) before it goes. Returns how many were evicted.
  template <typename Idle, typename OnEvict>
  int evict(Idle idle, OnEvict on_evict) noexcept {
    int n = 0;
    for (int i = 0; i < options_.max_vehicles; ++i) {
      VehicleState& v = pool_[static_cast<size_t>(i)];
      if (!used_[static_cast<size_t>(i)] || v.in_flight.load(std::memory_order_acquire) > 0) continue;
      const bool writer_gone = v.writer >= 0 && writers_[static_cast<size_t>(v.writer)].gone;
      if (!writer_gone && !idle(static_cast<const VehicleState&>(v))) continue;
      on_evict(static_cast<const VehicleState&>(v));
      remove(i);
      ++n;
    }
    return n;
  }

  int size() const noexcept { return size_; }
  const VehicleTableOptions& options() const noexcept { return options_; }
  // Vehicles held by `writer` now (0 if unknown).
  int vehicles_of(const WriterKey& writer) const noexcept;

 private:
  struct WriterEntry {
    WriterKey key;
    int vehicles = 0;
    bool used = false;
    bool gone = false;
  };
  int find_writer(const WriterKey& key) const noexcept;
  int add_writer(const WriterKey& key) noexcept;
  void release_writer(int w) noexcept;
  uint32_t home(uint32_t vehicle_id) const noexcept;
  void remove(int pool_index) noexcept;

  VehicleTableOptions options_;
  std::unique_ptr<VehicleState[]> pool_;  // stable addresses: FrameSlots point into it
  std::vector<uint8_t> used_;
  std::vector<int> free_;   // unused pool indices (a stack)
  std::vector<int> index_;  // open addressing: vehicle_id -> pool index, -1 empty
  uint32_t mask_ = 0;
  std::vector<WriterEntry> writers_;
  int size_ = 0;
};

}  // namespace curbside::service
