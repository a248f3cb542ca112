#include "dds/probe_frames.hpp"

#include <gtest/gtest.h>

namespace curbside::dds {
namespace {

TEST(ProbeFrames, IntactFrameIsRecognised) {
  auto f = make_probe_frame(7, 42, 3);
  EXPECT_TRUE(probe_frame_is_intact(f, 3));
}

TEST(ProbeFrames, AnyChangedValueIsDetected) {
  auto f = make_probe_frame(7, 42, 3);
  f.pedestrians()[2].situational()[5] += 0.5f;
  EXPECT_FALSE(probe_frame_is_intact(f, 3));
  auto g = make_probe_frame(7, 42, 3);
  g.frame_seq(43);  // values no longer match the sequence number
  EXPECT_FALSE(probe_frame_is_intact(g, 3));
}

TEST(OrderChecker, AcceptsConsecutiveFramesPerVehicle) {
  OrderChecker c;
  EXPECT_TRUE(c.observe(1, 0).ok());
  EXPECT_TRUE(c.observe(2, 0).ok());
  EXPECT_TRUE(c.observe(1, 1).ok());
  EXPECT_EQ(c.vehicles(), 2u);
}

TEST(OrderChecker, ReportsGapsAndRepeats) {
  OrderChecker c;
  ASSERT_TRUE(c.observe(1, 0).ok());
  Status gap = c.observe(1, 2);
  EXPECT_EQ(gap.code(), ErrorCode::internal);
  EXPECT_EQ(gap.message(), "vehicle 1: expected frame 1, got 2");
  OrderChecker d;
  ASSERT_TRUE(d.observe(3, 0).ok());
  EXPECT_FALSE(d.observe(3, 0).ok());
}

}  // namespace
}  // namespace curbside::dds
