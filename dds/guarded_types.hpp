// Guarded type support for every topic curbsided reads: the fastddsgen types with a
// deserialize() that cannot throw, allocates nothing beyond the IDL bounds and refuses what
// cdr_prescan refuses (shared/dds/NOTES.md: the generated one catches only
// NotEnoughMemoryException, and an XCDR2 header aborted the process on Fast DDS's receive thread).
//
// GuardedFeatureFrameType (and GuardedObservationFrameType alike) also decides the reader's instances: getKey() maps a
// vehicle_id to its InstanceSlots instance (a slot of its own while it is live, else a shared newcomer bucket), so no
// writer — however many vehicle ids it invents — can exhaust the reader's max_instances and lock new vehicles out. Fast
// DDS computes the key this way for every sample without an inline key hash, which is every ALIVE sample to a reader
// that does not ask for inline QoS (Fast DDS and Cyclone writers alike). See docs/idl.md, "Limits".
//
//   auto type = std::make_unique<GuardedFeatureFrameType>(2048, 64, idle_ns, seed);
//   GuardedFeatureFrameType* guard = type.get();
//   auto reader = Reader<...>::create(participant, "curbside/features", profile, {}, std::move(type));
//   if (reader->take_next_sample(&frame, &info) == OK && guard->last_refusal().problem != none) ...
//
// Thread safety: deserialize()/getKey() run on Fast DDS threads (the key) and on the taking
// thread (the sample). last_refusal() and last_undecodable() belong to the ONE thread that takes
// samples; undecodable() may be read from anywhere.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "curbside/dds/cdr_prescan.hpp"
#include "curbside/dds/instance_slots.hpp"
#include "curbside/idl/curbsidePubSubTypes.h"

namespace curbside::dds {

// A keyed topic's guard (the features and the observations topics): the generated PubSubType
// `Base` with `Traits` saying how to prescan the sample and what a refused sample keeps
// (FeatureFrameGuard, ObservationFrameGuard below). Each has its own InstanceSlots: every reader
// has its own instances.
template <typename Base, typename Traits>
class GuardedKeyedType : public Base {
 public:
  GuardedKeyedType(uint32_t slots, uint32_t newcomer_buckets, int64_t slot_idle_ns, uint64_t seed);

  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5 = false) override;
  void* createData() override;
  void deleteData(void* data) override;

  // The sample last taken into a caller's object had a good header but broke a bound: its
  // header fields are set, its sequences are empty, and this says what was wrong (answer it).
  const CdrVerdict& last_refusal() const noexcept { return last_refusal_; }
  // Samples dropped untaken (no trustworthy header), and why the newest one was.
  uint64_t undecodable() const noexcept { return undecodable_.load(std::memory_order_relaxed); }
  const CdrVerdict& last_undecodable() const noexcept { return last_undecodable_; }
  // The reader's instances, for the taking thread to tell them whom the service admitted or
  // refused (InstanceSlots::claim(), release()).
  InstanceSlots& instance_slots() noexcept { return instances_; }

 private:
  bool is_key_object(const void* data) const noexcept;

  InstanceSlots instances_;
  // The objects Fast DDS created through createData(): its history decodes keys into them.
  static constexpr int kKeyObjects = 4;
  std::atomic<const void*> key_objects_[kKeyObjects] = {};
  std::atomic<uint64_t> undecodable_{0};
  CdrVerdict last_refusal_;
  CdrVerdict last_undecodable_;
};

// curbside/features: the FeatureFrame prescan; a refused sample keeps vehicle_id .. schema_hash.
struct FeatureFrameGuard {
  using Sample = msg::FeatureFrame;
  using Header = FeatureFrameHeader;
  static CdrVerdict prescan(const uint8_t* data, size_t length, size_t max_length, Header* header) noexcept {
    return prescan_feature_frame(data, length, max_length, header);
  }
  static void keep_header(const Header& h, Sample& f);
};

// curbside/observations: the ObservationFrame prescan; a refused sample keeps vehicle_id ..
// source_stamp_ns.
struct ObservationFrameGuard {
  using Sample = msg::ObservationFrame;
  using Header = ObservationFrameHeader;
  static CdrVerdict prescan(const uint8_t* data, size_t length, size_t max_length, Header* header) noexcept {
    return prescan_observation_frame(data, length, max_length, header);
  }
  static void keep_header(const Header& h, Sample& f);
};

using GuardedFeatureFrameType = GuardedKeyedType<msg::FeatureFramePubSubType, FeatureFrameGuard>;
using GuardedObservationFrameType = GuardedKeyedType<msg::ObservationFramePubSubType, ObservationFrameGuard>;
// Defined in guarded_types.cpp for these two.
extern template class GuardedKeyedType<msg::FeatureFramePubSubType, FeatureFrameGuard>;
extern template class GuardedKeyedType<msg::ObservationFramePubSubType, ObservationFrameGuard>;

class GuardedControlRequestType : public msg::ControlRequestPubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  uint64_t undecodable() const noexcept { return undecodable_.load(std::memory_order_relaxed); }
  // Why the newest refused request was refused (the taking thread only).
  const CdrVerdict& last_undecodable() const noexcept { return last_undecodable_; }

 private:
  std::atomic<uint64_t> undecodable_{0};
  CdrVerdict last_undecodable_;
};

// The intent type with a getKey() that keeps no state. The generated one serialises the key into
// one buffer shared by every caller, and curbsided's workers write concurrently (Fast DDS calls
// getKey() outside the writer's lock): a race could file an answer under another vehicle.
// Same key hash as the generated code (the big-endian vehicle_id, zero-padded; MD5 when asked).
class ConcurrentIntentFrameType : public msg::IntentFramePubSubType {
 public:
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5 = false) override;
};

}  // namespace curbside::dds
