// The HTTP endpoint on a real socket (127.0.0.1, an ephemeral port): what /metrics and /healthz
// serve before and after a status arrives, and the address checks.
#include "curbside/service/metrics_endpoint.hpp"

#include <httplib.h>

#include <gtest/gtest.h>

namespace curbside::service {
namespace {

msg::ServiceStatus status_in(msg::ServiceState state, uint64_t received) {
  msg::ServiceStatus s;
  s.instance_id("svc");
  s.state(state);
  s.received(received);
  return s;
}

TEST(MetricsEndpoint, ServesTheNewestStatusAndHealthFollowsTheState) {
  auto m = MetricsEndpoint::start("127.0.0.1:0", true);
  ASSERT_TRUE(m.ok()) << m.status().to_string();
  ASSERT_GT((*m)->port(), 0);
  httplib::Client client("127.0.0.1", (*m)->port());
  auto before = client.Get("/metrics");
  ASSERT_TRUE(before);
  EXPECT_EQ(before->status, 503);
  auto starting = client.Get("/healthz");
  ASSERT_TRUE(starting);
  EXPECT_EQ(starting->status, 503);
  EXPECT_EQ(starting->body, "STARTING\n");

  (*m)->update(status_in(msg::STATE_READY, 42));
  auto metrics = client.Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_EQ(metrics->status, 200);
  EXPECT_NE(metrics->body.find("\ncurbside_frames_received_total 42\n"), std::string::npos) << metrics->body;
  EXPECT_EQ(metrics->get_header_value("Content-Type"), "text/plain; version=0.0.4; charset=utf-8");
  auto ready = client.Get("/healthz");
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->status, 200);
  EXPECT_EQ(ready->body, "READY\n");

  (*m)->update(status_in(msg::STATE_DRAINING, 43));
  auto draining = client.Get("/healthz");
  ASSERT_TRUE(draining);
  EXPECT_EQ(draining->status, 503);
  EXPECT_EQ(draining->body, "DRAINING\n");
  auto missing = client.Get("/nothing");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
}

TEST(MetricsEndpoint, ATakenPortIsAnErrorAtStart) {
  auto first = MetricsEndpoint::start("127.0.0.1:0", true);
  ASSERT_TRUE(first.ok());
  auto second = MetricsEndpoint::start("127.0.0.1:" + std::to_string((*first)->port()), true);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), ErrorCode::unavailable);
  EXPECT_NE(second.status().message().find("metrics_listen: cannot listen on 127.0.0.1:"), std::string::npos)
      << second.status().message();
}

TEST(MetricsEndpoint, LoopbackOnlyRefusesOtherHostsBeforeBinding) {
  auto m = MetricsEndpoint::start("0.0.0.0:0", true);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(m.status().message().find("metrics_listen: host 0.0.0.0 is not 127.0.0.1"), std::string::npos);
}

TEST(MetricsEndpoint, ListenAddressErrorsNameTheKeyAndThePart) {
  EXPECT_EQ(parse_listen_address("9464").status().message(),
            "metrics_listen: '9464' is not HOST:PORT (for example 127.0.0.1:9464)");
  EXPECT_EQ(parse_listen_address("localhost:9464").status().message(),
            "metrics_listen: host 'localhost' is not a dotted IPv4 address");
  EXPECT_EQ(parse_listen_address("127.0.0.1:70000").status().message(), "metrics_listen: port '70000' is not 0..65535");
  EXPECT_EQ(parse_listen_address("127.0.0.1:9x").status().message(), "metrics_listen: port '9x' is not 0..65535");
  auto ok = parse_listen_address("127.0.0.1:9464");
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(ok->host, "127.0.0.1");
  EXPECT_EQ(ok->port, 9464);
}

}  // namespace
}  // namespace curbside::service
