// LoadStep: one step of curbside-load (V vehicles x P pedestrians at one rate for T seconds): what
// was sent, the answers, client and peer CPU, and the service's own counters over the same
// interval; the --find-max rule that accepts a step; and its CSV row (bench/service-end-to-end
// and tests/clients/clients_load_test.cpp read the columns by name).
//   write_load_csv_header(csv);  write_load_csv_row(csv, {false, "spread", 10, 20}, step);
//   if (!find_max_accepts(step, 50000)) break;
// Thread safety: plain values and pure functions.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "curbside/clients/answer_tally.hpp"
#include "curbside/idl/curbside.h"

namespace curbside::client {

// A ServiceStatus's counters (or their deltas over a step); seen: a status was received at all.
struct ServiceCounters {
  uint64_t received = 0, answered = 0, invalid = 0, expired = 0, shed = 0, skipped = 0;
  uint64_t stamp_ns = 0;
  bool seen = false;
};

ServiceCounters service_counters(const msg::ServiceStatus& status);
// after - before, counter by counter; stamp_ns 0, seen as in `after`.
ServiceCounters counters_delta(const ServiceCounters& before, const ServiceCounters& after);

struct LoadStep {
  double rate_hz = 0;  // frames per second per vehicle
  double seconds = 0;  // the sending time (without the drain)
  uint64_t sent = 0;
  AnswerSummary answers;                                                // to the step's frames, after the drain
  double client_cpu_pct = 0, service_cpu_pct = -1, service_cpu_s = -1;  // over the step and its drain; < 0: unknown
  ServiceCounters service;                                              // deltas over the step (all 0 against the echo)
};

// Frames sent and never answered.
uint64_t lost_answers(const LoadStep& step);
// --find-max goes on while p99 <= the bound, at most 1 in 1000 frames is unanswered and at most
// 1 + 1 in 1000 answers is not OK.
bool find_max_accepts(const LoadStep& step, double p99_bound_us);

// What a CSV row says besides the step: the peer ("echo" or "service") and the load's shape.
struct LoadShape {
  bool echo = false;
  std::string schedule;  // "spread" or "burst"
  int vehicles = 0;
  int pedestrians = 0;
  bool observations = false;  // raw observations on curbside/observations instead of feature frames
  const char* mode() const { return echo ? "echo" : observations ? "observations" : "service"; }
};

// The header line ("mode,schedule,...,svc_skipped\n") and one row, with the stream's formatting.
void write_load_csv_header(std::ostream& out);
void write_load_csv_row(std::ostream& out, const LoadShape& shape, const LoadStep& step);

}  // namespace curbside::client
