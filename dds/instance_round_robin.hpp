// InstanceRoundRobin<PubSubType>: takes a keyed DataReader's samples one at a time, one instance
// after another. Fast DDS 2.9's take_next_sample() starts from the first instance that has data
// every time (its ReadTakeCommand walks the instances in handle order), so while the receive
// thread is behind, a vehicle in a low instance is served before every vehicle in a higher one,
// and those wait until their KEEP_LAST histories replace frames nobody took: seen as the last
// vehicles of a 50-vehicle burst losing their first frames (service_dds_test under ThreadSanitizer
// on a loaded machine). take_next_instance() after the instance served last gives each vehicle
// with a frame waiting one frame per round, oldest first.
//   InstanceRoundRobin<msg::FeatureFramePubSubType> rr(reader);
//   rr.sample().pedestrians().reserve(msg::MAX_PEDESTRIANS);   // once: no allocation afterwards
//   while (rr.take()) use(rr.sample(), rr.info());
// Thread safety: one thread (the one that takes).
#pragma once

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

namespace curbside::dds {

template <typename PubSubType>
class InstanceRoundRobin {
 public:
  using Sample = typename PubSubType::type;

  explicit InstanceRoundRobin(eprosima::fastdds::dds::DataReader* reader) : reader_(reader), samples_(1), infos_(1) {}

  // The sample take() filled; reused by every take(), so capacity reserved here stays. (Through
  // buffer(): operator[] throws while the length is 0, as it is before the first take.)
  Sample& sample() noexcept { return *static_cast<Sample*>(samples_.buffer()[0]); }
  const eprosima::fastdds::dds::SampleInfo& info() const noexcept {
    return *static_cast<const eprosima::fastdds::dds::SampleInfo*>(infos_.buffer()[0]);
  }

  // Takes the oldest sample of the next instance after the one served last that has a sample,
  // wrapping around to the first; false when no instance has one.
  bool take() {
    for (int pass = 0; pass < 2; ++pass) {
      // The sequences own one element each: take_next_instance() deserializes into it.
      samples_.length(0);
      infos_.length(0);
      if (reader_->take_next_instance(samples_, infos_, 1, cursor_) ==
              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK &&
          infos_.length() == 1) {
        cursor_ = infos_[0].instance_handle;
        return true;
      }
      if (cursor_ == eprosima::fastrtps::rtps::c_InstanceHandle_Unknown) return false;
      cursor_ = eprosima::fastrtps::rtps::c_InstanceHandle_Unknown;  // past the last instance: start over
    }
    return false;
  }

 private:
  eprosima::fastdds::dds::DataReader* reader_;
  eprosima::fastdds::dds::LoanableSequence<Sample> samples_;
  eprosima::fastdds::dds::LoanableSequence<eprosima::fastdds::dds::SampleInfo> infos_;
  eprosima::fastrtps::rtps::InstanceHandle_t cursor_ = eprosima::fastrtps::rtps::c_InstanceHandle_Unknown;
};

}  // namespace curbside::dds
