// Intake validation and IDL <-> engine translation: each kind of bad frame is recognised, and
// the message names the field exactly.
#include "curbside/service/frame_translation.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "curbside/idl/curbsidePubSubTypes.h"
#include "curbside/idl/curbside_ros2PubSubTypes.h"

#include "curbside/service/service_test_util.hpp"

namespace curbside::service {
namespace {

class FrameTranslation : public ::testing::Test {
 protected:
  void SetUp() override {
    auto g = load_generation(testing::golden_bundle(), 1);
    ASSERT_TRUE(g.ok()) << g.status().to_string();
    model_ = *g;
    auto t = read_sample_csv(testing::golden_inputs(), model_->model->schema());
    ASSERT_TRUE(t.ok()) << t.status().to_string();
    table_ = std::move(*t);
    slot_ = std::make_unique<FrameSlot>();
  }
  msg::FeatureFrame frame(int n) { return testing::frame_from_table(table_, model_->schema_hash, 7, 3, 0, n); }
  std::string error_of(const msg::FeatureFrame& f) {
    translate_frame(f, *model_, 42, *slot_);
    ErrorText t;
    describe_frame_error(slot_->error, t);
    return t.c_str();
  }

  std::shared_ptr<const ModelGeneration> model_;
  SampleTable table_;
  std::unique_ptr<FrameSlot> slot_;
};

TEST_F(FrameTranslation, ValidFrameIsCopiedValueForValue) {
  const auto f = frame(3);
  translate_frame(f, *model_, 42, *slot_);
  EXPECT_EQ(slot_->error.field, FrameField::none);
  EXPECT_EQ(slot_->vehicle_id, 7u);
  EXPECT_EQ(slot_->frame_seq, 3u);
  EXPECT_EQ(slot_->receive_stamp_ns, 42u);
  ASSERT_EQ(slot_->n_pedestrians, 3);
  EXPECT_EQ(slot_->track_id[2], 1002u);
  EXPECT_EQ(slot_->stream(1, 2)[5], f.pedestrians()[1].situational()[5]);
  EXPECT_EQ(slot_->stream(2, 0)[3], f.pedestrians()[2].attention()[3]);
}

TEST_F(FrameTranslation, WrongSchemaHashNamesBothHashes) {
  auto f = frame(1);
  f.schema_hash(0x1234);
  ErrorText expected;
  expected.append("schema_hash: 0x1234 does not match the model's ").append_hex(model_->schema_hash);
  EXPECT_EQ(error_of(f), expected.c_str());
}

TEST_F(FrameTranslation, EmptyFrameIsRejected) {
  EXPECT_EQ(error_of(frame(0)), "pedestrians: empty (a frame needs 1..64)");
}

TEST_F(FrameTranslation, OversizeFrameIsRejected) {
  EXPECT_EQ(error_of(frame(65)), "pedestrians: 65 entries, more than MAX_PEDESTRIANS = 64");
}

TEST_F(FrameTranslation, WrongStreamSizeNamesPedestrianAndStream) {
  auto f = frame(4);
  f.pedestrians()[2].positional().push_back(1.0f);
  EXPECT_EQ(error_of(f), "pedestrians[2].positional: 4 values, the model expects 3");
  auto g = frame(2);
  g.pedestrians()[1].attention().resize(97, 0.0f);
  EXPECT_EQ(error_of(g), "pedestrians[1].attention: 97 values, the model expects 4");
}

TEST_F(FrameTranslation, NonFiniteValueNamesItsIndex) {
  auto f = frame(3);
  f.pedestrians()[1].situational()[4] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(error_of(f), "pedestrians[1].situational[4]: NaN");
  auto g = frame(3);
  g.pedestrians()[0].attention()[2] = -std::numeric_limits<float>::infinity();
  EXPECT_EQ(error_of(g), "pedestrians[0].attention[2]: -inf");
}

TEST_F(FrameTranslation, DuplicateTrackIdNamesBothPedestrians) {
  auto f = frame(5);
  f.pedestrians()[4].track_id(f.pedestrians()[1].track_id());
  EXPECT_EQ(error_of(f), "pedestrians[4].track_id: 1001 repeats pedestrians[1]");
}

TEST_F(FrameTranslation, EngineRowErrorsBecomeFieldNames) {
  PedestrianOutput out;
  out.status = ErrorCode::invalid_argument;
  out.error.problem = InputProblem::non_finite;
  out.error.stream = Stream::interaction;
  out.error.index = 2;
  out.error.value = std::numeric_limits<float>::infinity();
  ErrorText t;
  describe_frame_error(frame_error_from(out, 5), t);
  EXPECT_STREQ(t.c_str(), "pedestrians[5].interaction[2]: +inf (product of two raw features overflowed)");

  out.error.problem = InputProblem::out_of_range;
  out.error.stream = Stream::positional;
  out.error.index = 0;
  out.error.value = 1e25f;
  out.error.bound = 1000.0f;
  describe_frame_error(frame_error_from(out, 1), t);
  EXPECT_STREQ(t.c_str(), "pedestrians[1].positional[0]: 1e+25 is out of range (|x - median| / iqr > 1000)");

  out.status = ErrorCode::internal;
  const FrameError e = frame_error_from(out, 3);
  EXPECT_EQ(e.field, FrameField::non_finite_output);
  describe_frame_error(e, t);
  EXPECT_STREQ(t.c_str(), "pedestrians[3]: the engine's output is not finite");
}

TEST_F(FrameTranslation, HeaderAndDecodeErrorsNameTheirField) {
  ErrorText t;
  describe_frame_error(FrameError{FrameField::frame_seq, -1, 0, 1000, uint64_t{1} << 62, 5, 0.0f, 0.0f}, t);
  EXPECT_STREQ(t.c_str(),
               "frame_seq: 4611686018427387904 is 4611686018427387899 after the vehicle's last (5), more than "
               "max_seq_jump = 1000");
  const uint64_t now = 2'000'000'000'000'000'000ULL;
  describe_frame_error(FrameError{FrameField::source_stamp, -1, 1, 1000, now + 3'600'000'000'000ULL, now, 0.0f, 0.0f},
                       t);
  EXPECT_STREQ(t.c_str(),
               "source_stamp_ns: 2000003600000000000 is 3600000 ms ahead of the service's clock, more than "
               "max_stamp_skew_ms = 1000");
  describe_frame_error(FrameError{FrameField::source_stamp, -1, 0, 10000, 0, now, 0.0f, 0.0f}, t);
  EXPECT_STREQ(t.c_str(), "source_stamp_ns: 0 is 2000000000000 ms old, more than max_stamp_age_ms = 10000");

  dds::CdrVerdict v;
  v.problem = dds::CdrProblem::stream;
  v.field = dds::CdrField::stream;
  v.pedestrian = 2;
  v.stream = 1;
  v.got = 1000;
  v.bound = 96;
  translate_frame(frame(1), *model_, 42, *slot_);
  set_decode_error(v, *slot_);
  EXPECT_EQ(slot_->n_pedestrians, 0);
  EXPECT_EQ(slot_->vehicle_id, 7u);
  describe_frame_error(slot_->error, t);
  EXPECT_STREQ(t.c_str(), "pedestrians[2].positional: 1000 values, more than MAX_STREAM_FEATURES = 96");
}

TEST_F(FrameTranslation, IntentCarriesEngineOutputsAndDecision) {
  const auto f = frame(3);
  translate_frame(f, *model_, 42, *slot_);
  PedestrianOutput out[3];
  out[0].p_raw = 0.25f;
  out[0].p_cal = 0.3f;
  out[0].crossing = false;
  out[0].confidence = 0.7f;
  out[0].kl_score = 0.5f;
  out[0].d2 = 3.0f;
  out[0].d2_cc = 2.0f;
  out[0].kl_percentile = 0.125f;
  out[0].d2_percentile = 0.5f;
  out[0].d2_cc_percentile = 0.875f;
  out[0].attention[1][2] = 0.75f;
  out[1] = out[0];
  out[1].crossing = true;
  out[1].abstain = true;
  out[1].reason = AbstainReason::out_of_distribution;
  out[2] = out[0];
  out[2].abstain = true;
  out[2].reason = AbstainReason::ambiguous;
  msg::IntentFrame intent;
  prepare_intent(intent);
  fill_intent_header(*slot_, *model_, intent);
  fill_intent_pedestrians(*slot_, out, intent);
  ASSERT_EQ(intent.pedestrians().size(), 3u);
  EXPECT_EQ(intent.vehicle_id(), 7u);
  EXPECT_EQ(intent.model().name().to_string(), model_->name);
  EXPECT_EQ(intent.pedestrians()[0].decision(), msg::DECISION_NO_CROSS);
  EXPECT_EQ(intent.pedestrians()[0].reason(), msg::REASON_CONFIDENT);
  EXPECT_EQ(intent.pedestrians()[0].attention()[6], 0.75f);  // row 1, column 2
  EXPECT_EQ(intent.pedestrians()[1].decision(), msg::DECISION_ABSTAIN);
  EXPECT_EQ(intent.pedestrians()[1].reason(), msg::REASON_OUT_OF_DISTRIBUTION);
  EXPECT_EQ(intent.pedestrians()[1].track_id(), 1001u);
  EXPECT_EQ(intent.pedestrians()[2].decision(), msg::DECISION_ABSTAIN);
  EXPECT_EQ(intent.pedestrians()[2].reason(), msg::REASON_AMBIGUOUS);
  EXPECT_EQ(intent.pedestrians()[0].kl_percentile(), 0.125f);
  EXPECT_EQ(intent.pedestrians()[0].d2_percentile(), 0.5f);
  EXPECT_EQ(intent.pedestrians()[0].d2_class_percentile(), 0.875f);

  curbside_msgs::msg::dds_::IntentFrame_ ros;
  mirror_intent(intent, ros);
  EXPECT_EQ(ros.vehicle_id(), 7u);
  ASSERT_EQ(ros.pedestrians().size(), 3u);
  EXPECT_EQ(ros.pedestrians()[1].decision(), static_cast<uint8_t>(msg::DECISION_ABSTAIN));
  EXPECT_EQ(ros.pedestrians()[2].reason(), static_cast<uint8_t>(msg::REASON_AMBIGUOUS));
  EXPECT_EQ(ros.pedestrians()[0].d2_class(), 2.0f);
  EXPECT_EQ(ros.pedestrians()[0].kl_percentile(), 0.125f);
  EXPECT_EQ(ros.pedestrians()[0].d2_percentile(), 0.5f);
  EXPECT_EQ(ros.pedestrians()[0].d2_class_percentile(), 0.875f);
}

TEST(Ros2Mirror, TypeNameFollowsTheRos2Convention) {
  curbside_msgs::msg::dds_::IntentFrame_PubSubType type;
  EXPECT_STREQ(type.getName(), "curbside_msgs::msg::dds_::IntentFrame_");
  EXPECT_FALSE(type.m_isGetKeyDefined);  // unkeyed, so ROS 2 readers match
  msg::IntentFramePubSubType keyed;
  EXPECT_TRUE(keyed.m_isGetKeyDefined);
}

}  // namespace
}  // namespace curbside::service
