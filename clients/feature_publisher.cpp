#include "curbside/clients/feature_publisher.hpp"

#include "curbside/clients/frame_validation.hpp"
#include "curbside/clients/subscription.hpp"

namespace curbside::client {

Result<std::unique_ptr<FeaturePublisher>> FeaturePublisher::create(dds::Participant& participant,
                                                                   const FeatureSchema* schema) {
  auto w = dds::Writer<msg::FeatureFramePubSubType>::create(participant, kFeaturesTopic, "curbside_features_writer");
  if (!w) return w.status();
  return std::unique_ptr<FeaturePublisher>(new FeaturePublisher(std::move(*w), schema));
}

Status FeaturePublisher::publish(const msg::FeatureFrame& frame) {
  if (auto s = validate_feature_frame(frame, schema_); !s.ok()) return s;
  return writer_->write(frame);
}

}  // namespace curbside::client
