// DDS Security end to end over loopback: curbsided runs as identity `curbsided` (its environment
// alone: CURBSIDE_DDS_SECURITY_DIR / CURBSIDE_DDS_IDENTITY) on a PKI that scripts/make-pki
// generates into the build tree. An authorised participant gets intent; a participant whose
// certificate comes from another CA, one without security, and an authenticated one without
// publish permission get nothing in and nothing out, while authorised traffic flows beside them.
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "curbside/dds/dds_environment.hpp"
#include "curbside/dds/probe_frames.hpp"
#include "curbside/dds/reader.hpp"
#include "curbside/dds/writer.hpp"
#include "curbside/idl/curbsidePubSubTypes.h"
#include "curbside/model/model.hpp"
#include "curbside/model/sample_csv.hpp"
#include "tests/support/child_process.hpp"

namespace curbside {
namespace {

using namespace std::chrono_literals;
using testing::build_binary;
using testing::ChildProcess;
using FeaturesWriter = dds::Writer<msg::FeatureFramePubSubType>;
using IntentReader = dds::Reader<msg::IntentFramePubSubType>;
using StatusReader = dds::Reader<msg::ServiceStatusPubSubType>;

// Vehicle ids no other test uses, so content checks cannot be confused by foreign traffic.
constexpr uint32_t kVehicleBase = 91000;
constexpr uint32_t kIntruderVehicle = 91666;
constexpr uint32_t kPlainVehicle = 91777;

const std::string kPki = std::string(CURBSIDE_BINARY_DIR) + "/test-tmp/security/pki";

// Runs scripts/make-pki into kPki once per test process (every suite needs it; it is idempotent
// but a run costs a few seconds on a loaded machine).
void ensure_pki() {
  static bool done = false;
  if (done) return;
  std::filesystem::create_directories(kPki);
  auto pki = ChildProcess::spawn({"/bin/bash", std::string(CURBSIDE_SOURCE_DIR) + "/scripts/make-pki", kPki});
  ASSERT_TRUE(pki.ok()) << pki.status().to_string();
  ASSERT_EQ((*pki)->wait_for_exit(60s), 0) << (*pki)->output();
  done = true;
}

// A participant on the test's domain and loopback profile; secure as `identity` unless empty.
Result<std::unique_ptr<dds::Participant>> participant(const std::string& name, const std::string& identity) {
  auto env = dds::DdsEnvironment::from_env();
  if (!env) return env.status();
  dds::ParticipantOptions o = env->participant_options(name);
  o.require_loopback = true;
  if (!identity.empty()) {
    o.security_dir = kPki;
    o.security_identity = identity;
  }
  return dds::Participant::create(o);
}

class SecureDeployment : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ASSERT_NO_FATAL_FAILURE(ensure_pki());

    auto m = Model::load(std::string(CURBSIDE_TEST_DATA_DIR) + "/model/golden/bundle");
    ASSERT_TRUE(m.ok()) << m.status().to_string();
    model_ = new std::shared_ptr<const Model>(*m);
    auto t = read_sample_csv(std::string(CURBSIDE_TEST_DATA_DIR) + "/model/golden/inputs.csv", (*model_)->schema());
    ASSERT_TRUE(t.ok()) << t.status().to_string();
    table_ = new SampleTable(std::move(*t));
    // The golden inputs also hold deliberately bad rows: use only rows the engine accepts.
    good_rows_ = new std::vector<int>();
    for (int r = 0; r < table_->rows(); ++r) {
      bool good = table_->errors[static_cast<size_t>(r)].empty();
      for (int s = 0; s < 3 && good; ++s) {
        for (int i = 0; i < table_->dims[s]; ++i) {
          const float x = table_->values[s][static_cast<size_t>(r * table_->dims[s] + i)];
          good = good && std::isfinite(x) &&
                 std::fabs(x) < 100.0f;  // the golden rows of extreme values are refused (engine input range)
        }
      }
      if (good) good_rows_->push_back(r);
    }
    ASSERT_FALSE(good_rows_->empty());

