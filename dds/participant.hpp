// Participant: the owning handle of one DomainParticipant with its Publisher, Subscriber and the
// topics created through it. Built only by create(), which loads the profile files, checks the
// loopback policy when asked to (before anything is sent), and never leaks on failure.
//   ParticipantOptions o;  o.domain_id = 7;  o.profile_files = {"deploy/profiles/loopback.xml"};
//   auto p = Participant::create(o);          // Result<std::unique_ptr<Participant>>
//   auto w = Writer<msg::FeatureFramePubSubType>::create(**p, "curbside/features", "features_writer");
// Destroy writers and readers before their Participant (declare them after it).
// Thread safety: create()/topic() are for set-up threads; the handle itself is immutable after.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include "curbside/base/status.hpp"

namespace curbside::dds {

struct ParticipantOptions {
  int domain_id = 0;
  std::vector<std::string> profile_files;  // loaded in order; later files may use earlier ones
  std::string participant_profile = "curbside_loopback";
  std::string name;  // shown in discovery; empty keeps the profile's
  // Refuse any participant the loopback policy rejects. CURBSIDE_REQUIRE_LOOPBACK=1 in the
  // environment forces this on for every participant of the process.
  bool require_loopback = false;
  std::vector<std::string> partitions;  // publisher and subscriber partitions (sharding)
  // DDS Security (dds/security_settings.hpp): a scripts/make-pki folder and the identity to run
  // as. Empty security_dir: taken from CURBSIDE_DDS_SECURITY_DIR / CURBSIDE_DDS_IDENTITY, so any
  // program runs secure through its environment alone; both empty: security off.
  std::string security_dir;
  std::string security_identity;
};

class Participant {
 public:
  [[nodiscard]] static Result<std::unique_ptr<Participant>> create(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* get() const noexcept { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const noexcept { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const noexcept { return subscriber_; }
  int domain_id() const noexcept { return domain_id_; }

  // Registers the type (once) and returns the topic with this name (created once).
  [[nodiscard]] Result<eprosima::fastdds::dds::Topic*> topic(
      const std::string& name, std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type);

 private:
  Participant() = default;
  // Members in creation order; the destructor deletes in reverse.
  int domain_id_ = 0;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex topics_mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace curbside::dds
