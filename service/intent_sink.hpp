// IntentSink: where a worker hands each finished answer. The service's sink writes the DDS intent
// topic (and its ROS 2 mirror); tests use an in-memory sink, so the worker is testable without DDS.
//   class MySink : public IntentSink { bool publish(msg::IntentFrame& f) noexcept override; };  // false: not sent
// Thread safety: publish() is called concurrently by every worker; implementations must allow it.
#pragma once

#include "curbside/idl/curbside.h"

namespace curbside::service {

class IntentSink {
 public:
  virtual ~IntentSink() = default;
  // Returns false if the answer could not be sent (counted by the worker).
  virtual bool publish(msg::IntentFrame& frame) noexcept = 0;
};

}  // namespace curbside::service