    auto svc = ChildProcess::spawn({"/usr/bin/env", "CURBSIDE_DDS_SECURITY_DIR=" + kPki,
                                    "CURBSIDE_DDS_IDENTITY=curbsided", build_binary("curbsided"), "--model",
                                    std::string(CURBSIDE_TEST_DATA_DIR) + "/model/golden/bundle", "--instance-id",
                                    "secure-svc", "--status-period-ms", "200", "--workers", "1"});
    ASSERT_TRUE(svc.ok()) << svc.status().to_string();
    service_ = svc->release();

    auto p = participant("secure-tester", "tester");
    ASSERT_TRUE(p.ok()) << p.status().to_string();
    tester_ = p->release();
    auto w = FeaturesWriter::create(*tester_, "curbside/features", "curbside_features_test_writer");
    ASSERT_TRUE(w.ok()) << w.status().to_string();
    features_ = w->release();
    auto r = IntentReader::create(*tester_, "curbside/intent", "curbside_intent_test_reader");
    ASSERT_TRUE(r.ok()) << r.status().to_string();
    intent_ = r->release();
    auto s = StatusReader::create(*tester_, "curbside/status", "curbside_status_reader");
    ASSERT_TRUE(s.ok()) << s.status().to_string();
    status_ = s->release();
    ASSERT_TRUE(features_->wait_for_matched(1, 30s) && intent_->wait_for_matched(1, 30s) &&
                status_->wait_for_matched(1, 30s))
        << "secure curbsided never matched the secure tester:\n"
        << service_->output();
    // The other half of discovery: the service's reader has matched our writer (its status says
    // so). Until then a frame is lost; the security handshake makes this window long.
    const auto until = std::chrono::steady_clock::now() + 30s;
    while (status_after(0, 1s).features_publishers() < 1) {
      ASSERT_LT(std::chrono::steady_clock::now(), until)
          << "secure curbsided's features reader never matched the tester:\n"
          << service_->output();
    }
  }

  static void TearDownTestSuite() {
    delete status_;
    delete intent_;
    delete features_;
    delete tester_;
    if (service_) {
      service_->send_signal(SIGTERM);
      EXPECT_EQ(service_->wait_for_exit(20s), 0) << service_->output();
      delete service_;
    }
    delete good_rows_;
    delete table_;
    delete model_;
  }

  void SetUp() override {
    if (!tester_ || !status_) GTEST_SKIP() << "suite set-up failed";
  }

