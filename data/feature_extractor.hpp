// Computes the attention, positional and situational streams of curbside-features-3
// (feature_table.hpp) from one 15-frame window. Fitted state: the text embedding, fitted on
// the training split's descriptions only; state() / from_state() carry it into the bundle so a
// serving-side client computes bit-identical features. Two entry points share one arithmetic:
// extract(WindowView, ...) for a window of a PSI tree, and extract(WindowInputs, ...) for a
// window assembled elsewhere (the streaming extractor, data/streaming_extractor.hpp).
//   auto fx = FeatureExtractor::fit(dataset, Split::train, {});     // Result<FeatureExtractor>
//   FeatureExtractor::VideoCache cache = fx->prepare(dataset.videos[0]);
//   fx->extract(WindowView(dataset, window), cache, att, pos, sit);  // dims from fx->schema()
// Thread safety: a FeatureExtractor is immutable, share const; a VideoCache is immutable after
// prepare() and may be shared by threads extracting windows of that video; a Workspace and a
// WindowTextCache belong to one thread at a time.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "curbside/base/status.hpp"
#include "curbside/data/description_cues.hpp"
#include "curbside/data/psi_sample.hpp"
#include "curbside/data/text_embedding.hpp"
#include "curbside/model/feature_schema.hpp"

namespace curbside::data {

struct FeatureExtractorOptions {
  TextEmbeddingOptions text;  // dims = 32 by default
};

// One observed frame of a window, as the window's arithmetic reads it: pointers into storage
// the caller keeps alive for the call.
struct WindowFrame {
  std::optional<float> speed_kmh;        // non-finite values count as missing
  const DrivingVote* driving = nullptr;  // the frame's driving-decision votes (empty: none)
  int n_driving = 0;
  const RoadUser* objects = nullptr;  // every road user of the frame, the target included
  int n_objects = 0;
  // The frame's pedestrians and vehicles other than the target (count_road_users()).
  int n_other_pedestrians = 0;
  int n_other_vehicles = 0;
};

// Pedestrians and vehicles (car, bus, semi-truck, motorcycle and bicycle) among `objects`,
// leaving out the pedestrians whose track id is `target_track_id` (kNoTarget: none).
struct RoadUserCounts {
  int pedestrians = 0;
  int vehicles = 0;
};
inline constexpr int kNoTarget = -2147483647 - 1;
RoadUserCounts count_road_users(const RoadUser* objects, int n_objects, int target_track_id) noexcept;

// Everything one window's features depend on, t = 0..14 (the label frame is never read).
struct WindowInputs {
  const Box* boxes = nullptr;  // the target's 15 boxes
  int target_track_id = -1;    // the pedestrian objects with this id are the target, not others
  int track_age_frames = 0;    // frame id at t = 14 minus the segment's first frame id
  bool later_segment = false;  // the segment follows a gap after an earlier segment
  std::array<WindowFrame, kObservedFrames> frames{};
  // Per annotator a, description_rows[a][t] for t = 0..14 (kNoText: none). The ids index cues
  // and counts (cue flags and term counts of each text; entry kNoText is never read).
  const TextId* const* description_rows = nullptr;
  int n_description_rows = 0;
  const CueFlags* cues = nullptr;
  const TermCounts* counts = nullptr;
};

// The text embedding of the last window a cache saw: extract() reuses it when the window's set
// of distinct descriptions (by id) is the same, and recomputes it otherwise. Whoever owns the
// ids must invalidate() the cache when an id comes to mean another text.
struct WindowTextCache {
  bool valid = false;
  std::vector<TextId> ids;       // the window's distinct description ids, in first-seen order
  std::vector<float> embedding;  // text_embedding().dims() values
  void invalidate() noexcept { valid = false; }
};

class FeatureExtractor {
 public:
  // Per-video precomputation over PsiVideo::texts: cue flags and term counts of each text.
  struct VideoCache {
    std::vector<CueFlags> cues;
    std::vector<TermCounts> counts;
  };

  // Fits the text embedding on the distinct descriptions of the videos of `train`.
  static Result<FeatureExtractor> fit(const PsiDataset& ds, Split train, const FeatureExtractorOptions& options);
  // Fits on a list of description texts (what fit() collects from the training split).
  static Result<FeatureExtractor> fit_texts(const std::vector<std::string>& texts,
                                            const FeatureExtractorOptions& options);
  // Restores from state(); checks the schema version and text dims.
  static Result<FeatureExtractor> from_state(const nlohmann::json& state);
  // {"schema_version": "curbside-features-3", "text_embedding": {...}}
  nlohmann::json state() const;

  const FeatureSchema& schema() const noexcept { return schema_; }
  const TextEmbedding& text_embedding() const noexcept { return text_; }

  // Scratch memory of extract(WindowInputs): sized once by make_workspace(), after which
  // extract() allocates nothing unless it computes a text embedding (a cache miss).
  struct Workspace {
    std::vector<TextId> ids;   // the window's distinct description ids
    std::vector<float> acc;    // one per vocabulary term, kept zero between calls
    std::vector<int> touched;  // vocabulary terms with a non-zero count
    TermCounts counts;         // the window's document
  };
  // `max_window_texts` bounds the distinct descriptions of one window the workspace holds
  // without growing (more are still handled, by growing it).
  Workspace make_workspace(int max_window_texts) const;
  WindowTextCache make_text_cache(int max_window_texts) const;

  VideoCache prepare(const PsiVideo& video) const;
  // Writes schema().dim(attention|positional|situational) finite values to att, pos, sit.
  void extract(const WindowView& w, const VideoCache& cache, float* att, float* pos, float* sit) const;
  // The same arithmetic over assembled inputs. `text_cache` may be null (always recompute).
  void extract(const WindowInputs& in, Workspace& ws, WindowTextCache* text_cache, float* att, float* pos,
               float* sit) const;

 private:
  // text_missing and the text embedding of the window whose distinct descriptions are ws.ids.
  void embed_window_text(const WindowInputs& in, Workspace& ws, WindowTextCache* text_cache, float* sit) const;

  FeatureSchema schema_;
  TextEmbedding text_;
};

}  // namespace curbside::data
