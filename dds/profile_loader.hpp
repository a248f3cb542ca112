// Loads Fast DDS XML profile files (transports, participant and QoS profiles) into the
// process-wide profile registry, checking the return code the library otherwise lets you drop.
//   CURBSIDE_RETURN_IF_ERROR(curbside::dds::load_profiles_file("deploy/profiles/loopback.xml"));
// Thread safety: safe to call from several threads; loading the same file twice is a no-op.
#pragma once

#include <string>

#include "curbside/base/status.hpp"

namespace curbside::dds {

[[nodiscard]] Status load_profiles_file(const std::string& path);

}  // namespace curbside::dds