  // A valid frame of `n` pedestrians from the golden inputs (rows the engine accepts).
  static msg::FeatureFrame frame(uint32_t vehicle, uint64_t seq, int n = 2) {
    msg::FeatureFrame f;
    f.vehicle_id(vehicle);
    f.frame_seq(seq);
    f.schema_hash((*model_)->schema().hash());
    f.source_stamp_ns(static_cast<uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count()));
    for (int k = 0; k < n; ++k) {
      const int r = (*good_rows_)[static_cast<size_t>(k) % good_rows_->size()];
      msg::PedestrianFeatures p;
      p.track_id(static_cast<uint32_t>(100 + k));
      std::vector<float>* dst[3] = {&p.attention(), &p.positional(), &p.situational()};
      for (int s = 0; s < 3; ++s) {
        const float* src = table_->values[s].data() + static_cast<size_t>(r) * static_cast<size_t>(table_->dims[s]);
        dst[s]->assign(src, src + table_->dims[s]);
      }
      f.pedestrians().push_back(p);
    }
    return f;
  }

  // Takes every intent the tester has and records it by vehicle.
  static void drain_intent() {
    std::vector<msg::IntentFrame> got;
    intent_->take(got);
    for (const auto& f : got) answered_[f.vehicle_id()].insert(f.frame_seq());
  }

  // The newest status sample of the secure service, waiting for one stamped after `after_ns`.
  static msg::ServiceStatus status_after(uint64_t after_ns, std::chrono::milliseconds timeout = 5s) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      std::vector<msg::ServiceStatus> got;
      status_->wait_for_data(50ms);
      status_->take(got);
      for (const auto& s : got) latest_status_ = s;
      if (latest_status_.stamp_ns() > after_ns) break;
    }
    return latest_status_;
  }

  static uint64_t now_ns() {
    return static_cast<uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count());
  }

  // The service's `received` counter once it has counted at least `at_least` frames (or timeout).
  static uint64_t received_when_at_least(uint64_t at_least) {
    const auto until = std::chrono::steady_clock::now() + 10s;
    msg::ServiceStatus s = status_after(now_ns());
    while (s.received() < at_least && std::chrono::steady_clock::now() < until) s = status_after(s.stamp_ns());
    // One more period: anything else that was accepted would show up now.
    return status_after(now_ns()).received();
  }

  // For `duration`, the tester sends one authorised frame of `vehicle` every 100 ms and `also`
  // runs every 50 ms (the attacker's turn). Returns how many authorised frames were sent.
  template <typename Fn>
  static int authorised_traffic_while(uint32_t vehicle, std::chrono::milliseconds duration, Fn also) {
    int sent = 0;
    const auto until = std::chrono::steady_clock::now() + duration;
    for (int tick = 0; std::chrono::steady_clock::now() < until; ++tick) {
      if (tick % 2 == 0) {
        EXPECT_TRUE(features_->write(frame(vehicle, static_cast<uint64_t>(sent))).ok());
        ++sent;
      }
      also(tick);
      drain_intent();
      std::this_thread::sleep_for(50ms);
    }
    return sent;
  }

  static size_t answers_for(uint32_t vehicle) {
    drain_intent();
    auto it = answered_.find(vehicle);
    return it == answered_.end() ? 0 : it->second.size();
  }
  static bool wait_for_answers(uint32_t vehicle, size_t n, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (answers_for(vehicle) < n && std::chrono::steady_clock::now() < until) intent_->wait_for_data(50ms);
    return answers_for(vehicle) >= n;
  }

  static inline std::shared_ptr<const Model>* model_ = nullptr;
  static inline SampleTable* table_ = nullptr;
  static inline std::vector<int>* good_rows_ = nullptr;
  static inline ChildProcess* service_ = nullptr;
  static inline dds::Participant* tester_ = nullptr;
  static inline FeaturesWriter* features_ = nullptr;
  static inline IntentReader* intent_ = nullptr;
  static inline StatusReader* status_ = nullptr;
  static inline std::map<uint32_t, std::set<uint64_t>> answered_;
  static inline msg::ServiceStatus latest_status_;
};

