# DDS Security and an encrypted overlay for deploy/stack.yml (deploy/swarm.sh deploy --secure):
#   docker stack deploy -c deploy/stack.yml -c deploy/stack.secure.yml cfsnav
# The overlay's VXLAN traffic between nodes is IPsec-encrypted (Docker's `encrypted` option),
# and over it DDS Security: only the run's identities join, every sample is encrypted, and each
# actor may write only its own partition (README, "Faults, bad input and trust").
# The certificates are swarm secrets (deploy/swarm.sh secrets --certs DIR): the learner gets the
# CA, the governance and its own identity; the actors the CA, the governance and one tar of the
# actor identities, from which each task unpacks its own (deploy/entry.sh): a swarm gives
# every task of a service the same secrets, and an actor's id comes from its slot. So every
# actor task holds every actor's key, never the learner's; the permissions still bind each
# identity to its own partition. Replicas beyond the bundle's identities fail, one line each.
version: "3.8"

services:
  learner:
    environment:
      CFSNAV_DDS_CERTS: /run/secrets/dds
    secrets:
      - {source: dds_ca, target: dds/ca.pem, uid: "10001", gid: "10001", mode: 0400}
      - {source: dds_governance, target: dds/governance.p7s, uid: "10001", gid: "10001", mode: 0400}
      - {source: dds_learner_cert, target: dds/learner/cert.pem, uid: "10001", gid: "10001", mode: 0400}
      - {source: dds_learner_key, target: dds/learner/key.pem, uid: "10001", gid: "10001", mode: 0400}
      - {source: dds_learner_permissions, target: dds/learner/permissions.p7s, uid: "10001", gid: "10001", mode: 0400}

  actor:
    environment:
      CFSNAV_DDS_CERTS: /run/secrets/dds
    secrets:
      - {source: dds_ca, target: dds/ca.pem, uid: "10001", gid: "10001", mode: 0400}
      - {source: dds_governance, target: dds/governance.p7s, uid: "10001", gid: "10001", mode: 0400}
      - {source: dds_actors, target: dds/actors.tar, uid: "10001", gid: "10001", mode: 0400}

networks:
  cfsnav:
    driver_opts:
      encrypted: "true"

secrets:
  dds_ca: {external: true, name: cfsnav_dds_ca}
  dds_governance: {external: true, name: cfsnav_dds_governance}
  dds_learner_cert: {external: true, name: cfsnav_dds_learner_cert}
  dds_learner_key: {external: true, name: cfsnav_dds_learner_key}
  dds_learner_permissions: {external: true, name: cfsnav_dds_learner_permissions}
  dds_actors: {external: true, name: cfsnav_dds_actors}
