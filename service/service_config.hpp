// ServiceConfig: every setting of curbsided in one struct, filled by ONE loader from (in order)
// the built-in defaults below, the CURBSIDE_DDS_* environment, a JSON config file and the
// command line. service/README.md documents the file format; every key has the name of its field.
//   LoadOutcome outcome;
//   auto cfg = load_service_config(argc, argv, &outcome);   // Result<ServiceConfig>; errors name the key
//   if (!cfg) { fprintf(stderr, "%s\n", outcome.message.c_str()); return outcome.exit_code; }
// Thread safety: plain values.
#pragma once

#include <string>
#include <vector>

#include "curbside/base/status.hpp"

namespace curbside::service {

// Shed notices per frame slot: each worker preallocates queue_capacity x this many ShedNotices
// (~100 bytes each), the reserved path that answers frames shed at intake OVERLOADED while all
// its slots are in use (service/README.md, "Overload").
inline constexpr int kShedNoticesPerSlot = 4;

struct ServiceConfig {
  std::string config_file;  // where the file settings came from ("" = none)
  std::string model;        // model bundle directory (required)
  // The bundle for observation frames with no annotator input (service/perception_routing.hpp);
  // "" = none. It must share `model`'s schema and extractor state.
  std::string perception_model;
  std::string profile;  // DDS participant/transport XML (default: $CURBSIDE_DDS_PROFILE)
  std::string qos;      // QoS XML (default: qos.xml beside `profile`)
  std::string participant_profile = "curbside_loopback";
  int domain = 0;                       // DDS domain id (default: $CURBSIDE_DDS_DOMAIN or 0)
  bool require_loopback = false;        // refuse a non-loopback participant ($CURBSIDE_REQUIRE_LOOPBACK=1)
  std::string instance_id;              // key of the status topic (default: "curbsided-<pid>")
  std::vector<std::string> partitions;  // DDS partitions (sharding, deploy issue)

  int workers = 0;              // inference threads; 0 = one per core (clamped to 1..MAX_WORKERS)
  int max_batch = 64;           // pedestrians per engine call; >= MAX_PEDESTRIANS so any frame fits
  int queue_capacity = 64;      // frames queued per worker (preallocated slots)
                                // (+ kShedNoticesPerSlot x this many shed notices: see above)
  int deadline_ms = 100;        // older than this (source stamp) at dequeue -> EXPIRED; 0 = off
  int drain_timeout_ms = 2000;  // SIGTERM: longest time spent answering queued frames
  int status_period_ms = 1000;  // status sample period
  // Intake limits (docs/idl.md, "Limits"): what a peer on the bus may claim.
  int max_vehicles = 2048;          // vehicles in the table at once; a new one beyond is refused
  int max_vehicles_per_writer = 0;  // vehicles one features DataWriter may hold; 0 = half of max_vehicles
  int vehicle_idle_ms = 5000;       // a vehicle silent this long is evicted (unregistered on intent)
  int max_observed_vehicles = 256;  // vehicles with a track history (0.9 MB each) at once; 0 = no observations
  int max_seq_jump = 1000;          // frame_seq further than this from the vehicle's last: INVALID_ARGUMENT
  int max_stamp_age_ms = 10000;     // source_stamp_ns older than this: INVALID_ARGUMENT (0 always is)
  int max_stamp_skew_ms = 1000;     // source_stamp_ns further ahead of our clock: INVALID_ARGUMENT
  bool ros2_mirror = false;         // also publish the unkeyed ROS 2 mirror of intent (opt-in: it doubles every write)
  bool pin_workers = true;          // each worker on its own CPU of the process's mask (with 2+ workers and CPUs)
  // High availability (docs/deploy.md (High availability)): -1 = SHARED ownership of curbside/intent (one instance
  // per shard; every reader matches). >= 0 = EXCLUSIVE ownership with this strength: replicas of
  // a shard (primary high, standby low) all answer, a reader keeps only the strongest live
  // writer's answers per vehicle, and only EXCLUSIVE readers (curbside_intent_reader_exclusive)
  // match. The mirror stays SHARED.
  int ownership_strength = -1;
  std::string metrics_listen;  // "HOST:PORT" of the /metrics + /healthz server; "" = off

  // QoS profile names in `qos` (the bounds of the DDS histories, i.e. the service's memory).
  std::string features_reader_profile = "curbside_features_reader";
  std::string features_topic = "curbside/features";
  std::string observations_topic = "curbside/observations";  // read with features_reader_profile too
  std::string intent_topic = "curbside/intent";
  std::string status_topic = "curbside/status";
  std::string control_topic = "curbside/control";
  std::string ros2_intent_topic = "rt/curbside/intent";
};

// Exit code for a loader error: 0 for --help (status code ok is never returned as an error, so
// --help comes back as not_found with the help text as message), 2 for a bad argument or value,
// 1 for an unreadable or unparsable file.
struct LoadOutcome {
  int exit_code = 0;    // meaningful when !config
  std::string message;  // help text or the error line
};

// Parses argv (CLI11): --config FILE --model DIR --perception-model DIR --profile FILE --qos FILE --domain N --workers
// N
// --max-batch N --queue-capacity N --deadline-ms N --drain-timeout-ms N
// --status-period-ms N --max-vehicles N --max-vehicles-per-writer N --vehicle-idle-ms N --max-seq-jump N
// --max-stamp-age-ms N --max-stamp-skew-ms N --instance-id S --metrics-listen HOST:PORT --ownership-strength N
// --ros2-mirror / --no-ros2-mirror --pin-workers / --no-pin-workers --help. On failure returns the exit code and the
// message to print.
[[nodiscard]] Result<ServiceConfig> load_service_config(int argc, const char* const* argv, LoadOutcome* outcome);

// Applies a parsed JSON config file over `cfg` (unknown keys and wrong types are errors naming the
// key, prefixed with `where`).
[[nodiscard]] Status apply_config_json(const std::string& text, const std::string& where, ServiceConfig& cfg);

// Range and consistency checks; the message names the key ("workers: 40 is outside 1..16").
[[nodiscard]] Status validate(const ServiceConfig& cfg);

}  // namespace curbside::service
