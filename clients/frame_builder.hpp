// FrameBuilder: PSI-style observations -> one validated FeatureFrame, with the bundle's feature
// extractor state (the text embedding fitted at training time) and schema hash, so a client sends
// exactly the features the model was trained on.
//   auto fb = FrameBuilder::from_bundle(bundle);               // Result<FrameBuilder>
//   fb->begin(vehicle_id, frame_seq, now_ns());
//   Status s = fb->add(track_id, data::WindowView(ds, window), cache);   // cache = fb->extractor().prepare(video)
//   Status v = fb->finish();                                    // validate_feature_frame, then publish fb->frame()
// Thread safety: one FrameBuilder per thread (it owns the frame being built).
#pragma once

#include <cstdint>
#include <vector>

#include "curbside/base/status.hpp"
#include "curbside/data/feature_extractor.hpp"
#include "curbside/idl/curbside.h"
#include "curbside/model/bundle.hpp"

namespace curbside::client {

class FrameBuilder {
 public:
  // invalid_argument if the bundle has no extractor state or its schema differs from the
  // extractor's (the hash names both).
  [[nodiscard]] static Result<FrameBuilder> from_bundle(const Bundle& bundle);

  void begin(uint32_t vehicle_id, uint64_t frame_seq, uint64_t source_stamp_ns);
  // Computes the three raw streams of one 15-frame window. invalid_argument when the frame
  // already holds MAX_PEDESTRIANS pedestrians or the track id is already in it.
  [[nodiscard]] Status add(uint32_t track_id, const data::WindowView& window,
                           const data::FeatureExtractor::VideoCache& cache);
  // Adds precomputed raw streams (checked by finish()).
  [[nodiscard]] Status add_raw(uint32_t track_id, std::vector<float> attention, std::vector<float> positional,
                               std::vector<float> situational);
  // Validates the frame against the schema (sizes, bounds, finiteness, unique tracks).
  [[nodiscard]] Status finish() const;

  const msg::FeatureFrame& frame() const noexcept { return frame_; }
  const data::FeatureExtractor& extractor() const noexcept { return extractor_; }
  const FeatureSchema& schema() const noexcept { return extractor_.schema(); }

 private:
  explicit FrameBuilder(data::FeatureExtractor fx) : extractor_(std::move(fx)) {}
  data::FeatureExtractor extractor_;
  msg::FeatureFrame frame_;
};

}  // namespace curbside::client
