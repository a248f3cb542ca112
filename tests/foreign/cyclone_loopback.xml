<?xml version="1.0" encoding="UTF-8" ?>
<!--
  cyclone_loopback: the Cyclone DDS configuration of the foreign fuzz participant
  (tests/foreign/fuzz), passed through CYCLONEDDS_URI. Like deploy/profiles/loopback.xml for Fast
  DDS, nothing it sends can leave the host:
  - the loopback interface only, and no multicast at all (Cyclone's default discovery is
    multicast SPDP to 239.255.0.1);
  - discovery by unicast to 127.0.0.1 only, probing participant indices 0..MaxAutoParticipantIndex
    (Fast DDS participants on the host take indices from 0: the service, the test's participant,
    ...; Fast DDS's own probing, maxInitialPeersRange 32, reaches Cyclone's index too);
  - no shared memory (iceoryx) and no other transport.
  The domain id is the caller's (Domain id="any": the program passes the test's
  CURBSIDE_DDS_DOMAIN to dds_create_participant).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <Transport>udp</Transport>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1" />
      </Peers>
    </Discovery>
    <SharedMemory>
      <Enable>false</Enable>
    </SharedMemory>
  </Domain>
</CycloneDDS>
