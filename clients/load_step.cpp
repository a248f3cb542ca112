#include "curbside/clients/load_step.hpp"

namespace curbside::client {

ServiceCounters service_counters(const msg::ServiceStatus& s) {
  return {s.received(), s.answered(), s.invalid(), s.expired(), s.shed(), s.skipped(), s.stamp_ns(), true};
}

ServiceCounters counters_delta(const ServiceCounters& before, const ServiceCounters& after) {
  return {after.received - before.received,
          after.answered - before.answered,
          after.invalid - before.invalid,
          after.expired - before.expired,
          after.shed - before.shed,
          after.skipped - before.skipped,
          0,
          after.seen};
}

uint64_t lost_answers(const LoadStep& step) {
  return step.sent > step.answers.count ? step.sent - step.answers.count : 0;
}

bool find_max_accepts(const LoadStep& step, double p99_bound_us) {
  const AnswerSummary& a = step.answers;
  const bool lost = a.count + step.sent / 1000 < step.sent;
  const bool bad = a.ok + a.ok / 1000 + 1 < a.count;
  return !(a.p99_us > p99_bound_us || lost || bad);
}

void write_load_csv_header(std::ostream& out) {
  out << "mode,schedule,vehicles,pedestrians,rate_hz,seconds,sent,answers,lost,ok,expired,overloaded,invalid,other,"
         "p50_us,p90_us,p99_us,p999_us,max_us,client_cpu_pct,service_cpu_pct,svc_received,svc_answered,"
         "svc_expired,svc_shed,svc_skipped\n";
}

void write_load_csv_row(std::ostream& out, const LoadShape& shape, const LoadStep& step) {
  const AnswerSummary& a = step.answers;
  const ServiceCounters& svc = step.service;
  out << shape.mode() << ',' << shape.schedule << ',' << shape.vehicles << ',' << shape.pedestrians << ','
      << step.rate_hz << ',' << step.seconds << ',' << step.sent << ',' << a.count << ',' << lost_answers(step) << ','
      << a.ok << ',' << a.expired << ',' << a.overloaded << ',' << a.invalid << ',' << a.other << ',' << a.p50_us << ','
      << a.p90_us << ',' << a.p99_us << ',' << a.p999_us << ',' << a.max_us << ',' << step.client_cpu_pct << ','
      << step.service_cpu_pct << ',' << svc.received << ',' << svc.answered << ',' << svc.expired << ',' << svc.shed
      << ',' << svc.skipped << '\n';
}

}  // namespace curbside::client
