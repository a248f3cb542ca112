// validate_feature_frame(): the checks a FeatureFrame must pass before it is written. fastddsgen
// 2.3 does not check sequence bounds, and an oversize sample is dropped by Fast DDS silently, so
// the client refuses it here with the field named ("pedestrians[3].situational: 97 values, the
// IDL bound is 96"). With a schema it also checks the stream sizes, finiteness, the schema hash
// and unique track ids: exactly what curbsided would answer INVALID_ARGUMENT for.
//   Status s = validate_feature_frame(frame, &bundle.schema);
// Thread safety: pure function.
#pragma once

#include "curbside/base/status.hpp"
#include "curbside/idl/curbside.h"
#include "curbside/model/feature_schema.hpp"

namespace curbside::client {

// `schema` may be null: then only the IDL bounds and a non-empty pedestrian list are checked.
[[nodiscard]] Status validate_feature_frame(const msg::FeatureFrame& frame, const FeatureSchema* schema);

}  // namespace curbside::client
