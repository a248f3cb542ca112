#include "curbside/clients/frame_validation.hpp"

#include <cmath>
#include <string>
#include <unordered_set>

namespace curbside::client {
namespace {

Status check_stream(const std::vector<float>& v, size_t p, const char* name, const FeatureSchema* schema,
                    Stream stream) {
  const std::string field = "pedestrians[" + std::to_string(p) + "]." + name;
  if (v.size() > msg::MAX_STREAM_FEATURES) {
    return invalid_argument(field + ": " + std::to_string(v.size()) + " values, the IDL bound is " +
                            std::to_string(msg::MAX_STREAM_FEATURES));
  }
  if (schema != nullptr) {
    const size_t want = static_cast<size_t>(schema->dim(stream));
    if (v.size() != want) {
      return invalid_argument(field + ": " + std::to_string(v.size()) + " values, the schema has " +
                              std::to_string(want));
    }
  }
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      return invalid_argument(field + "[" + std::to_string(i) + "]: " + (std::isnan(v[i]) ? "NaN" : "infinite"));
    }
  }
  return Status::ok_status();
}

}  // namespace

Status validate_feature_frame(const msg::FeatureFrame& frame, const FeatureSchema* schema) {
  const auto& peds = frame.pedestrians();
  if (peds.empty()) return invalid_argument("pedestrians: empty (send no frame instead)");
  if (peds.size() > msg::MAX_PEDESTRIANS) {
    return invalid_argument("pedestrians: " + std::to_string(peds.size()) + " entries, the IDL bound is " +
                            std::to_string(msg::MAX_PEDESTRIANS));
  }
  if (schema != nullptr && frame.schema_hash() != schema->hash()) {
    return invalid_argument("schema_hash: " + std::to_string(frame.schema_hash()) + " is not the model's " +
                            std::to_string(schema->hash()));
  }
  std::unordered_set<uint32_t> tracks;
  for (size_t p = 0; p < peds.size(); ++p) {
    if (!tracks.insert(peds[p].track_id()).second) {
      return invalid_argument("pedestrians[" + std::to_string(p) + "].track_id: duplicate " +
                              std::to_string(peds[p].track_id()));
    }
    if (auto s = check_stream(peds[p].attention(), p, "attention", schema, Stream::attention); !s.ok()) return s;
    if (auto s = check_stream(peds[p].positional(), p, "positional", schema, Stream::positional); !s.ok()) return s;
    if (auto s = check_stream(peds[p].situational(), p, "situational", schema, Stream::situational); !s.ok()) return s;
  }
  return Status::ok_status();
}

}  // namespace curbside::client
