#include "curbside/dds/profile_loader.hpp"

#include <filesystem>
#include <mutex>
#include <set>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

namespace curbside::dds {

Status load_profiles_file(const std::string& path) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return not_found("DDS profile file '" + path + "' does not exist");
  }
  const std::string key = std::filesystem::canonical(path, ec).string();
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.count(key)) return Status::ok_status();
  auto* factory = eprosima::fastdds::dds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(path) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    return invalid_argument("DDS profile file '" + path +
                            "' was rejected by the Fast DDS XML parser (see its log above)");
  }
  loaded.insert(key);
  return Status::ok_status();
}

}  // namespace curbside::dds
