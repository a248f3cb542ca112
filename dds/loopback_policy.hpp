// The loopback policy: a participant may talk only over shared memory and UDPv4 on 127.0.0.0/8,
// with no multicast. Every test, demo and benchmark participant is checked against it before it
// is created (Participant::create with require_loopback), so no packet can leave the host.
//   Status s = check_loopback_only(qos);   // invalid_argument naming the offending setting
// Thread safety: pure function.
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "curbside/base/status.hpp"

namespace curbside::dds {

[[nodiscard]] Status check_loopback_only(const eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace curbside::dds
