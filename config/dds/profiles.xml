<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS participant profiles of AAM-VDT. Every process creates its participant from one of these
  (dds.profile in its config, or VDT_DDS_PROFILE; default vdt.localhost).

  vdt.localhost keeps every packet on this host: discovery and user data go over UDP on 127.0.0.1 only and
  over shared memory; no multicast, no other interface. Discovery is unicast to the initial peers on
  127.0.0.1, which Fast DDS expands to maxInitialPeersRange participant ids per host (4 by default, too few
  for a full system plus observers and tests): 64 here.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>vdt_loopback_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>64</maxInitialPeersRange>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>vdt_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="vdt.localhost" is_default_profile="true">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>vdt_shm</transport_id>
          <transport_id>vdt_loopback_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration>
              <sec>5</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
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
