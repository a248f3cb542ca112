// The Prometheus rendering: exact lines for known numbers, label escaping, and the format as
// Prometheus's own checker (`promtool check metrics`, Debian package prometheus) reads it.
#include "curbside/service/metrics_text.hpp"

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/run_command.hpp"

namespace curbside::service {
namespace {

msg::ServiceStatus sample_status() {
  msg::ServiceStatus s;
  s.instance_id("svc-\"east\"\\1");
  s.state(msg::STATE_DEGRADED);
  s.stamp_ns(1'700'000'000'500'000'000ULL);
  s.model().name("bundle");
  s.model().weights_sha256("ab12");
  s.received(1234);
  s.answered(1230);
  s.invalid(3);
  s.expired(2);
  s.shed(7);
  s.internal(5);
  s.skipped(11);
  s.undecodable(12);
  s.refused_vehicles(13);
  s.evicted_vehicles(14);
  s.publish_failures(15);
  s.active_vehicles(16);
  s.reloads(1);
  s.reload_failures(4);
  s.queue_depth(5);
  s.features_publishers(3);
  s.workers().resize(2);
  s.workers()[0].utilisation(0.25f);
  s.workers()[0].frames(600);
  s.workers()[0].batches(100);
  s.workers()[1].utilisation(0.5f);
  s.workers()[1].frames(630);
  s.workers()[1].batches(90);
  s.end_to_end_latency().p99_us(2500.0f);
  s.end_to_end_latency().max_us(4096.0f);
  return s;
}

bool has_line(const std::string& text, const std::string& line) {
  return text.find("\n" + line + "\n") != std::string::npos;
}

TEST(MetricsText, CountersGaugesAndQuantilesCarryTheStatusNumbers) {
  const std::string m = "\n" + render_prometheus_metrics(sample_status());
  EXPECT_TRUE(has_line(m, "curbside_frames_received_total 1234")) << m;
  EXPECT_TRUE(has_line(m, "curbside_frames_answered_total 1230"));
  EXPECT_TRUE(has_line(m, "curbside_frames_invalid_total 3"));
  EXPECT_TRUE(has_line(m, "curbside_frames_expired_total 2"));
  EXPECT_TRUE(has_line(m, "curbside_frames_shed_total 7"));
  EXPECT_TRUE(has_line(m, "curbside_frames_internal_total 5"));
  EXPECT_TRUE(has_line(m, "curbside_frames_skipped_total 11"));
  EXPECT_TRUE(has_line(m, "curbside_samples_undecodable_total 12"));
  EXPECT_TRUE(has_line(m, "curbside_frames_refused_vehicle_total 13"));
  EXPECT_TRUE(has_line(m, "curbside_vehicles_evicted_total 14"));
  EXPECT_TRUE(has_line(m, "curbside_publish_failures_total 15"));
  EXPECT_TRUE(has_line(m, "curbside_vehicles_active 16"));
  EXPECT_TRUE(has_line(m, "curbside_model_reloads_total 1"));
  EXPECT_TRUE(has_line(m, "curbside_model_reload_failures_total 4"));
  EXPECT_TRUE(has_line(m, "curbside_queue_depth_frames 5"));
  EXPECT_TRUE(has_line(m, "curbside_features_publishers 3"));
  EXPECT_TRUE(has_line(m, "curbside_status_timestamp_seconds 1700000000.5"));
  EXPECT_TRUE(has_line(m, "curbside_state{state=\"DEGRADED\"} 1"));
  EXPECT_TRUE(has_line(m, "curbside_state{state=\"READY\"} 0"));
  EXPECT_TRUE(has_line(m, "curbside_worker_utilisation_ratio{worker=\"1\"} 0.5"));
  EXPECT_TRUE(has_line(m, "curbside_worker_frames_total{worker=\"0\"} 600"));
  EXPECT_TRUE(has_line(m, "curbside_worker_batches_total{worker=\"1\"} 90"));
  EXPECT_TRUE(has_line(m, "curbside_latency_percentile_seconds{stage=\"end_to_end\",percentile=\"99\"} 0.0025"));
  EXPECT_TRUE(has_line(m, "curbside_latency_percentile_seconds{stage=\"end_to_end\",percentile=\"100\"} 0.004096"));
  EXPECT_TRUE(has_line(m, "# TYPE curbside_frames_received_total counter"));
}

TEST(MetricsText, LabelValuesAreEscaped) {
  const std::string m = render_prometheus_metrics(sample_status());
  EXPECT_NE(m.find("instance_id=\"svc-\\\"east\\\"\\\\1\""), std::string::npos) << m;
}

TEST(MetricsText, HealthIsOkOnlyWhileServing) {
  EXPECT_EQ(health_http_code(msg::STATE_READY), 200);
  EXPECT_EQ(health_http_code(msg::STATE_DEGRADED), 200);
  EXPECT_EQ(health_http_code(msg::STATE_STARTING), 503);
  EXPECT_EQ(health_http_code(msg::STATE_DRAINING), 503);
  EXPECT_EQ(health_http_code(msg::STATE_STOPPED), 503);
}

// promtool reads the exposition from stdin; its exit code is 0 only for a well-formed one.
TEST(MetricsText, PromtoolAcceptsTheExposition) {
  const std::string path = ::testing::TempDir() + "curbside_metrics.txt";
  {
    FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    const std::string m = render_prometheus_metrics(sample_status());
    std::fwrite(m.data(), 1, m.size(), f);
    std::fclose(f);
  }
  ASSERT_EQ(std::system("command -v promtool >/dev/null 2>&1"), 0)
      << "promtool not found: install the Debian package 'prometheus' (scripts/debian-packages.txt)";
  int rc = -1;
  const std::string out = curbside::testing::run_command("promtool check metrics < '" + path + "'", &rc);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_EQ(out, "") << "promtool reported problems (lint included):\n" << out;
}

}  // namespace
}  // namespace curbside::service
