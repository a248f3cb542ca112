// InstanceSlots: which reader instance a vehicle's frames go to, decided where Fast DDS asks for
// a sample's key. A vehicle seen within the idle time has a slot of its own (its KEEP_LAST
// history is its own, as with one instance per vehicle); when every slot is taken by a vehicle
// seen within the idle time, further ids share a few newcomer buckets until a slot frees up
// (least recently seen first). So the reader's instances are bounded (slots + buckets) however
// many ids arrive. The slots also follow the service's admission: an id the service refused
// keeps its slot only until another id needs one (release()), and a vehicle the service admitted
// from a bucket takes such a slot at once (claim()). Without that, a writer flooding more ids
// than there are slots kept every slot "live", and a vehicle arriving meanwhile shared a bucket
// with the flood, whose frames replaced most of its own before they were taken.
//   InstanceSlots s(2048, 64, 5'000'000'000, seed);
//   uint32_t i = s.instance_of(17, now_ns);   // 0..2047: its slot; 2048..2111: a bucket
//   s.release(99);                            // refused: its slot goes to the next id that needs one
//   s.claim(17, now_ns);                      // admitted: a slot now, if one can be had
// Thread safety: all from any thread, under one mutex: Fast DDS computes keys under the
// reader's own lock, so only the taking thread's release() and claim() contend with it.
#pragma once

#include <cstdint>
#include <mutex>
#include <vector>

namespace curbside::dds {

class InstanceSlots {
 public:
  InstanceSlots(uint32_t slots, uint32_t buckets, int64_t idle_ns, uint64_t seed);

  uint32_t instance_of(uint32_t vehicle_id, int64_t now_ns);
  // The service refused this vehicle: its slot (if it holds one) is the first to be reused.
  void release(uint32_t vehicle_id);
  // The service admitted this vehicle: it keeps its slot (a released one is its own again), or
  // takes a free, released or quiet one; if none, it stays in its bucket until one frees.
  void claim(uint32_t vehicle_id, int64_t now_ns);
  // The bucket of an id that holds no slot (no lookup, no change).
  uint32_t bucket_of(uint32_t vehicle_id) const noexcept;

  uint32_t slots() const noexcept { return slots_; }
  uint32_t instances() const noexcept { return slots_ + buckets_; }

 private:
  static constexpr int32_t kNone = -1;
  uint32_t home(uint32_t vehicle_id) const noexcept;
  int32_t find(uint32_t vehicle_id) const noexcept;  // slot, or kNone
  void index_insert(uint32_t vehicle_id, int32_t slot) noexcept;
  void index_erase(uint32_t vehicle_id) noexcept;
  void lru_unlink(int32_t s) noexcept;
  void lru_push_front(int32_t s) noexcept;
  void lru_push_back(int32_t s) noexcept;
  // A slot for an id that has none (free, released, or quiet: in that order), indexed and at the
  // front of the recency list; kNone if every slot belongs to a live, unrefused vehicle.
  int32_t take_slot(uint32_t vehicle_id, int64_t now_ns) noexcept;

  uint32_t slots_;
  uint32_t buckets_;
  int64_t idle_ns_;
  uint64_t seed_;
  std::mutex mutex_;
  // Per slot: its vehicle, when it was last seen, and its place in the recency list.
  std::vector<uint32_t> vehicle_;
  std::vector<int64_t> seen_ns_;
  std::vector<int32_t> prev_, next_;
  std::vector<uint8_t> released_;        // refused by the service; such slots sit at the tail
  int32_t head_ = kNone, tail_ = kNone;  // most / least recently seen
  uint32_t used_ = 0;
  // Open addressing vehicle_id -> slot (kNone: empty), deleted by backward shift.
  std::vector<int32_t> index_;
  uint32_t mask_ = 0;
};

}  // namespace curbside::dds
