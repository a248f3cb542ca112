// The clock of every source_stamp_ns and of every latency Curbside measures: the system clock
// (wall time), so stamps taken on different hosts compare once their clocks are synchronised.
//   frame.source_stamp_ns(curbside::dds::now_ns());
// Thread safety: a read of the system clock.
#pragma once

#include <chrono>
#include <cstdint>

namespace curbside::dds {

inline uint64_t now_ns() {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

}  // namespace curbside::dds
