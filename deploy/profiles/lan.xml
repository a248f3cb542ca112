<?xml version="1.0" encoding="UTF-8" ?>
<!--
  lan: a fleet across hosts on one trusted LAN segment (several curbsided instances sharded by
  partition, clients on other machines). NEVER used by tests: it is refused by the loopback
  policy on purpose (its whitelist is not 127.0.0.1).

  >>> EDIT BEFORE USE: replace 192.0.2.10 (a documentation-only address, RFC 5737, that no
  >>> machine has) with the IPv4 address of THIS host's interface on the fleet network, one
  >>> <address> per interface. Fast DDS 2.9 takes IP addresses here, not interface names.
  >>> With the placeholder left in, no interface matches, so the profile cannot work.

  Shared memory stays on for peers on the same host. Discovery is Fast DDS's default SIMPLE
  protocol: SPDP multicast to 239.255.0.1 on the whitelisted interface(s), so every participant
  on the segment finds the others with no list of peers. Cost: discovery traffic grows with
  (participants)^2; past a few dozen participants, or where multicast is blocked, use the
  discovery-server profiles. docs/deploy.md ("lan").
  Fast DDS 2.9.1 quirk: inside <userTransports> the parser accepts <transport_id>, not <id>.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>curbside_lan_shm</transport_id>
        <type>SHM</type>
        <segment_size>16777216</segment_size>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>curbside_lan_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>192.0.2.10</address> <!-- PLACEHOLDER: this host's fleet-network IPv4 address -->
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="curbside_lan">
      <rtps>
        <name>curbside</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>curbside_lan_shm</transport_id>
          <transport_id>curbside_lan_udp</transport_id>
        </userTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
