<?xml version="1.0" encoding="UTF-8"?>
<!-- cfsnav's Cyclone DDS profile inside docker-compose (deploy/docker-compose.yml): the
     container's eth0 on the compose network, no multicast, and the learner's service name as
     the one peer: every actor announces itself to the learner, which learns the actor's
     address from that announcement (actors need not discover each other). The large-sample
     tuning of cyclonedds.xml. Across hosts, list each host (or the learner's) as a Peer and
     name the interface that reaches them. -->
<CycloneDDS><Domain id="any">
  <General>
    <Interfaces><NetworkInterface name="eth0"/></Interfaces>
    <AllowMulticast>false</AllowMulticast>
    <MaxMessageSize>65500B</MaxMessageSize>
    <FragmentSize>63KiB</FragmentSize>
  </General>
  <Discovery>
    <ParticipantIndex>auto</ParticipantIndex>
    <MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
    <Peers><Peer address="learner"/></Peers>
  </Discovery>
  <Internal>
    <SocketReceiveBufferSize min="default" max="4MiB"/>
    <SocketSendBufferSize min="default" max="4MiB"/>
    <NackDelay>1ms</NackDelay>
    <HeartbeatInterval>2ms</HeartbeatInterval>
  </Internal>
</Domain></CycloneDDS>
