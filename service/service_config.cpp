#include "curbside/service/service_config.hpp"

#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "curbside/dds/dds_environment.hpp"
#include "curbside/idl/curbside.h"
#include "curbside/service/metrics_endpoint.hpp"

namespace curbside::service {
namespace {

using nlohmann::json;

Status type_error(const std::string& where, const std::string& key, const char* expected) {
  return invalid_argument(where + ": " + key + ": expected " + expected);
}

Status read_int(const json& v, const std::string& where, const std::string& key, int& out) {
  if (!v.is_number_integer()) return type_error(where, key, "an integer");
  const auto x = v.get<long long>();
  if (x < INT32_MIN || x > INT32_MAX) return invalid_argument(where + ": " + key + ": out of range");
  out = static_cast<int>(x);
  return Status::ok_status();
}

Status read_string(const json& v, const std::string& where, const std::string& key, std::string& out) {
  if (!v.is_string()) return type_error(where, key, "a string");
  out = v.get<std::string>();
  return Status::ok_status();
}

Status check_range(const char* key, int value, int lo, int hi) {
  if (value < lo || value > hi) {
    return invalid_argument(std::string(key) + ": " + std::to_string(value) + " is outside " + std::to_string(lo) +
                            ".." + std::to_string(hi));
  }
  return Status::ok_status();
}

}  // namespace

Status apply_config_json(const std::string& text, const std::string& where, ServiceConfig& cfg) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    return invalid_argument(where + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) return invalid_argument(where + ": the top level must be an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    const json& v = it.value();
    Status s;
    if (k == "model")
      s = read_string(v, where, k, cfg.model);
    else if (k == "perception_model")
      s = read_string(v, where, k, cfg.perception_model);
    else if (k == "profile")
      s = read_string(v, where, k, cfg.profile);
    else if (k == "qos")
      s = read_string(v, where, k, cfg.qos);
    else if (k == "participant_profile")
      s = read_string(v, where, k, cfg.participant_profile);
    else if (k == "domain")
      s = read_int(v, where, k, cfg.domain);
    else if (k == "instance_id")
      s = read_string(v, where, k, cfg.instance_id);
    else if (k == "workers")
      s = read_int(v, where, k, cfg.workers);
    else if (k == "max_batch")
      s = read_int(v, where, k, cfg.max_batch);
    else if (k == "max_delay_us")  // removed in 0.2: refused by name, so an old config says why it stopped
      s = invalid_argument(where +
                           ": max_delay_us: no longer a setting (a worker no longer waits for more frames: "
                           "batches form under load); delete the key");
    else if (k == "queue_capacity")
      s = read_int(v, where, k, cfg.queue_capacity);
    else if (k == "deadline_ms")
      s = read_int(v, where, k, cfg.deadline_ms);
    else if (k == "drain_timeout_ms")
      s = read_int(v, where, k, cfg.drain_timeout_ms);
    else if (k == "status_period_ms")
      s = read_int(v, where, k, cfg.status_period_ms);
    else if (k == "max_vehicles")
      s = read_int(v, where, k, cfg.max_vehicles);
    else if (k == "max_vehicles_per_writer")
      s = read_int(v, where, k, cfg.max_vehicles_per_writer);
    else if (k == "vehicle_idle_ms")
      s = read_int(v, where, k, cfg.vehicle_idle_ms);
    else if (k == "max_observed_vehicles")
      s = read_int(v, where, k, cfg.max_observed_vehicles);
    else if (k == "max_seq_jump")
      s = read_int(v, where, k, cfg.max_seq_jump);
    else if (k == "max_stamp_age_ms")
      s = read_int(v, where, k, cfg.max_stamp_age_ms);
    else if (k == "max_stamp_skew_ms")
      s = read_int(v, where, k, cfg.max_stamp_skew_ms);
    else if (k == "ownership_strength")
      s = read_int(v, where, k, cfg.ownership_strength);
    else if (k == "features_topic")
      s = read_string(v, where, k, cfg.features_topic);
    else if (k == "observations_topic")
      s = read_string(v, where, k, cfg.observations_topic);
    else if (k == "features_reader_profile")
      s = read_string(v, where, k, cfg.features_reader_profile);
    else if (k == "intent_topic")
      s = read_string(v, where, k, cfg.intent_topic);
    else if (k == "status_topic")
      s = read_string(v, where, k, cfg.status_topic);
    else if (k == "control_topic")
      s = read_string(v, where, k, cfg.control_topic);
    else if (k == "ros2_intent_topic")
      s = read_string(v, where, k, cfg.ros2_intent_topic);
    else if (k == "metrics_listen")
      s = read_string(v, where, k, cfg.metrics_listen);
    else if (k == "ros2_mirror") {
      if (!v.is_boolean()) return type_error(where, k, "true or false");
      cfg.ros2_mirror = v.get<bool>();
    } else if (k == "pin_workers") {
      if (!v.is_boolean()) return type_error(where, k, "true or false");
      cfg.pin_workers = v.get<bool>();
    } else if (k == "partitions") {
      if (!v.is_array()) return type_error(where, k, "an array of strings");
      cfg.partitions.clear();
      for (size_t i = 0; i < v.size(); ++i) {
        if (!v[i].is_string()) return type_error(where, k + "[" + std::to_string(i) + "]", "a string");
        cfg.partitions.push_back(v[i].get<std::string>());
      }
    } else {
      return invalid_argument(where + ": unknown key '" + k + "'");
    }
    CURBSIDE_RETURN_IF_ERROR(s);
  }
  return Status::ok_status();
}

