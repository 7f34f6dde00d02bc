<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS participant profiles of AAM-VDT. Every process creates its participant from one of these
  (dds.profile in its config, or VDT_DDS_PROFILE; default vdt.localhost).

  vdt.localhost keeps every packet on this host: discovery and user data go over UDP on 127.0.0.1 only; no
  multicast, no other interface. Discovery is unicast to the initial peers on 127.0.0.1, which Fast DDS
  expands to maxInitialPeersRange participant ids per host (4 by default, too few for a full system plus
  observers and tests): 64 here.

  No shared memory by default: over Fast DDS 2.9's SHM transport a process killed with SIGKILL can leave its
  port to be "cleaned" while others still write into it, and processes started afterwards heard nothing
  (measured: 4 of 10 subscribers killed and restarted beside a 100 Hz twin stayed deaf for good; 0 of 10 over
  UDP). Test teams kill processes on purpose, so the default must survive it. vdt.localhost.shm adds shared
  memory for whoever needs its lower CPU cost and never kills a process.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>vdt_loopback_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>64</maxInitialPeersRange>
        <!-- 4 MiB socket buffers: with the kernel's 208 KiB, one gateway taking 100 twins at 100 Hz delivered
             130 ms late on a whole core (bench_d2p_gateway); with these, 4.8 ms on a third of one. The kernel
             caps them at net.core.rmem_max / wmem_max (README). -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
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

    <!-- vdt.localhost plus shared memory for same-host data: less CPU per sample, but see above: not for
         runs in which processes are killed. -->
    <participant profile_name="vdt.localhost.shm">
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
