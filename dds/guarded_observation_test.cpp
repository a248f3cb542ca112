// The guarded type support of curbside/observations: a well-formed ObservationFrame decodes in
// either byte order; sequence lengths and texts beyond the IDL bounds are refused before
// anything is allocated, with the header kept (so the service answers naming the field); other
// encapsulations, truncations and random bytes are dropped and counted, never thrown.
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "curbside/dds/guarded_types.hpp"

namespace curbside::dds {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

msg::ObservationFrame make_observation(size_t n_users, size_t n_descriptions, size_t text_bytes = 20) {
  msg::ObservationFrame f;
  f.vehicle_id(31);
  f.frame_seq(17);
  f.source_stamp_ns(123456789);
  f.frame_index(400);
  f.has_ego_speed(true);
  f.ego_speed_kmh(12.5f);
  f.decisions().resize(2);
  f.decisions()[1].speed(msg::SPEED_INCREASE);
  for (size_t i = 0; i < n_users; ++i) {
    msg::ObservedRoadUser u;
    u.track_id(static_cast<uint32_t>(i));
    u.object_class(i % 2 ? msg::OBJECT_CAR : msg::OBJECT_PEDESTRIAN);
    u.box().x1(10.0f * static_cast<float>(i));
    u.box().x2(10.0f * static_cast<float>(i) + 5.0f);
    u.box().y2(40.0f);
    f.road_users().push_back(u);
  }
  for (size_t i = 0; i < n_descriptions; ++i) {
    msg::PedestrianDescription d;
    d.track_id(0);
    d.describer_id(static_cast<uint32_t>(i));
    d.text(std::string(text_bytes, 'a'));
    d.has_cues(i % 2 == 1);
    d.cues_stated()[3] = 1;
    f.descriptions().push_back(d);
  }
  return f;
}

std::vector<uint8_t> serialize(msg::ObservationFrame f, bool little = true) {
  msg::ObservationFramePubSubType type;
  SerializedPayload_t payload(type.m_typeSize * 2);
  EXPECT_TRUE(type.serialize(&f, &payload));
  std::vector<uint8_t> bytes(payload.data, payload.data + payload.length);
  if (!little) {  // re-encode big-endian through Fast CDR directly
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload.data), payload.max_size);
    eprosima::fastcdr::Cdr ser(buffer, eprosima::fastcdr::Cdr::BIG_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
    ser.serialize_encapsulation();
    f.serialize(ser);
    bytes.assign(payload.data, payload.data + ser.getSerializedDataLength());
  }
  return bytes;
}

struct DecodedObservation {
  bool delivered = false;
  CdrVerdict refusal;
  msg::ObservationFrame frame;
};

DecodedObservation decode(GuardedObservationFrameType& type, const std::vector<uint8_t>& bytes) {
  SerializedPayload_t payload(static_cast<uint32_t>(bytes.size() + 8));
  if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  DecodedObservation d;
  d.delivered = type.deserialize(&payload, &d.frame);
  d.refusal = type.last_refusal();
  return d;
}

std::string text_of(const CdrVerdict& v) {
  char out[256];
  describe_cdr_verdict(v, out, sizeof out);
  return out;
}

