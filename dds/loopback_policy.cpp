#include "curbside/dds/loopback_policy.hpp"

#include <memory>
#include <string>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

namespace curbside::dds {
namespace {

using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::LocatorList_t;

bool is_loopback_v4(const std::string& address) { return address.rfind("127.", 0) == 0; }

bool is_loopback(const Locator_t& locator) {
  if (locator.kind == LOCATOR_KIND_SHM) return true;
  if (locator.kind != LOCATOR_KIND_UDPv4) return false;  // TCP, UDPv6: not allowed here
  return locator.address[12] == 127;
}

Status check_list(const LocatorList_t& list, const std::string& field, bool must_be_empty) {
  size_t i = 0;
  for (const auto& locator : list) {
    if (must_be_empty) {
      return invalid_argument(field + " must be empty (no multicast), has " +
                              eprosima::fastrtps::rtps::IPLocator::ip_to_string(locator));
    }
    if (!is_loopback(locator)) {
      return invalid_argument(field + "[" + std::to_string(i) +
                              "] = " + eprosima::fastrtps::rtps::IPLocator::ip_to_string(locator) +
                              " is not a loopback UDPv4 or shared-memory locator");
    }
    ++i;
  }
  return Status::ok_status();
}

}  // namespace

Status check_loopback_only(const eprosima::fastdds::dds::DomainParticipantQos& qos) {
  using eprosima::fastdds::rtps::SharedMemTransportDescriptor;
  using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
  const std::string where = "participant '" + std::string(qos.name().c_str()) + "': ";
  if (qos.transport().use_builtin_transports) {
    return invalid_argument(where +
                            "transport.use_builtin_transports is true (the built-in UDP "
                            "transport binds every interface and multicasts discovery)");
  }
  if (qos.transport().user_transports.empty()) {
    return invalid_argument(where + "transport.user_transports is empty");
  }
  for (size_t i = 0; i < qos.transport().user_transports.size(); ++i) {
    const auto& t = qos.transport().user_transports[i];
    const std::string field = where + "transport.user_transports[" + std::to_string(i) + "]";
    if (std::dynamic_pointer_cast<SharedMemTransportDescriptor>(t)) continue;
    auto udp = std::dynamic_pointer_cast<UDPv4TransportDescriptor>(t);
    if (!udp) return invalid_argument(field + " is neither SHM nor UDPv4");
    if (udp->interfaceWhiteList.empty()) {
      return invalid_argument(field + ".interfaceWhiteList is empty (UDPv4 would use every interface)");
    }
    for (const auto& address : udp->interfaceWhiteList) {
      if (!is_loopback_v4(address)) {
        return invalid_argument(field + ".interfaceWhiteList contains non-loopback '" + address + "'");
      }
    }
  }
  const auto& builtin = qos.wire_protocol().builtin;
  CURBSIDE_RETURN_IF_ERROR(
      check_list(builtin.metatrafficMulticastLocatorList, where + "builtin.metatrafficMulticastLocatorList", true));
  CURBSIDE_RETURN_IF_ERROR(
      check_list(qos.wire_protocol().default_multicast_locator_list, where + "default_multicast_locator_list", true));
  if (builtin.metatrafficUnicastLocatorList.empty()) {
    return invalid_argument(where +
                            "builtin.metatrafficUnicastLocatorList is empty (Fast DDS "
                            "would then add the default multicast discovery locator)");
  }
  CURBSIDE_RETURN_IF_ERROR(
      check_list(builtin.metatrafficUnicastLocatorList, where + "builtin.metatrafficUnicastLocatorList", false));
  // A Discovery Server client talks to its servers only, and a server waits for clients: neither
  // needs initial peers. Every other protocol (SIMPLE) must have them, or it falls back to multicast.
  using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
  const auto protocol = builtin.discovery_config.discoveryProtocol;
  const bool is_client = protocol == DiscoveryProtocol_t::CLIENT || protocol == DiscoveryProtocol_t::SUPER_CLIENT;
  const bool is_server = protocol == DiscoveryProtocol_t::SERVER || protocol == DiscoveryProtocol_t::BACKUP;
  if (is_client && builtin.discovery_config.m_DiscoveryServers.empty()) {
    return invalid_argument(where +
                            "builtin.discovery_config is a Discovery Server CLIENT with no "
                            "discoveryServersList");
  }
  if (builtin.initialPeersList.empty() && !is_client && !is_server) {
    return invalid_argument(where +
                            "builtin.initialPeersList is empty (discovery would fall back "
                            "to multicast)");
  }
  CURBSIDE_RETURN_IF_ERROR(check_list(builtin.initialPeersList, where + "builtin.initialPeersList", false));
  CURBSIDE_RETURN_IF_ERROR(
      check_list(qos.wire_protocol().default_unicast_locator_list, where + "default_unicast_locator_list", false));
  for (const auto& server : builtin.discovery_config.m_DiscoveryServers) {
    CURBSIDE_RETURN_IF_ERROR(
        check_list(server.metatrafficUnicastLocatorList, where + "discovery server locators", false));
  }
  return Status::ok_status();
}

}  // namespace curbside::dds
