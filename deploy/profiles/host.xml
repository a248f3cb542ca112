<?xml version="1.0" encoding="UTF-8" ?>
<!--
  host: production on ONE machine (curbsided, its clients and a planner on the same host).
  Shared memory carries the data (Fast DDS picks SHM for peers on the same host); UDPv4 bound to
  127.0.0.1 carries discovery. Decision: no multicast at all, discovery through unicast initial
  peers on 127.0.0.1, so the deployment cannot leak onto the plant network even if a NIC is up
  (it passes the loopback policy, dds::check_loopback_only). Compared with loopback.xml (tests):
  16 MiB shared-memory segments (about 220 IDL-maximum 75 KB frames in flight, against 55)
  and room for 64 participants on the host. Cost: nothing off-host can join; use lan.xml or
  the discovery-server profiles for that. docs/deploy.md ("host").
  Fast DDS 2.9.1 quirk: inside <userTransports> the parser accepts <transport_id>, not <id>.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>curbside_host_shm</transport_id>
        <type>SHM</type>
        <segment_size>16777216</segment_size>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>curbside_host_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- initial peers without a port probe participant ids 0..63 -->
        <maxInitialPeersRange>64</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="curbside_host">
      <rtps>
        <name>curbside</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>curbside_host_shm</transport_id>
          <transport_id>curbside_host_udp</transport_id>
        </userTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- The same without shared memory, for a client that runs as ANOTHER user than curbsided
         (e.g. the planner under its own account while the systemd unit runs as `curbside`).
         Fast DDS 2.9's SHM segments and port files are per user: across users, discovery works
         (UDP) but no data arrives, silently (seen here with curbside-dds-probe as root and as
         nobody: 0 of 40 frames). A participant without SHM makes both ends use UDP on
         127.0.0.1. Only the cross-user client needs this profile. -->
    <participant profile_name="curbside_host_udp">
      <rtps>
        <name>curbside</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>curbside_host_udp</transport_id>
        </userTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
