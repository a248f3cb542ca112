#include "curbside/dds/dds_environment.hpp"

#include <cstdlib>
#include <filesystem>

namespace curbside::dds {

Result<DdsEnvironment> DdsEnvironment::from_env() {
  DdsEnvironment env;
  if (const char* p = std::getenv("CURBSIDE_DDS_PROFILE"); p && *p) env.profile_file = p;
  if (const char* q = std::getenv("CURBSIDE_DDS_QOS"); q && *q) {
    env.qos_file = q;
  } else if (!env.profile_file.empty()) {
    env.qos_file = default_qos_file(env.profile_file);
  }
  if (const char* n = std::getenv("CURBSIDE_DDS_PARTICIPANT_PROFILE"); n && *n) env.participant_profile = n;
  if (const char* d = std::getenv("CURBSIDE_DDS_DOMAIN"); d && *d) {
    char* end = nullptr;
    const long v = std::strtol(d, &end, 10);
    if (*end != '\0' || v < 0 || v > 232) {
      return invalid_argument(std::string("CURBSIDE_DDS_DOMAIN='") + d + "' is not a domain id in 0..232");
    }
    env.domain_id = static_cast<int>(v);
  }
  if (const char* r = std::getenv("CURBSIDE_REQUIRE_LOOPBACK"); r && *r) {
    const std::string s = r;
    if (s != "0" && s != "1") return invalid_argument("CURBSIDE_REQUIRE_LOOPBACK='" + s + "' must be 0 or 1");
    env.require_loopback = s == "1";
  }
  return env;
}

ParticipantOptions DdsEnvironment::participant_options(const std::string& name) const {
  ParticipantOptions o;
  o.domain_id = domain_id;
  if (!profile_file.empty()) o.profile_files.push_back(profile_file);
  if (!qos_file.empty()) o.profile_files.push_back(qos_file);
  o.name = name;
  if (!participant_profile.empty()) o.participant_profile = participant_profile;
  o.require_loopback = require_loopback;
  return o;
}

std::string DdsEnvironment::default_qos_file(const std::string& profile_file) {
  return (std::filesystem::path(profile_file).parent_path() / "qos.xml").string();
}

}  // namespace curbside::dds
