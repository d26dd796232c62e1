<?xml version="1.0" encoding="UTF-8"?>
<!-- cfsnav's Cyclone DDS profile for one host: everything on loopback (no multicast; peers
     found on localhost), tuned for MB-sized samples as measured on this kind of machine
     (docs/architecture.md, platform facts: 1.5-2.4 GB/s for 1-8 MB samples): 65500 B messages, 63 KiB fragments,
     4 MiB socket buffers, 1 ms NACK delay, 2 ms heartbeats; participant indices up to 120 so
     that dozens of actors fit on one host. It is also compiled into the binaries as the
     default (common/dds); select another with transport.cyclonedds_config or CYCLONEDDS_URI. -->
<CycloneDDS><Domain id="any">
  <General>
    <Interfaces><NetworkInterface name="lo"/></Interfaces>
    <AllowMulticast>false</AllowMulticast>
    <MaxMessageSize>65500B</MaxMessageSize>
    <FragmentSize>63KiB</FragmentSize>
  </General>
  <Discovery>
    <ParticipantIndex>auto</ParticipantIndex>
    <MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
    <Peers><Peer address="localhost"/></Peers>
  </Discovery>
  <Internal>
    <SocketReceiveBufferSize min="4MiB"/>
    <SocketSendBufferSize min="4MiB"/>
    <NackDelay>1ms</NackDelay>
    <HeartbeatInterval>2ms</HeartbeatInterval>
  </Internal>
</Domain></CycloneDDS>
