// The guarded type support on bytes no conforming writer produces: other encapsulations, lengths
// beyond the IDL bounds, truncations and random bytes. Each case asserts the specific refusal,
// and that decoding never allocates past the bounds.
#include "curbside/dds/guarded_types.hpp"

#include <cstring>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace curbside::dds {
namespace {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

msg::FeatureFrame make_frame(uint32_t vehicle, int n_peds, int dims = 4) {
  msg::FeatureFrame f;
  f.vehicle_id(vehicle);
  f.frame_seq(17);
  f.source_stamp_ns(123456789);
  f.schema_hash(0xabcdef);
  for (int p = 0; p < n_peds; ++p) {
    msg::PedestrianFeatures ped;
    ped.track_id(static_cast<uint32_t>(100 + p));
    ped.attention().assign(static_cast<size_t>(dims), 0.5f);
    ped.positional().assign(static_cast<size_t>(dims), 1.5f);
    ped.situational().assign(static_cast<size_t>(dims), 2.5f);
    f.pedestrians().push_back(ped);
  }
  return f;
}

// The bytes a Fast DDS writer would put on the wire for `f`.
std::vector<uint8_t> serialize(msg::FeatureFrame f) {
  msg::FeatureFramePubSubType type;
  SerializedPayload_t payload(type.m_typeSize * 2);
  EXPECT_TRUE(type.serialize(&f, &payload));
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

struct Decoded {
  bool delivered = false;
  CdrVerdict refusal;
  msg::FeatureFrame frame;
};

Decoded decode(GuardedFeatureFrameType& type, const std::vector<uint8_t>& bytes) {
  SerializedPayload_t payload(static_cast<uint32_t>(bytes.size() + 8));
  if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  Decoded d;
  d.delivered = type.deserialize(&payload, &d.frame);
  d.refusal = type.last_refusal();
  return d;
}

void put_u32_le(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<size_t>(i)] = static_cast<uint8_t>(v >> (8 * i));
}

// Body offsets of a little-endian FeatureFrame: vehicle_id @0, frame_seq @8, source_stamp @16,
// schema_hash @24, pedestrian count @32, first track_id @36, its attention length @40.
constexpr size_t kPedCount = 4 + 32;
constexpr int64_t kIdleNs = 5'000'000'000;
constexpr size_t kFirstAttentionLength = 4 + 40;

TEST(GuardedFeatureFrame, DecodesAWellFormedFrameInEitherByteOrder) {
  GuardedFeatureFrameType type(64, 8, kIdleNs, 1);
  auto bytes = serialize(make_frame(7, 3));
  ASSERT_EQ(bytes[1], 0x01) << "expected little-endian CDR from this host";
  auto d = decode(type, bytes);
  ASSERT_TRUE(d.delivered);
  EXPECT_EQ(d.refusal.problem, CdrProblem::none);
  EXPECT_EQ(d.frame.vehicle_id(), 7u);
  ASSERT_EQ(d.frame.pedestrians().size(), 3u);
  EXPECT_EQ(d.frame.pedestrians()[2].situational()[3], 2.5f);

  // The same frame big-endian, as another host may send it.
  msg::FeatureFrame f = make_frame(9, 2);
  char buf[4096];
  eprosima::fastcdr::FastBuffer fb(buf, sizeof buf);
  eprosima::fastcdr::Cdr ser(fb, eprosima::fastcdr::Cdr::BIG_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  ser.serialize_encapsulation();
  f.serialize(ser);
  std::vector<uint8_t> be(buf, buf + ser.getSerializedDataLength());
  ASSERT_EQ(be[1], 0x00);
  auto e = decode(type, be);
  ASSERT_TRUE(e.delivered);
  EXPECT_EQ(e.frame.vehicle_id(), 9u);
  EXPECT_EQ(e.frame.frame_seq(), 17u);
  ASSERT_EQ(e.frame.pedestrians().size(), 2u);
  EXPECT_EQ(e.frame.pedestrians()[1].positional()[0], 1.5f);
  EXPECT_EQ(type.undecodable(), 0u);
}

TEST(GuardedFeatureFrame, Xcdr2AndUnknownEncapsulationsAreDroppedAndCounted) {
  GuardedFeatureFrameType type(64, 8, kIdleNs, 1);
  const uint16_t ids[] = {0x0006, 0x0007, 0x0002, 0x0003, 0x0010, 0xffff};
  uint64_t n = 0;
  for (uint16_t id : ids) {
    auto bytes = serialize(make_frame(7, 2));
    bytes[0] = static_cast<uint8_t>(id >> 8);
    bytes[1] = static_cast<uint8_t>(id);
    EXPECT_FALSE(decode(type, bytes).delivered) << id;
    EXPECT_EQ(type.undecodable(), ++n);
    EXPECT_EQ(type.last_undecodable().problem, CdrProblem::encapsulation);
    EXPECT_EQ(type.last_undecodable().got, id);
  }
  char text[256];
  describe_cdr_verdict(type.last_undecodable(), text, sizeof text);
  EXPECT_STREQ(text, "sample: encapsulation 0xffff, expected XCDR1 (0x0000 or 0x0001)");
}

TEST(GuardedFeatureFrame, LengthsBeyondTheBoundsAreRefusedBeforeAllocationWithTheHeaderKept) {
  GuardedFeatureFrameType type(64, 8, kIdleNs, 1);
  auto bytes = serialize(make_frame(7, 2));
  put_u32_le(bytes, kPedCount, 0x7fffffff);  // claims 2^31 pedestrians
  auto d = decode(type, bytes);
  ASSERT_TRUE(d.delivered);  // answerable: the header is intact
  EXPECT_EQ(d.refusal.problem, CdrProblem::pedestrians);
  EXPECT_EQ(d.refusal.got, 0x7fffffffu);
  EXPECT_EQ(d.frame.vehicle_id(), 7u);
  EXPECT_EQ(d.frame.frame_seq(), 17u);
  EXPECT_TRUE(d.frame.pedestrians().empty());
  EXPECT_LE(d.frame.pedestrians().capacity(), msg::MAX_PEDESTRIANS);
  char text[256];
  describe_cdr_verdict(d.refusal, text, sizeof text);
  EXPECT_STREQ(text, "pedestrians: 2147483647 entries, more than MAX_PEDESTRIANS = 64");

  auto s = serialize(make_frame(7, 2));
  put_u32_le(s, kFirstAttentionLength, 97);
  auto e = decode(type, s);
  ASSERT_TRUE(e.delivered);
  EXPECT_EQ(e.refusal.problem, CdrProblem::stream);
  describe_cdr_verdict(e.refusal, text, sizeof text);
  EXPECT_STREQ(text, "pedestrians[0].attention: 97 values, more than MAX_STREAM_FEATURES = 96");
  EXPECT_EQ(type.undecodable(), 0u);
}

TEST(GuardedFeatureFrame, TruncatedSamplesAreRefusedWhereTheyEnd) {
  GuardedFeatureFrameType type(64, 8, kIdleNs, 1);
  const auto full = serialize(make_frame(7, 2));
  for (size_t n = 0; n < full.size(); ++n) {
    std::vector<uint8_t> cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
    auto d = decode(type, cut);
    const bool header = n >= 4 + 32;  // vehicle_id .. schema_hash
    if (header) {
      ASSERT_TRUE(d.delivered) << n;
      EXPECT_EQ(d.refusal.problem, CdrProblem::truncated) << n;
    } else {
      EXPECT_FALSE(d.delivered) << n;
    }
  }
  EXPECT_EQ(type.undecodable(), 4u + 32u);
}

TEST(GuardedFeatureFrame, ASampleLargerThanTheLargestValidFrameIsDropped) {
  GuardedFeatureFrameType type(64, 8, kIdleNs, 1);
  auto bytes = serialize(make_frame(7, 1));
  bytes.resize(type.m_typeSize + 1, 0);
  EXPECT_FALSE(decode(type, bytes).delivered);
  EXPECT_EQ(type.last_undecodable().problem, CdrProblem::too_large);
}

TEST(GuardedFeatureFrame, RandomAndMutatedBytesNeverThrowNorExceedTheBounds) {
  GuardedFeatureFrameType type(64, 8, kIdleNs, 1);
  std::mt19937 rng(20261220);
  const auto valid = serialize(make_frame(7, 5, 12));
  for (int i = 0; i < 20000; ++i) {
    std::vector<uint8_t> bytes;
    if (i % 2 == 0) {
      bytes.resize(rng() % 600);
      for (auto& b : bytes) b = static_cast<uint8_t>(rng());
      if (bytes.size() >= 2 && i % 4 == 0) bytes[0] = 0, bytes[1] = 1;  // a plausible header
    } else {
      bytes = valid;
      const int flips = 1 + static_cast<int>(rng() % 8);
      for (int k = 0; k < flips; ++k) bytes[rng() % bytes.size()] ^= static_cast<uint8_t>(1u << (rng() % 8));
    }
    Decoded d;
    ASSERT_NO_THROW(d = decode(type, bytes));
    if (!d.delivered) continue;
    ASSERT_LE(d.frame.pedestrians().size(), msg::MAX_PEDESTRIANS);
    for (const auto& p : d.frame.pedestrians()) {
      ASSERT_LE(p.attention().size(), msg::MAX_STREAM_FEATURES);
      ASSERT_LE(p.positional().size(), msg::MAX_STREAM_FEATURES);
      ASSERT_LE(p.situational().size(), msg::MAX_STREAM_FEATURES);
    }
  }
}

TEST(GuardedFeatureFrame, KeysAreAVehiclesOwnSlotOrOnceTheSlotsAreTakenANewcomerBucket) {
  GuardedFeatureFrameType type(16, 4, kIdleNs, 42);
  std::set<std::vector<uint8_t>> handles;
  std::vector<uint8_t> slot_handle;
  msg::FeatureFrame f;
  for (uint32_t v = 0; v < 10000; ++v) {
    f.vehicle_id(v);
    InstanceHandle_t h;
    ASSERT_TRUE(type.getKey(&f, &h));
    ASSERT_TRUE(h.isDefined());
    std::vector<uint8_t> bytes(16);
    for (int i = 0; i < 16; ++i) bytes[static_cast<size_t>(i)] = h.value[i];
    if (v == 7) slot_handle = bytes;
    handles.insert(bytes);
  }
  EXPECT_EQ(handles.size(), 16u + 4u);  // 16 slots (vehicles 0..15), then the buckets
  EXPECT_EQ(slot_handle[15], 7);        // vehicle 7 took the 8th slot
}

TEST(GuardedFeatureFrame, TheKeyObjectGetsOnlyTheVehicleAndRefusedSamplesTheFirstBucket) {
  GuardedFeatureFrameType type(64, 8, kIdleNs, 1);
  void* key = type.createData();
  auto bytes = serialize(make_frame(33, 2));
  SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  ASSERT_TRUE(type.deserialize(&payload, key));
  auto* frame = static_cast<msg::FeatureFrame*>(key);
  EXPECT_EQ(frame->vehicle_id(), 33u);
  EXPECT_TRUE(frame->pedestrians().empty());  // not decoded: only the key is needed
  payload.data[1] = 0x07;                     // XCDR2
  ASSERT_TRUE(type.deserialize(&payload, key));
  EXPECT_EQ(frame->vehicle_id(), 0u);
  InstanceHandle_t h;
  ASSERT_TRUE(type.getKey(key, &h));
  EXPECT_EQ(h.value[15], 64);         // the first newcomer bucket, after the 64 slots
  EXPECT_EQ(type.undecodable(), 0u);  // counted when taken, not when keyed
  type.deleteData(key);
}

TEST(GuardedControlRequest, OverlongStringsAndBadEncapsulationsAreDropped) {
  GuardedControlRequestType type;
  msg::ControlRequest req;
  req.instance_id("svc-1");
  req.model_path("/models/a");
  SerializedPayload_t payload(type.m_typeSize);
  ASSERT_TRUE(type.serialize(&req, &payload));
  msg::ControlRequest out;
  ASSERT_TRUE(type.deserialize(&payload, &out));
  EXPECT_EQ(out.model_path().to_string(), "/models/a");

  SerializedPayload_t bad(type.m_typeSize);
  ASSERT_TRUE(type.serialize(&req, &bad));
  bad.data[4] = 0xff;  // instance_id's length: 255 characters, bound 63
  EXPECT_FALSE(type.deserialize(&bad, &out));
  EXPECT_EQ(type.last_undecodable().problem, CdrProblem::string_length);
  EXPECT_EQ(type.last_undecodable().field, CdrField::instance_id);
  bad.data[4] = 6;
  bad.data[1] = 0x06;
  EXPECT_FALSE(type.deserialize(&bad, &out));
  EXPECT_EQ(type.last_undecodable().problem, CdrProblem::encapsulation);
  EXPECT_EQ(type.undecodable(), 2u);
}

TEST(ConcurrentIntentFrame, KeysMatchTheGeneratedTypeWithAndWithoutMd5) {
  ConcurrentIntentFrameType ours;
  msg::IntentFramePubSubType generated;
  msg::IntentFrame f;
  for (uint32_t v : {0u, 1u, 255u, 65536u, 0xdeadbeefu}) {
    f.vehicle_id(v);
    for (bool md5 : {false, true}) {
      InstanceHandle_t a, b;
      ASSERT_TRUE(ours.getKey(&f, &a, md5));
      ASSERT_TRUE(generated.getKey(&f, &b, md5));
      EXPECT_EQ(a, b) << v << (md5 ? " md5" : "");
    }
  }
}

}  // namespace
}  // namespace curbside::dds
