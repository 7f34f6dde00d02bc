<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS participant profiles for a site of several ground machines (docs/DEPLOYMENT.md). One file for the
  whole site, the same on every host: Fast DDS 2.9.1 has no variables in XML, and the interface whitelist of
  2.9.1 matches IP addresses only (names from 2.13), so the file lists every host's address and each host's
  participants use the one that is local to them (entries that are not local are skipped; if none is local the
  library logs "All whitelist interfaces were filtered out" and hears nothing).

  The example site (edit the addresses for yours; the namespace tests recreate exactly this site):
    twin     198.18.15.10   flight-dynamics, aerodb-service, recorder, discovery server 0
    gateway  198.18.15.20   d2p-gateway (+ the aircraft behind it, MAVLink on the host's loopback)
    operator 198.18.15.30   console, vdt pub/fly, discovery server 1 (BACKUP)
    observer 198.18.15.40   vdt, the Cyclone observer
  198.18.0.0/15 is the range reserved for network benchmarks (RFC 2544): not routed anywhere.

  Choose a profile with VDT_DDS_PROFILES=<this file> and VDT_DDS_PROFILE=<name> (the launcher sets both from
  the host's launch file), or dds.profile in a service's config:
    vdt.lan            simple discovery, unicast to the initial peers (every host), no multicast
    vdt.ds.client      discovery through the Discovery Server (server 0, backup server 1)
    vdt.ds.observer    the same as a SUPER_CLIENT: sees every participant and endpoint (vdt list, recorder)
    vdt.ds.server0/1   the servers themselves: fast-discovery-server -x vdt.ds.server0@site.xml

  Shared memory is off everywhere: /dev/shm crosses network namespaces, and SHM bypasses the network where
  faults are injected (and survives kill -9 badly, see profiles.xml).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>vdt_site_udp</transport_id>
        <type>UDPv4</type>
        <!-- Initial peers without a port are tried on this many participant ids per host (4 by default): the
             twin host runs the launcher, three services, a discovery server and whatever vdt is attached. -->
        <maxInitialPeersRange>16</maxInitialPeersRange>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <interfaceWhiteList>
          <address>198.18.15.10</address>
          <address>198.18.15.20</address>
          <address>198.18.15.30</address>
          <address>198.18.15.40</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="vdt.lan">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>vdt_site_udp</transport_id>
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
          <!-- A locator without an address: announced once per local interface the whitelist lets through, so
               each host announces its own site address and nothing else. Defining it (and the initial peers)
               also turns multicast off. -->
          <metatrafficUnicastLocatorList>
            <locator/>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>198.18.15.10</address></udpv4></locator>
            <locator><udpv4><address>198.18.15.20</address></udpv4></locator>
            <locator><udpv4><address>198.18.15.30</address></udpv4></locator>
            <locator><udpv4><address>198.18.15.40</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- A client of both discovery servers. The prefixes are those `fast-discovery-server -i N` gives
         (44.53.<N>.5f.45.50.52.4f.53.49.4d.41, "DS<N>_EPROSIMA"): the servers below use the same ones. -->
    <participant profile_name="vdt.ds.client">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>vdt_site_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>198.18.15.10</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
              <RemoteServer prefix="44.53.01.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>198.18.15.30</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <clientAnnouncementPeriod>
              <nanosec>450000000</nanosec>
            </clientAnnouncementPeriod>
            <leaseDuration>
              <sec>5</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator/>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>

    <!-- Observers: Discovery Server v2 relays only what matches a client's endpoints, and a monitor must see
         everything (ROS_SUPER_CLIENT does not exist in 2.9.1: it is set here). -->
    <participant profile_name="vdt.ds.observer">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>vdt_site_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SUPER_CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>198.18.15.10</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
              <RemoteServer prefix="44.53.01.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>198.18.15.30</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <clientAnnouncementPeriod>
              <nanosec>450000000</nanosec>
            </clientAnnouncementPeriod>
            <leaseDuration>
              <sec>5</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator/>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>

    <!-- Discovery server 0 (twin host). Stop it with SIGINT: in 2.9.1 SIGTERM kills it without a clean
         shutdown (systemd: KillSignal=SIGINT). -->
    <participant profile_name="vdt.ds.server0">
      <rtps>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>vdt_site_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <leaseDuration>
              <sec>5</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>198.18.15.10</address><port>11811</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>

    <!-- Discovery server 1 (operator host), a BACKUP: it persists its discovery state in its working
         directory (server-<prefix>*.json/.db) and restarts from it. Linked to server 0, so that clients that
         reach only one of the two still discover each other. -->
    <participant profile_name="vdt.ds.server1">
      <rtps>
        <prefix>44.53.01.5f.45.50.52.4f.53.49.4d.41</prefix>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>vdt_site_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>BACKUP</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>198.18.15.10</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
            <leaseDuration>
              <sec>5</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>1</sec>
            </leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>198.18.15.30</address><port>11811</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
