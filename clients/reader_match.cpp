#include "curbside/clients/reader_match.hpp"

#include <algorithm>

namespace curbside::client {

void ReaderMatch::before(const msg::ServiceStatus& s) {
  uint32_t& b = baseline_[s.instance_id().to_string()];
  b = std::max(b, count(s));
}

void ReaderMatch::after(const msg::ServiceStatus& s, uint64_t matched_ns) {
  if (s.stamp_ns() <= matched_ns) return;
  latest_[s.instance_id().to_string()] = count(s);
}

bool ReaderMatch::done() const { return !latest_.empty() && waiting_for().empty(); }

std::string ReaderMatch::waiting_for() const {
  std::string waiting;
  for (const auto& [instance, count] : latest_) {
    const auto b = baseline_.find(instance);
    if (count > (b == baseline_.end() ? 0u : b->second)) continue;
    waiting += (waiting.empty() ? "" : ", ") + instance;
  }
  return waiting;
}

}  // namespace curbside::client
