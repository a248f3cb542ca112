#include "curbside/dds/participant.hpp"

#include <cstdlib>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "curbside/dds/loopback_policy.hpp"
#include "curbside/dds/profile_loader.hpp"
#include "curbside/dds/security_settings.hpp"

namespace curbside::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

Result<std::unique_ptr<Participant>> Participant::create(const ParticipantOptions& options) {
  for (const auto& file : options.profile_files) CURBSIDE_RETURN_IF_ERROR(load_profiles_file(file));
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options.participant_profile, qos) != ReturnCode_t::RETCODE_OK) {
    return not_found("DDS participant profile '" + options.participant_profile +
                     "' is not defined in the loaded profile files");
  }
  if (!options.name.empty()) qos.name(options.name);
  // The environment can only tighten the policy: tests and the demo set it for every process.
  const char* env = std::getenv("CURBSIDE_REQUIRE_LOOPBACK");
  const bool require_loopback = options.require_loopback || (env && std::string(env) == "1");
  if (require_loopback) CURBSIDE_RETURN_IF_ERROR(check_loopback_only(qos));
  SecuritySettings security{options.security_dir, options.security_identity};
  if (!security.enabled()) {
    auto from_env = SecuritySettings::from_env();
    if (!from_env) return from_env.status();
    security = *from_env;
  }
  CURBSIDE_RETURN_IF_ERROR(security.apply(qos));

  std::unique_ptr<Participant> self(new Participant());
  self->domain_id_ = options.domain_id;
  // The exact QoS that was checked is the one used: no second lookup of the profile.
  self->participant_ = factory->create_participant(options.domain_id, qos);
  if (!self->participant_) {
    return unavailable("could not create a DDS participant on domain " + std::to_string(options.domain_id) +
                       (security.enabled() ? " with DDS security identity '" + security.identity + "' from " +
                                                 security.dir + " (see the Fast DDS security log above)"
                                           : std::string()));
  }
  fdds::PublisherQos pub_qos = fdds::PUBLISHER_QOS_DEFAULT;
  fdds::SubscriberQos sub_qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  for (const auto& partition : options.partitions) {
    pub_qos.partition().push_back(partition.c_str());
    sub_qos.partition().push_back(partition.c_str());
  }
  self->publisher_ = self->participant_->create_publisher(pub_qos);
  self->subscriber_ = self->participant_->create_subscriber(sub_qos);
  if (!self->publisher_ || !self->subscriber_) return internal_error("could not create DDS publisher/subscriber");
  return self;
}

Participant::~Participant() {
  if (!participant_) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

Result<fdds::Topic*> Participant::topic(const std::string& name, std::unique_ptr<fdds::TopicDataType> type) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  auto it = topics_.find(name);
  if (it != topics_.end()) return it->second;
  const std::string type_name = type->getName();
  fdds::TypeSupport support(type.release());
  if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    return internal_error("could not register DDS type " + type_name);
  }
  fdds::Topic* topic = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (!topic) return internal_error("could not create DDS topic '" + name + "' of type " + type_name);
  topics_.emplace(name, topic);
  return topic;
}

}  // namespace curbside::dds