Status validate(const ServiceConfig& c) {
  if (c.model.empty()) return invalid_argument("model: required (a model bundle directory; --model DIR)");
  if (c.profile.empty()) {
    return invalid_argument("profile: required (a DDS profile XML; --profile FILE or CURBSIDE_DDS_PROFILE)");
  }
  CURBSIDE_RETURN_IF_ERROR(check_range("domain", c.domain, 0, 232));
  CURBSIDE_RETURN_IF_ERROR(check_range("workers", c.workers, 1, static_cast<int>(msg::MAX_WORKERS)));
  CURBSIDE_RETURN_IF_ERROR(check_range("max_batch", c.max_batch, static_cast<int>(msg::MAX_PEDESTRIANS), 4096));
  CURBSIDE_RETURN_IF_ERROR(check_range("queue_capacity", c.queue_capacity, 2, 65536));
  CURBSIDE_RETURN_IF_ERROR(check_range("deadline_ms", c.deadline_ms, 0, 3600000));
  CURBSIDE_RETURN_IF_ERROR(check_range("drain_timeout_ms", c.drain_timeout_ms, 0, 600000));
  CURBSIDE_RETURN_IF_ERROR(check_range("status_period_ms", c.status_period_ms, 10, 60000));
  CURBSIDE_RETURN_IF_ERROR(check_range("max_vehicles", c.max_vehicles, 1, 1 << 20));
  CURBSIDE_RETURN_IF_ERROR(check_range("max_vehicles_per_writer", c.max_vehicles_per_writer, 0, c.max_vehicles));
  CURBSIDE_RETURN_IF_ERROR(check_range("vehicle_idle_ms", c.vehicle_idle_ms, 100, 3600000));
  // Above max_vehicles it changes nothing (the table bounds it), so the default fits any table.
  CURBSIDE_RETURN_IF_ERROR(check_range("max_observed_vehicles", c.max_observed_vehicles, 0, 1 << 20));
  CURBSIDE_RETURN_IF_ERROR(check_range("max_seq_jump", c.max_seq_jump, 1, 1 << 30));
  CURBSIDE_RETURN_IF_ERROR(check_range("max_stamp_age_ms", c.max_stamp_age_ms, 1, 86400000));
  CURBSIDE_RETURN_IF_ERROR(check_range("max_stamp_skew_ms", c.max_stamp_skew_ms, 0, 86400000));
  if (c.deadline_ms > c.max_stamp_age_ms) {
    return invalid_argument("deadline_ms: " + std::to_string(c.deadline_ms) + " is above max_stamp_age_ms (" +
                            std::to_string(c.max_stamp_age_ms) + "): frames would be refused before they could expire");
  }
  if (c.ownership_strength < -1) {
    return invalid_argument("ownership_strength: " + std::to_string(c.ownership_strength) +
                            " is outside 0..2147483647 (-1 or absent: SHARED ownership)");
  }
  if (c.instance_id.empty() || c.instance_id.size() > msg::MAX_NAME_CHARS) {
    return invalid_argument("instance_id: must be 1.." + std::to_string(msg::MAX_NAME_CHARS) + " characters");
  }
  const std::pair<const char*, const std::string*> topics[] = {
      {"features_topic", &c.features_topic}, {"observations_topic", &c.observations_topic},
      {"intent_topic", &c.intent_topic},     {"status_topic", &c.status_topic},
      {"control_topic", &c.control_topic},   {"ros2_intent_topic", &c.ros2_intent_topic}};
  for (const auto& [key, value] : topics) {
    if (value->empty()) return invalid_argument(std::string(key) + ": must not be empty");
  }
  if (!c.metrics_listen.empty()) {
    auto address = parse_listen_address(c.metrics_listen);
    if (!address) return address.status();
  }
  return Status::ok_status();
}

