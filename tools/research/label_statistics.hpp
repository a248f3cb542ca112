// Label statistics of a PSI-style ground truth, for calibrating the synthetic presets against
// the real val GT (docs/data.md "Real vs synthetic"): segments per video, samples per segment,
// class balance, label changes within a segment, spread of the soft labels.
//   auto real = statistics_of_gt_file(shared + "/psi/data/val_intent_gt.json");
//   auto synth = statistics_of_sidecar(root + "/synthetic_truth.json", "val");
//   std::cout << format_side_by_side(*real, *synth);
// Thread safety: pure functions.
#pragma once

#include <array>
#include <map>
#include <string>

#include "curbside/base/status.hpp"

namespace curbside::data::synth {

struct LabelStatistics {
  int videos = 0, segments = 0, samples = 0, positives = 0;
  int max_segments_per_video = 0;
  double mean_samples_per_segment = 0, median_samples_per_segment = 0;
  int min_samples_per_segment = 0, max_samples_per_segment = 0;
  int label_changes = 0;  // consecutive samples of a segment with different labels
  int segments_with_change = 0;
  int soft_label_half = 0;               // samples with soft label exactly 0.5
  std::array<int, 11> soft_histogram{};  // soft label rounded to 0.0, 0.1, ..., 1.0
};

// video -> segment -> label frame -> (label, soft label)
using LabelTable = std::map<std::string, std::map<std::string, std::map<int, std::pair<int, double>>>>;

LabelStatistics compute_label_statistics(const LabelTable& table);
// The official GT format (FORMAT.md §9.1): video -> track -> frame -> {intent, intent_prob}.
[[nodiscard]] Result<LabelStatistics> statistics_of_gt_file(const std::string& path);
// The curbside-synth sidecar, restricted to one split's normal-family videos (the shifted family
// is a deliberate change of the generative model, so it is not what is calibrated).
[[nodiscard]] Result<LabelStatistics> statistics_of_sidecar(const std::string& path, const std::string& split);
std::string format_side_by_side(const LabelStatistics& real, const LabelStatistics& synth);

}  // namespace curbside::data::synth
