#include "curbside/dds/loopback_policy.hpp"

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "curbside/dds/participant.hpp"
#include "curbside/dds/profile_loader.hpp"

namespace curbside::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
const std::string kLoopback = std::string(CURBSIDE_SOURCE_DIR) + "/deploy/profiles/loopback.xml";
const std::string kLeaky = std::string(CURBSIDE_TEST_DATA_DIR) + "/dds/leaky.xml";

fdds::DomainParticipantQos loopback_qos() {
  EXPECT_TRUE(load_profiles_file(kLoopback).ok());
  fdds::DomainParticipantQos qos;
  EXPECT_EQ(fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile("curbside_loopback", qos),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  return qos;
}

TEST(LoopbackPolicy, AcceptsTheLoopbackProfile) {
  Status s = check_loopback_only(loopback_qos());
  EXPECT_TRUE(s.ok()) << s.to_string();
}

TEST(LoopbackPolicy, RejectsLibraryDefaults) {
  Status s = check_loopback_only(fdds::PARTICIPANT_QOS_DEFAULT);
  ASSERT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_NE(s.message().find("use_builtin_transports"), std::string::npos) << s.message();
}

TEST(LoopbackPolicy, RejectsANonLoopbackWhitelist) {
  auto qos = loopback_qos();
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {"127.0.0.1", "10.1.2.3"};
  qos.transport().user_transports.push_back(udp);
  Status s = check_loopback_only(qos);
  ASSERT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_NE(s.message().find("non-loopback '10.1.2.3'"), std::string::npos) << s.message();
}

TEST(LoopbackPolicy, RejectsAnEmptyWhitelist) {
  auto qos = loopback_qos();
  qos.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  Status s = check_loopback_only(qos);
  ASSERT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_NE(s.message().find("interfaceWhiteList is empty"), std::string::npos) << s.message();
}

TEST(LoopbackPolicy, RejectsMulticastDiscovery) {
  auto qos = loopback_qos();
  eprosima::fastrtps::rtps::Locator_t multicast;
  eprosima::fastrtps::rtps::IPLocator::createLocator(LOCATOR_KIND_UDPv4, "239.255.0.1", 7400, multicast);
  qos.wire_protocol().builtin.metatrafficMulticastLocatorList.push_back(multicast);
  Status s = check_loopback_only(qos);
  ASSERT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_NE(s.message().find("metatrafficMulticastLocatorList must be empty"), std::string::npos) << s.message();
}

TEST(LoopbackPolicy, RejectsARemoteInitialPeer) {
  auto qos = loopback_qos();
  eprosima::fastrtps::rtps::Locator_t peer;
  eprosima::fastrtps::rtps::IPLocator::createLocator(LOCATOR_KIND_UDPv4, "192.168.1.20", 7412, peer);
  qos.wire_protocol().builtin.initialPeersList.push_back(peer);
  Status s = check_loopback_only(qos);
  ASSERT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_NE(s.message().find("initialPeersList[1] = 192.168.1.20"), std::string::npos) << s.message();
}

// The guard that makes the policy binding: with CURBSIDE_REQUIRE_LOOPBACK=1 (set by CTest for
// every test) a participant whose profile is not loopback-only is refused before it exists.
TEST(LoopbackPolicy, TestParticipantWithoutTheProfileIsRefused) {
  ASSERT_STREQ(std::getenv("CURBSIDE_REQUIRE_LOOPBACK"), "1") << "CTest must set CURBSIDE_REQUIRE_LOOPBACK=1";
  ParticipantOptions o;
  o.domain_id = 99;
  o.profile_files = {kLeaky};
  o.participant_profile = "curbside_test_leaky";
  auto p = Participant::create(o);
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(p.status().message().find("participant 'leaky': transport.use_builtin_transports"), std::string::npos)
      << p.status().message();
  EXPECT_TRUE(fdds::DomainParticipantFactory::get_instance()->lookup_participants(99).empty());
}

TEST(LoopbackPolicy, TestParticipantWithTheProfileIsCreated) {
  ParticipantOptions o;
  o.domain_id = 99;
  o.profile_files = {kLoopback};
  auto p = Participant::create(o);
  ASSERT_TRUE(p.ok()) << p.status().to_string();
  EXPECT_EQ((*p)->domain_id(), 99);
}

TEST(ProfileLoader, NamesAMissingFile) {
  Status s = load_profiles_file("no/such/profile.xml");
  EXPECT_EQ(s.code(), ErrorCode::not_found);
  EXPECT_NE(s.message().find("no/such/profile.xml"), std::string::npos);
}

// No code may create a DomainParticipant except through Participant::create, where the guard
// lives: scan the sources so a new call site cannot slip past the policy.
TEST(LoopbackPolicy, OnlyParticipantCreateCallsTheFactory) {
  namespace fs = std::filesystem;
  const fs::path root = CURBSIDE_SOURCE_DIR;
  std::vector<std::string> offenders;
  for (const char* dir : {"dds", "service", "clients", "model", "data", "tests", "bench"}) {
    if (!fs::exists(root / dir)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(root / dir)) {
      const auto ext = entry.path().extension();
      if (ext != ".cpp" && ext != ".hpp" && ext != ".h") continue;
      const auto rel = fs::relative(entry.path(), root).string();
      if (rel == "dds/participant.cpp" || rel == "dds/loopback_policy_test.cpp") continue;
      std::ifstream in(entry.path());
      std::stringstream text;
      text << in.rdbuf();
      if (text.str().find("create_participant") != std::string::npos) offenders.push_back(rel);
    }
  }
  EXPECT_TRUE(offenders.empty()) << "call Participant::create instead of the factory in: " << offenders.front();
}

}  // namespace
}  // namespace curbside::dds
