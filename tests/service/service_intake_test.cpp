// curbsided's intake against peers that do not play by the rules (issue 23), over real DDS:
// samples no conforming writer sends (raw bytes under our type name), values far out of range,
// lying sequence numbers and stamps, a writer inventing thousands of vehicle ids, and vehicles
// that come and go. Each test names the finding it covers; a Cyclone DDS writer covers the same
// ground from outside in tests/foreign/.
#include <signal.h>

#include <algorithm>
#include <cstring>
#include <set>

#include <gtest/gtest.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include "tests/service/service_harness.hpp"

namespace curbside {
namespace {

using namespace std::chrono_literals;
using testing::ServiceHarness;

#ifdef CURBSIDE_SANITIZED          // set by the build in sanitizer trees (cmake/CurbsideTesting.cmake)
constexpr bool kSanitized = true;  // instrumented memory: the RSS bound is checked uninstrumented only
#else
constexpr bool kSanitized = false;
#endif

// A sample of raw bytes, sent under FeatureFrame's type name: the 4-byte encapsulation header
// included, exactly as given. The key is only for our writer's own history.
struct RawBytes {
  uint32_t vehicle_id = 0;
  std::vector<uint8_t> bytes;
};

class RawFeatureFrameType : public eprosima::fastdds::dds::TopicDataType {
 public:
  using type = RawBytes;
  RawFeatureFrameType() {
    setName("curbside::msg::FeatureFrame");
    m_typeSize = 2u << 20;  // room for a 1 MiB lie
    m_isGetKeyDefined = true;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto* raw = static_cast<RawBytes*>(data);
    if (raw->bytes.size() > payload->max_size) return false;
    std::memcpy(payload->data, raw->bytes.data(), raw->bytes.size());
    payload->length = static_cast<uint32_t>(raw->bytes.size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<uint32_t>(static_cast<RawBytes*>(data)->bytes.size()); };
  }
  void* createData() override { return new RawBytes(); }
  void deleteData(void* data) override { delete static_cast<RawBytes*>(data); }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool) override {
    const uint32_t id = static_cast<RawBytes*>(data)->vehicle_id;
    for (uint8_t i = 0; i < 16; ++i) handle->value[i] = i < 4 ? static_cast<uint8_t>(id >> (24 - 8 * i)) : 0;
    return true;
  }
};

// The little-endian CDR of a frame, as our writers send it.
std::vector<uint8_t> cdr_of(msg::FeatureFrame f) {
  msg::FeatureFramePubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(&f, &payload));
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

void put_u32_le(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<size_t>(i)] = static_cast<uint8_t>(v >> (8 * i));
}
constexpr size_t kPedestrianCount = 4 + 32;  // byte offset of the pedestrian sequence length

