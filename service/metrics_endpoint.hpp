// MetricsEndpoint: an optional HTTP server (cpp-httplib, its own threads) with GET /metrics
// (Prometheus text of the newest status) and GET /healthz (200 while serving, 503 otherwise).
// It only ever reads a copy of the status the status thread hands it about once a second, so a
// scrape never touches the receive → infer → publish path.
//   auto m = MetricsEndpoint::start("127.0.0.1:9464", /*loopback_only=*/true);   // port 0: any free
//   (*m)->update(status);   (*m)->port();
// Thread safety: update() from any thread; the server threads read under a mutex.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "curbside/base/status.hpp"
#include "curbside/idl/curbside.h"

namespace httplib {
class Server;
}

namespace curbside::service {

struct ListenAddress {
  std::string host;
  int port = 0;
};

// "HOST:PORT" with a dotted IPv4 host and PORT in 0..65535; errors name the key `metrics_listen`.
[[nodiscard]] Result<ListenAddress> parse_listen_address(const std::string& text);

class MetricsEndpoint {
 public:
  // Binds before returning, so a taken port or a bad address is an error here, not later.
  // loopback_only refuses any host but 127.0.0.1 (the tests' and demo's network rule).
  [[nodiscard]] static Result<std::unique_ptr<MetricsEndpoint>> start(const std::string& listen, bool loopback_only);
  ~MetricsEndpoint();
  MetricsEndpoint(const MetricsEndpoint&) = delete;
  MetricsEndpoint& operator=(const MetricsEndpoint&) = delete;

  void update(const msg::ServiceStatus& status);
  int port() const noexcept { return port_; }
  const std::string& host() const noexcept { return host_; }

 private:
  MetricsEndpoint();
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  std::atomic<bool> loop_exited_{false};  // the accept loop has returned
  std::string host_;
  int port_ = 0;
  std::mutex mutex_;
  msg::ServiceStatus latest_;  // guarded by mutex_
  bool have_status_ = false;   // guarded by mutex_
};

}  // namespace curbside::service
