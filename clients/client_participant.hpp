// make_client_participant(): the DDS participant of a Curbside client, from the environment
// (CURBSIDE_DDS_PROFILE / CURBSIDE_DDS_QOS / CURBSIDE_DDS_DOMAIN / CURBSIDE_REQUIRE_LOOPBACK) with
// optional command-line overrides of the profile file and domain.
//   auto p = make_client_participant({"curbside-planner", "", -1});   // Result<unique_ptr<Participant>>
// Thread safety: call at start-up.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "curbside/base/status.hpp"
#include "curbside/dds/participant.hpp"

namespace curbside::client {

struct ClientDdsOptions {
  std::string name;          // participant name shown in discovery
  std::string profile_file;  // empty: $CURBSIDE_DDS_PROFILE
  int domain_id = -1;        // < 0: $CURBSIDE_DDS_DOMAIN (or 0)
  // DDS partitions (sharding: the shard's vehicle group); empty: none. The "= {}" keeps 3-field
  // aggregate initialisers free of -Wmissing-field-initializers.
  std::vector<std::string> partitions = {};
};

[[nodiscard]] Result<std::unique_ptr<dds::Participant>> make_client_participant(const ClientDdsOptions& options);

}  // namespace curbside::client
