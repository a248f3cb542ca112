#include "curbside/data/psi_sample.hpp"

#include <gtest/gtest.h>

namespace curbside::data {
namespace {

TEST(AggregateVotes, MeanRuleWithNotSureAsHalfVote) {
  // votes 1, 1, 0.5, 0 -> mean 2.5/4 = 0.625 >= 0.5 -> label 1;
  // disagreeing with 1: the 0.5 and the 0 -> 2/4 = 0.5.
  const auto a = aggregate_votes({Intent::cross, Intent::cross, Intent::not_sure, Intent::not_cross});
  EXPECT_FLOAT_EQ(a.soft_label, 0.625f);
  EXPECT_EQ(a.label, 1);
  EXPECT_FLOAT_EQ(a.disagreement, 0.5f);
}

TEST(AggregateVotes, AllNotSureIsCrossWithFullDisagreement) {
  // mean 0.5 -> label 1 (>=), and every 0.5 != 1 -> disagreement 1.
  const auto a = aggregate_votes({Intent::not_sure, Intent::not_sure, Intent::not_sure});
  EXPECT_FLOAT_EQ(a.soft_label, 0.5f);
  EXPECT_EQ(a.label, 1);
  EXPECT_FLOAT_EQ(a.disagreement, 1.0f);
}

TEST(AggregateVotes, MajorityNotCross) {
  // 0, 0, 1 -> 1/3 < 0.5 -> label 0; one vote (the 1) disagrees -> 1/3.
  const auto a = aggregate_votes({Intent::not_cross, Intent::not_cross, Intent::cross});
  EXPECT_FLOAT_EQ(a.soft_label, 1.0f / 3.0f);
  EXPECT_EQ(a.label, 0);
  EXPECT_FLOAT_EQ(a.disagreement, 1.0f / 3.0f);
}

TEST(IntentStrings, OnlyTheThreeOfficialSpellingsParse) {
  EXPECT_EQ(intent_from_string("cross"), Intent::cross);
  EXPECT_EQ(intent_from_string("not_cross"), Intent::not_cross);
  EXPECT_EQ(intent_from_string("not_sure"), Intent::not_sure);
  EXPECT_FALSE(intent_from_string("not cross").has_value());
  EXPECT_FALSE(intent_from_string("").has_value());
}

TEST(ObjectTypes, PsiSpellingsRoundTrip) {
  EXPECT_EQ(object_type_from_string("semi-truck"), ObjectType::semi_truck);
  EXPECT_EQ(object_type_from_string("traffic light"), ObjectType::traffic_light);
  EXPECT_EQ(object_type_from_string("zeppelin"), ObjectType::other);
  EXPECT_STREQ(to_string(ObjectType::construction_cone), "construction cone");
}

PsiDataset two_annotator_video() {
  PsiDataset ds;
  PsiVideo v;
  v.name = "video_0001";
  v.texts = {"", "looking at my car", "standing still"};
  v.frames.resize(20);
  PedestrianSegment s;
  s.name = "track_3";
  s.source_track = "track_3";
  s.track_id = 3;
  AnnotatorLabels a, b;
  for (int i = 0; i < 18; ++i) {
    s.frame_ids.push_back(2 + i);
    s.boxes.push_back(Box{float(i), 0, float(i) + 10, 50});
    a.intent.push_back(Intent::cross);
    b.intent.push_back(Intent::not_sure);
    a.description.push_back(i < 5 ? 1 : kNoText);
    b.description.push_back(i < 3 ? 2 : 1);
    a.key_frame.push_back(0);
    b.key_frame.push_back(0);
  }
  s.annotators = {a, b};
  v.frames[5].objects = {RoadUser{ObjectType::pedestrian, 3, Box{}}, RoadUser{ObjectType::car, 7, Box{1, 2, 3, 4}},
                         RoadUser{ObjectType::pedestrian, 4, Box{}}};
  v.frames[5].speed_kmh = 12.5f;
  v.segments.push_back(s);
  ds.videos.push_back(v);
  SampleWindow w;
  w.start = 2;
  ds.windows.push_back(w);
  return ds;
}

TEST(WindowView, IndexesIntoTheSegmentFromTheWindowStart) {
  const PsiDataset ds = two_annotator_video();
  const WindowView v(ds, ds.windows[0]);
  EXPECT_EQ(v.frame_id(0), 4);  // frame_ids start at 2, window starts at position 2
  EXPECT_EQ(v.frame_ids()[14], 18);
  EXPECT_FLOAT_EQ(v.boxes()[14].x1, 16.0f);
  EXPECT_EQ(v.speed_kmh(1), 12.5f);  // frame 5
  EXPECT_FALSE(v.speed_kmh(0).has_value());
}

TEST(WindowView, DescriptionsAreDistinctInFirstAppearanceOrder) {
  const PsiDataset ds = two_annotator_video();
  const WindowView v(ds, ds.windows[0]);
  std::vector<TextId> d;
  v.descriptions(d);
  // t=0 is position 2: a holds 1, b holds 2 -> [1, 2]; later only 1 or none.
  EXPECT_EQ(d, (std::vector<TextId>{1, 2}));
}

TEST(WindowView, OtherRoadUsersExcludeTheTarget) {
  const PsiDataset ds = two_annotator_video();
  const WindowView v(ds, ds.windows[0]);
  std::vector<const RoadUser*> o;
  v.other_road_users(1, o);  // frame 5
  ASSERT_EQ(o.size(), 2u);
  EXPECT_EQ(o[0]->type, ObjectType::car);
  EXPECT_EQ(o[1]->track_id, 4);
}

}  // namespace
}  // namespace curbside::data
