#include "curbside/data/feature_table.hpp"

#include <gtest/gtest.h>

namespace curbside::data {
namespace {

TEST(FeatureTable, StreamsHaveTheDocumentedLayout) {
  auto s = build_feature_schema(32);
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  EXPECT_EQ(s->version(), "curbside-features-3");
  EXPECT_EQ(s->dim(Stream::attention), kNumAttentionFeatures);
  EXPECT_EQ(s->dim(Stream::positional), kNumPositionalFeatures);
  EXPECT_EQ(s->dim(Stream::situational), kSitTextFirst + 32);
  EXPECT_EQ(s->index_of(Stream::attention, "not_noticed_vehicle"), kAttNotNoticed);
  EXPECT_EQ(s->index_of(Stream::positional, "time_to_midline_s"), kPosTimeToMidline);
  EXPECT_EQ(s->index_of(Stream::situational, "speed_missing"), kSitSpeedMissing);
  EXPECT_EQ(s->index_of(Stream::situational, "text_lsa_00"), kSitTextFirst);
  EXPECT_EQ(s->index_of(Stream::situational, "text_lsa_31"), kSitTextFirst + 31);
  EXPECT_EQ(s->interaction_name(0), "looking_at_vehicle*midline_distance_h");
  EXPECT_EQ(s->interaction_name(2), "hesitation*ego_accel_kmh_s");
  for (const auto& f : s->features()) {
    EXPECT_FALSE(f.unit.empty()) << f.name;
    EXPECT_FALSE(f.definition.empty()) << f.name;
  }
}

TEST(FeatureTable, HashIsStableAndDependsOnTextDims) {
  auto a = build_feature_schema(32), b = build_feature_schema(32), c = build_feature_schema(16);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->hash(), b->hash());
  EXPECT_NE(a->hash(), c->hash());
}

TEST(FeatureTable, RejectsZeroTextDims) {
  auto s = build_feature_schema(0);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(s.status().message().find("text_dims"), std::string::npos);
}

}  // namespace
}  // namespace curbside::data