Result<ServiceConfig> load_service_config(int argc, const char* const* argv, LoadOutcome* outcome) {
  auto fail = [&](int code, const std::string& message) -> Status {
    if (outcome) *outcome = LoadOutcome{code, message};
    return invalid_argument(message);
  };

  ServiceConfig cfg;
  cfg.instance_id = "curbsided-" + std::to_string(::getpid());

  // 1. Environment (the test and demo harness pins profile, domain and the loopback policy).
  auto env = dds::DdsEnvironment::from_env();
  if (!env) return fail(2, env.status().message());
  cfg.profile = env->profile_file;
  cfg.qos = env->qos_file;
  cfg.domain = env->domain_id;
  if (!env->participant_profile.empty()) cfg.participant_profile = env->participant_profile;
  cfg.require_loopback = env->require_loopback;

  // 2. Command line, parsed first so --config is known; its values are applied after the file.
  CLI::App app{"curbsided: pedestrian crossing-intent inference service over DDS (service/README.md)"};
  std::string config_file, model, perception_model, profile, qos, instance_id, features_reader_profile, metrics_listen;
  int domain = -1, workers = -1, max_batch = -1, queue_capacity = -1, deadline_ms = -1;
  int drain_timeout_ms = -1, status_period_ms = -1, ownership_strength = -1;
  int max_vehicles = -1, max_vehicles_per_writer = -1, vehicle_idle_ms = -1, max_seq_jump = -1;
  int max_observed_vehicles = -1;
  int max_stamp_age_ms = -1, max_stamp_skew_ms = -1;
  bool mirror = false;
  app.add_option("--config", config_file, "JSON config file (keys = the option names with '_')");
  app.add_option("--model", model, "model bundle directory (required, here or in the config)");
  auto* perception_opt =
      app.add_option("--perception-model", perception_model,
                     "bundle for vehicles that send no descriptions and no driving decisions (\"\": none)");
  app.add_option("--profile", profile, "DDS participant/transport profile XML");
  app.add_option("--qos", qos, "DDS QoS profile XML (default: qos.xml beside --profile)");
  app.add_option("--domain", domain, "DDS domain id");
  app.add_option("--instance-id", instance_id, "service instance id (status key)");
  app.add_option("--workers", workers, "inference worker threads (default: one per core)");
  app.add_option("--max-batch", max_batch, "max pedestrians per engine call (>= 64)");
  app.add_option("--queue-capacity", queue_capacity, "frames queued per worker");
  app.add_option("--deadline-ms", deadline_ms, "frames older than this at dequeue are EXPIRED (0: off)");
  app.add_option("--drain-timeout-ms", drain_timeout_ms, "longest drain on SIGTERM");
  app.add_option("--status-period-ms", status_period_ms, "status sample period");
  app.add_option("--max-vehicles", max_vehicles, "vehicles in the table at once");
  app.add_option("--max-vehicles-per-writer", max_vehicles_per_writer, "vehicles one features writer may hold");
  app.add_option("--vehicle-idle-ms", vehicle_idle_ms, "evict a vehicle silent this long");
  app.add_option("--max-observed-vehicles", max_observed_vehicles,
                 "vehicles with a track history (observations) at once");
  app.add_option("--max-seq-jump", max_seq_jump, "largest frame_seq step accepted from a vehicle");
  app.add_option("--max-stamp-age-ms", max_stamp_age_ms, "oldest source_stamp_ns accepted");
  app.add_option("--max-stamp-skew-ms", max_stamp_skew_ms, "furthest source_stamp_ns ahead of this clock accepted");
  auto* strength_opt = app.add_option("--ownership-strength", ownership_strength,
                                      "EXCLUSIVE ownership of curbside/intent with this strength (HA; default SHARED)");
  // Opt-in (issue 27): the mirror doubles every intent write. --no-ros2-mirror overrides a file's true.
  auto* mirror_opt = app.add_flag("--ros2-mirror,!--no-ros2-mirror", mirror,
                                  "also publish the unkeyed ROS 2 mirror topic (default off)");
  bool pin = true;
  auto* pin_opt = app.add_flag("--pin-workers,!--no-pin-workers", pin,
                               "each worker on its own CPU of the process's affinity mask (default on)");
  app.add_option("--metrics-listen", metrics_listen, "serve /metrics and /healthz on HOST:PORT (port 0: any free)");
  app.add_option("--features-reader-profile", features_reader_profile, "QoS profile of the features reader");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    if (outcome) *outcome = LoadOutcome{0, app.help()};
    return not_found("help");
  } catch (const CLI::ParseError& e) {
    return fail(2, std::string("curbsided: ") + e.what());
  }

  // 3. Config file.
  if (!config_file.empty()) {
    std::ifstream in(config_file);
    if (!in) return fail(1, "curbsided: " + config_file + ": cannot open");
    std::stringstream text;
    text << in.rdbuf();
    Status s = apply_config_json(text.str(), config_file, cfg);
    if (!s.ok()) return fail(1, "curbsided: " + s.message());
    cfg.config_file = config_file;
  }
  const std::string env_qos = env->qos_file;

  // 4. Command-line overrides.
  if (!model.empty()) cfg.model = model;
  if (perception_opt->count() > 0) cfg.perception_model = perception_model;
  if (!profile.empty()) cfg.profile = profile;
  if (!qos.empty()) cfg.qos = qos;
  if (!instance_id.empty()) cfg.instance_id = instance_id;
  if (domain >= 0) cfg.domain = domain;
  if (workers >= 0) cfg.workers = workers;
  if (max_batch >= 0) cfg.max_batch = max_batch;
  if (queue_capacity >= 0) cfg.queue_capacity = queue_capacity;
  if (deadline_ms >= 0) cfg.deadline_ms = deadline_ms;
  if (drain_timeout_ms >= 0) cfg.drain_timeout_ms = drain_timeout_ms;
  if (status_period_ms >= 0) cfg.status_period_ms = status_period_ms;
  if (max_vehicles >= 0) cfg.max_vehicles = max_vehicles;
  if (max_vehicles_per_writer >= 0) cfg.max_vehicles_per_writer = max_vehicles_per_writer;
  if (vehicle_idle_ms >= 0) cfg.vehicle_idle_ms = vehicle_idle_ms;
  if (max_observed_vehicles >= 0) cfg.max_observed_vehicles = max_observed_vehicles;
  if (max_seq_jump >= 0) cfg.max_seq_jump = max_seq_jump;
  if (max_stamp_age_ms >= 0) cfg.max_stamp_age_ms = max_stamp_age_ms;
  if (max_stamp_skew_ms >= 0) cfg.max_stamp_skew_ms = max_stamp_skew_ms;
  if (strength_opt->count() > 0) cfg.ownership_strength = ownership_strength;
  if (mirror_opt->count() > 0) cfg.ros2_mirror = mirror;
  if (pin_opt->count() > 0) cfg.pin_workers = pin;
  if (!metrics_listen.empty()) cfg.metrics_listen = metrics_listen;
  if (!features_reader_profile.empty()) cfg.features_reader_profile = features_reader_profile;

  // A profile given without a QoS file gets the qos.xml beside it.
  if (!cfg.profile.empty() && (cfg.qos.empty() || (!profile.empty() && qos.empty() && cfg.qos == env_qos))) {
    cfg.qos = dds::DdsEnvironment::default_qos_file(cfg.profile);
  }
  if (cfg.workers == 0) {
    const unsigned cores = std::thread::hardware_concurrency();
    cfg.workers = static_cast<int>(std::clamp<unsigned>(cores == 0 ? 1 : cores, 1, msg::MAX_WORKERS));
  }
  const std::string prefix =
      cfg.config_file.empty() ? "curbsided: " : "curbsided: " + cfg.config_file + " / command line: ";
  Status v = validate(cfg);
  if (!v.ok()) return fail(2, prefix + v.message());
  return cfg;
}

}  // namespace curbside::service
