// SecuritySettings: which DDS Security identity a participant runs as, and the Fast DDS
// participant properties (builtin PKI-DH, Access-Permissions, AES-GCM-GMAC) that make it so.
// The files come from a folder laid out by scripts/make-pki: DIR/identities/IDENTITY/*.
//   auto s = SecuritySettings::from_env();             // CURBSIDE_DDS_SECURITY_DIR, CURBSIDE_DDS_IDENTITY
//   if (s && s->enabled()) CURBSIDE_RETURN_IF_ERROR(s->apply(qos));
// Thread safety: from_env() reads the environment (call at start-up); apply() is a pure function of
// the settings and the files.
#pragma once

#include <string>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "curbside/base/status.hpp"

namespace curbside::dds {

struct SecuritySettings {
  std::string dir;       // empty: security off
  std::string identity;  // folder name under DIR/identities (e.g. "curbsided", "planner")

  bool enabled() const noexcept { return !dir.empty(); }

  // Empty CURBSIDE_DDS_SECURITY_DIR: security off. A directory without an identity is an error.
  [[nodiscard]] static Result<SecuritySettings> from_env();

  // The identity's folder: DIR/identities/IDENTITY.
  std::string identity_dir() const;

  // Checks that every file exists, then sets the dds.sec.* properties on qos with file:// URIs
  // (absolute paths). not_found names the missing file; invalid_argument a bad identity name.
  [[nodiscard]] Status apply(eprosima::fastdds::dds::DomainParticipantQos& qos) const;
};

}  // namespace curbside::dds