uint64_t now_ns() {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

std::vector<msg::IntentFrame> answers_of(ServiceHarness& h, uint32_t vehicle) {
  std::vector<msg::IntentFrame> out;
  for (const auto& a : h.answers()) {
    if (a.vehicle_id() == vehicle) out.push_back(a);
  }
  return out;
}

std::string describe(const std::vector<msg::IntentFrame>& answers) {
  std::string out;
  for (const auto& a : answers) {
    out += std::to_string(a.vehicle_id()) + "/" + std::to_string(a.frame_seq()) + ": " + std::to_string(a.status()) +
           " " + a.status_message().to_string() + "\n";
  }
  return out;
}

std::string last_status(ServiceHarness& h) {
  const auto all = h.statuses();
  if (all.empty()) return "no status";
  const auto& s = all.back();
  return "status: received " + std::to_string(s.received()) + ", answered " + std::to_string(s.answered()) +
         ", publish_failures " + std::to_string(s.publish_failures()) + ", refused_vehicles " +
         std::to_string(s.refused_vehicles()) + ", evicted " + std::to_string(s.evicted_vehicles()) + ", active " +
         std::to_string(s.active_vehicles()) + ", middleware_dropped " + std::to_string(s.middleware_dropped()) +
         ", rotations " + std::to_string(s.intent_writer_rotations());
}

bool all_finite(const msg::IntentFrame& a) {
  for (const auto& p : a.pedestrians()) {
    const float v[] = {p.p_raw(), p.p_cal(), p.confidence(), p.kl_score(), p.d2(), p.d2_class()};
    for (float x : v) {
      if (!std::isfinite(x)) return false;
    }
    for (float x : p.attention()) {
      if (!std::isfinite(x)) return false;
    }
  }
  return true;
}

// Findings 1, 3 and 8: an XCDR2 header, garbage, and length fields claiming far more than the
// IDL bounds. The service stays up, refuses each kind by name or counts it, its resident set
// does not balloon, and a well-behaved vehicle is answered throughout.
TEST(ServiceIntake, ForeignBytesAreRefusedCountedAndNeverCrashTheService) {
  ServiceHarness h;
  ASSERT_TRUE(h.start({"--workers", "1", "--deadline-ms", "0"}));  // no EXPIRED under a sanitizer
  // Its own participant: the harness's already has curbside/features with the real type.
  auto raw_participant = testing::make_test_participant("raw-bytes");
  ASSERT_TRUE(raw_participant);
  auto raw_writer =
      dds::Writer<RawFeatureFrameType>::create(*raw_participant, "curbside/features", "curbside_features_test_writer");
  ASSERT_TRUE(raw_writer.ok()) << raw_writer.status().to_string();
  ASSERT_TRUE(h.wait_for_status([](const msg::ServiceStatus& s) { return s.features_publishers() >= 2; }, 30s));
  // Discovery is asymmetric: the service's reader can count this writer before the writer has
  // matched the reader, and a sample written in between is lost (shared/dds/NOTES.md).
  ASSERT_TRUE((*raw_writer)->wait_for_matched(1, 30s));
  const long rss_start = h.service_rss_kib();

  RawBytes raw;
  raw.vehicle_id = 5;
  uint64_t good_seq = 0;
  auto send_good = [&] { ASSERT_TRUE(h.write(h.frame(1, good_seq++, 0, 2))); };
  // XCDR2 (0x0007), as Cyclone DDS may send it: it aborted the service before (finding 1).
  raw.bytes = cdr_of(h.frame(5, 0, 0, 2));
  raw.bytes[0] = 0x00;
  raw.bytes[1] = 0x07;
  ASSERT_TRUE((*raw_writer)->write(raw).ok());
  send_good();
  // Plain garbage: too short for a header.
  raw.bytes = {0x00, 0x01, 0x00, 0x00, 0xde, 0xad};
  ASSERT_TRUE((*raw_writer)->write(raw).ok());
  send_good();
  // A pedestrian count of 2^31 - 1 in a 1 MiB sample (finding 3: Fast CDR would size vectors
  // from it). Larger than the largest valid frame, so it never reaches a decoder.
  raw.bytes = cdr_of(h.frame(5, 1, 0, 2));
  put_u32_le(raw.bytes, kPedestrianCount, 0x7fffffff);
  raw.bytes.resize(1u << 20, 0);
  for (int i = 0; i < 8; ++i) ASSERT_TRUE((*raw_writer)->write(raw).ok());
  send_good();
  // The same lie in a small sample: the header is intact, so it is answered, naming the field.
  raw.bytes = cdr_of(h.frame(5, 2, 0, 2));
  put_u32_le(raw.bytes, kPedestrianCount, 0x7fffffff);
  ASSERT_TRUE((*raw_writer)->write(raw).ok());
  send_good();

  ASSERT_TRUE(h.wait_for_status([](const msg::ServiceStatus& s) { return s.undecodable() >= 2; }, 30s))
      << h.service().output();
  ASSERT_TRUE(dds::poll_until([&] { return answers_of(h, 5).size() >= 1 && answers_of(h, 1).size() >= 4; }, 20s))
      << h.service().output();
  const auto refused = answers_of(h, 5);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0].status(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(refused[0].status_message().to_string(), "pedestrians: 2147483647 entries, more than MAX_PEDESTRIANS = 64");
  EXPECT_EQ(refused[0].frame_seq(), 2u);
  for (const auto& a : answers_of(h, 1)) EXPECT_EQ(a.status(), msg::STATUS_OK) << a.status_message().to_string();
  EXPECT_FALSE(h.service().exited()) << h.service().output();
  if (!kSanitized) {
    EXPECT_LT(h.service_rss_kib() - rss_start, 64 * 1024) << "resident set grew by more than 64 MiB";
  }
  EXPECT_TRUE(dds::poll_until(
      [&] { return h.service().output().find("undecodable features samples") != std::string::npos; }, 5s))
      << h.service().output();
  ASSERT_TRUE(h.service().send_signal(SIGTERM));
  EXPECT_EQ(h.service().wait_for_exit(30s), 0) << h.service().output();
}

// Finding 2: finite but huge inputs are refused naming the feature; no answer is ever OK with a
// non-finite number in it.
TEST(ServiceIntake, FiniteButHugeValuesAreRefusedNamingTheFeature) {
  ServiceHarness h;
  ASSERT_TRUE(h.start({"--workers", "1", "--deadline-ms", "0"}));  // no EXPIRED under a sanitizer
  auto f = h.frame(3, 0, 0, 2);
  f.pedestrians()[1].positional()[0] = 1e25f;
  ASSERT_TRUE(h.write(f));
  ASSERT_TRUE(h.write(h.frame(3, 1, 0, 2)));
  ASSERT_TRUE(h.wait_for_answers(2, 20s)) << h.service().output();
  const auto got = answers_of(h, 3);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].status(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(got[0].status_message().to_string().rfind("pedestrians[1].positional[0]: 1e+25 is out of range", 0), 0u)
      << got[0].status_message().to_string();
  EXPECT_EQ(got[1].status(), msg::STATUS_OK);
  for (const auto& a : h.answers()) EXPECT_TRUE(all_finite(a));
  ASSERT_TRUE(h.service().send_signal(SIGTERM));
  EXPECT_EQ(h.service().wait_for_exit(30s), 0);
}

// Finding 6: a frame claiming frame_seq 2^62 is refused, counts nothing as skipped and does not
// stop the vehicle's next frames from being served.
TEST(ServiceIntake, ALyingFrameSeqIsRefusedAndPoisonsNothing) {
  ServiceHarness h;
  ASSERT_TRUE(h.start({"--workers", "1", "--deadline-ms", "0"}));  // no EXPIRED under a sanitizer
  // One frame at a time: the reader keeps 4 frames per key bucket, and a burst could be thinned.
  size_t n = 0;
  auto send = [&](uint64_t seq) {
    ASSERT_TRUE(h.write(h.frame(4, seq, 0, 1)));
    ASSERT_TRUE(h.wait_for_answers(++n, 20s)) << describe(h.answers()) << h.service().output();
  };
  for (uint64_t s = 0; s < 3; ++s) send(s);
  send(uint64_t{1} << 62);
  for (uint64_t s = 3; s < 6; ++s) send(s);
  int ok = 0;
  for (const auto& a : answers_of(h, 4)) {
    if (a.frame_seq() == uint64_t{1} << 62) {
      EXPECT_EQ(a.status(), msg::STATUS_INVALID_ARGUMENT);
      EXPECT_NE(a.status_message().to_string().find("more than max_seq_jump = 1000"), std::string::npos)
          << a.status_message().to_string();
    } else {
      ok += a.status() == msg::STATUS_OK;
    }
  }
  EXPECT_EQ(ok, 6);
  msg::ServiceStatus st;
  ASSERT_TRUE(h.wait_for_status([](const msg::ServiceStatus& s) { return s.answered() >= 7; }, 10s, &st));
  EXPECT_EQ(st.skipped(), 0u);
  EXPECT_EQ(st.invalid(), 1u);
  ASSERT_TRUE(h.service().send_signal(SIGTERM));
  EXPECT_EQ(h.service().wait_for_exit(30s), 0);
}

// Finding 7: stamps of 0 and an hour ahead are refused (they bypassed the deadline), and the
// latency quantiles describe OK answers only.
TEST(ServiceIntake, ImpossibleStampsAreRefusedAndStayOutOfTheLatencyQuantiles) {
  ServiceHarness h;
  ASSERT_TRUE(h.start({"--workers", "1", "--deadline-ms", "0"}));  // no EXPIRED under a sanitizer
  auto zero = h.frame(6, 0, 0, 1);
  zero.source_stamp_ns(0);
  auto ahead = h.frame(6, 1, 0, 1);
  ahead.source_stamp_ns(now_ns() + 3600ull * 1000000000ull);
  auto stale = h.frame(6, 2, 0, 1);
  stale.source_stamp_ns(now_ns() - 86400ull * 1000000000ull);
  ASSERT_TRUE(h.write(zero));
  ASSERT_TRUE(h.write(ahead));
  ASSERT_TRUE(h.write(stale));
  ASSERT_TRUE(h.write(h.frame(6, 3, 0, 1)));
  ASSERT_TRUE(h.wait_for_answers(4, 20s)) << h.service().output();
  const auto got = answers_of(h, 6);
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[0].status_message().to_string().rfind("source_stamp_ns: 0 is ", 0), 0u)
      << got[0].status_message().to_string();
  EXPECT_NE(
      got[1].status_message().to_string().find("ms ahead of the service's clock, more than max_stamp_skew_ms = 1000"),
      std::string::npos)
      << got[1].status_message().to_string();
  EXPECT_NE(got[2].status_message().to_string().find("ms old, more than max_stamp_age_ms = 10000"), std::string::npos)
      << got[2].status_message().to_string();
  for (int i = 0; i < 3; ++i) EXPECT_EQ(got[static_cast<size_t>(i)].status(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(got[3].status(), msg::STATUS_OK);
  msg::ServiceStatus st;
  ASSERT_TRUE(h.wait_for_status([](const msg::ServiceStatus& s) { return s.answered() >= 4; }, 10s, &st));
  // One OK answer, made within this test: a garbage stamp would put the maximum at hours or days.
  EXPECT_LT(st.end_to_end_latency().max_us(), 60e6f);
  EXPECT_GT(st.end_to_end_latency().max_us(), 0.0f);
  ASSERT_TRUE(h.service().send_signal(SIGTERM));
  EXPECT_EQ(h.service().wait_for_exit(30s), 0);
}

// Finding 4: vehicles come and go, more over time than the intent writer has instances and far
// more than the table holds; every vehicle within the rules is answered and the departures are
// counted.
TEST(ServiceIntake, VehiclesComeAndGoBeyondTheTableAndTheIntentWritersInstances) {
  ServiceHarness h;
  // The production profiles and table size (2,048 vehicles, half of them per writer, an intent
  // writer of 8,192 instances); vehicles go quiet after 300 ms.
  ASSERT_TRUE(h.start({"--workers", "2", "--deadline-ms", "0", "--vehicle-idle-ms", "300"}));
  // 10,000 distinct vehicles, one frame each, at most about 750 at a time in the table; more
  // than the intent writer's 8,192 instances, so without eviction and writer replacement the
  // last ones would go unanswered.
  // Half of them from a second writer: a Fast DDS 2.9 writer cannot free its own instances
  // either (an unregister would wedge the service's reader), so one writer holds at most its
  // max_instances vehicle ids over its life (docs/idl.md, "Instance lifecycle").
  constexpr uint32_t kVisitors = 10000;
  auto second = dds::Writer<msg::FeatureFramePubSubType>::create(h.participant(), "curbside/features",
                                                                 "curbside_features_test_writer");
  ASSERT_TRUE(second.ok());
  ASSERT_TRUE(h.wait_for_status([](const msg::ServiceStatus& s) { return s.features_publishers() >= 2; }, 30s));
  ASSERT_TRUE((*second)->wait_for_matched(1, 30s));  // both directions, as above
  for (uint32_t v = 0; v < kVisitors; ++v) {
    const auto f = h.frame(100000 + v, 0, static_cast<int>(v), 1);
    if (v < kVisitors / 2) {
      ASSERT_TRUE(h.write(f));
    } else {
      ASSERT_TRUE((*second)->write(f).ok());
    }
    if (v % 250 == 249) std::this_thread::sleep_for(400ms);
  }
  EXPECT_TRUE(h.wait_for_answers(kVisitors, 60s))
      << h.answer_count() << " of " << kVisitors << "; " << last_status(h) << "\n"
      << h.service().output();
  std::set<uint32_t> answered;
  for (const auto& a : h.answers()) answered.insert(a.vehicle_id());
  EXPECT_EQ(answered.size(), kVisitors);
  std::string missing;
  for (uint32_t v = 0; v < kVisitors && missing.size() < 200; ++v) {
    if (!answered.count(100000 + v)) missing += " " + std::to_string(v);
  }
  EXPECT_TRUE(missing.empty()) << "unanswered:" << missing;
  msg::ServiceStatus st;
  ASSERT_TRUE(h.wait_for_status([](const msg::ServiceStatus& s) { return s.evicted_vehicles() >= 9000; }, 20s, &st))
      << h.service().output();
  EXPECT_LE(st.active_vehicles(), 1000u);
  EXPECT_EQ(st.refused_vehicles(), 0u);
  EXPECT_EQ(st.publish_failures(), 0u);
  EXPECT_GE(st.intent_writer_rotations(), 1u);  // 10,000 > 8,192 - 2,048
  ASSERT_TRUE(h.service().send_signal(SIGTERM));
  EXPECT_EQ(h.service().wait_for_exit(30s), 0) << h.service().output();
}

// Finding 5: one writer invents thousands of ids while alive. It gets its quota of 1,024, no
// more, and a new vehicle of another writer is served while the flood lasts. A service of its
// own, with a 2 s idle time: on finding 4's service (300 ms), a CI run's flood came round slower
// than that, its ids went quiet between rounds and left the table, and every invented id was
// admitted in turn (2026-12-22).
TEST(ServiceIntake, AFloodingWriterGetsItsQuotaAndCannotLockOthersOut) {
  ServiceHarness h;
  // Vehicles go quiet after 2 s: every flooded id comes round again well within that, even if
  // the flood runs at a quarter of its pace (a quiet id leaves the table, and a flood whose ids
  // come and go may hold every one of them over time within its quota).
  constexpr auto kIdle = 2000ms;
  ASSERT_TRUE(h.start({"--workers", "2", "--deadline-ms", "0", "--vehicle-idle-ms", std::to_string(kIdle.count())}));
  // The flooder is a participant of its own, as an unvetted peer is: a writer of the harness's
  // participant would share its shared-memory segment with vehicle 7's writer and starve that
  // writer's sends.
  auto flood_participant = curbside::testing::make_test_participant("curbside-intake-flooder");
  ASSERT_TRUE(flood_participant);
  auto flooder = dds::Writer<msg::FeatureFramePubSubType>::create(*flood_participant, "curbside/features",
                                                                  "curbside_features_test_writer");
  ASSERT_TRUE(flooder.ok());
  ASSERT_TRUE(h.wait_for_status([](const msg::ServiceStatus& s) { return s.features_publishers() >= 2; }, 30s));
  ASSERT_TRUE((*flooder)->wait_for_matched(1, 30s));
  // The flood runs on its own thread for 3 s: 2,500 ids, more than the reader's 2,048 instance
  // slots, round and round, so every one stays live. Meanwhile a new vehicle of the harness's
  // writer sends a frame every 50 ms: it must keep being answered, and some answers OK while
  // the flood lasts. The flood is paced at kFloodPerMs frames a millisecond, never catching up
  // after a delay, well below what the service's DDS receive path drains (at 40 a millisecond,
  // beside a build, vehicle 7 lost most of its frames): past that, the service's shared-memory
  // port is full whenever the other writer tries, and no intake can answer frames that never
  // reach it (docs/idl.md, "Limits"). Under ThreadSanitizer this flood still loses a sample now
  // and then; vehicle 7's later frames then wait for the repair, which the test writer's 100 ms
  // heartbeat brings in time (with Fast DDS's default 3 s, only its first 3 and last 4 frames
  // were answered). "While the flood lasts" is the service's publish stamp, not when the answer
  // reaches this process: on a loaded machine the flood's answers can hold vehicle 7's up in
  // this reader.
  constexpr uint32_t kFloodIds = 2500;
  constexpr uint32_t kFloodPerMs = 5;
  std::atomic<bool> flooding{true};
  std::atomic<uint32_t> flood_written{0};
  std::thread flood([&] {
    auto tick = std::chrono::steady_clock::now();
    for (uint32_t i = 0; flooding; ++i) {
      (void)(*flooder)->write(h.frame(200000 + i % kFloodIds, i / kFloodIds, 0, 1));
      flood_written.store(i + 1, std::memory_order_relaxed);
      if (i % kFloodPerMs == kFloodPerMs - 1) {
        tick = std::max(tick + 1ms, std::chrono::steady_clock::now());
        std::this_thread::sleep_until(tick);
      }
    }
  });
  const auto t0 = std::chrono::steady_clock::now();
  size_t sent_during_flood = 0;
  for (uint64_t seq = 0; std::chrono::steady_clock::now() - t0 < 3s; ++seq) {
    ASSERT_TRUE(h.write(h.frame(7, seq, 0, 1)));
    ++sent_during_flood;
    std::this_thread::sleep_for(50ms);
  }
  const uint64_t flood_end_ns = now_ns();
  const auto flood_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  flooding = false;
  flood.join();
  const std::string flood_rate =
      "the flood wrote " + std::to_string(flood_written.load()) + " frames in " + std::to_string(flood_seconds) + " s";
  // The premise of the quota check: each id came round again within the idle time.
  ASSERT_GE(flood_written.load() / flood_seconds, kFloodIds / std::chrono::duration<double>(kIdle).count())
      << flood_rate << ": its ids went quiet between rounds";
  // Vehicle 7 keeps being answered. A frame lost in transport holds its writer's later frames
  // back until the repair, which the 100 ms heartbeat brings; the service's KEEP_LAST 4 reader
  // then keeps the newest four of what arrived at once. So a few frames in a row may go
  // unanswered now and then under ThreadSanitizer; with the 3 s default, 53 in a row were.
  const uint64_t last_seq = sent_during_flood - 1;
  const auto answered_seqs = [&] {
    std::set<uint64_t> seqs;
    for (const auto& a : answers_of(h, 7)) seqs.insert(a.frame_seq());
    return seqs;
  };
  // Answers come in order, so once the last is in, the rest are too.
  EXPECT_TRUE(dds::poll_until([&] { return answered_seqs().count(last_seq) > 0; }, 20s))
      << "vehicle 7's last frame (" << last_seq << ") was never answered";
  const std::set<uint64_t> seqs = answered_seqs();
  uint64_t longest_gap = 0;
  for (uint64_t q = 0, gap = 0; q <= last_seq; ++q) {
    gap = seqs.count(q) ? 0 : gap + 1;
    longest_gap = std::max(longest_gap, gap);
  }
  const std::string vehicle_7 = std::to_string(seqs.size()) + " of " + std::to_string(sent_during_flood) +
                                " answered; " + flood_rate + "; " + last_status(h) + "\n" + describe(answers_of(h, 7));
  EXPECT_LE(longest_gap, 6u) << "frames unanswered in a row (300 ms); " << vehicle_7;
  EXPECT_GE(seqs.size() * 10, sent_during_flood * 9) << vehicle_7;
  size_t ok_during_flood = 0;
  for (const auto& a : answers_of(h, 7)) {
    ok_during_flood += a.status() == msg::STATUS_OK && a.publish_stamp_ns() <= flood_end_ns;
  }
  EXPECT_GT(ok_during_flood, 0u) << describe(answers_of(h, 7)) << last_status(h);
  msg::ServiceStatus st;
  ASSERT_TRUE(h.wait_for_status([](const msg::ServiceStatus& s) { return s.refused_vehicles() > 0; }, 20s, &st));
  size_t flood_answers = 0;
  std::set<uint32_t> flood_ids;
  for (const auto& a : h.answers()) {
    if (a.vehicle_id() >= 200000) {
      ++flood_answers;
      flood_ids.insert(a.vehicle_id());
    }
  }
  EXPECT_GT(flood_answers, 0u);
  // No flooded id goes quiet within the test, so at most the quota is ever admitted.
  EXPECT_LE(flood_ids.size(), 1024u) << "more invented ids admitted than the writer's quota; " << flood_rate << "; "
                                     << last_status(h);
  EXPECT_TRUE(dds::poll_until(
      [&] {
        return h.service().output().find("its writer holds max_vehicles_per_writer vehicles") != std::string::npos;
      },
      5s))
      << h.service().output();
  ASSERT_TRUE(h.service().send_signal(SIGTERM));
  EXPECT_EQ(h.service().wait_for_exit(30s), 0) << h.service().output();
}

}  // namespace
}  // namespace curbside
