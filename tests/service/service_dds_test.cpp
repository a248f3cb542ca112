// curbsided as a separate process over real DDS (loopback profile): answers equal what the
// offline CLI curbside-infer computes for the same rows, per-vehicle order with 2 workers and 50 vehicles, nothing lost
// under sustainable load, every kind of malformed frame answered correctly among valid ones, the ROS 2 mirror.
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/service/service_harness.hpp"

namespace curbside {
namespace {

using namespace std::chrono_literals;
using testing::ServiceHarness;

// One output row of curbside-infer (tools/infer_main.cpp; columns named in its header).
struct InferRow {
  std::string status;
  double p_raw = 0, p_cal = 0, confidence = 0, kl_score = 0, d2 = 0, d2_cc = 0;
  double kl_percentile = 0, d2_percentile = 0, d2_cc_percentile = 0;
  bool crossing = false, abstain = false;
  std::string reason;             // none, out_of_distribution, ambiguous
  std::vector<double> attention;  // A_att_att .. A_int_int, row-major
};

// Runs the offline CLI on the harness's input CSV and model; returns its rows by row number.
std::map<int, InferRow> run_curbside_infer(const ServiceHarness& h) {
  const std::string out = ::testing::TempDir() + "service_dds_infer.csv";
  auto child = testing::ChildProcess::spawn({testing::build_binary("curbside-infer"), "--model", h.model_dir(),
                                             "--input", testing::fixture("model/golden/inputs.csv"), "--output", out});
  if (!child.ok() || (*child)->wait_for_exit(60s) != 0) {
    ADD_FAILURE() << "curbside-infer failed: " << (child.ok() ? (*child)->output() : child.status().to_string());
    return {};
  }
  std::ifstream in(out);
  std::string line;
  std::getline(in, line);
  std::map<std::string, size_t> col;
  {
    std::stringstream header(line);
    std::string name;
    for (size_t i = 0; std::getline(header, name, ','); ++i) col[name] = i;
  }
  std::map<int, InferRow> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) f.push_back(cell);
    f.resize(col.size());
    auto num = [&](const char* name) { return f[col.at(name)].empty() ? 0.0 : std::stod(f[col.at(name)]); };
    InferRow r;
    r.status = f[col.at("status")];
    if (r.status == "ok") {
      r.p_raw = num("p_raw");
      r.p_cal = num("p_cal");
      r.confidence = num("confidence");
      r.kl_score = num("kl_score");
      r.d2 = num("d2");
      r.d2_cc = num("d2_cc");
      r.crossing = f[col.at("crossing")] == "1";
      r.abstain = f[col.at("abstain")] == "1";
      r.kl_percentile = num("kl_percentile");
      r.d2_percentile = num("d2_percentile");
      r.d2_cc_percentile = num("d2_cc_percentile");
      r.reason = f[col.at("reason")];
      const char* streams[] = {"att", "pos", "sit", "int"};
      for (const char* t : streams) {
        for (const char* u : streams) r.attention.push_back(num((std::string("A_") + t + "_" + u).c_str()));
      }
    }
    rows[std::stoi(f[col.at("row")])] = r;
  }
  return rows;
}

