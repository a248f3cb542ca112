#include "curbside/clients/answer_tally.hpp"

#include <gtest/gtest.h>

#include "curbside/idl/curbside.h"

namespace curbside::client {
namespace {

TEST(AnswerTally, BeforeMeasuringAnAnswerOnlyMarksItsVehicleWarm) {
  AnswerTally t(2);
  t.on_answer(1, 0, 1000, msg::STATUS_OK, 2000);
  EXPECT_EQ(t.warm(), (std::vector<uint8_t>{0, 1}));
  EXPECT_EQ(t.answers(), 0u);
  EXPECT_EQ(t.summary().duplicates, 0u);
}

TEST(AnswerTally, FramesBelowTheFirstMeasuredSeqStayWarmUpFrames) {
  AnswerTally t(2);
  t.start_measuring({10, 0});
  t.on_answer(0, 9, 1000, msg::STATUS_OK, 2000);   // a late warm-up answer
  t.on_answer(0, 10, 1000, msg::STATUS_OK, 2000);  // the first measured frame
  t.on_answer(1, 0, 1000, msg::STATUS_OK, 2000);
  EXPECT_EQ(t.warm(), (std::vector<uint8_t>{1, 0}));
  EXPECT_EQ(t.answers(), 2u);
}

// The stages split an OK answer's latency at the service's stamps; an answer whose stamps are out
// of order (another host's clock) or that is not OK adds to none of them.
TEST(AnswerTally, StagesSplitOkAnswersAtTheServiceStamps) {
  AnswerTally t(1);
  t.start_measuring({0});
  const ServiceStamps stamps{3000, 10000, 11000};
  t.on_answer(0, 0, 1000, msg::STATUS_OK, 15000, &stamps);
  const ServiceStamps skewed{500, 10000, 11000};  // taken "before" it was sent
  t.on_answer(0, 1, 1000, msg::STATUS_OK, 15000, &skewed);
  t.on_answer(0, 2, 1000, msg::STATUS_OVERLOADED, 15000, &stamps);
  t.on_answer(0, 3, 1000, msg::STATUS_OK, 15000);  // no stamps: the echo's answers
  const AnswerSummary s = t.summary();
  EXPECT_EQ(s.ok, 3u);
  const double expected[] = {2.0, 7.0, 1.0, 4.0};  // us: 1000->3000->10000->11000->15000 ns
  for (int i = 0; i < static_cast<int>(Stage::count); ++i) {
    EXPECT_EQ(s.stages[i].count, 1u) << stage_name(static_cast<Stage>(i));
    EXPECT_EQ(s.stages[i].p50_us, expected[i]) << stage_name(static_cast<Stage>(i));
    EXPECT_EQ(s.stages[i].p99_us, expected[i]) << stage_name(static_cast<Stage>(i));
  }
  t.clear_step();
  EXPECT_EQ(t.summary().stages[0].count, 0u);
}

TEST(AnswerTally, CountsEachFrameOnceAndASecondAnswerAsADuplicate) {
  AnswerTally t(1);
  t.start_measuring({0});
  t.on_answer(0, 5, 1000, msg::STATUS_OK, 3000);
  t.on_answer(0, 5, 1000, msg::STATUS_OK, 9000);
  const AnswerSummary s = t.summary();
  EXPECT_EQ(s.count, 1u);
  EXPECT_EQ(s.duplicates, 1u);
  EXPECT_EQ(s.ok, 1u);
  EXPECT_EQ(s.p50_us, 2.0);  // (3000 - 1000) ns; the duplicate's latency is not recorded
  EXPECT_EQ(s.max_us, 2.0);
}

TEST(AnswerTally, SplitsTheAnswersByStatus) {
  AnswerTally t(1);
  t.start_measuring({0});
  const int statuses[] = {msg::STATUS_OK,         msg::STATUS_EXPIRED,
                          msg::STATUS_OVERLOADED, msg::STATUS_INVALID_ARGUMENT,
                          msg::STATUS_INTERNAL,   msg::STATUS_OK};
  uint64_t seq = 0;
  for (int st : statuses) t.on_answer(0, seq++, 0, st, 1000);
  const AnswerSummary s = t.summary();
  EXPECT_EQ(s.count, 6u);
  EXPECT_EQ(s.ok, 2u);
  EXPECT_EQ(s.expired, 1u);
  EXPECT_EQ(s.overloaded, 1u);
  EXPECT_EQ(s.invalid, 1u);
  EXPECT_EQ(s.other, 1u);
}

TEST(AnswerTally, PercentilesAreNearestRankInMicroseconds) {
  AnswerTally t(1);
  t.start_measuring({0});
  for (uint64_t i = 1; i <= 100; ++i) t.on_answer(0, i, 0, msg::STATUS_OK, i * 1000);  // 1..100 us
  const AnswerSummary s = t.summary();
  EXPECT_EQ(s.p50_us, 50.0);
  EXPECT_EQ(s.p90_us, 90.0);
  EXPECT_EQ(s.p99_us, 99.0);
  EXPECT_EQ(s.p999_us, 100.0);
  EXPECT_EQ(s.max_us, 100.0);
}

TEST(AnswerTally, AReceiptBeforeTheStampCountsAsZeroLatency) {
  AnswerTally t(1);
  t.start_measuring({0});
  t.on_answer(0, 0, 5000, msg::STATUS_OK, 1000);
  EXPECT_EQ(t.summary().max_us, 0.0);
}

TEST(AnswerTally, IgnoresAVehicleOutsideTheFleet) {
  AnswerTally t(2);
  t.start_measuring({0, 0});
  t.on_answer(2, 0, 0, msg::STATUS_OK, 1000);
  EXPECT_EQ(t.answers(), 0u);
  EXPECT_EQ(t.warm(), (std::vector<uint8_t>{0, 0}));
}

TEST(AnswerTally, ClearStepZeroesTheCountsButRemembersTheAnsweredFrames) {
  AnswerTally t(1);
  t.start_measuring({0});
  t.on_answer(0, 3, 0, msg::STATUS_OK, 1000);
  t.clear_step();
  EXPECT_EQ(t.summary().count, 0u);
  EXPECT_EQ(t.summary().p99_us, 0.0);
  t.on_answer(0, 3, 0, msg::STATUS_OK, 2000);  // the same frame again, in the next step
  const AnswerSummary s = t.summary();
  EXPECT_EQ(s.count, 0u);
  EXPECT_EQ(s.duplicates, 1u);
}

}  // namespace
}  // namespace curbside::client
