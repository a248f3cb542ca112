// Live decisions: the planner's JSON-lines log (`curbside-planner --format json`) of a live
// replay (`curbside-replay --observations --manifest M`) laid onto a feature split's windows, so
// the same scorer reads what the planner did live. The manifest maps (vehicle, frame_seq) to
// (video, frame index f); the answer for that frame is for the windows whose last observed frame
// is f, i.e. label frame f + 1, and its pedestrian `track` is the segment's track id (the N of
// "track_N" / "track_N-k"). Every window of a replayed frame gets one outcome, so a window not
// answered in time is counted, never dropped (docs/planning.md, "Live scoring"):
//   answered       an OK answer with this pedestrian, fresh, no fallback: the planner's policy
//                  action and rule from the log
//   expired / shed / invalid / other_status   a non-OK frame status (EXPIRED, OVERLOADED,
//                  INVALID_ARGUMENT, any other): YIELD under frame_status, as the planner does
//   service_down / service_state   the planner's frame-level fallback was in force: YIELD
//   stale          the answer arrived more than the policy's stale_ms after the observation
//                  was sent (latency_us): YIELD under stale
//   no_answer      no decision line for the frame, or an OK one without this pedestrian:
//                  YIELD under `no_answer` (the stale fallback's action when answers stop)
// Windows of frames the replay never sent are `not_sent` and left out of the live table.
//   auto m = read_replay_manifest("manifest.csv");                     // Result<ReplayManifestRows>
//   auto live = read_live_decisions("planner.jsonl", *m, dataset.split("test"), thresholds);
// Thread safety: immutable values and pure functions.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "curbside/base/status.hpp"
#include "curbside/clients/planner_policy.hpp"
#include "curbside/data/feature_dataset.hpp"
#include "curbside/planning/decision_tally.hpp"

namespace curbside::planning {

struct ReplayManifestRow {
  uint32_t vehicle = 0;
  uint64_t frame_seq = 0;
  std::string video;
  int64_t frame_index = 0;  // the video's own frame id (last observed frame of the answered windows)
};
using ReplayManifestRows = std::vector<ReplayManifestRow>;

// not_found for a missing file; invalid_argument naming the line for a bad header or cell.
[[nodiscard]] Result<ReplayManifestRows> read_replay_manifest(const std::string& path);

enum class LiveOutcome : int {
  answered = 0,
  no_answer,
  expired,
  shed,
  invalid,
  other_status,
  stale,
  service_down,
  service_state,
  not_sent,
};
inline constexpr int kNumLiveOutcomes = static_cast<int>(LiveOutcome::not_sent) + 1;
[[nodiscard]] const char* to_string(LiveOutcome o) noexcept;  // "answered", "no_answer", ...

// The scorer's rule index of a window answered by no line: after client::Rule's values.
inline constexpr int kNoAnswerRule = client::kNumRules;
[[nodiscard]] std::vector<std::string> live_rule_names();  // policy_rule_names() + "no_answer"

struct LiveWindow {
  LiveOutcome outcome = LiveOutcome::not_sent;
  FrameDecision decision;  // what the planner did at the window's label frame (YIELD unless answered)
  float p_cal = 0;         // the served p_cal (answered, stale and fallback windows)
  // Every observed frame of the window has a decision line. A frame without one may never have
  // reached the service (a history that overflowed while it was behind), and then the service
  // built the window over a gap: its answer need not equal offline's (eval-live's parity).
  bool history_answered = true;
};

struct LiveDecisions {
  std::vector<LiveWindow> windows;  // one per window of the split, split row order
  std::array<int64_t, kNumLiveOutcomes> outcomes{};
  int64_t frames_sent = 0;                        // manifest rows of this split's videos
  int64_t frames_answered = 0;                    // of those, with a decision line
  int64_t unmatched_pedestrians = 0;              // answers for a (video, track, frame) with no window in the split
  std::map<std::string, int64_t> fallback_lines;  // the log's "fallback" transitions, by rule
};

// not_found for a missing log; invalid_argument naming the line for a decision line without
// its fields, an unknown action or rule, or a (vehicle, frame_seq) in the manifest twice.
[[nodiscard]] Result<LiveDecisions> read_live_decisions(const std::string& log_path, const ReplayManifestRows& manifest,
                                                        const data::FeatureSplit& split,
                                                        const client::PolicyThresholds& th);

}  // namespace curbside::planning
