// Every XML file in deploy/profiles parses with the project's loader; the profiles tests and
// single-host production use pass the loopback policy, the lan profile is refused by it, and the
// discovery-server pair agree on the server's prefix and locator.
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "curbside/dds/loopback_policy.hpp"
#include "curbside/dds/participant.hpp"
#include "curbside/dds/profile_loader.hpp"
#include "curbside/service/service_config.hpp"

namespace curbside::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
using eprosima::fastrtps::rtps::IPLocator;

const std::string kProfiles = std::string(CURBSIDE_SOURCE_DIR) + "/deploy/profiles";

fdds::DomainParticipantQos qos_of(const std::string& file, const std::string& profile) {
  Status s = load_profiles_file(kProfiles + "/" + file);
  EXPECT_TRUE(s.ok()) << s.to_string();
  fdds::DomainParticipantQos qos;
  EXPECT_EQ(fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(profile, qos),
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      << file << ": no participant profile " << profile;
  return qos;
}

TEST(DeployProfiles, EveryFileInTheFolderParses) {
  std::set<std::string> seen;
  for (const auto& entry : std::filesystem::directory_iterator(kProfiles)) {
    if (entry.path().extension() != ".xml") continue;
    seen.insert(entry.path().filename().string());
    Status s = load_profiles_file(entry.path().string());
    EXPECT_TRUE(s.ok()) << s.to_string();
  }
  // The files docs/deploy.md documents must be there (other files, e.g. a security profile, are
  // parsed above too).
  const std::set<std::string> expected = {
      "discovery-server-client.xml", "discovery-server-server.xml", "host.xml", "lan.xml", "loopback.xml", "qos.xml"};
  for (const auto& name : expected) EXPECT_TRUE(seen.count(name)) << name << " is missing";
}

TEST(DeployProfiles, HostProfileIsLoopbackOnlyAndCreatesAParticipant) {
  auto qos = qos_of("host.xml", "curbside_host");
  Status s = check_loopback_only(qos);
  EXPECT_TRUE(s.ok()) << s.to_string();
  EXPECT_EQ(qos.wire_protocol().builtin.discovery_config.discoveryProtocol, DiscoveryProtocol_t::SIMPLE);
  EXPECT_EQ(qos.transport().user_transports.size(), 2u);  // SHM + UDPv4

  ParticipantOptions o;
  o.domain_id = 99;  // the unit-test domain (cmake/CurbsideTesting.cmake)
  o.profile_files = {kProfiles + "/host.xml", kProfiles + "/qos.xml"};
  o.participant_profile = "curbside_host";
  o.require_loopback = true;
  auto p = Participant::create(o);
  EXPECT_TRUE(p.ok()) << p.status().to_string();
}

TEST(DeployProfiles, HostUdpProfileIsLoopbackOnlyWithoutSharedMemory) {
  auto qos = qos_of("host.xml", "curbside_host_udp");
  Status s = check_loopback_only(qos);
  EXPECT_TRUE(s.ok()) << s.to_string();
  ASSERT_EQ(qos.transport().user_transports.size(), 1u);  // UDPv4 only: usable across user accounts
  EXPECT_TRUE(std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(
      qos.transport().user_transports.front()));
}

TEST(DeployProfiles, LanProfileIsRefusedByTheLoopbackPolicy) {
  auto qos = qos_of("lan.xml", "curbside_lan");
  Status s = check_loopback_only(qos);
  ASSERT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_NE(s.message().find("interfaceWhiteList contains non-loopback '192.0.2.10'"), std::string::npos)
      << s.message();

  // And through the loader, the way a test process would try to use it: refused before creation.
  ParticipantOptions o;
  o.domain_id = 99;
  o.profile_files = {kProfiles + "/lan.xml"};
  o.participant_profile = "curbside_lan";
  o.require_loopback = true;
  auto p = Participant::create(o);
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.status().message().find("192.0.2.10"), std::string::npos) << p.status().message();
}

