// Reads a PSI 1.0/2.0 annotation tree (FORMAT.md §1) into a PsiDataset: cv_annotation.json,
// pedestrian_intent.json and driving_decision.json per video, plus the split file. Each file is
// parsed once. When only key-frame cognitive files exist the official extension is applied
// (data/psi_extension.hpp); segments and windows follow the baseline (data/psi_segments.hpp).
//   ReaderOptions opt; opt.skip_bad = true;
//   Result<PsiDataset> ds = read_psi_tree("/data/PSI", opt);
//   for (const SkippedVideo& s : ds->skipped) std::cerr << s.video << ": " << s.reason << "\n";
// Thread safety: read_psi_tree may use several threads internally; calls are independent.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "curbside/base/status.hpp"
#include "curbside/data/psi_sample.hpp"

namespace curbside::data {

struct ReaderOptions {
  // The split file; empty: the first of <tree>/splits/PSI2_split.json, <tree>/splits/PSI1_split.json
  // for the trees PSI2.0_TrainVal, PSI2.0_Test, PSI1.0 and ROOT itself.
  std::string split_file;
  // Which split lists to read (videos of other splits are not opened).
  std::vector<Split> splits = {Split::train, Split::val, Split::test};
  // Skip a video with a bad or missing file and list it in PsiDataset::skipped, instead of
  // failing the whole read.
  bool skip_bad = false;
  // Re-run the extension from cognitive_annotation_key_frame even where
  // cognitive_annotation_extended files exist.
  bool force_key_frame_extension = false;
  int train_stride = 1;  // max(1, int((1 - 0.9) * 15)) = 1 (FORMAT.md §6.1)
  int eval_stride = 1;   // val/test overlap 1 -> 0 -> clamped to 1
  int threads = 1;       // videos read in parallel
  // Called after each video (from any reader thread, serialised): done, total, video name.
  std::function<void(size_t, size_t, const std::string&)> progress;
};

// Errors name the file relative to `root` and the JSON path, e.g.
// "PSI2.0_TrainVal/annotations/cognitive_annotation_key_frame/video_0003/pedestrian_intent.json:
//  pedestrians.track_1.cognitive_annotations.nlp_vid_1_uid_2.intent[4]: unknown intent 'crosss'".
[[nodiscard]] Result<PsiDataset> read_psi_tree(const std::string& root, const ReaderOptions& options = {});

// One video from an annotations directory (the folder holding cv_annotation/ and
// cognitive_annotation_*). `shown_prefix` is prepended to file names in error messages.
[[nodiscard]] Result<PsiVideo> read_psi_video(const std::string& annotations_dir, const std::string& video,
                                              const std::string& shown_prefix, bool force_key_frame_extension = false);

// The official split file: video name -> split. Errors name the file and the JSON path.
[[nodiscard]] Result<std::vector<std::pair<std::string, Split>>> read_split_file(const std::string& path,
                                                                                 const std::string& shown);

}  // namespace curbside::data
