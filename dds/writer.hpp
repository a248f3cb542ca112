// Writer<PubSubType>: the owning handle of one typed DataWriter, its QoS taken from a named XML
// profile (QoS lives only in deploy/profiles/*.xml). A per-writer setting the XML cannot hold
// for every instance (OWNERSHIP strength of one service replica) is applied on top by an optional
// override that edits the profile's QoS before the writer is created.
//   auto w = Writer<msg::FeatureFramePubSubType>::create(participant, "curbside/features", "curbside_features_writer");
//   Status s = (*w)->write(frame);
// Thread safety: write() may be called from any thread (Fast DDS serialises internally).
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include "curbside/base/status.hpp"
#include "curbside/dds/participant.hpp"
#include "curbside/dds/poll_until.hpp"

namespace curbside::dds {

template <typename PubSubType>
class Writer {
 public:
  using Sample = typename PubSubType::type;
  // Edits the QoS read from the profile (empty: the profile as is).
  using QosOverride = std::function<void(eprosima::fastdds::dds::DataWriterQos&)>;

  [[nodiscard]] static Result<std::unique_ptr<Writer>> create(Participant& participant, const std::string& topic_name,
                                                              const std::string& qos_profile,
                                                              const QosOverride& qos_override = {}) {
    auto topic = participant.topic(topic_name, std::make_unique<PubSubType>());
    if (!topic) return topic.status();
    // Always through the profile's QoS, so the override (if any) edits exactly what the profile says.
    eprosima::fastdds::dds::DataWriterQos qos;
    if (participant.publisher()->get_datawriter_qos_from_profile(qos_profile, qos) !=
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      return invalid_argument("no DataWriter QoS profile '" + qos_profile + "' for '" + topic_name + "'");
    }
    if (qos_override) qos_override(qos);
    auto* writer = participant.publisher()->create_datawriter(*topic, qos);
    if (!writer) {
      return invalid_argument("could not create DataWriter on '" + topic_name + "' with QoS profile '" + qos_profile +
                              "' (inconsistent QoS, or not permitted by DDS security)");
    }
    return std::unique_ptr<Writer>(new Writer(participant, writer));
  }

  ~Writer() { participant_.publisher()->delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // unavailable when the sample could not be queued (history full past max_blocking_time, or a
  // sequence longer than its IDL bound, which Fast DDS 2.9 refuses silently).
  [[nodiscard]] Status write(const Sample& sample) {
    if (writer_->write(const_cast<Sample*>(&sample))) return Status::ok_status();
    return unavailable("DataWriter::write refused the sample on '" + std::string(writer_->get_topic()->get_name()) +
                       "'");
  }

  int matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

  // Waits until at least `n` readers are matched.
  [[nodiscard]] bool wait_for_matched(int n, std::chrono::milliseconds timeout) const {
    return poll_until([&] { return matched() >= n; }, timeout);
  }

  // Waits until every written sample is acknowledged by all matched reliable readers.
  [[nodiscard]] bool wait_for_acknowledgments(std::chrono::milliseconds timeout) {
    eprosima::fastrtps::Duration_t d(static_cast<int32_t>(timeout.count() / 1000),
                                     static_cast<uint32_t>((timeout.count() % 1000) * 1000000));
    return writer_->wait_for_acknowledgments(d) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  eprosima::fastdds::dds::DataWriter* get() const noexcept { return writer_; }

 private:
  Writer(Participant& participant, eprosima::fastdds::dds::DataWriter* writer)
      : participant_(participant), writer_(writer) {}
  Participant& participant_;
  eprosima::fastdds::dds::DataWriter* writer_;
};

}  // namespace curbside::dds
