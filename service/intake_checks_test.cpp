// The sequence and stamp windows: a lying frame is refused and moves nothing; a vehicle that
// restarts its count is answered again from its third frame.
#include "curbside/service/intake_checks.hpp"

#include <gtest/gtest.h>

namespace curbside::service {
namespace {

constexpr uint64_t kWindow = 1000;

TEST(CheckSequence, GapsWithinTheWindowAreCountedAsMissing) {
  VehicleState v;
  EXPECT_EQ(check_sequence(v, 10, kWindow).verdict, SequenceVerdict::first);
  auto c = check_sequence(v, 11, kWindow);
  EXPECT_EQ(c.verdict, SequenceVerdict::next);
  EXPECT_EQ(c.missing, 0u);
  c = check_sequence(v, 15, kWindow);
  EXPECT_EQ(c.verdict, SequenceVerdict::next);
  EXPECT_EQ(c.missing, 3u);
  EXPECT_EQ(v.last_seq, 15u);
}

TEST(CheckSequence, OneFrameClaimingAHugeSequenceMovesNothing) {
  VehicleState v;
  (void)check_sequence(v, 100, kWindow);
  const auto c = check_sequence(v, uint64_t{1} << 62, kWindow);
  EXPECT_EQ(c.verdict, SequenceVerdict::jump);
  EXPECT_EQ(c.missing, 0u);
  EXPECT_EQ(v.last_seq, 100u);
  // The vehicle's next honest frame is an ordinary next frame.
  const auto next = check_sequence(v, 101, kWindow);
  EXPECT_EQ(next.verdict, SequenceVerdict::next);
  EXPECT_EQ(next.missing, 0u);
}

TEST(CheckSequence, LateAndDuplicateFramesAreAnsweredWithoutMovingTheBaseline) {
  VehicleState v;
  (void)check_sequence(v, 500, kWindow);
  EXPECT_EQ(check_sequence(v, 500, kWindow).verdict, SequenceVerdict::late);
  EXPECT_EQ(check_sequence(v, 20, kWindow).verdict, SequenceVerdict::late);
  EXPECT_EQ(v.last_seq, 500u);
}

TEST(CheckSequence, ARestartedCountIsAcceptedFromItsThirdAgreeingFrame) {
  VehicleState v;
  (void)check_sequence(v, 50000, kWindow);
  EXPECT_EQ(check_sequence(v, 0, kWindow).verdict, SequenceVerdict::jump);
  EXPECT_EQ(check_sequence(v, 1, kWindow).verdict, SequenceVerdict::jump);
  EXPECT_EQ(check_sequence(v, 2, kWindow).verdict, SequenceVerdict::rebased);
  EXPECT_EQ(v.last_seq, 2u);
  EXPECT_EQ(check_sequence(v, 3, kWindow).verdict, SequenceVerdict::next);
}

TEST(CheckSequence, ScatteredLiesNeverRebase) {
  VehicleState v;
  (void)check_sequence(v, 10, kWindow);
  const uint64_t lies[] = {uint64_t{1} << 40, uint64_t{1} << 50, uint64_t{1} << 60, 1u << 30, uint64_t{1} << 62};
  for (uint64_t s : lies) EXPECT_EQ(check_sequence(v, s, kWindow).verdict, SequenceVerdict::jump);
  EXPECT_EQ(v.last_seq, 10u);
}

TEST(CheckStamp, ZeroTooOldAndTooFarAheadAreRefused) {
  const uint64_t now = 1'800'000'000'000'000'000ULL;
  const uint64_t ms = 1'000'000;
  EXPECT_EQ(check_stamp(0, now, 10000 * ms, 1000 * ms), StampVerdict::too_old);
  EXPECT_EQ(check_stamp(now - 10001 * ms, now, 10000 * ms, 1000 * ms), StampVerdict::too_old);
  EXPECT_EQ(check_stamp(now - 10000 * ms, now, 10000 * ms, 1000 * ms), StampVerdict::ok);
  EXPECT_EQ(check_stamp(now + 1000 * ms, now, 10000 * ms, 1000 * ms), StampVerdict::ok);
  EXPECT_EQ(check_stamp(now + 3600 * 1000 * ms, now, 10000 * ms, 1000 * ms), StampVerdict::in_the_future);
  EXPECT_EQ(check_stamp(now, now, 10000 * ms, 0), StampVerdict::ok);
}

}  // namespace
}  // namespace curbside::service
