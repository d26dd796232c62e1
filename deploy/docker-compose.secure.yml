# DDS Security in docker-compose: only the run's identities join, every sample is encrypted, and
# each actor may write only its own partition (README, "Faults, bad input and trust"). Over
# deploy/docker-compose.yml:
#   deploy/make-certs.sh --out secrets/certs --actors 3 --owner 10001:10001   # as root
#   CFSNAV_DASHBOARD_TOKEN_FILE=$PWD/secrets/token CFSNAV_CERTS=$PWD/secrets/certs \
#     docker-compose -f deploy/docker-compose.yml -f deploy/docker-compose.secure.yml up -d
# The certificates are compose secrets: each process gets the CA, the governance and its own
# identity only, in the layout transport.security.certs_dir reads (/run/secrets). An actor's
# permissions grant its own id alone, so the actors here have fixed ids (actor-0, actor-1,
# actor-2), not ids hashed from host names, and the scaled `actor` service of the base file is
# left out (profile "plain"). Another actor: a service like these three and a certificate from
# make-certs.sh --actors.
version: "3.8"

x-actor-environment: &actor-environment
  CYCLONEDDS_URI: file:///etc/cfsnav/cyclonedds.xml
  CFSNAV_CONFIG: ${CFSNAV_CONFIG:-configs/quickstart.pbtxt}

# An actor of id CFSNAV_ACTOR_ID (each service below sets it, with its certificate's secret).
x-actor: &actor
  image: cfsnav:latest
  command:
    - sh
    - -c
    - >-
      exec cfsnav-actor --config "$${CFSNAV_CONFIG}" --actor-id "$${CFSNAV_ACTOR_ID}"
      --set transport.security.enabled=true --set transport.security.certs_dir=/run/secrets
  volumes:
    - ./cyclonedds-containers.xml:/etc/cfsnav/cyclonedds.xml:ro
  restart: unless-stopped
  read_only: true
  tmpfs:
    - /tmp
  cap_drop:
    - ALL
  security_opt:
    - no-new-privileges:true
  depends_on:
    - learner

services:
  learner:
    command:
      - cfsnav-learner
      - --config
      - ${CFSNAV_CONFIG:-configs/quickstart.pbtxt}
      - --run-dir
      - /runs/learner
      - --set
      - dashboard.bind_address="0.0.0.0"
      - --set
      - dashboard.access_token_file="/run/secrets/dashboard_token"
      - --set
      - transport.security.enabled=true
      - --set
      - transport.security.certs_dir="/run/secrets"
    secrets:
      - dashboard_token
      - source: dds_ca
        target: ca.pem
      - source: dds_governance
        target: governance.p7s
      - source: dds_learner
        target: learner

  actor:
    profiles: ["plain"]

  actor-0:
    <<: *actor
    environment:
      <<: *actor-environment
      CFSNAV_ACTOR_ID: "0"
    secrets:
      - source: dds_ca
        target: ca.pem
      - source: dds_governance
        target: governance.p7s
      - source: dds_actor_0
        target: actor-0

  actor-1:
    <<: *actor
    environment:
      <<: *actor-environment
      CFSNAV_ACTOR_ID: "1"
    secrets:
      - source: dds_ca
        target: ca.pem
      - source: dds_governance
        target: governance.p7s
      - source: dds_actor_1
        target: actor-1

  actor-2:
    <<: *actor
    environment:
      <<: *actor-environment
      CFSNAV_ACTOR_ID: "2"
    secrets:
      - source: dds_ca
        target: ca.pem
      - source: dds_governance
        target: governance.p7s
      - source: dds_actor_2
        target: actor-2

secrets:
  dds_ca:
    file: ${CFSNAV_CERTS:?set CFSNAV_CERTS to deploy/make-certs.sh's directory}/ca.pem
  dds_governance:
    file: ${CFSNAV_CERTS:?set CFSNAV_CERTS}/governance.p7s
  dds_learner:
    file: ${CFSNAV_CERTS:?set CFSNAV_CERTS}/learner
  dds_actor_0:
    file: ${CFSNAV_CERTS:?set CFSNAV_CERTS}/actor-0
  dds_actor_1:
    file: ${CFSNAV_CERTS:?set CFSNAV_CERTS}/actor-1
  dds_actor_2:
    file: ${CFSNAV_CERTS:?set CFSNAV_CERTS}/actor-2
