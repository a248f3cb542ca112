// Prometheus text exposition (format 0.0.4) of one ServiceStatus sample: the same numbers the
// status topic carries, for operators who scrape HTTP instead of subscribing to DDS.
//   std::string body = render_prometheus_metrics(status);   // served at /metrics
//   int code = health_http_code(status.state());            // 200 while serving, else 503
// Thread safety: pure functions.
#pragma once

#include <string>

#include "curbside/idl/curbside.h"

namespace curbside::service {

std::string render_prometheus_metrics(const msg::ServiceStatus& status);

// 200 while the service answers frames (READY, DEGRADED), 503 otherwise (STARTING, DRAINING,
// STOPPED): a load balancer or orchestrator stops sending to an instance that is going away.
int health_http_code(msg::ServiceState state);

}  // namespace curbside::service
