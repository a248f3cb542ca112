// Tells a features writer when the services' readers have matched it back. Discovery is
// asymmetric: a writer sees its match before the remote reader has matched the writer, and a
// VOLATILE sample written in between is lost (shared/dds/NOTES.md). Each service counts, in its
// status, the features writers its reader has matched; a new writer is known to every service
// once each one that reports after the writer matched counts more writers than before.
//   ReaderMatch m;  m.before(status);                       // statuses seen before the writer exists
//   m.after(status, matched_ns);  if (m.done()) ... publish  // statuses stamped after the match
// Thread safety: none; one thread feeds it.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "curbside/idl/curbside.h"

namespace curbside::client {

class ReaderMatch {
 public:
  // Which writers to count: features writers (features_publishers) or, for an
  // ObservationPublisher, observations writers (observations_publishers).
  enum class Topic { features, observations };
  explicit ReaderMatch(Topic topic = Topic::features) : topic_(topic) {}

  // A status received before the writer was created: its instance's baseline count.
  void before(const msg::ServiceStatus& s);
  // A status received once the writer saw its match at `matched_ns` (older stamps are ignored).
  void after(const msg::ServiceStatus& s, uint64_t matched_ns);
  // Some service reported after the match, and every such service counts more features writers
  // than its baseline (an instance without a baseline counts from 0).
  bool done() const;
  // The instances that reported after the match but still count no more than their baseline.
  std::string waiting_for() const;

 private:
  std::map<std::string, uint32_t> baseline_;  // instance -> features_publishers before
  std::map<std::string, uint32_t> latest_;    // instance -> features_publishers after the match
  Topic topic_;
  uint32_t count(const msg::ServiceStatus& s) const {
    return topic_ == Topic::features ? s.features_publishers() : s.observations_publishers();
  }
};

}  // namespace curbside::client
