<?xml version="1.0" encoding="UTF-8" ?>
<!--
  discovery-server-server: the Fast DDS Discovery Server (a SERVER participant) that every
  Curbside participant with discovery-server-client.xml registers with. No multicast: clients
  send their announcements to the server only, and the server tells each client about the
  participants whose endpoints match its own. Run it with the Debian fastdds-tools CLI:
    fastdds discovery -x deploy/profiles/discovery-server-server.xml
  (the CLI takes the profile marked is_default_profile; it creates its participant on domain 0,
  which does not matter: clients reach the server through the locator below, whatever their
  domain — checked by tests/deploy/discovery_server_test.cpp). It can also be a curbside program
  that creates a participant with profile curbside_ds_server.
  As shipped it listens on 127.0.0.1:11811 (tests, one host). For a fleet, replace 127.0.0.1 by
  the server host's address in BOTH the locator and the whitelist, and in the client profile.
  The GUID prefix is the one `fastdds discovery -i 0` uses (44.53.<id>.5f.45.50.52.4f.53.49.4d.41).
  docs/deploy.md ("discovery server").
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>curbside_ds_server_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="curbside_ds_server" is_default_profile="true">
      <rtps>
        <name>curbside-discovery-server</name>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>curbside_ds_server_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
