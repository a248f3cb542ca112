#include "curbside/dds/security_settings.hpp"

#include <cstdlib>
#include <filesystem>
#include <utility>
#include <vector>

namespace curbside::dds {

namespace fs = std::filesystem;

Result<SecuritySettings> SecuritySettings::from_env() {
  SecuritySettings s;
  if (const char* d = std::getenv("CURBSIDE_DDS_SECURITY_DIR"); d && *d) s.dir = d;
  if (const char* i = std::getenv("CURBSIDE_DDS_IDENTITY"); i && *i) s.identity = i;
  if (s.enabled() && s.identity.empty()) {
    return invalid_argument("CURBSIDE_DDS_SECURITY_DIR='" + s.dir +
                            "' is set but CURBSIDE_DDS_IDENTITY is not (which identity under identities/?)");
  }
  return s;
}

std::string SecuritySettings::identity_dir() const { return (fs::path(dir) / "identities" / identity).string(); }

Status SecuritySettings::apply(eprosima::fastdds::dds::DomainParticipantQos& qos) const {
  if (!enabled()) return Status::ok_status();
  if (identity.empty() || identity.find('/') != std::string::npos || identity == "." || identity == "..") {
    return invalid_argument("DDS security identity '" + identity + "' is not a folder name under " + dir +
                            "/identities");
  }
  const fs::path base = identity_dir();
  std::error_code ec;
  if (!fs::is_directory(base, ec)) {
    return not_found("DDS security identity folder '" + base.string() + "' does not exist (run scripts/make-pki " +
                     dir + ")");
  }
  // property name -> file in the identity's folder
  const std::vector<std::pair<const char*, const char*>> files = {
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", "identity_ca.pem"},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", "cert.pem"},
      {"dds.sec.auth.builtin.PKI-DH.private_key", "key.pem"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", "permissions_ca.pem"},
      {"dds.sec.access.builtin.Access-Permissions.governance", "governance.p7s"},
      {"dds.sec.access.builtin.Access-Permissions.permissions", "permissions.p7s"},
  };
  std::vector<std::pair<std::string, std::string>> properties = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
  for (const auto& [property, file] : files) {
    const fs::path path = base / file;
    if (!fs::is_regular_file(path, ec)) {
      return not_found("DDS security file '" + path.string() + "' (" + property + ") does not exist");
    }
    properties.emplace_back(property, "file://" + fs::absolute(path, ec).lexically_normal().string());
  }
  auto& list = qos.properties().properties();
  for (auto& [name, value] : properties) {
    bool replaced = false;
    for (auto& p : list) {
      if (p.name() == name) {
        p.value(value);
        replaced = true;
      }
    }
    if (!replaced) list.emplace_back(name, value);
  }
  return Status::ok_status();
}

}  // namespace curbside::dds
