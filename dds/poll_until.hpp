// poll_until: waits until `done()` holds or the timeout passes, checking every 10 ms; for
// middleware states that have no condition to wait on (matched counts).
//   if (!poll_until([&] { return w.matched() >= 1; }, 5s)) ...
// Thread safety: calls done() from the calling thread only.
#pragma once

#include <chrono>
#include <thread>

namespace curbside::dds {

template <typename Done>
[[nodiscard]] bool poll_until(const Done& done, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace curbside::dds
