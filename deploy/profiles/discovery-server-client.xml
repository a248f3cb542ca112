<?xml version="1.0" encoding="UTF-8" ?>
<!--
  discovery-server-client: a Curbside participant (curbsided, replay, planner, load, probe) that
  discovers its peers ONLY through the Discovery Server of discovery-server-server.xml, at
  127.0.0.1:11811 as shipped. No multicast and no initial peers: without the server, nothing is
  discovered (tests/deploy/discovery_server_test.cpp asserts it). Data then flows directly
  between the participants (shared memory on one host, UDPv4 otherwise), not through the server.
  Select it with  CURBSIDE_DDS_PROFILE=deploy/profiles/discovery-server-client.xml
  CURBSIDE_DDS_PARTICIPANT_PROFILE=curbside_ds_client  (curbsided: "participant_profile" in its
  config file). For a fleet: replace 127.0.0.1 in the server locator by the server's address and
  the whitelist address by this host's address. docs/deploy.md ("discovery server").
  Fast DDS 2.9.1 quirk: inside <userTransports> the parser accepts <transport_id>, not <id>.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>curbside_ds_client_shm</transport_id>
        <type>SHM</type>
        <segment_size>4194304</segment_size>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>curbside_ds_client_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="curbside_ds_client">
      <rtps>
        <name>curbside</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>curbside_ds_client_shm</transport_id>
          <transport_id>curbside_ds_client_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
