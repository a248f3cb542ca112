// AnswerTally: curbside-load's count of the answers to its frames. Per vehicle it remembers which
// frame_seq were answered (a second answer to one frame is a duplicate, counted apart), splits the
// answers by status and records their end-to-end latency (source stamp -> receipt) in us. Frames
// below a vehicle's first measured seq are warm-up frames: an answer to one only marks the vehicle
// warm. Until start_measuring(), every frame is a warm-up frame.
//   AnswerTally t(vehicles);
//   t.on_answer(vehicle, seq, source_ns, status, now_ns(), &stamps);   // the subscription's thread
//   t.start_measuring(next_seq);  t.clear_step();  ...  AnswerSummary s = t.summary();
// Thread safety: every member may be called from any thread (one mutex).
#pragma once

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

#include "curbside/clients/latency_stats.hpp"

namespace curbside::client {

// The service's stamps in an answer (IntentFrame receive/infer/publish_stamp_ns), on the clock
// of the host the service runs on.
struct ServiceStamps {
  uint64_t receive_ns = 0, infer_ns = 0, publish_ns = 0;
};

// Where an OK answer's microseconds went, from its stamps: the frame's write and transport
// (source -> taken by the service), queue + featurise + engine (taken -> after the engine), the
// answer's assembly (-> just before the write), the answer's write and transport (-> receipt).
// Only answers whose stamps are in that order count: they must share one clock (one host).
enum class Stage { to_service, in_service, answer, back, count };
const char* stage_name(Stage s) noexcept;

struct StageSummary {
  uint64_t count = 0;
  double p50_us = 0, p99_us = 0;
};

// The answers since the last clear_step().
struct AnswerSummary {
  uint64_t count = 0;       // distinct frames answered (duplicates not included)
  uint64_t duplicates = 0;  // further answers to a frame already answered
  uint64_t ok = 0, expired = 0, overloaded = 0, invalid = 0, other = 0;  // `count` by status
  double p50_us = 0, p90_us = 0, p99_us = 0, p999_us = 0, max_us = 0;    // nearest rank; 0 if none
  StageSummary stages[static_cast<int>(Stage::count)];                   // OK answers with stamps
};

class AnswerTally {
 public:
  explicit AnswerTally(size_t vehicles);

  // One answer to frame `seq` of `vehicle` (a msg::StatusCode in `status`), received at `now_ns`.
  // A vehicle id >= the vehicle count is ignored; a receipt before the stamp counts as 0 us.
  // `stamps`: the service's, if the answer has them (the DDS echo's do not).
  void on_answer(uint32_t vehicle, uint64_t seq, uint64_t source_ns, int status, uint64_t now_ns,
                 const ServiceStamps* stamps = nullptr);
  // Per vehicle, 1 once an answer to one of its warm-up frames arrived.
  std::vector<uint8_t> warm() const;
  // From now on frames >= first_seq[v] of vehicle v are measured (one entry per vehicle).
  void start_measuring(const std::vector<uint64_t>& first_seq);
  // Zeroes the counts and latencies; the answered seqs stay, so a late answer is a duplicate.
  void clear_step();
  uint64_t answers() const;  // AnswerSummary::count so far
  AnswerSummary summary() const;

 private:
  mutable std::mutex mu_;
  std::vector<std::vector<uint8_t>> answered_;  // per vehicle, per frame_seq: answers received
  std::vector<uint64_t> measured_from_;         // per vehicle: its first measured frame_seq
  std::vector<uint8_t> warm_;
  AnswerSummary counts_;             // the counts only: the percentiles come from latency_us_
  mutable LatencyStats latency_us_;  // mutable: percentile() sorts in place
  mutable LatencyStats stage_us_[static_cast<int>(Stage::count)];
};

}  // namespace curbside::client
