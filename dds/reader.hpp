// Reader<PubSubType>: the owning handle of one typed DataReader (QoS from a named XML profile,
// optionally edited by a QosOverride before creation, like Writer's), read on a thread the caller
// owns through a WaitSet, never on the transport's listener thread.
//   auto r = Reader<msg::IntentFramePubSubType>::create(participant, "curbside/intent", "curbside_intent_reader");
//   std::vector<msg::IntentFrame> got;
//   while (running) if ((*r)->wait_for_data(100ms)) (*r)->take(got);
// Thread safety: one thread calls wait_for_data()/take(); matched() from anywhere.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "curbside/base/status.hpp"
#include "curbside/dds/participant.hpp"
#include "curbside/dds/poll_until.hpp"

namespace curbside::dds {

template <typename PubSubType>
class Reader {
 public:
  using Sample = typename PubSubType::type;
  // Edits the QoS read from the profile (empty: the profile as is).
  using QosOverride = std::function<void(eprosima::fastdds::dds::DataReaderQos&)>;

  // `type`: the type support to register (default: a new PubSubType); a guarded one decides
  // how samples decode (dds/guarded_types.hpp).
  [[nodiscard]] static Result<std::unique_ptr<Reader>> create(Participant& participant, const std::string& topic_name,
                                                              const std::string& qos_profile,
                                                              const QosOverride& qos_override = {},
                                                              std::unique_ptr<PubSubType> type = nullptr) {
    if (!type) {
      if constexpr (std::is_default_constructible_v<PubSubType>) type = std::make_unique<PubSubType>();
    }
    if (!type) return invalid_argument("no type support given for '" + topic_name + "'");
    auto topic = participant.topic(topic_name, std::move(type));
    if (!topic) return topic.status();
    // Always through the profile's QoS, so the override (if any) edits exactly what the profile says.
    eprosima::fastdds::dds::DataReaderQos qos;
    if (participant.subscriber()->get_datareader_qos_from_profile(qos_profile, qos) !=
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      return invalid_argument("no DataReader QoS profile '" + qos_profile + "' for '" + topic_name + "'");
    }
    if (qos_override) qos_override(qos);
    auto* reader = participant.subscriber()->create_datareader(*topic, qos);
    if (!reader) {
      return invalid_argument("could not create DataReader on '" + topic_name + "' with QoS profile '" + qos_profile +
                              "' (inconsistent QoS, or not permitted by DDS security)");
    }
    return std::unique_ptr<Reader>(new Reader(participant, reader));
  }

  ~Reader() {
    waitset_.detach_condition(reader_->get_statuscondition());
    participant_.subscriber()->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // True when data may be available; false on timeout.
  // Reuses one ConditionSeq: a fresh one per call was a heap allocation per wake-up of the
  // service's receive thread.
  bool wait_for_data(std::chrono::milliseconds timeout) {
    eprosima::fastrtps::Duration_t d(static_cast<int32_t>(timeout.count() / 1000),
                                     static_cast<uint32_t>((timeout.count() % 1000) * 1000000));
    return waitset_.wait(active_, d) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  // Appends every available valid sample to `out` (up to `max`), and its SampleInfo to `infos`
  // if given (which writer sent it: publication_handle); returns how many were added.
  size_t take(std::vector<Sample>& out, size_t max = SIZE_MAX,
              std::vector<eprosima::fastdds::dds::SampleInfo>* infos = nullptr) {
    size_t n = 0;
    eprosima::fastdds::dds::SampleInfo info;
    while (n < max) {
      out.emplace_back();
      if (reader_->take_next_sample(&out.back(), &info) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        out.pop_back();
        break;
      }
      if (!info.valid_data) {
        out.pop_back();
        continue;
      }
      if (infos) infos->push_back(info);
      ++n;
    }
    return n;
  }

  int matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }

  [[nodiscard]] bool wait_for_matched(int n, std::chrono::milliseconds timeout) const {
    return poll_until([&] { return matched() >= n; }, timeout);
  }

  // Samples the middleware reports lost (gaps it gave up on) and rejected (history full), for
  // diagnostics when a reliable stream has a hole.
  std::string loss_report() const {
    eprosima::fastdds::dds::SampleLostStatus lost;
    eprosima::fastdds::dds::SampleRejectedStatus rejected;
    reader_->get_sample_lost_status(lost);
    reader_->get_sample_rejected_status(rejected);
    return "middleware reports " + std::to_string(lost.total_count) + " lost, " + std::to_string(rejected.total_count) +
           " rejected samples";
  }

  eprosima::fastdds::dds::DataReader* get() const noexcept { return reader_; }

  // Makes wait_for_data() also wake when `other` has data (one thread waiting on several
  // readers). Detach before `other` is destroyed.
  template <typename Other>
  void wake_also_for(Reader<Other>& other) {
    waitset_.attach_condition(other.get()->get_statuscondition());
    ++attached_;
    active_.reserve(static_cast<size_t>(attached_));  // wait() fills it without allocating
  }
  template <typename Other>
  void stop_waking_for(Reader<Other>& other) {
    waitset_.detach_condition(other.get()->get_statuscondition());
  }

 private:
  Reader(Participant& participant, eprosima::fastdds::dds::DataReader* reader)
      : participant_(participant), reader_(reader) {
    auto& condition = reader_->get_statuscondition();
    condition.set_enabled_statuses(eprosima::fastdds::dds::StatusMask::data_available());
    waitset_.attach_condition(condition);
    active_.reserve(1);  // the one condition attached (wake_also_for adds more)
  }
  Participant& participant_;
  eprosima::fastdds::dds::DataReader* reader_;
  eprosima::fastdds::dds::WaitSet waitset_;
  eprosima::fastdds::dds::ConditionSeq active_;
  int attached_ = 1;
};

}  // namespace curbside::dds
