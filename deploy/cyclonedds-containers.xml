<?xml version="1.0" encoding="UTF-8"?>
<!-- cfsnav's Cyclone DDS profile in containers: docker-compose (deploy/docker-compose.yml,
     mounted), the Docker Swarm stack (deploy/stack.yml) and Kubernetes (deploy/k8s), the
     latter two from the image's copy, /opt/cfsnav/deploy/cyclonedds-containers.xml. The
     container's eth0 (compose's network; the stack's overlay, which comes before
     docker_gwbridge's eth1; the pod's network), no multicast (overlays carry none), and one
     unicast peer: CFSNAV_DDS_PEER, by default "learner", the learner's service name. Every
     actor announces itself to that peer, and the learner learns the actor's address from the
     announcement (actors need not discover each other). Cyclone resolves that name once, at
     start: the actors' entry (deploy/entry.sh) starts an actor only once the name resolves,
     and restarts it when the name moves to a new address (a replaced learner task or pod).
     The participant range: each container has an address of its own and runs one process
     with one participant, so each takes index 0, and replicas never compete for indices
     however many there are. An actor announces itself to the peer's ports of indices
     0..MaxAutoParticipantIndex; 3 (not Cyclone 0.10's default 9, nor the 120 that one host
     of many processes needs, deploy/cyclonedds.xml) keeps that to 4 datagrams per period.
     The large-sample tuning of cyclonedds.xml. Across hosts without an orchestrator, name
     the interface that reaches the others and list their addresses under Peers. -->
<CycloneDDS><Domain id="any">
  <General>
    <Interfaces><NetworkInterface name="eth0"/></Interfaces>
    <AllowMulticast>false</AllowMulticast>
    <MaxMessageSize>65500B</MaxMessageSize>
    <FragmentSize>63KiB</FragmentSize>
  </General>
  <Discovery>
    <ParticipantIndex>auto</ParticipantIndex>
    <MaxAutoParticipantIndex>3</MaxAutoParticipantIndex>
    <Peers><Peer address="${CFSNAV_DDS_PEER:-learner}"/></Peers>
  </Discovery>
  <Internal>
    <SocketReceiveBufferSize min="default" max="4MiB"/>
    <SocketSendBufferSize min="default" max="4MiB"/>
    <NackDelay>1ms</NackDelay>
    <HeartbeatInterval>2ms</HeartbeatInterval>
  </Internal>
</Domain></CycloneDDS>
