// Reader of the synthetic generator's sidecar ROOT/synthetic_truth.json (written by
// synth/synth_tree.hpp): per sample the Bayes posterior p_label, per video the `shifted`
// (out-of-distribution) flag and which of its segments are bystanders (targets the ego does not
// react to; sidecars written before session 14 lack that list). Real PSI trees have no sidecar.
//   auto t = read_synthetic_truth(root);            // Result<std::optional<SyntheticTruth>>
//   if (t.ok() && *t) auto p = (*t)->p_label("video_0001", "track_1", 15);   // Result<double>
// Thread safety: immutable after reading; share const.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>

#include "curbside/base/status.hpp"

namespace curbside::data {

class SyntheticTruth {
 public:
  struct Video {
    std::string split;
    bool shifted = false;
    std::map<std::string, std::map<int, double>> p_label;  // track -> label frame -> p
    bool roles_known = false;                              // the video lists its bystander segments
    std::set<std::string> bystander_segments;              // keys of p_label
  };

  // not_found naming the missing video/track/frame: the sidecar must cover every sample.
  [[nodiscard]] Result<double> p_label(const std::string& video, const std::string& track, int frame) const;
  [[nodiscard]] Result<bool> shifted(const std::string& video) const;
  // Every video lists its bystander segments (false for an older sidecar, or one without videos).
  [[nodiscard]] bool has_roles() const noexcept;
  // not_found for an unknown video or segment; invalid_argument when the video lists no roles.
  [[nodiscard]] Result<bool> bystander(const std::string& video, const std::string& track) const;
  const std::map<std::string, Video>& videos() const noexcept { return videos_; }

  static Result<SyntheticTruth> parse(const std::string& path, const std::string& shown);

 private:
  std::string shown_;
  std::map<std::string, Video> videos_;
};

// nullopt when ROOT/synthetic_truth.json does not exist; an error when it exists but is bad.
[[nodiscard]] Result<std::optional<SyntheticTruth>> read_synthetic_truth(const std::string& root);

}  // namespace curbside::data