TEST_F(SecureDeployment, AnAuthorisedPublisherGetsEveryFrameAnsweredBySecureCurbsided) {
  constexpr int kFrames = 20;
  for (int seq = 0; seq < kFrames; ++seq) {
    ASSERT_TRUE(features_->write(frame(kVehicleBase + 1, static_cast<uint64_t>(seq))).ok());
    // One vehicle at 10 Hz: faster, a receive path slowed by TSan and AES-GCM falls behind and the
    // reader's KEEP_LAST 4 thins the backlog (seen: 13 of 20 at 50 Hz), a documented limit.
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_TRUE(wait_for_answers(kVehicleBase + 1, kFrames, 15s))
      << answers_for(kVehicleBase + 1) << " of " << kFrames << " answered\n"
      << service_->output();
  EXPECT_EQ(*answered_[kVehicleBase + 1].begin(), 0u);
  EXPECT_EQ(*answered_[kVehicleBase + 1].rbegin(), static_cast<uint64_t>(kFrames - 1));
  EXPECT_GE(received_when_at_least(kFrames), static_cast<uint64_t>(kFrames));
}

TEST_F(SecureDeployment, AParticipantFromAnotherCaCanNeitherInjectFeaturesNorReadIntent) {
  const uint64_t before = received_when_at_least(0);
  // The intruder is self-consistent (its documents are signed by the CA that signed its
  // certificate), so it starts; nobody in the real PKI trusts that CA.
  auto intruder = participant("intruder", "intruder");
  ASSERT_TRUE(intruder.ok()) << intruder.status().to_string();
  auto w = FeaturesWriter::create(**intruder, "curbside/features", "curbside_features_test_writer");
  ASSERT_TRUE(w.ok()) << w.status().to_string();
  auto r = IntentReader::create(**intruder, "curbside/intent", "curbside_intent_test_reader");
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  // Positive control: a second participant of the rogue PKI authenticates the first and gets its
  // frames, so the intruder's credentials work and only the trust boundary stops it.
  auto twin = participant("intruder-twin", "intruder");
  ASSERT_TRUE(twin.ok()) << twin.status().to_string();
  auto twin_reader =
      dds::Reader<msg::FeatureFramePubSubType>::create(**twin, "curbside/features", "curbside_features_reader");
  ASSERT_TRUE(twin_reader.ok()) << twin_reader.status().to_string();
  ASSERT_TRUE((*twin_reader)->wait_for_matched(1, 20s)) << "two rogue-CA participants never matched each other";

  std::vector<msg::IntentFrame> stolen;
  std::vector<msg::FeatureFrame> twin_got;
  const int sent = authorised_traffic_while(kVehicleBase + 2, 3s, [&](int tick) {
    EXPECT_TRUE((*w)->write(frame(kIntruderVehicle, static_cast<uint64_t>(tick))).ok());
    (*r)->take(stolen);
    (*twin_reader)->take(twin_got);
  });
  ASSERT_TRUE(wait_for_answers(kVehicleBase + 2, static_cast<size_t>(sent), 10s))
      << "authorised traffic beside the intruder stalled";
  (*r)->take(stolen);

  EXPECT_EQ((*w)->matched(), 1) << "the intruder's features writer matched a reader other than its twin's";
  EXPECT_FALSE(twin_got.empty()) << "the rogue twin received none of the intruder's frames";
  for (const auto& f : twin_got)
    EXPECT_EQ(f.vehicle_id(), kIntruderVehicle) << "the rogue twin read an authorised frame";
  EXPECT_EQ((*r)->matched(), 0) << "the intruder's intent reader matched a writer";
  EXPECT_TRUE(stolen.empty()) << "the intruder read " << stolen.size() << " intent samples";
  EXPECT_EQ(answers_for(kIntruderVehicle), 0u) << "the service answered the intruder's frames";
  EXPECT_EQ(received_when_at_least(before + static_cast<uint64_t>(sent)), before + static_cast<uint64_t>(sent))
      << "the service accepted frames that the tester did not send";
}

TEST_F(SecureDeployment, AParticipantWithoutSecurityGetsNothingEitherWay) {
  const uint64_t before = received_when_at_least(0);
  auto plain = participant("plain", "");
  ASSERT_TRUE(plain.ok()) << plain.status().to_string();
  auto w = FeaturesWriter::create(**plain, "curbside/features", "curbside_features_test_writer");
  ASSERT_TRUE(w.ok()) << w.status().to_string();
  auto r = IntentReader::create(**plain, "curbside/intent", "curbside_intent_test_reader");
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  auto s = StatusReader::create(**plain, "curbside/status", "curbside_status_reader");
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  // Positive control: another unsecured participant discovers this one and gets its frames.
  auto twin = participant("plain-twin", "");
  ASSERT_TRUE(twin.ok()) << twin.status().to_string();
  auto twin_reader =
      dds::Reader<msg::FeatureFramePubSubType>::create(**twin, "curbside/features", "curbside_features_reader");
  ASSERT_TRUE(twin_reader.ok()) << twin_reader.status().to_string();
  ASSERT_TRUE((*twin_reader)->wait_for_matched(1, 20s)) << "two unsecured participants never matched each other";

  std::vector<msg::IntentFrame> stolen;
  std::vector<msg::ServiceStatus> stolen_status;
  std::vector<msg::FeatureFrame> twin_got;
  const int sent = authorised_traffic_while(kVehicleBase + 3, 3s, [&](int tick) {
    EXPECT_TRUE((*w)->write(frame(kPlainVehicle, static_cast<uint64_t>(tick))).ok());
    (*r)->take(stolen);
    (*s)->take(stolen_status);
    (*twin_reader)->take(twin_got);
  });
  ASSERT_TRUE(wait_for_answers(kVehicleBase + 3, static_cast<size_t>(sent), 10s))
      << "authorised traffic beside the plain participant stalled: " << answers_for(kVehicleBase + 3) << " of " << sent
      << " answered\n"
      << service_->output();

  // Matched counts are not asserted here: unsecured participants of other build trees' tests on
  // this host may share the domain id. What they publish cannot carry our vehicle ids or the
  // secure service's instance id, so the content checks below are exact.
  size_t ours_at_twin = 0, authorised_at_twin = 0, intent_ours = 0, status_ours = 0;
  for (const auto& f : twin_got) {
    ours_at_twin += f.vehicle_id() == kPlainVehicle ? 1 : 0;
    authorised_at_twin += (f.vehicle_id() > kVehicleBase && f.vehicle_id() < kVehicleBase + 10) ? 1 : 0;
  }
  for (const auto& f : stolen) intent_ours += f.vehicle_id() >= kVehicleBase ? 1 : 0;
  for (const auto& st : stolen_status) status_ours += std::string(st.instance_id()) == "secure-svc" ? 1 : 0;
  EXPECT_GT(ours_at_twin, 0u) << "the unsecured twin received none of the unsecured frames";
  EXPECT_EQ(authorised_at_twin, 0u) << "an unsecured reader read the authorised participant's frames";
  EXPECT_EQ(intent_ours, 0u) << "an unsecured participant read intent of this test's vehicles";
  EXPECT_EQ(status_ours, 0u) << "an unsecured participant read the secure service's status";
  EXPECT_EQ(answers_for(kPlainVehicle), 0u);
  EXPECT_EQ(received_when_at_least(before + static_cast<uint64_t>(sent)), before + static_cast<uint64_t>(sent));
}

TEST_F(SecureDeployment, AnAuthenticatedPlannerMayReadIntentButIsRefusedAFeaturesWriter) {
  const uint64_t before = received_when_at_least(0);
  auto planner = participant("planner", "planner");
  ASSERT_TRUE(planner.ok()) << planner.status().to_string();
  // Its own permissions (signed by the permissions CA) do not grant publish on curbside/features
  // or curbside/control: access control refuses the writers.
  auto w = FeaturesWriter::create(**planner, "curbside/features", "curbside_features_test_writer");
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(w.status().message().find("curbside/features"), std::string::npos) << w.status().message();
  auto c = dds::Writer<msg::ControlRequestPubSubType>::create(**planner, "curbside/control", "curbside_control_writer");
  EXPECT_FALSE(c.ok());
  // Positive control: the same participant is authenticated and may subscribe to intent.
  auto r = IntentReader::create(**planner, "curbside/intent", "curbside_intent_test_reader");
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  ASSERT_TRUE((*r)->wait_for_matched(1, 20s)) << "the planner never matched the secure service";

  std::vector<msg::IntentFrame> read;
  const int sent = authorised_traffic_while(kVehicleBase + 4, 2s, [&](int) { (*r)->take(read); });
  ASSERT_TRUE(wait_for_answers(kVehicleBase + 4, static_cast<size_t>(sent), 10s));
  const auto until = std::chrono::steady_clock::now() + 5s;
  auto count_ours = [&] {
    size_t n = 0;
    for (const auto& f : read) n += f.vehicle_id() == kVehicleBase + 4 ? 1 : 0;
    return n;
  };
  while (count_ours() < static_cast<size_t>(sent) && std::chrono::steady_clock::now() < until) {
    (*r)->wait_for_data(50ms);
    (*r)->take(read);
  }
  EXPECT_EQ(count_ours(), static_cast<size_t>(sent)) << "the authorised planner missed intent";
  EXPECT_EQ(received_when_at_least(before + static_cast<uint64_t>(sent)), before + static_cast<uint64_t>(sent));
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// exit code of `openssl ARGS...`, with its output in *out
int openssl(const std::vector<std::string>& args, std::string* out = nullptr) {
  std::vector<std::string> argv = {"/usr/bin/openssl"};
  argv.insert(argv.end(), args.begin(), args.end());
  auto c = ChildProcess::spawn(argv);
  if (!c.ok()) return -2;
  const int rc = (*c)->wait_for_exit(30s);
  if (out) *out = (*c)->output();
  return rc;
}

// The PKI itself: trust chains as intended, signatures valid, a second run changes nothing.
TEST(MakePki, IdentitiesChainToTheirCaDocumentsVerifyAndASecondRunChangesNothing) {
  namespace fs = std::filesystem;
  const fs::path dir = std::string(CURBSIDE_BINARY_DIR) + "/test-tmp/security/pki-fresh";
  fs::remove_all(dir);
  const std::vector<std::string> make = {"/bin/bash", std::string(CURBSIDE_SOURCE_DIR) + "/scripts/make-pki",
                                         dir.string()};
  auto first = ChildProcess::spawn(make);
  ASSERT_TRUE(first.ok());
  ASSERT_EQ((*first)->wait_for_exit(60s), 0) << (*first)->output();
  std::map<std::string, std::string> before;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) before[e.path().string()] = slurp(e.path());
  }
  EXPECT_EQ(before.size(), 73u)
      << "3 CAs x 2 files + governance x 2 + 8 identities x 8 files + the intruder's governance.xml";

  const std::string ca = (dir / "ca").string();
  const std::string ids = (dir / "identities").string();
  std::string out;
  EXPECT_EQ(openssl({"verify", "-CAfile", ca + "/identity_ca.pem", ids + "/planner/cert.pem"}, &out), 0) << out;
  EXPECT_NE(openssl({"verify", "-CAfile", ca + "/identity_ca.pem", ids + "/intruder/cert.pem"}, &out), 0)
      << "the intruder's certificate verifies against the real identity CA: " << out;
  EXPECT_EQ(openssl({"x509", "-noout", "-text", "-in", ids + "/curbsided/cert.pem"}, &out), 0);
  EXPECT_NE(out.find("prime256v1"), std::string::npos) << "identity key is not ECDSA P-256:\n" << out;
  for (const std::string& doc :
       std::vector<std::string>{dir.string() + "/governance.p7s", ids + "/replay/permissions.p7s"}) {
    EXPECT_EQ(
        openssl({"smime", "-verify", "-in", doc, "-CAfile", ca + "/permissions_ca.pem", "-out", "/dev/null"}, &out), 0)
        << doc << ": " << out;
  }
  EXPECT_NE(openssl({"smime", "-verify", "-in", ids + "/intruder/permissions.p7s", "-CAfile",
                     ca + "/permissions_ca.pem", "-out", "/dev/null"},
                    &out),
            0)
      << "the intruder's permissions verify against the real permissions CA";
  const std::string planner = slurp(ids + "/planner/permissions.xml");
  EXPECT_NE(planner.find("<subject_name>CN=planner,O=Curbside Test</subject_name>"), std::string::npos);
  EXPECT_EQ(planner.find("<publish>"), std::string::npos) << "the planner may publish something";

  auto second = ChildProcess::spawn(make);
  ASSERT_TRUE(second.ok());
  ASSERT_EQ((*second)->wait_for_exit(60s), 0) << (*second)->output();
  size_t after = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    ++after;
    auto it = before.find(e.path().string());
    ASSERT_NE(it, before.end()) << "second run created " << e.path();
    EXPECT_EQ(it->second, slurp(e.path())) << "second run changed " << e.path();
  }
  EXPECT_EQ(after, before.size());
}

