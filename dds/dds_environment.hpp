// DdsEnvironment: the DDS settings a Curbside program takes from its environment, so tests, the
// demo and benchmarks can pin every process to the loopback profile and a private domain.
//   CURBSIDE_DDS_PROFILE       participant/transport XML profile file (e.g. deploy/profiles/loopback.xml)
//   CURBSIDE_DDS_QOS           topic QoS XML file (default: qos.xml beside the profile file)
//   CURBSIDE_DDS_DOMAIN        domain id (default 0)
//   CURBSIDE_DDS_PARTICIPANT_PROFILE  participant profile name in that file (default curbside_loopback)
//   CURBSIDE_REQUIRE_LOOPBACK  "1": refuse any participant the loopback policy rejects
//   auto env = DdsEnvironment::from_env();   // Result<DdsEnvironment>, invalid values are errors
// Thread safety: reads the environment; call at start-up.
#pragma once

#include <string>

#include "curbside/base/status.hpp"
#include "curbside/dds/participant.hpp"

namespace curbside::dds {

struct DdsEnvironment {
  std::string profile_file;
  std::string qos_file;
  std::string participant_profile;  // empty: ParticipantOptions' default (curbside_loopback)
  int domain_id = 0;
  bool require_loopback = false;

  [[nodiscard]] static Result<DdsEnvironment> from_env();
  // Participant options for this environment: the profile file, then the QoS file.
  ParticipantOptions participant_options(const std::string& name) const;
  // The QoS file that goes with a profile file: qos.xml in the same folder.
  static std::string default_qos_file(const std::string& profile_file);
};

}  // namespace curbside::dds
