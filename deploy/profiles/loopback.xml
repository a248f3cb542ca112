<?xml version="1.0" encoding="UTF-8" ?>
<!--
  loopback: every Curbside test, demo and benchmark uses this profile (or a stricter one).
  Shared memory plus UDPv4 bound to 127.0.0.1 only; no multicast anywhere; discovery through
  unicast initial peers on 127.0.0.1. Nothing this participant sends can leave the host.
  Why each element is here: docs/deploy.md ("loopback"). Fast DDS 2.9.1 quirk: inside
  <userTransports> the parser accepts <transport_id>, not the XSD's <id>.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>curbside_loopback_shm</transport_id>
        <type>SHM</type>
        <segment_size>4194304</segment_size>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>curbside_loopback_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- initial peers without a port probe participant ids 0..N-1: leave room for the
             service, its standby, replay, planner, load generator and test peers on one host -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="curbside_loopback" is_default_profile="true">
      <rtps>
        <name>curbside</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>curbside_loopback_shm</transport_id>
          <transport_id>curbside_loopback_udp</transport_id>
        </userTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
