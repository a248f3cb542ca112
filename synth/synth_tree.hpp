// Writes a complete synthetic PSI 2.0-style tree (FORMAT.md §1 layout) plus the ground-truth
// sidecar ROOT/synthetic_truth.json, from a preset and a seed. Same preset + seed => the same
// bytes.
//   SynthConfig cfg; cfg.preset = "tiny"; cfg.seed = 7;
//   Result<SynthSummary> s = write_synthetic_tree(cfg, "out/psi_synth");
// Thread safety: reentrant; concurrent calls must use different roots.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "curbside/base/status.hpp"
#include "curbside/synth/scene_model.hpp"
#include "curbside/synth/window_posterior.hpp"

namespace curbside::data::synth {

inline constexpr const char* kTruthFormat = "curbside-synthetic-truth-1";

struct SynthConfig {
  std::string preset = "tiny";  // tiny | psi2 | custom (with n_videos)
  int n_videos = 0;             // > 0 overrides the preset's video count (official proportions)
  uint64_t seed = 1;
  std::string shared_dir;  // CURBSIDE_SHARED_DIR, for psi2's real video names
};

struct PlannedVideo {
  VideoPlan plan;
  std::string split;  // train | val | test
};

// The video list of a configuration: names, splits and which videos are `shifted`.
[[nodiscard]] Result<std::vector<PlannedVideo>> plan_videos(const SynthConfig& cfg);

// A target track's segments as the baseline builds them (FORMAT.md §6.1): maximal runs of
// consecutive observed frames, the first frame after each gap dropped, runs of length > 16
// kept, named track_N or track_N-k.
struct Segment {
  std::string name;
  std::vector<int> frames;
};
std::vector<Segment> split_segments(int track_id, const std::vector<int>& observed_frames);

// The posterior of every sample window of one video, segment by segment: windows[w] observes
// segment.frames[w .. w+14] and is labelled at segment.frames[w+15]. The one place that walks a
// video's windows, for the sidecar and for bayes_scores alike.
struct SegmentTruth {
  const TargetTrack* track = nullptr;  // into `video`, which must outlive this
  Segment segment;
  std::vector<WindowTruth> windows;
};
std::vector<SegmentTruth> segment_truths(const FamilyParams& params, const SyntheticVideo& video,
                                         const EvidenceMask& mask = {});

struct SplitSummary {
  int videos = 0, segments = 0, samples = 0, positives = 0, shifted_samples = 0;
  double bayes_auc = 0;  // AUC of p_label against the PSI label
};
struct SynthSummary {
  std::vector<std::string> split_names;  // train, val, test
  std::vector<SplitSummary> splits;
  double seconds = 0;
};

[[nodiscard]] Result<SynthSummary> write_synthetic_tree(const SynthConfig& cfg, const std::string& root);

// The sampled videos of a configuration without writing anything (tests, statistics).
[[nodiscard]] Result<std::vector<SyntheticVideo>> sample_videos(const SynthConfig& cfg,
                                                                std::vector<PlannedVideo>* plan = nullptr);

// The posterior of every window of one split, with some evidence withheld (EvidenceMask: the
// cost of each source). With PosteriorFamily::normal, shifted videos are scored as if they were
// of the normal family: what a model that learned the normal scenes perfectly (reading every cue
// exactly) would output.
enum class TargetRole { any, ego_relevant, bystander };
enum class PosteriorFamily { own, normal };
struct WindowScores {
  std::vector<double> p_label;
  std::vector<int> label;
  std::vector<uint8_t> shifted, bystander;
  // AUC of p_label over the windows of one role (all of them for TargetRole::any).
  double auc(TargetRole role = TargetRole::any) const;
};
WindowScores bayes_scores(const std::vector<SyntheticVideo>& videos, const std::vector<PlannedVideo>& plan,
                          const std::string& split, const EvidenceMask& mask,
                          PosteriorFamily family = PosteriorFamily::own);
// bayes_scores(...).auc(role).
double bayes_auc(const std::vector<SyntheticVideo>& videos, const std::vector<PlannedVideo>& plan,
                 const std::string& split, const EvidenceMask& mask, TargetRole role = TargetRole::any);

}  // namespace curbside::data::synth
