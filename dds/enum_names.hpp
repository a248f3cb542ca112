// Names of the IDL enums as they appear in logs, JSON lines and metrics labels, written once.
//   std::printf("%s", service_state_name(status.state()));   // "READY"
// Thread safety: pure functions.
#pragma once

#include "curbside/idl/curbside.h"

namespace curbside::dds {

inline const char* service_state_name(msg::ServiceState s) {
  switch (s) {
    case msg::STATE_STARTING:
      return "STARTING";
    case msg::STATE_READY:
      return "READY";
    case msg::STATE_DEGRADED:
      return "DEGRADED";
    case msg::STATE_DRAINING:
      return "DRAINING";
    case msg::STATE_STOPPED:
      return "STOPPED";
  }
  return "UNKNOWN";
}

}  // namespace curbside::dds
