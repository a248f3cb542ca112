// InstanceRoundRobin against a real Fast DDS reader: with one vehicle's frames piled up ahead of
// two others', it takes one frame per vehicle in turn, each vehicle's oldest first, where
// take_next_sample() empties the first vehicle before it looks at the next (the reason it exists).
#include "curbside/dds/instance_round_robin.hpp"

#include <chrono>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "curbside/dds/poll_until.hpp"
#include "curbside/dds/probe_frames.hpp"
#include "curbside/dds/reader.hpp"
#include "curbside/dds/writer.hpp"
#include "curbside/idl/curbsidePubSubTypes.h"
#include "tests/support/test_participant.hpp"

namespace curbside {
namespace {

using FramePubSub = msg::FeatureFramePubSubType;
using namespace std::chrono_literals;
using Taken = std::vector<std::pair<uint32_t, uint64_t>>;  // (vehicle, frame_seq) in take order

class RoundRobinTake : public ::testing::Test {
 protected:
  void SetUp() override {
    participant_ = testing::make_test_participant("round-robin");
    ASSERT_TRUE(participant_);
    auto w = dds::Writer<FramePubSub>::create(*participant_, "curbside/round-robin", "curbside_probe_reliable_writer");
    ASSERT_TRUE(w.ok()) << w.status().to_string();
    writer_ = std::move(*w);
    auto r = dds::Reader<FramePubSub>::create(*participant_, "curbside/round-robin", "curbside_probe_reliable_reader");
    ASSERT_TRUE(r.ok()) << r.status().to_string();
    reader_ = std::move(*r);
    ASSERT_TRUE(writer_->wait_for_matched(1, 20s));
    // Vehicle 1's five frames first, then one each of vehicles 2 and 3: all waiting at once.
    for (uint64_t seq = 0; seq < 5; ++seq) ASSERT_TRUE(writer_->write(dds::make_probe_frame(1, seq, 1)).ok());
    ASSERT_TRUE(writer_->write(dds::make_probe_frame(2, 0, 1)).ok());
    ASSERT_TRUE(writer_->write(dds::make_probe_frame(3, 0, 1)).ok());
    ASSERT_TRUE(dds::poll_until([&] { return reader_->get()->get_unread_count() == 7; }, 10s))
        << reader_->get()->get_unread_count() << " of 7 frames arrived";
  }

  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<FramePubSub>> writer_;
  std::unique_ptr<dds::Reader<FramePubSub>> reader_;
};

TEST_F(RoundRobinTake, TakesOneFramePerVehicleInTurnOldestFirst) {
  dds::InstanceRoundRobin<FramePubSub> rr(reader_->get());
  Taken taken;
  while (rr.take()) {
    ASSERT_TRUE(rr.info().valid_data);
    taken.emplace_back(rr.sample().vehicle_id(), rr.sample().frame_seq());
  }
  const Taken expected = {{1, 0}, {2, 0}, {3, 0}, {1, 1}, {1, 2}, {1, 3}, {1, 4}};
  EXPECT_EQ(taken, expected);
  EXPECT_FALSE(rr.take());  // empty, and stays so
}

TEST_F(RoundRobinTake, TakeNextSampleEmptiesTheFirstVehicleFirst) {
  msg::FeatureFrame f;
  eprosima::fastdds::dds::SampleInfo info;
  Taken taken;
  while (reader_->get()->take_next_sample(&f, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    taken.emplace_back(f.vehicle_id(), f.frame_seq());
  }
  const Taken expected = {{1, 0}, {1, 1}, {1, 2}, {1, 3}, {1, 4}, {2, 0}, {3, 0}};
  EXPECT_EQ(taken, expected);
}

}  // namespace
}  // namespace curbside
