#include "curbside/planning/pedestrian_timelines.hpp"

#include <gtest/gtest.h>

namespace curbside::planning {
namespace {

TEST(PedestrianTimelines, OrdersEachSegmentByFrameAndMarksContinuity) {
  // Rows out of order; track_1 has a gap between frames 17 and 19.
  const std::vector<data::SampleKey> keys = {{"video_0002", "track_3", 40},
                                             {"video_0001", "track_1", 17},
                                             {"video_0001", "track_1", 16},
                                             {"video_0001", "track_1", 19},
                                             {"video_0002", "track_3", 41}};
  auto t = PedestrianTimelines::from_keys(keys, {1, 0, 0, 1, 1}, {1, 0, 0, 0, 1}, {0, 0, 0, 0, 0});
  ASSERT_TRUE(t) << t.status().to_string();
  ASSERT_EQ(t->size(), 5u);
  EXPECT_EQ(t->videos(), (std::vector<std::string>{"video_0002", "video_0001"}));
  EXPECT_EQ(t->segments(), 2);
  EXPECT_EQ(t->order(), (std::vector<size_t>{0, 4, 2, 1, 3}));
  EXPECT_FALSE(t->entry(0).continues);  // first frame of its segment
  EXPECT_TRUE(t->entry(4).continues);
  EXPECT_FALSE(t->entry(2).continues);  // a new segment
  EXPECT_TRUE(t->entry(1).continues);
  EXPECT_FALSE(t->entry(3).continues);  // after the gap
  EXPECT_EQ(t->entry(0).cell, Cell::bystander_normal);
  EXPECT_EQ(t->entry(1).cell, Cell::ego_normal);
  EXPECT_EQ(t->entry(3).label, 1);
}

TEST(PedestrianTimelines, CellsAreRoleTimesFamily) {
  EXPECT_EQ(make_cell(false, false), Cell::ego_normal);
  EXPECT_EQ(make_cell(true, false), Cell::bystander_normal);
  EXPECT_EQ(make_cell(false, true), Cell::ego_shifted);
  EXPECT_EQ(make_cell(true, true), Cell::bystander_shifted);
  EXPECT_STREQ(to_string(Cell::bystander_shifted), "bystander/shifted");
}

TEST(PedestrianTimelines, RefusesARepeatedKeyNamingIt) {
  const std::vector<data::SampleKey> keys = {{"video_0001", "track_1", 16}, {"video_0001", "track_1", 16}};
  auto t = PedestrianTimelines::from_keys(keys, {0, 0}, {0, 0}, {0, 0});
  ASSERT_FALSE(t);
  EXPECT_EQ(t.status().code(), ErrorCode::invalid_argument);
  EXPECT_EQ(t.status().message(), "keys: video_0001/track_1/16 appears twice");
}

TEST(PedestrianTimelines, RefusesASplitWithoutRolesNamingTheField) {
  data::FeatureSplit sp;
  sp.name = "test";
  sp.n = 1;
  sp.keys = {{"video_0001", "track_1", 16}};
  sp.label = {1.0f};
  sp.shifted = {0};
  auto t = PedestrianTimelines::from_split(sp);
  ASSERT_FALSE(t);
  EXPECT_EQ(t.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(t.status().message().find("split test: bystander: 0 flags for 1 windows"), std::string::npos)
      << t.status().message();
  sp.bystander = {1};
  auto ok = PedestrianTimelines::from_split(sp);
  ASSERT_TRUE(ok) << ok.status().to_string();
  EXPECT_EQ(ok->entry(0).cell, Cell::bystander_normal);
}

}  // namespace
}  // namespace curbside::planning
