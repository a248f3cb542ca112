// Computes the attention, positional and situational streams of curbside-features-3
// (feature_table.hpp) from one 15-frame PSI window. Fitted state: the text embedding, fitted on
// the training split's descriptions only; state() / from_state() carry it into the bundle so a
// serving-side client computes bit-identical features.
//   auto fx = FeatureExtractor::fit(dataset, Split::train, {});     // Result<FeatureExtractor>
//   FeatureExtractor::VideoCache cache = fx->prepare(dataset.videos[0]);
//   fx->extract(WindowView(dataset, window), cache, att, pos, sit);  // dims from fx->schema()
// Thread safety: a FeatureExtractor is immutable, share const; a VideoCache is immutable after
// prepare() and may be shared by threads extracting windows of that video.
#pragma once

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

  VideoCache prepare(const PsiVideo& video) const;
  // Writes schema().dim(attention|positional|situational) finite values to att, pos, sit.
  void extract(const WindowView& w, const VideoCache& cache, float* att, float* pos, float* sit) const;

 private:
  FeatureSchema schema_;
  TextEmbedding text_;
};

}  // namespace curbside::data
