#include "curbside/dds/instance_slots.hpp"

namespace curbside::dds {
namespace {

uint64_t mix64(uint64_t x) noexcept {  // splitmix64 finaliser
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

InstanceSlots::InstanceSlots(uint32_t slots, uint32_t buckets, int64_t idle_ns, uint64_t seed)
    : slots_(slots), buckets_(buckets > 0 ? buckets : 1), idle_ns_(idle_ns), seed_(seed) {
  vehicle_.assign(slots_, 0);
  seen_ns_.assign(slots_, 0);
  prev_.assign(slots_, kNone);
  next_.assign(slots_, kNone);
  released_.assign(slots_, 0);
  uint32_t cap = 16;
  while (cap < slots_ * 2) cap <<= 1;
  mask_ = cap - 1;
  index_.assign(cap, kNone);
}

uint32_t InstanceSlots::home(uint32_t vehicle_id) const noexcept {
  return static_cast<uint32_t>(mix64(vehicle_id ^ seed_)) & mask_;
}

uint32_t InstanceSlots::bucket_of(uint32_t vehicle_id) const noexcept {
  return slots_ + static_cast<uint32_t>(mix64(vehicle_id ^ ~seed_) % buckets_);
}

int32_t InstanceSlots::find(uint32_t vehicle_id) const noexcept {
  for (uint32_t i = home(vehicle_id); index_[i] != kNone; i = (i + 1) & mask_) {
    if (vehicle_[static_cast<size_t>(index_[i])] == vehicle_id) return index_[i];
  }
  return kNone;
}

void InstanceSlots::index_insert(uint32_t vehicle_id, int32_t slot) noexcept {
  uint32_t i = home(vehicle_id);
  while (index_[i] != kNone) i = (i + 1) & mask_;
  index_[i] = slot;
}

void InstanceSlots::index_erase(uint32_t vehicle_id) noexcept {
  uint32_t hole = home(vehicle_id);
  while (vehicle_[static_cast<size_t>(index_[hole])] != vehicle_id) hole = (hole + 1) & mask_;
  // Backward shift: pull later entries of the run into the hole so lookups never stop early.
  for (uint32_t next = (hole + 1) & mask_; index_[next] != kNone; next = (next + 1) & mask_) {
    const uint32_t want = home(vehicle_[static_cast<size_t>(index_[next])]);
    const bool stays = hole <= next ? (want > hole && want <= next) : (want > hole || want <= next);
    if (stays) continue;
    index_[hole] = index_[next];
    hole = next;
  }
  index_[hole] = kNone;
}

void InstanceSlots::lru_unlink(int32_t s) noexcept {
  const auto u = static_cast<size_t>(s);
  if (prev_[u] != kNone)
    next_[static_cast<size_t>(prev_[u])] = next_[u];
  else
    head_ = next_[u];
  if (next_[u] != kNone)
    prev_[static_cast<size_t>(next_[u])] = prev_[u];
  else
    tail_ = prev_[u];
  prev_[u] = next_[u] = kNone;
}

void InstanceSlots::lru_push_front(int32_t s) noexcept {
  const auto u = static_cast<size_t>(s);
  prev_[u] = kNone;
  next_[u] = head_;
  if (head_ != kNone) prev_[static_cast<size_t>(head_)] = s;
  head_ = s;
  if (tail_ == kNone) tail_ = s;
}

void InstanceSlots::lru_push_back(int32_t s) noexcept {
  const auto u = static_cast<size_t>(s);
  next_[u] = kNone;
  prev_[u] = tail_;
  if (tail_ != kNone) next_[static_cast<size_t>(tail_)] = s;
  tail_ = s;
  if (head_ == kNone) head_ = s;
}

int32_t InstanceSlots::take_slot(uint32_t vehicle_id, int64_t now_ns) noexcept {
  int32_t s = kNone;
  if (used_ < slots_) {
    s = static_cast<int32_t>(used_++);
  } else if (released_[static_cast<size_t>(tail_)] || now_ns - seen_ns_[static_cast<size_t>(tail_)] > idle_ns_) {
    s = tail_;  // refused by the service, or the least recently seen vehicle has gone quiet
    index_erase(vehicle_[static_cast<size_t>(s)]);
    lru_unlink(s);
  } else {
    return kNone;  // every slot is in use by a live vehicle the service has not refused
  }
  vehicle_[static_cast<size_t>(s)] = vehicle_id;
  released_[static_cast<size_t>(s)] = 0;
  index_insert(vehicle_id, s);
  seen_ns_[static_cast<size_t>(s)] = now_ns;
  lru_push_front(s);
  return s;
}

uint32_t InstanceSlots::instance_of(uint32_t vehicle_id, int64_t now_ns) {
  if (slots_ == 0) return bucket_of(vehicle_id);
  std::lock_guard<std::mutex> lock(mutex_);
  int32_t s = find(vehicle_id);
  if (s == kNone) {
    s = take_slot(vehicle_id, now_ns);
    return s == kNone ? bucket_of(vehicle_id) : static_cast<uint32_t>(s);
  }
  if (released_[static_cast<size_t>(s)]) return static_cast<uint32_t>(s);  // stays at the tail, to be reused
  lru_unlink(s);
  seen_ns_[static_cast<size_t>(s)] = now_ns;
  lru_push_front(s);
  return static_cast<uint32_t>(s);
}

void InstanceSlots::release(uint32_t vehicle_id) {
  if (slots_ == 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const int32_t s = find(vehicle_id);
  if (s == kNone || released_[static_cast<size_t>(s)]) return;
  released_[static_cast<size_t>(s)] = 1;
  lru_unlink(s);
  lru_push_back(s);
}

void InstanceSlots::claim(uint32_t vehicle_id, int64_t now_ns) {
  if (slots_ == 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const int32_t s = find(vehicle_id);
  if (s == kNone) {
    (void)take_slot(vehicle_id, now_ns);
    return;
  }
  if (!released_[static_cast<size_t>(s)]) return;  // its own, live slot: instance_of() keeps it fresh
  released_[static_cast<size_t>(s)] = 0;
  lru_unlink(s);
  seen_ns_[static_cast<size_t>(s)] = now_ns;
  lru_push_front(s);
}

}  // namespace curbside::dds
