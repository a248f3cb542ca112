#include "curbside/dds/security_settings.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

namespace curbside::dds {
namespace {

namespace fs = std::filesystem;

const char* const kFiles[] = {"identity_ca.pem",    "cert.pem",       "key.pem",
                              "permissions_ca.pem", "governance.p7s", "permissions.p7s"};

// A make-pki-shaped folder with empty files: apply() checks presence, Fast DDS checks content.
fs::path make_folder(const std::string& leaf, const std::string& identity, const std::string& skip = "") {
  const fs::path dir = fs::path(CURBSIDE_BINARY_DIR) / "test-tmp" / "security_settings" / leaf;
  fs::remove_all(dir);
  fs::create_directories(dir / "identities" / identity);
  for (const char* f : kFiles) {
    if (f != skip) std::ofstream(dir / "identities" / identity / f) << "x";
  }
  return dir;
}

// A default DomainParticipantQos already carries a few library properties.
size_t default_property_count() {
  return eprosima::fastdds::dds::DomainParticipantQos().properties().properties().size();
}

std::map<std::string, std::string> properties(const eprosima::fastdds::dds::DomainParticipantQos& qos) {
  std::map<std::string, std::string> m;
  for (const auto& p : qos.properties().properties()) m[p.name()] = p.value();
  return m;
}

TEST(SecuritySettings, DisabledLeavesTheQosUntouched) {
  eprosima::fastdds::dds::DomainParticipantQos qos;
  const size_t before = qos.properties().properties().size();
  ASSERT_TRUE(SecuritySettings{}.apply(qos).ok());
  EXPECT_EQ(qos.properties().properties().size(), before);
}

TEST(SecuritySettings, SetsTheNineBuiltinPluginPropertiesWithAbsoluteFileUris) {
  const fs::path dir = make_folder("complete", "planner");
  eprosima::fastdds::dds::DomainParticipantQos qos;
  ASSERT_TRUE((SecuritySettings{dir.string(), "planner"}.apply(qos).ok()));
  const auto p = properties(qos);
  EXPECT_EQ(p.size(), default_property_count() + 9);
  EXPECT_EQ(p.at("dds.sec.auth.plugin"), "builtin.PKI-DH");
  EXPECT_EQ(p.at("dds.sec.access.plugin"), "builtin.Access-Permissions");
  EXPECT_EQ(p.at("dds.sec.crypto.plugin"), "builtin.AES-GCM-GMAC");
  const std::string id = "file://" + (dir / "identities" / "planner").lexically_normal().string() + "/";
  EXPECT_EQ(p.at("dds.sec.auth.builtin.PKI-DH.identity_ca"), id + "identity_ca.pem");
  EXPECT_EQ(p.at("dds.sec.auth.builtin.PKI-DH.identity_certificate"), id + "cert.pem");
  EXPECT_EQ(p.at("dds.sec.auth.builtin.PKI-DH.private_key"), id + "key.pem");
  EXPECT_EQ(p.at("dds.sec.access.builtin.Access-Permissions.permissions_ca"), id + "permissions_ca.pem");
  EXPECT_EQ(p.at("dds.sec.access.builtin.Access-Permissions.governance"), id + "governance.p7s");
  EXPECT_EQ(p.at("dds.sec.access.builtin.Access-Permissions.permissions"), id + "permissions.p7s");
}

TEST(SecuritySettings, ApplyingTwiceReplacesInsteadOfDuplicating) {
  const fs::path dir = make_folder("twice", "replay");
  eprosima::fastdds::dds::DomainParticipantQos qos;
  ASSERT_TRUE((SecuritySettings{dir.string(), "replay"}.apply(qos).ok()));
  ASSERT_TRUE((SecuritySettings{dir.string(), "replay"}.apply(qos).ok()));
  EXPECT_EQ(qos.properties().properties().size(), default_property_count() + 9);
}

TEST(SecuritySettings, AMissingKeyIsNotFoundNamingTheFileAndProperty) {
  const fs::path dir = make_folder("nokey", "curbsided", "key.pem");
  eprosima::fastdds::dds::DomainParticipantQos qos;
  const Status s = SecuritySettings{dir.string(), "curbsided"}.apply(qos);
  EXPECT_EQ(s.code(), ErrorCode::not_found);
  EXPECT_NE(s.message().find("curbsided/key.pem"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("dds.sec.auth.builtin.PKI-DH.private_key"), std::string::npos) << s.message();
  EXPECT_EQ(qos.properties().properties().size(), default_property_count()) << "nothing is set when a file is missing";
}

TEST(SecuritySettings, AnUnknownIdentityIsNotFoundNamingItsFolder) {
  const fs::path dir = make_folder("unknown", "planner");
  eprosima::fastdds::dds::DomainParticipantQos qos;
  const Status s = SecuritySettings{dir.string(), "plannr"}.apply(qos);
  EXPECT_EQ(s.code(), ErrorCode::not_found);
  EXPECT_NE(s.message().find("identities/plannr"), std::string::npos) << s.message();
}

TEST(SecuritySettings, AnIdentityThatIsAPathIsRejected) {
  const fs::path dir = make_folder("path", "planner");
  eprosima::fastdds::dds::DomainParticipantQos qos;
  const Status s = SecuritySettings{dir.string(), "../planner"}.apply(qos);
  EXPECT_EQ(s.code(), ErrorCode::invalid_argument);
  EXPECT_NE(s.message().find("'../planner'"), std::string::npos) << s.message();
}

TEST(SecuritySettings, FromEnvNeedsAnIdentityWhenTheFolderIsSet) {
  ::setenv("CURBSIDE_DDS_SECURITY_DIR", "/nonexistent-pki", 1);
  ::unsetenv("CURBSIDE_DDS_IDENTITY");
  auto missing = SecuritySettings::from_env();
  ::setenv("CURBSIDE_DDS_IDENTITY", "planner", 1);
  auto both = SecuritySettings::from_env();
  ::unsetenv("CURBSIDE_DDS_SECURITY_DIR");
  ::unsetenv("CURBSIDE_DDS_IDENTITY");
  auto none = SecuritySettings::from_env();

  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(missing.status().message().find("CURBSIDE_DDS_IDENTITY"), std::string::npos);
  ASSERT_TRUE(both.ok());
  EXPECT_EQ(both->dir, "/nonexistent-pki");
  EXPECT_EQ(both->identity, "planner");
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->enabled());
}

}  // namespace
}  // namespace curbside::dds
