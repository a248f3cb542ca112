// ObservationPublisher: the typed, owning writer of curbside/observations (QoS profile
// curbside_features_writer: the same per-vehicle history and instance limits as features). A
// vehicle or simulator hands it what the streaming extractor takes (data::ObservationFrame,
// streaming_extractor_frame.hpp) and the service computes the features; publish() converts and
// checks the IDL's bounds first, so an oversize frame is refused with the field named instead of
// vanishing in Fast DDS (shared/dds/NOTES.md). The frame's stamp_ns is the sample's
// source_stamp_ns: the service refuses one outside its stamp window (docs/idl.md, "Limits").
//   auto pub = ObservationPublisher::create(*participant);
//   Status s = (*pub)->publish(vehicle_id, frame_seq, frame);
// Thread safety: one thread per publisher (it reuses one sample); to_sample() is a pure function.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>

#include "curbside/base/status.hpp"
#include "curbside/data/streaming_extractor_frame.hpp"
#include "curbside/dds/writer.hpp"
#include "curbside/idl/curbsidePubSubTypes.h"

namespace curbside::client {

class ObservationPublisher {
 public:
  [[nodiscard]] static Result<std::unique_ptr<ObservationPublisher>> create(dds::Participant& participant);

  // `frame` as the IDL sample (into `out`, whose sequences are reused). invalid_argument naming
  // the field when it does not fit the IDL: more than MAX_ROAD_USERS road users,
  // MAX_DECISION_VOTES votes or MAX_DESCRIPTIONS descriptions, a text over
  // MAX_DESCRIPTION_CHARS bytes, a negative stamp, frame index or track id. Every other rule
  // (boxes, increasing frames, ...) is the service's, answered by name.
  [[nodiscard]] static Status to_sample(uint32_t vehicle_id, uint64_t frame_seq, const data::ObservationFrame& frame,
                                        msg::ObservationFrame& out);
  // to_sample(), then write: invalid_argument naming the field, or unavailable if DDS refused it.
  [[nodiscard]] Status publish(uint32_t vehicle_id, uint64_t frame_seq, const data::ObservationFrame& frame);

  int matched() const { return writer_->matched(); }
  [[nodiscard]] bool wait_for_matched(int n, std::chrono::milliseconds timeout) const {
    return writer_->wait_for_matched(n, timeout);
  }
  [[nodiscard]] bool wait_for_acknowledgments(std::chrono::milliseconds timeout) {
    return writer_->wait_for_acknowledgments(timeout);
  }

 private:
  explicit ObservationPublisher(std::unique_ptr<dds::Writer<msg::ObservationFramePubSubType>> w)
      : writer_(std::move(w)) {}
  std::unique_ptr<dds::Writer<msg::ObservationFramePubSubType>> writer_;
  msg::ObservationFrame sample_;
};

}  // namespace curbside::client
