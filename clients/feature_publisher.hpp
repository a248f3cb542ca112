// FeaturePublisher: the typed, owning writer of curbside/features (QoS profile
// curbside_features_writer). publish() validates the frame first (frame_validation.hpp), so an
// oversize or malformed frame is refused with the field named instead of vanishing in Fast DDS.
//   auto pub = FeaturePublisher::create(*participant, &bundle.schema);
//   Status s = (*pub)->publish(frame);
// Thread safety: publish() may be called from any thread; the schema must outlive the publisher.
#pragma once

#include <chrono>
#include <memory>

#include "curbside/base/status.hpp"
#include "curbside/dds/writer.hpp"
#include "curbside/idl/curbsidePubSubTypes.h"
#include "curbside/model/feature_schema.hpp"

namespace curbside::client {

class FeaturePublisher {
 public:
  // `schema` may be null (bounds-only validation).
  [[nodiscard]] static Result<std::unique_ptr<FeaturePublisher>> create(dds::Participant& participant,
                                                                        const FeatureSchema* schema);
  // invalid_argument naming the field, or unavailable if DDS refused the sample.
  [[nodiscard]] Status publish(const msg::FeatureFrame& frame);
  // Readers (service instances) matched.
  int matched() const { return writer_->matched(); }
  [[nodiscard]] bool wait_for_matched(int n, std::chrono::milliseconds timeout) const {
    return writer_->wait_for_matched(n, timeout);
  }
  [[nodiscard]] bool wait_for_acknowledgments(std::chrono::milliseconds timeout) {
    return writer_->wait_for_acknowledgments(timeout);
  }

 private:
  FeaturePublisher(std::unique_ptr<dds::Writer<msg::FeatureFramePubSubType>> w, const FeatureSchema* schema)
      : writer_(std::move(w)), schema_(schema) {}
  std::unique_ptr<dds::Writer<msg::FeatureFramePubSubType>> writer_;
  const FeatureSchema* schema_;
};

}  // namespace curbside::client
