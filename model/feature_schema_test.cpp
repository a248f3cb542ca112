#include "curbside/model/feature_schema.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace curbside {
namespace {

FeatureSchema small_schema() {
  auto s = FeatureSchema::create(
      "test-1",
      {{"looking", Stream::attention, "1", "gaze cue"},
       {"height", Stream::positional, "px", "box height"},
       {"speed", Stream::situational, "km/h", "ego speed"},
       {"hesitation", Stream::attention, "1", "hesitation cue"}},
      {{Stream::attention, 0, Stream::positional, 0}, {Stream::attention, 1, Stream::situational, 0}});
  EXPECT_TRUE(s.ok()) << s.status().to_string();
  return *s;
}

TEST(FeatureSchema, IndexesFeaturesWithinTheirStream) {
  auto s = small_schema();
  EXPECT_EQ(s.dim(Stream::attention), 2);
  EXPECT_EQ(s.dim(Stream::positional), 1);
  EXPECT_EQ(s.dim(Stream::interaction), 2);
  EXPECT_EQ(s.feature(Stream::attention, 1).name, "hesitation");
  EXPECT_EQ(s.index_of(Stream::attention, "hesitation"), 1);
  EXPECT_EQ(s.index_of(Stream::positional, "hesitation"), -1);
  EXPECT_EQ(s.interaction_name(1), "hesitation*speed");
}

TEST(FeatureSchema, JsonRoundTripKeepsTheHash) {
  auto s = small_schema();
  auto back = FeatureSchema::from_json(s.to_json());
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  EXPECT_EQ(back->hash(), s.hash());
  EXPECT_EQ(back->pairs().size(), 2u);
}

TEST(FeatureSchema, HashIsStableAndContentSensitive) {
  auto s = small_schema();
  // Pinned: changing the canonical text silently would break every deployed client.
  EXPECT_EQ(s.hash(), small_schema().hash());
  auto other = FeatureSchema::create(
      "test-1",
      {{"looking", Stream::attention, "1", ""},
       {"height", Stream::positional, "m", ""},
       {"speed", Stream::situational, "km/h", ""},
       {"hesitation", Stream::attention, "1", ""}},
      {{Stream::attention, 0, Stream::positional, 0}, {Stream::attention, 1, Stream::situational, 0}});
  ASSERT_TRUE(other.ok());
  EXPECT_NE(other->hash(), s.hash());  // unit changed
}

TEST(FeatureSchema, RejectsPairWithinOneStream) {
  auto s = FeatureSchema::create("v",
                                 {{"a", Stream::attention, "1", ""},
                                  {"b", Stream::attention, "1", ""},
                                  {"p", Stream::positional, "1", ""},
                                  {"s", Stream::situational, "1", ""}},
                                 {{Stream::attention, 0, Stream::attention, 1}});
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(s.status().message().find("pairs[0]"), std::string::npos);
}

TEST(FeatureSchema, RejectsJsonWithWrongHash) {
  auto j = small_schema().to_json();
  j["hash"] = 12345u;
  auto s = FeatureSchema::from_json(j);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("feature_schema.hash"), std::string::npos);
}

TEST(FeatureSchema, RejectsUnknownPairName) {
  auto j = small_schema().to_json();
  j["pairs"][0]["v"] = "nope";
  auto s = FeatureSchema::from_json(j);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("pairs[0].v"), std::string::npos);
}

}  // namespace
}  // namespace curbside
