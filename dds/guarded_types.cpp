#include "curbside/dds/guarded_types.hpp"

#include <chrono>
#include <cstring>

#include <fastrtps/utils/md5.h>

namespace curbside::dds {
namespace {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

// The key object whose sample was just refused, per Fast DDS thread: getKey() follows the
// key's deserialize() on the same thread, and sends it to the first newcomer bucket.
thread_local const void* t_refused_key = nullptr;

// Instance handle of an InstanceSlots instance: never all zeros (that is HANDLE_NIL).
void slot_handle(uint32_t bucket, InstanceHandle_t* handle) noexcept {
  for (uint8_t i = 0; i < 16; ++i) handle->value[i] = 0;
  handle->value[0] = 0xcb;
  handle->value[12] = static_cast<uint8_t>(bucket >> 24);
  handle->value[13] = static_cast<uint8_t>(bucket >> 16);
  handle->value[14] = static_cast<uint8_t>(bucket >> 8);
  handle->value[15] = static_cast<uint8_t>(bucket);
}

int64_t steady_now_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// createData()/deleteData() bookkeeping of the objects Fast DDS decodes keys into.
template <size_t N>
void remember(std::atomic<const void*> (&objects)[N], const void* data) noexcept {
  for (auto& slot : objects) {
    const void* expected = nullptr;
    if (slot.compare_exchange_strong(expected, data)) break;
  }
}
template <size_t N>
void forget(std::atomic<const void*> (&objects)[N], const void* data) noexcept {
  for (auto& slot : objects) {
    const void* expected = data;
    if (slot.compare_exchange_strong(expected, nullptr)) break;
  }
}
template <size_t N>
bool holds(const std::atomic<const void*> (&objects)[N], const void* data) noexcept {
  for (const auto& slot : objects) {
    if (slot.load(std::memory_order_relaxed) == data) return true;
  }
  return false;
}

// The decode path both keyed guarded types share. `verdict` is the prescan's. A key object (Fast
// DDS computing the instance) gets only the key, from set_key(header_ok); a refused sample goes to
// the first newcomer bucket (getKey) and is dropped when taken. A well-formed sample is decoded by
// decode() (the generated code; a throw or false means Fast CDR disagreed with the prescan: dropped).
// A refused one with an intact header keeps it (keep_header()) and is delivered with
// last_refusal saying why; anything else is dropped and counted.
template <typename Decode, typename SetKey, typename KeepHeader>
bool guarded_decode(CdrVerdict verdict, bool is_key, const void* data, const SerializedPayload_t& payload,
                    Decode decode, SetKey set_key, KeepHeader keep_header, CdrVerdict& last_refusal,
                    CdrVerdict& last_undecodable, std::atomic<uint64_t>& undecodable) {
  if (is_key) {
    set_key(verdict.header_ok);
    t_refused_key = verdict.header_ok ? nullptr : data;
    return true;
  }
  last_refusal = CdrVerdict{};
  if (verdict.problem == CdrProblem::none) {
    try {
      if (decode()) return true;
    } catch (...) {
      // Fall through: the prescan passed it, so this is Fast CDR disagreeing with it.
    }
    verdict = CdrVerdict{};
    verdict.problem = CdrProblem::truncated;
    verdict.got = payload.length;
  }
  if (verdict.header_ok) {
    keep_header();
    last_refusal = verdict;
    return true;
  }
  last_undecodable = verdict;
  undecodable.fetch_add(1, std::memory_order_relaxed);
  return false;
}

}  // namespace

void FeatureFrameGuard::keep_header(const Header& h, Sample& f) {
  f.vehicle_id(h.vehicle_id);
  f.frame_seq(h.frame_seq);
  f.source_stamp_ns(h.source_stamp_ns);
  f.schema_hash(h.schema_hash);
  f.pedestrians().clear();
}

void ObservationFrameGuard::keep_header(const Header& h, Sample& f) {
  f.vehicle_id(h.vehicle_id);
  f.frame_seq(h.frame_seq);
  f.source_stamp_ns(h.source_stamp_ns);
  f.decisions().clear();
  f.road_users().clear();
  f.descriptions().clear();
}

template <typename Base, typename Traits>
GuardedKeyedType<Base, Traits>::GuardedKeyedType(uint32_t slots, uint32_t newcomer_buckets, int64_t slot_idle_ns,
                                                 uint64_t seed)
    : instances_(slots, newcomer_buckets, slot_idle_ns, seed) {}

template <typename Base, typename Traits>
void* GuardedKeyedType<Base, Traits>::createData() {
  void* data = Base::createData();
  remember(key_objects_, data);
  return data;
}

template <typename Base, typename Traits>
void GuardedKeyedType<Base, Traits>::deleteData(void* data) {
  forget(key_objects_, data);
  Base::deleteData(data);
}

template <typename Base, typename Traits>
bool GuardedKeyedType<Base, Traits>::is_key_object(const void* data) const noexcept {
  return holds(key_objects_, data);
}

template <typename Base, typename Traits>
bool GuardedKeyedType<Base, Traits>::deserialize(SerializedPayload_t* payload, void* data) {
  auto* sample = static_cast<typename Traits::Sample*>(data);
  typename Traits::Header header;
  const CdrVerdict verdict = Traits::prescan(payload->data, payload->length, this->m_typeSize, &header);
  return guarded_decode(
      verdict, is_key_object(data), data, *payload, [&] { return Base::deserialize(payload, data); },
      [&](bool header_ok) { sample->vehicle_id(header_ok ? header.vehicle_id : 0u); },
      [&] { Traits::keep_header(header, *sample); }, last_refusal_, last_undecodable_, undecodable_);
}

template <typename Base, typename Traits>
bool GuardedKeyedType<Base, Traits>::getKey(void* data, InstanceHandle_t* handle, bool /*force_md5*/) {
  const uint32_t bucket =
      data == t_refused_key
          ? instances_.slots()
          : instances_.instance_of(static_cast<typename Traits::Sample*>(data)->vehicle_id(), steady_now_ns());
  slot_handle(bucket, handle);
  return true;
}

template class GuardedKeyedType<msg::FeatureFramePubSubType, FeatureFrameGuard>;
template class GuardedKeyedType<msg::ObservationFramePubSubType, ObservationFrameGuard>;

bool GuardedControlRequestType::deserialize(SerializedPayload_t* payload, void* data) {
  CdrVerdict verdict = prescan_control_request(payload->data, payload->length, m_typeSize);
  if (verdict.problem == CdrProblem::none) {
    try {
      if (msg::ControlRequestPubSubType::deserialize(payload, data)) return true;
    } catch (...) {
    }
    verdict.problem = CdrProblem::truncated;  // Fast CDR disagreed with the prescan
    verdict.got = payload->length;
  }
  last_undecodable_ = verdict;
  undecodable_.fetch_add(1, std::memory_order_relaxed);
  return false;
}

bool ConcurrentIntentFrameType::getKey(void* data, InstanceHandle_t* handle, bool force_md5) {
  const uint32_t id = static_cast<msg::IntentFrame*>(data)->vehicle_id();
  const unsigned char key[4] = {static_cast<unsigned char>(id >> 24), static_cast<unsigned char>(id >> 16),
                                static_cast<unsigned char>(id >> 8), static_cast<unsigned char>(id)};
  if (force_md5) {
    MD5 md5;  // Fast DDS's own (fastrtps/utils/md5.h), as the generated code uses
    md5.init();
    md5.update(key, 4);
    md5.finalize();
    for (uint8_t i = 0; i < 16; ++i) handle->value[i] = md5.digest[i];
  } else {
    for (uint8_t i = 0; i < 16; ++i) handle->value[i] = i < 4 ? key[i] : 0;
  }
  return true;
}

}  // namespace curbside::dds
