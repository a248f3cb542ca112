#include "curbside/clients/client_participant.hpp"

#include "curbside/dds/dds_environment.hpp"

namespace curbside::client {

Result<std::unique_ptr<dds::Participant>> make_client_participant(const ClientDdsOptions& options) {
  auto env = dds::DdsEnvironment::from_env();
  if (!env) return env.status();
  dds::ParticipantOptions p = env->participant_options(options.name);
  if (!options.profile_file.empty()) {
    p.profile_files = {options.profile_file, dds::DdsEnvironment::default_qos_file(options.profile_file)};
  }
  if (options.domain_id >= 0) p.domain_id = options.domain_id;
  p.partitions = options.partitions;
  if (p.profile_files.empty()) {
    return invalid_argument("no DDS profile: pass --profile or set CURBSIDE_DDS_PROFILE");
  }
  return dds::Participant::create(p);
}

}  // namespace curbside::client