TEST(ServiceDds, AnswersOverDdsEqualOfflineInferenceOnTheSameRows) {
  ServiceHarness h;
  // The ROS 2 mirror is opt-in: this test checks it, so it asks for it.
  ASSERT_TRUE(h.start({"--workers", "2", "--deadline-ms", "0", "--ros2-mirror"}));
  // 12 frames from 6 vehicles with 1..12 pedestrians, cycling through the golden input rows.
  struct Sent {
    uint32_t vehicle;
    uint64_t seq;
    int first;
    int n;
  };
  std::vector<Sent> sent;
  for (int i = 0; i < 12; ++i)
    sent.push_back({static_cast<uint32_t>(i % 6), static_cast<uint64_t>(i / 6), i * 3, i + 1});
  for (const auto& s : sent) ASSERT_TRUE(h.write(h.frame(s.vehicle, s.seq, s.first, s.n)));
  ASSERT_TRUE(h.wait_for_answers(sent.size(), 30s)) << h.service().output();

  // Offline reference: the curbside-infer binary on the same bundle and the same CSV rows.
  const auto reference = run_curbside_infer(h);
  ASSERT_FALSE(reference.empty());
  std::map<std::pair<uint32_t, uint64_t>, msg::IntentFrame> by_key;
  for (const auto& a : h.answers()) by_key[{a.vehicle_id(), a.frame_seq()}] = a;
  ASSERT_EQ(by_key.size(), sent.size());
  std::map<int, int> reasons;  // DecisionReason -> pedestrians seen on the wire
  for (const auto& s : sent) {
    const auto& a = by_key[{s.vehicle, s.seq}];
    ASSERT_EQ(a.status(), msg::STATUS_OK) << a.status_message().to_string();
    ASSERT_EQ(a.pedestrians().size(), static_cast<size_t>(s.n));
    for (int k = 0; k < s.n; ++k) {
      const auto& d = a.pedestrians()[static_cast<size_t>(k)];
      const auto it = reference.find(h.row(s.first + k) + 1);  // curbside-infer numbers rows from 1
      ASSERT_NE(it, reference.end()) << "row " << h.row(s.first + k);
      const InferRow& r = it->second;
      ASSERT_EQ(r.status, "ok");
      EXPECT_EQ(d.track_id(), static_cast<uint32_t>(1000 + k));
      EXPECT_NEAR(d.p_raw(), r.p_raw, 1e-6);
      EXPECT_NEAR(d.p_cal(), r.p_cal, 1e-6);
      EXPECT_NEAR(d.confidence(), r.confidence, 1e-6);
      EXPECT_NEAR(d.kl_score(), r.kl_score, 1e-6);
      EXPECT_NEAR(d.d2(), r.d2, 1e-6 * std::max(1.0, std::fabs(r.d2)));
      EXPECT_NEAR(d.d2_class(), r.d2_cc, 1e-6 * std::max(1.0, std::fabs(r.d2_cc)));
      EXPECT_EQ(d.decision(),
                r.abstain ? msg::DECISION_ABSTAIN : (r.crossing ? msg::DECISION_CROSS : msg::DECISION_NO_CROSS));
      EXPECT_NEAR(d.kl_percentile(), r.kl_percentile, 1e-6);
      EXPECT_NEAR(d.d2_percentile(), r.d2_percentile, 1e-6);
      EXPECT_NEAR(d.d2_class_percentile(), r.d2_cc_percentile, 1e-6);
      const msg::DecisionReason want = r.reason == "ambiguous"             ? msg::REASON_AMBIGUOUS
                                       : r.reason == "out_of_distribution" ? msg::REASON_OUT_OF_DISTRIBUTION
                                                                           : msg::REASON_CONFIDENT;
      EXPECT_EQ(d.reason(), want) << "row " << h.row(s.first + k) << " reason " << r.reason;
      ++reasons[static_cast<int>(d.reason())];
      for (int c = 0; c < 16; ++c)
        EXPECT_NEAR(d.attention()[static_cast<size_t>(c)], r.attention[static_cast<size_t>(c)], 1e-6);
    }
    EXPECT_GE(a.receive_stamp_ns(), a.source_stamp_ns());
    EXPECT_GE(a.infer_stamp_ns(), a.receive_stamp_ns());
    EXPECT_GE(a.publish_stamp_ns(), a.infer_stamp_ns());
    EXPECT_EQ(a.model().name().to_string(), "bundle");
  }
  // The golden bundle's thresholds put its rows on every path: each reason crossed the wire.
  EXPECT_GT(reasons[msg::REASON_CONFIDENT], 0);
  EXPECT_GT(reasons[msg::REASON_AMBIGUOUS], 0);
  EXPECT_GT(reasons[msg::REASON_OUT_OF_DISTRIBUTION], 0);
  // The unkeyed ROS 2 mirror carries the same answers.
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (h.mirror_count() < sent.size() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  const auto mirrored = h.mirror_answers();
  ASSERT_EQ(mirrored.size(), sent.size());
  for (const auto& m : mirrored) {
    const auto& a = by_key[{m.vehicle_id(), m.frame_seq()}];
    ASSERT_EQ(m.pedestrians().size(), a.pedestrians().size());
    EXPECT_EQ(m.status(), static_cast<uint8_t>(msg::STATUS_OK));
    EXPECT_EQ(m.pedestrians()[0].p_cal(), a.pedestrians()[0].p_cal());
    for (size_t k = 0; k < m.pedestrians().size(); ++k) {
      EXPECT_EQ(m.pedestrians()[k].reason(), static_cast<uint8_t>(a.pedestrians()[k].reason()));
      EXPECT_EQ(m.pedestrians()[k].d2_class_percentile(), a.pedestrians()[k].d2_class_percentile());
      EXPECT_EQ(m.pedestrians()[k].kl_percentile(), a.pedestrians()[k].kl_percentile());
    }
  }
  ASSERT_TRUE(h.service().send_signal(SIGTERM));
  EXPECT_EQ(h.service().wait_for_exit(30s), 0) << h.service().output();
}

TEST(ServiceDds, PerVehicleOrderHoldsWithTwoWorkersAndFiftyVehiclesAndNothingIsLost) {
  ServiceHarness h;
  ASSERT_TRUE(h.start({"--workers", "2", "--queue-capacity", "256", "--deadline-ms", "0"}));
  constexpr int kVehicles = 50, kFrames = 12;
  // Sustainable by construction at any speed (also under a sanitizer's slowdown): a round of one
  // frame per vehicle is written only when the round before the previous one is answered, so
  // at most 2 frames per vehicle are in flight (the reader keeps 4 per vehicle).
  for (int seq = 0; seq < kFrames; ++seq) {
    for (int v = 0; v < kVehicles; ++v) {
      ASSERT_TRUE(h.write(h.frame(static_cast<uint32_t>(v), static_cast<uint64_t>(seq), v + seq, 1 + (v + seq) % 5)));
    }
    if (seq >= 1) {
      ASSERT_TRUE(h.wait_for_answers(static_cast<size_t>(kVehicles * seq), 30s))
          << "round " << seq - 1 << ": got " << h.answer_count() << "\n"
          << h.service().output();
    }
  }
  if (!h.wait_for_answers(kVehicles * kFrames, 30s)) {
    // Name what is missing and what the service counted, so a failure says where frames went.
    std::set<std::pair<uint32_t, uint64_t>> got;
    for (const auto& a : h.answers()) got.insert({a.vehicle_id(), a.frame_seq()});
    std::string missing;
    for (int v = 0; v < kVehicles; ++v) {
      for (int seq = 0; seq < kFrames; ++seq) {
        if (!got.count({static_cast<uint32_t>(v), static_cast<uint64_t>(seq)})) {
          missing += " " + std::to_string(v) + "/" + std::to_string(seq);
        }
      }
    }
    msg::ServiceStatus last;
    (void)h.wait_for_status([](const msg::ServiceStatus&) { return true; }, 2s, &last);
    FAIL() << "got " << h.answer_count() << "; unanswered (vehicle/frame_seq):" << missing << "; service: received "
           << last.received() << " answered " << last.answered() << " skipped " << last.skipped() << " shed "
           << last.shed() << " publish_failures " << last.publish_failures() << " middleware_dropped "
           << last.middleware_dropped() << "\n"
           << h.service().output();
  }
  std::map<uint32_t, uint64_t> next;
  for (const auto& a : h.answers()) {
    EXPECT_EQ(a.status(), msg::STATUS_OK) << a.status_message().to_string();
    EXPECT_EQ(a.frame_seq(), next[a.vehicle_id()]) << "vehicle " << a.vehicle_id();
    next[a.vehicle_id()] = a.frame_seq() + 1;
  }
  EXPECT_EQ(next.size(), static_cast<size_t>(kVehicles));
  EXPECT_EQ(h.answer_count(), static_cast<size_t>(kVehicles * kFrames));
  // Key affinity splits the vehicles evenly: each worker serves 25 of the 50, all their frames.
  msg::ServiceStatus st;
  constexpr uint64_t kTotal = kVehicles * kFrames;
  ASSERT_TRUE(h.wait_for_status([&](const msg::ServiceStatus& s) { return s.answered() >= kTotal; }, 10s, &st));
  ASSERT_EQ(st.workers().size(), 2u);
  EXPECT_EQ(st.workers()[0].frames(), kTotal / 2);
  EXPECT_EQ(st.workers()[1].frames(), kTotal / 2);
  EXPECT_EQ(st.received(), kTotal);
  EXPECT_EQ(st.shed(), 0u);
  EXPECT_EQ(st.skipped(), 0u);
  EXPECT_EQ(st.internal(), 0u);
  // Without --ros2-mirror there is no mirror writer: 600 answers, none of them mirrored.
  EXPECT_EQ(h.mirror_count(), 0u);
  ASSERT_TRUE(h.service().send_signal(SIGTERM));
  EXPECT_EQ(h.service().wait_for_exit(30s), 0) << h.service().output();
}

TEST(ServiceDds, MalformedFramesAreEachAnsweredWithTheFieldAndOthersAreUnaffected) {
  ServiceHarness h;
  ASSERT_TRUE(h.start({"--workers", "2", "--deadline-ms", "0"}));
  struct Case {
    const char* what;
    msg::FeatureFrame frame;
    std::string expected;
  };
  std::vector<Case> cases;
  auto bad_hash = h.frame(1, 1, 0, 2);
  bad_hash.schema_hash(0xdeadbeef);
  char hash_text[64];
  std::snprintf(hash_text, sizeof(hash_text), "%llx", static_cast<unsigned long long>(h.model().schema().hash()));
  cases.push_back(
      {"schema hash", bad_hash, std::string("schema_hash: 0xdeadbeef does not match the model's 0x") + hash_text});
  cases.push_back({"empty", h.frame(1, 3, 0, 0), "pedestrians: empty (a frame needs 1..64)"});
  auto nan = h.frame(1, 5, 0, 3);
  nan.pedestrians()[2].attention()[1] = std::numeric_limits<float>::quiet_NaN();
  cases.push_back({"NaN", nan, "pedestrians[2].attention[1]: NaN"});
  auto inf = h.frame(1, 7, 0, 3);
  inf.pedestrians()[0].situational()[5] = std::numeric_limits<float>::infinity();
  cases.push_back({"Inf", inf, "pedestrians[0].situational[5]: +inf"});
  auto size = h.frame(1, 9, 0, 2);
  size.pedestrians()[1].positional().pop_back();
  cases.push_back({"stream size", size, "pedestrians[1].positional: 2 values, the model expects 3"});
  auto dup = h.frame(1, 11, 0, 4);
  dup.pedestrians()[3].track_id(1000);
  cases.push_back({"duplicate track", dup, "pedestrians[3].track_id: 1000 repeats pedestrians[0]"});
  auto big_stream = h.frame(1, 13, 0, 1);
  big_stream.pedestrians()[0].attention().resize(97, 0.5f);  // beyond MAX_STREAM_FEATURES
  cases.push_back(
      {"oversize stream", big_stream, "pedestrians[0].attention: 97 values, more than MAX_STREAM_FEATURES = 96"});
  cases.push_back({"oversize frame", h.frame(1, 15, 0, 65), "pedestrians: 65 entries, more than MAX_PEDESTRIANS = 64"});

  // Vehicle 1 alternates valid (even seq) and malformed (odd seq) frames; vehicle 2 sends valid
  // frames throughout.
  uint64_t seq2 = 0;
  for (size_t i = 0; i < cases.size(); ++i) {
    ASSERT_TRUE(h.write(h.frame(1, 2 * i, static_cast<int>(i), 2)));
    ASSERT_TRUE(h.write(cases[i].frame)) << cases[i].what;
    ASSERT_TRUE(h.write(h.frame(2, seq2++, static_cast<int>(i), 3)));
    // Sustainable at any speed: the next case goes out once this one is answered (the reader
    // keeps 4 frames per vehicle; a faster burst would be thinned, see docs/idl.md).
    ASSERT_TRUE(h.wait_for_answers(3 * (i + 1), 30s)) << "case " << cases[i].what << "\n" << h.service().output();
  }
  const size_t total = 3 * cases.size();
  const bool all = h.wait_for_answers(total, 30s);
  std::map<std::pair<uint32_t, uint64_t>, msg::IntentFrame> by_key;
  std::string got_keys;
  for (const auto& a : h.answers()) {
    by_key[{a.vehicle_id(), a.frame_seq()}] = a;
    got_keys += " " + std::to_string(a.vehicle_id()) + "/" + std::to_string(a.frame_seq());
  }
  ASSERT_TRUE(all) << "got" << got_keys << "\n" << h.service().output();
  ASSERT_EQ(by_key.size(), total);
  for (size_t i = 0; i < cases.size(); ++i) {
    const auto& good = by_key[{1u, 2 * i}];
    EXPECT_EQ(good.status(), msg::STATUS_OK) << good.status_message().to_string();
    EXPECT_EQ(good.pedestrians().size(), 2u);
    const auto& bad = by_key[{1u, cases[i].frame.frame_seq()}];
    EXPECT_EQ(bad.status(), msg::STATUS_INVALID_ARGUMENT) << cases[i].what;
    EXPECT_EQ(bad.status_message().to_string(), cases[i].expected) << cases[i].what;
    EXPECT_TRUE(bad.pedestrians().empty()) << cases[i].what;
  }
  for (uint64_t s = 0; s < seq2; ++s) {
    EXPECT_EQ((by_key[{2u, s}].status()), msg::STATUS_OK);
    EXPECT_EQ((by_key[{2u, s}].pedestrians().size()), 3u);
  }
  msg::ServiceStatus st;
  ASSERT_TRUE(h.wait_for_status([&](const msg::ServiceStatus& s) { return s.answered() >= total; }, 10s, &st));
  EXPECT_EQ(st.invalid(), cases.size());
  EXPECT_EQ(st.received(), total);
  ASSERT_TRUE(h.service().send_signal(SIGTERM));
  EXPECT_EQ(h.service().wait_for_exit(30s), 0) << h.service().output();
}

}  // namespace
}  // namespace curbside