TEST(DeployProfiles, DiscoveryServerClientTalksOnlyToTheServerOnLoopback) {
  auto qos = qos_of("discovery-server-client.xml", "curbside_ds_client");
  Status s = check_loopback_only(qos);
  EXPECT_TRUE(s.ok()) << s.to_string();
  const auto& builtin = qos.wire_protocol().builtin;
  EXPECT_EQ(builtin.discovery_config.discoveryProtocol, DiscoveryProtocol_t::CLIENT);
  EXPECT_TRUE(builtin.initialPeersList.empty());
  ASSERT_EQ(builtin.discovery_config.m_DiscoveryServers.size(), 1u);
  const auto& server = builtin.discovery_config.m_DiscoveryServers.front();
  ASSERT_EQ(server.metatrafficUnicastLocatorList.size(), 1u);
  const auto& locator = *server.metatrafficUnicastLocatorList.begin();
  EXPECT_EQ(IPLocator::ip_to_string(locator), "127.0.0.1");
  EXPECT_EQ(locator.port, 11811u);

  // The same server as the server profile: prefix and locator.
  auto server_qos = qos_of("discovery-server-server.xml", "curbside_ds_server");
  EXPECT_EQ(server_qos.wire_protocol().builtin.discovery_config.discoveryProtocol, DiscoveryProtocol_t::SERVER);
  EXPECT_EQ(server_qos.wire_protocol().prefix, server.guidPrefix);
  ASSERT_EQ(server_qos.wire_protocol().builtin.metatrafficUnicastLocatorList.size(), 1u);
  const auto& listen = *server_qos.wire_protocol().builtin.metatrafficUnicastLocatorList.begin();
  EXPECT_EQ(IPLocator::ip_to_string(listen), "127.0.0.1");
  EXPECT_EQ(listen.port, 11811u);
  Status ss = check_loopback_only(server_qos);
  EXPECT_TRUE(ss.ok()) << ss.to_string();
}

TEST(DeployProfiles, ClientWithoutServersIsRefused) {
  auto qos = qos_of("discovery-server-client.xml", "curbside_ds_client");
  qos.wire_protocol().builtin.discovery_config.m_DiscoveryServers.clear();
  Status s = check_loopback_only(qos);
  ASSERT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_NE(s.message().find("CLIENT with no discoveryServersList"), std::string::npos) << s.message();
}

TEST(DeployProfiles, SimpleDiscoveryStillNeedsInitialPeers) {
  auto qos = qos_of("host.xml", "curbside_host");
  qos.wire_protocol().builtin.initialPeersList.clear();
  Status s = check_loopback_only(qos);
  ASSERT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_NE(s.message().find("builtin.initialPeersList is empty"), std::string::npos) << s.message();
}

TEST(DeployConfig, HostConfigExampleIsAValidCurbsidedConfig) {
  const std::string path = std::string(CURBSIDE_SOURCE_DIR) + "/deploy/curbsided.host.json";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::stringstream text;
  text << in.rdbuf();
  service::ServiceConfig cfg;
  Status s = service::apply_config_json(text.str(), path, cfg);
  ASSERT_TRUE(s.ok()) << s.to_string();
  EXPECT_EQ(cfg.participant_profile, "curbside_host");
  EXPECT_EQ(cfg.profile, "/etc/curbside/profiles/host.xml");  // where deploy/systemd/curbsided.service installs it
  EXPECT_EQ(cfg.perception_model,
            "/usr/local/share/curbside/model-perception-only");  // CURBSIDE_INSTALL_PERCEPTION_MODEL
  // The profile it names exists in deploy/profiles under that participant profile name.
  auto qos = qos_of("host.xml", cfg.participant_profile);
  EXPECT_TRUE(check_loopback_only(qos).ok());
}

}  // namespace
}  // namespace curbside::dds
