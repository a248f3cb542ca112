#include "curbside/clients/walking_pedestrians.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "curbside/clients/client_test_tree.hpp"
#include "curbside/data/feature_extractor.hpp"
#include "curbside/data/streaming_extractor.hpp"

namespace curbside::client {
namespace {

TEST(WalkingPedestrians, EveryPedestrianMovesInsideTheImageOnConsecutiveFrames) {
  WalkingPedestrians w(20, 1);
  data::Box first[20];
  for (int t = 0; t < 400; ++t) {
    const data::ObservationFrame& f = w.next(1000 + t);
    ASSERT_EQ(f.frame_index, t);
    ASSERT_EQ(f.n_road_users, 20);
    ASSERT_TRUE(f.ego_speed_kmh.has_value());
    for (int k = 0; k < 20; ++k) {
      const data::RoadUser& u = f.road_users[k];
      EXPECT_EQ(u.track_id, k + 1);
      EXPECT_GE(u.box.x1, 0.0f);
      EXPECT_LE(u.box.x2, 1280.0f);
      EXPECT_LT(u.box.x1, u.box.x2);
      if (t == 0) first[k] = u.box;
    }
  }
  const data::ObservationFrame& last = w.next(2000);
  int moved = 0;
  for (int k = 0; k < 20; ++k) moved += std::fabs(last.road_users[k].box.x1 - first[k].x1) > 1.0f;
  EXPECT_GT(moved, 15) << "walkers walk";
}

// What the service makes of them: the streaming extractor takes every frame, and once the tracks
// hold 15 frames every pedestrian of every tick has a window.
TEST(WalkingPedestrians, TheStreamingExtractorGivesEveryPedestrianAWindowOnceTracksHoldFifteenFrames) {
  auto fx = data::FeatureExtractor::fit(testing::tiny_dataset(), data::Split::train, {});
  ASSERT_TRUE(fx.ok()) << fx.status().to_string();
  auto sx = data::StreamingExtractor::create(*fx, {});
  ASSERT_TRUE(sx.ok()) << sx.status().to_string();
  data::StreamingBatch out(fx->schema());
  WalkingPedestrians w(12, 3);
  for (int t = 0; t < 60; ++t) {
    const Status s = sx->push(w.next(1000000 + 33333333LL * t), out);
    ASSERT_TRUE(s.ok()) << "tick " << t << ": " << s.to_string();
    EXPECT_EQ(out.size(), t >= 14 ? 12 : 0) << "tick " << t;
  }
}

TEST(WalkingPedestrians, TheSameSeedGivesTheSameWalkAndAnotherSeedAnother) {
  WalkingPedestrians a(5, 7), b(5, 7), c(5, 8);
  for (int t = 0; t < 30; ++t) {
    const data::Box ba = a.next(t).road_users[3].box;
    const data::Box bb = b.next(t).road_users[3].box;
    EXPECT_EQ(ba.x1, bb.x1);
    (void)c.next(t);
  }
  EXPECT_NE(a.next(30).road_users[3].box.x1, c.next(30).road_users[3].box.x1);
}

TEST(WalkingPedestrians, PedestrianCountIsClampedToWhatOneFrameCarries) {
  WalkingPedestrians many(1000, 1), none(0, 1);
  EXPECT_EQ(many.next(1).n_road_users, data::kMaxPedestriansPerFrame);
  EXPECT_EQ(none.next(1).n_road_users, 1);
}

}  // namespace
}  // namespace curbside::client
