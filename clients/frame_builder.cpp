#include "curbside/clients/frame_builder.hpp"

#include <string>

#include "curbside/clients/frame_validation.hpp"

namespace curbside::client {

Result<FrameBuilder> FrameBuilder::from_bundle(const Bundle& bundle) {
  if (!bundle.extractor_state.is_object() || !bundle.extractor_state.contains("text_embedding")) {
    return invalid_argument(
        "model.json: extractor_state: no fitted feature extractor in this bundle "
        "(random test bundles have none; use a trained bundle)");
  }
  auto fx = data::FeatureExtractor::from_state(bundle.extractor_state);
  if (!fx) return invalid_argument("model.json: extractor_state: " + fx.status().message());
  if (fx->schema().hash() != bundle.schema.hash()) {
    return invalid_argument("model.json: feature_schema: hash " + std::to_string(bundle.schema.hash()) +
                            " differs from the extractor's " + std::to_string(fx->schema().hash()));
  }
  return FrameBuilder(std::move(*fx));
}

void FrameBuilder::begin(uint32_t vehicle_id, uint64_t frame_seq, uint64_t source_stamp_ns) {
  frame_.vehicle_id(vehicle_id);
  frame_.frame_seq(frame_seq);
  frame_.source_stamp_ns(source_stamp_ns);
  frame_.schema_hash(extractor_.schema().hash());
  frame_.pedestrians().clear();
}

Status FrameBuilder::add(uint32_t track_id, const data::WindowView& window,
                         const data::FeatureExtractor::VideoCache& cache) {
  const FeatureSchema& s = extractor_.schema();
  std::vector<float> a(static_cast<size_t>(s.dim(Stream::attention)));
  std::vector<float> p(static_cast<size_t>(s.dim(Stream::positional)));
  std::vector<float> t(static_cast<size_t>(s.dim(Stream::situational)));
  extractor_.extract(window, cache, a.data(), p.data(), t.data());
  return add_raw(track_id, std::move(a), std::move(p), std::move(t));
}

Status FrameBuilder::add_raw(uint32_t track_id, std::vector<float> attention, std::vector<float> positional,
                             std::vector<float> situational) {
  auto& peds = frame_.pedestrians();
  if (peds.size() >= msg::MAX_PEDESTRIANS) {
    return invalid_argument("pedestrians: frame already holds MAX_PEDESTRIANS = " +
                            std::to_string(msg::MAX_PEDESTRIANS));
  }
  for (const auto& q : peds) {
    if (q.track_id() == track_id) {
      return invalid_argument("pedestrians[" + std::to_string(peds.size()) + "].track_id: duplicate " +
                              std::to_string(track_id));
    }
  }
  msg::PedestrianFeatures f;
  f.track_id(track_id);
  f.attention(std::move(attention));
  f.positional(std::move(positional));
  f.situational(std::move(situational));
  peds.push_back(std::move(f));
  return Status::ok_status();
}

Status FrameBuilder::finish() const { return validate_feature_frame(frame_, &extractor_.schema()); }

}  // namespace curbside::client
