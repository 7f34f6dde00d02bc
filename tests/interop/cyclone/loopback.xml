<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Cyclone DDS 0.10 configuration for joining the AAM-VDT bus on this host only (the counterpart of the Fast DDS
  profile vdt.localhost in config/dds/profiles.xml): UDP on 127.0.0.1 only, no multicast, unicast discovery to
  the peers on 127.0.0.1. Fast DDS participants take ids 0..63 on a host (maxInitialPeersRange 64), so Cyclone
  probes as many participant indices. Use it with any Cyclone program: CYCLONEDDS_URI=file:///path/loopback.xml
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>63</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
