#include "curbside/service/metrics_endpoint.hpp"

#include <arpa/inet.h>
#include <sys/socket.h>

#include <chrono>

#include <httplib.h>

#include "curbside/base/thread_name.hpp"
#include "curbside/dds/enum_names.hpp"
#include "curbside/service/metrics_text.hpp"

namespace curbside::service {

Result<ListenAddress> parse_listen_address(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    return invalid_argument("metrics_listen: '" + text + "' is not HOST:PORT (for example 127.0.0.1:9464)");
  }
  ListenAddress a;
  a.host = text.substr(0, colon);
  in_addr parsed{};
  if (inet_pton(AF_INET, a.host.c_str(), &parsed) != 1) {
    return invalid_argument("metrics_listen: host '" + a.host + "' is not a dotted IPv4 address");
  }
  const std::string port = text.substr(colon + 1);
  if (port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos || std::stoi(port) > 65535) {
    return invalid_argument("metrics_listen: port '" + port + "' is not 0..65535");
  }
  a.port = std::stoi(port);
  return a;
}

MetricsEndpoint::MetricsEndpoint() : server_(std::make_unique<httplib::Server>()) {}

Result<std::unique_ptr<MetricsEndpoint>> MetricsEndpoint::start(const std::string& listen, bool loopback_only) {
  auto address = parse_listen_address(listen);
  if (!address) return address.status();
  if (loopback_only && address->host != "127.0.0.1") {
    return invalid_argument("metrics_listen: host " + address->host +
                            " is not 127.0.0.1 and this process must stay on loopback (CURBSIDE_REQUIRE_LOOPBACK=1)");
  }
  std::unique_ptr<MetricsEndpoint> m(new MetricsEndpoint());
  MetricsEndpoint* self = m.get();
  // The library's default also sets SO_REUSEPORT, which lets a second instance bind the same port
  // and silently take half the scrapes: only SO_REUSEADDR (fast restart) is kept.
  m->server_->set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  m->server_->Get("/metrics", [self](const httplib::Request&, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(self->mutex_);
    if (!self->have_status_) {
      res.status = 503;
      res.set_content("no status yet\n", "text/plain");
      return;
    }
    res.set_content(render_prometheus_metrics(self->latest_), "text/plain; version=0.0.4; charset=utf-8");
  });
  m->server_->Get("/healthz", [self](const httplib::Request&, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(self->mutex_);
    const auto state = self->have_status_ ? self->latest_.state() : msg::STATE_STARTING;
    res.status = health_http_code(state);
    res.set_content(std::string(dds::service_state_name(state)) + "\n", "text/plain");
  });
  const int port = address->port == 0 ? m->server_->bind_to_any_port(address->host)
                                      : (m->server_->bind_to_port(address->host, address->port) ? address->port : -1);
  if (port < 0) return unavailable("metrics_listen: cannot listen on " + listen + " (address in use or not local)");
  m->host_ = address->host;
  m->port_ = port;
  m->thread_ = std::thread([self] {
    (void)name_this_thread("curbside-metrics");
    self->server_->listen_after_bind();
    self->loop_exited_.store(true);
  });
  return m;
}

MetricsEndpoint::~MetricsEndpoint() {
  // httplib's stop() acts only once the accept loop runs: wait for that (or for the loop to have
  // ended), so a destructor right after start() cannot leave the loop and the join hanging.
  while (thread_.joinable() && !loop_exited_.load()) {
    if (server_->is_running()) {
      server_->stop();  // once: the library asserts the socket is still open on a second call
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (thread_.joinable()) thread_.join();
}

void MetricsEndpoint::update(const msg::ServiceStatus& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  latest_ = status;
  have_status_ = true;
}

}  // namespace curbside::service
