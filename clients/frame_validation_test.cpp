#include "curbside/clients/frame_validation.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "curbside/model/random_bundle.hpp"

namespace curbside::client {
namespace {

// A schema of 3 attention, 2 positional, 5 situational features (make_random_schema).
const FeatureSchema& schema() {
  static const FeatureSchema s = make_random_schema(3, 2, 5, 2);
  return s;
}

msg::FeatureFrame valid_frame(int n) {
  msg::FeatureFrame f;
  f.vehicle_id(3);
  f.schema_hash(schema().hash());
  for (int i = 0; i < n; ++i) {
    msg::PedestrianFeatures p;
    p.track_id(static_cast<uint32_t>(i + 1));
    p.attention(std::vector<float>(3, 0.5f));
    p.positional(std::vector<float>(2, 0.5f));
    p.situational(std::vector<float>(5, 0.5f));
    f.pedestrians().push_back(p);
  }
  return f;
}

void expect_error(const msg::FeatureFrame& f, const FeatureSchema* s, const std::string& message) {
  const Status st = validate_feature_frame(f, s);
  EXPECT_EQ(st.code(), ErrorCode::invalid_argument);
  EXPECT_EQ(st.message(), message);
}

TEST(FrameValidation, AcceptsAValidFrame) {
  EXPECT_TRUE(validate_feature_frame(valid_frame(2), &schema()).ok());
  EXPECT_TRUE(validate_feature_frame(valid_frame(64), &schema()).ok());
}

TEST(FrameValidation, RefusesWhatFastDdsWouldDropSilently) {
  expect_error(valid_frame(65), nullptr, "pedestrians: 65 entries, the IDL bound is 64");
  auto f = valid_frame(2);
  f.pedestrians()[1].situational(std::vector<float>(97, 0.0f));
  expect_error(f, nullptr, "pedestrians[1].situational: 97 values, the IDL bound is 96");
  f.pedestrians()[1].situational(std::vector<float>(96, 0.0f));
  EXPECT_TRUE(validate_feature_frame(f, nullptr).ok());  // within the bound, no schema given
}

TEST(FrameValidation, ChecksTheSchemaWhenGiven) {
  auto f = valid_frame(3);
  f.pedestrians()[2].positional(std::vector<float>(3, 0.0f));
  expect_error(f, &schema(), "pedestrians[2].positional: 3 values, the schema has 2");
  f = valid_frame(3);
  f.pedestrians()[0].attention()[2] = std::numeric_limits<float>::quiet_NaN();
  expect_error(f, &schema(), "pedestrians[0].attention[2]: NaN");
  f = valid_frame(3);
  f.pedestrians()[1].situational()[4] = std::numeric_limits<float>::infinity();
  expect_error(f, &schema(), "pedestrians[1].situational[4]: infinite");
  f = valid_frame(3);
  f.pedestrians()[2].track_id(1);
  expect_error(f, &schema(), "pedestrians[2].track_id: duplicate 1");
  f = valid_frame(1);
  f.schema_hash(schema().hash() + 1);
  expect_error(
      f, &schema(),
      "schema_hash: " + std::to_string(schema().hash() + 1) + " is not the model's " + std::to_string(schema().hash()));
  expect_error(valid_frame(0), &schema(), "pedestrians: empty (send no frame instead)");
}

}  // namespace
}  // namespace curbside::client
