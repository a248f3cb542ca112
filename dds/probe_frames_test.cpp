#include "curbside/dds/probe_frames.hpp"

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

TEST(FrameLedger, BooksConsecutiveFramesPerVehicle) {
  FrameLedger ledger;
  EXPECT_TRUE(ledger.observe(1, 0).ok());
  EXPECT_TRUE(ledger.observe(2, 0).ok());
  EXPECT_TRUE(ledger.observe(1, 1).ok());
  EXPECT_EQ(ledger.vehicles(), 2u);
  EXPECT_EQ(ledger.reordered(), 0);
  EXPECT_EQ(ledger.missing(3, 2), 1 + 2);  // vehicle 2 frame 1, vehicle 0 frames 0 and 1
}

TEST(FrameLedger, RefusesRepeatsAndCountsLateFramesAsReordered) {
  FrameLedger ledger;
  ASSERT_TRUE(ledger.observe(1, 0).ok());
  ASSERT_TRUE(ledger.observe(1, 2).ok());
  EXPECT_EQ(ledger.missing(2, 3), 1 + 3);
  ASSERT_TRUE(ledger.observe(1, 1).ok());
  EXPECT_EQ(ledger.reordered(), 1);
  Status repeat = ledger.observe(1, 2);
  EXPECT_EQ(repeat.code(), ErrorCode::internal);
  EXPECT_EQ(repeat.message(), "vehicle 1: frame 2 arrived twice");
}

}  // namespace
}  // namespace curbside::dds