// Two secure probe processes (identity `probe`) complete a paced round trip with nothing lost.
TEST(SecureProbe, PingAndEchoProcessesRoundTripUnderSecurity) {
  ASSERT_NO_FATAL_FAILURE(ensure_pki());
  const std::vector<std::string> env = {"/usr/bin/env", "CURBSIDE_DDS_SECURITY_DIR=" + kPki,
                                        "CURBSIDE_DDS_IDENTITY=probe"};
  auto with_env = [&](std::vector<std::string> args) {
    std::vector<std::string> argv = env;
    argv.push_back(build_binary("curbside-dds-probe"));
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  };
  auto echo = ChildProcess::spawn(with_env({"echo", "--count", "120", "--duration-s", "60"}));
  ASSERT_TRUE(echo.ok());
  auto ping = ChildProcess::spawn(with_env({"ping", "--vehicles", "2", "--rate-hz", "60", "--duration-s", "1"}));
  ASSERT_TRUE(ping.ok());
  EXPECT_EQ((*ping)->wait_for_exit(60s), 0) << (*ping)->output();
  EXPECT_EQ((*echo)->wait_for_exit(30s), 0) << (*echo)->output();
  EXPECT_NE((*ping)->output().find("received=120"), std::string::npos) << (*ping)->output();
}

}  // namespace
}  // namespace curbside
