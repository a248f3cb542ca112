#include "curbside/service/metrics_text.hpp"

#include "curbside/dds/enum_names.hpp"

#include <cmath>
#include <cstdio>
#include <string_view>

namespace curbside::service {
namespace {

constexpr msg::ServiceState kStates[] = {msg::STATE_STARTING, msg::STATE_READY, msg::STATE_DEGRADED,
                                         msg::STATE_DRAINING, msg::STATE_STOPPED};

// Label values escape backslash, double quote and newline (exposition format rules).
std::string escape_label(std::string_view v) {
  std::string out;
  out.reserve(v.size());
  for (char c : v) {
    if (c == '\\')
      out += "\\\\";
    else if (c == '"')
      out += "\\\"";
    else if (c == '\n')
      out += "\\n";
    else
      out += c;
  }
  return out;
}

std::string number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  // Counters print as exact integers; other values with 15 significant digits (what a double
  // holds exactly, and enough for a nanosecond stamp in seconds to the microsecond).
  char buf[64];
  if (v == std::floor(v) && std::fabs(v) < 1e15)
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

class Writer {
 public:
  void family(const char* name, const char* type, const char* help) {
    out_ += "# HELP ";
    out_ += name;
    out_ += ' ';
    out_ += help;
    out_ += "\n# TYPE ";
    out_ += name;
    out_ += ' ';
    out_ += type;
    out_ += '\n';
  }
  void sample(const char* name, const std::string& labels, double value) {
    out_ += name;
    if (!labels.empty()) out_ += "{" + labels + "}";
    out_ += ' ';
    out_ += number(value);
    out_ += '\n';
  }
  void single(const char* name, const char* type, const char* help, double value) {
    family(name, type, help);
    sample(name, "", value);
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

void percentiles(Writer& w, const char* stage, const msg::LatencyQuantiles& q) {
  const std::pair<const char*, float> points[] = {
      {"50", q.p50_us()}, {"90", q.p90_us()}, {"99", q.p99_us()}, {"99.9", q.p999_us()}, {"100", q.max_us()}};
  for (const auto& [percentile, value_us] : points) {
    w.sample("curbside_latency_percentile_seconds",
             std::string("stage=\"") + stage + "\",percentile=\"" + percentile + "\"",
             static_cast<double>(value_us) / 1e6);
  }
}

}  // namespace

int health_http_code(msg::ServiceState state) {
  return state == msg::STATE_READY || state == msg::STATE_DEGRADED ? 200 : 503;
}

std::string render_prometheus_metrics(const msg::ServiceStatus& s) {
  Writer w;
  w.family("curbside_info", "gauge", "Service instance and the model it serves (value is always 1).");
  w.sample("curbside_info",
           "instance_id=\"" + escape_label(s.instance_id().to_string()) + "\",model=\"" +
               escape_label(s.model().name().to_string()) + "\",weights_sha256=\"" +
               escape_label(s.model().weights_sha256().to_string()) + "\"",
           1);
  w.family("curbside_state", "gauge", "1 for the service's current state, 0 for the others.");
  for (auto st : kStates)
    w.sample("curbside_state", std::string("state=\"") + dds::service_state_name(st) + "\"", st == s.state() ? 1 : 0);
  w.single("curbside_status_timestamp_seconds", "gauge", "Wall-clock time of the status these numbers come from.",
           static_cast<double>(s.stamp_ns()) / 1e9);
  w.single("curbside_frames_received_total", "counter", "Feature frames taken from DDS.",
           static_cast<double>(s.received()));
  w.single("curbside_frames_answered_total", "counter",
           "Intent samples published, any status (publish failures excluded).", static_cast<double>(s.answered()));
  w.single("curbside_frames_invalid_total", "counter", "Frames answered INVALID_ARGUMENT.",
           static_cast<double>(s.invalid()));
  w.single("curbside_frames_expired_total", "counter", "Frames answered EXPIRED (older than deadline_ms at dequeue).",
           static_cast<double>(s.expired()));
  w.single("curbside_frames_shed_total", "counter",
           "Frames answered OVERLOADED (a newer frame of the vehicle was queued, or its worker's slots were full).",
           static_cast<double>(s.shed()));
  w.single("curbside_frames_internal_total", "counter",
           "Frames answered INTERNAL (the engine refused the batch or produced a non-finite output).",
           static_cast<double>(s.internal()));
  w.single("curbside_frames_skipped_total", "counter",
           "frame_seq gaps within max_seq_jump seen at intake (never received).", static_cast<double>(s.skipped()));
  w.single("curbside_samples_undecodable_total", "counter",
           "Samples dropped before decoding (encapsulation, truncation, garbage); never answered.",
           static_cast<double>(s.undecodable()));
  w.single("curbside_frames_refused_vehicle_total", "counter",
           "Frames of vehicles refused admission (table full, writer over its quota); never answered.",
           static_cast<double>(s.refused_vehicles()));
  w.single("curbside_vehicles_evicted_total", "counter", "Vehicles dropped after going silent or losing their writer.",
           static_cast<double>(s.evicted_vehicles()));
  w.single("curbside_publish_failures_total", "counter", "Answers the intent writer refused (not counted as answered).",
           static_cast<double>(s.publish_failures()));
  w.single("curbside_samples_middleware_dropped_total", "counter",
           "Features samples the DDS reader lost or rejected (oversize, history limits).",
           static_cast<double>(s.middleware_dropped()));
  w.single("curbside_intent_writer_rotations_total", "counter",
           "Intent DataWriters replaced before their instances ran out.",
           static_cast<double>(s.intent_writer_rotations()));
  w.single("curbside_vehicles_active", "gauge", "Vehicles in the service's table.",
           static_cast<double>(s.active_vehicles()));
  w.single("curbside_model_reloads_total", "counter", "Successful model reloads.", static_cast<double>(s.reloads()));
  w.single("curbside_model_reload_failures_total", "counter", "Rejected model bundles (the old model kept serving).",
           static_cast<double>(s.reload_failures()));
  w.single("curbside_queue_depth_frames", "gauge", "Frames queued across all workers.",
           static_cast<double>(s.queue_depth()));
  w.single("curbside_features_publishers", "gauge",
           "Feature publishers (DataWriters) the service's reader has matched.",
           static_cast<double>(s.features_publishers()));
  w.family("curbside_worker_utilisation_ratio", "gauge", "Busy fraction of each worker over the last status period.");
  for (size_t i = 0; i < s.workers().size(); ++i) {
    w.sample("curbside_worker_utilisation_ratio", "worker=\"" + std::to_string(i) + "\"", s.workers()[i].utilisation());
  }
  w.family("curbside_worker_frames_total", "counter", "Frames each worker processed.");
  for (size_t i = 0; i < s.workers().size(); ++i) {
    w.sample("curbside_worker_frames_total", "worker=\"" + std::to_string(i) + "\"",
             static_cast<double>(s.workers()[i].frames()));
  }
  w.family("curbside_worker_batches_total", "counter", "Engine calls each worker made.");
  for (size_t i = 0; i < s.workers().size(); ++i) {
    w.sample("curbside_worker_batches_total", "worker=\"" + std::to_string(i) + "\"",
             static_cast<double>(s.workers()[i].batches()));
  }
  // Percentiles of the service's own histograms since start. Not a Prometheus summary (the status
  // carries no sum or count), so a gauge with a `percentile` label; 100 is the maximum.
  w.family("curbside_latency_percentile_seconds", "gauge",
           "Latency percentiles since start: queue (intake to dequeue), inference (engine call), end_to_end (source "
           "stamp to publish).");
  percentiles(w, "queue", s.queue_latency());
  percentiles(w, "inference", s.inference_latency());
  percentiles(w, "end_to_end", s.end_to_end_latency());
  return w.take();
}

}  // namespace curbside::service