GuardedObservationFrameType make_type() { return GuardedObservationFrameType(64, 8, 1'000'000'000, 1); }

TEST(GuardedObservationFrame, DecodesAWellFormedObservationInEitherByteOrder) {
  for (const bool little : {true, false}) {
    auto type = make_type();
    const msg::ObservationFrame sent = make_observation(5, 3);
    const DecodedObservation d = decode(type, serialize(sent, little));
    ASSERT_TRUE(d.delivered);
    EXPECT_EQ(d.refusal.problem, CdrProblem::none);
    EXPECT_EQ(d.frame, sent);
    EXPECT_EQ(type.undecodable(), 0u);
  }
}

TEST(GuardedObservationFrame, TheLargestValidObservationPasses) {
  auto type = make_type();
  const msg::ObservationFrame sent =
      make_observation(msg::MAX_ROAD_USERS, msg::MAX_DESCRIPTIONS, msg::MAX_DESCRIPTION_CHARS);
  const DecodedObservation d = decode(type, serialize(sent));
  ASSERT_TRUE(d.delivered);
  EXPECT_EQ(d.refusal.problem, CdrProblem::none);
  EXPECT_EQ(d.frame.descriptions().size(), msg::MAX_DESCRIPTIONS);
}

TEST(GuardedObservationFrame, SequencesBeyondTheirBoundsAreRefusedWithTheHeaderKept) {
  struct Case {
    msg::ObservationFrame frame;
    std::string message;
  };
  msg::ObservationFrame votes = make_observation(2, 1);
  votes.decisions().resize(msg::MAX_DECISION_VOTES + 1);
  std::vector<Case> cases = {
      {make_observation(msg::MAX_ROAD_USERS + 1, 0), "road_users: 129 entries, more than its bound 128"},
      {make_observation(2, msg::MAX_DESCRIPTIONS + 1), "descriptions: 65 entries, more than its bound 64"},
      {votes, "decisions: 9 entries, more than its bound 8"},
  };
  for (const Case& c : cases) {
    auto type = make_type();
    const std::vector<uint8_t> bytes = serialize(c.frame);
    ASSERT_LT(bytes.size(), type.m_typeSize) << c.message;  // within the size cap: the bound is what refuses it
    const DecodedObservation d = decode(type, bytes);
    ASSERT_TRUE(d.delivered) << c.message;
    EXPECT_EQ(text_of(d.refusal), c.message);
    EXPECT_EQ(d.frame.vehicle_id(), 31u);
    EXPECT_EQ(d.frame.frame_seq(), 17u);
    EXPECT_EQ(d.frame.source_stamp_ns(), 123456789u);
    EXPECT_TRUE(d.frame.road_users().empty());
    EXPECT_TRUE(d.frame.descriptions().empty());
  }
}

TEST(GuardedObservationFrame, AnOversizeTextIsRefusedByName) {
  auto type = make_type();
  // A text one byte over its bound, written as a peer with a larger bound would.
  msg::ObservationFrame f = make_observation(2, 3);
  std::vector<uint8_t> bytes = serialize(f);
  const std::string marker(20, 'a');
  // Find the second description's text (length 21 with the NUL) and claim 600 characters.
  size_t at = 0;
  int seen = 0;
  for (size_t i = 0; i + 4 < bytes.size(); ++i) {
    if (bytes[i] == 21 && bytes[i + 1] == 0 && bytes[i + 2] == 0 && bytes[i + 3] == 0 && bytes[i + 4] == 'a') {
      if (++seen == 2) {
        at = i;
        break;
      }
    }
  }
  ASSERT_GT(at, 0u);
  bytes[at] = 600 & 0xff;
  bytes[at + 1] = 600 >> 8;
  const DecodedObservation d = decode(type, bytes);
  ASSERT_TRUE(d.delivered);
  EXPECT_EQ(text_of(d.refusal), "descriptions[1].text: 599 characters, more than its bound 511");
}

TEST(GuardedObservationFrame, OtherEncapsulationsTruncationsAndRandomBytesAreDroppedAndCounted) {
  auto type = make_type();
  std::vector<uint8_t> bytes = serialize(make_observation(3, 2));
  std::vector<uint8_t> xcdr2 = bytes;
  xcdr2[1] = 0x07;
  EXPECT_FALSE(decode(type, xcdr2).delivered);
  EXPECT_EQ(text_of(type.last_undecodable()), "sample: encapsulation 0x0007, expected XCDR1 (0x0000 or 0x0001)");
  EXPECT_FALSE(decode(type, std::vector<uint8_t>(bytes.begin(), bytes.begin() + 10)).delivered);
  EXPECT_EQ(type.undecodable(), 2u);
  // Cut after the header: delivered with the header, refused by name.
  const DecodedObservation cut = decode(type, std::vector<uint8_t>(bytes.begin(), bytes.begin() + 40));
  ASSERT_TRUE(cut.delivered);
  EXPECT_EQ(cut.refusal.problem, CdrProblem::truncated);

  std::mt19937 rng(5);
  for (int round = 0; round < 2000; ++round) {
    std::vector<uint8_t> m = bytes;
    for (int k = 0; k < 6; ++k) m[4 + rng() % (m.size() - 4)] = static_cast<uint8_t>(rng());
    const DecodedObservation d = decode(type, m);  // must not throw
    if (d.delivered) {
      EXPECT_LE(d.frame.road_users().size(), msg::MAX_ROAD_USERS);
      EXPECT_LE(d.frame.descriptions().size(), msg::MAX_DESCRIPTIONS);
      EXPECT_LE(d.frame.decisions().size(), msg::MAX_DECISION_VOTES);
    }
  }
}

}  // namespace
}  // namespace curbside::dds
