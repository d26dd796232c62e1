# cfsnav on docker-compose: one learner (dashboard published on the host's loopback, run
# directory on a named volume), actors you scale, and a validator (the config's eval section:
# each eval.every_updates checkpoint on the learner's volume validated, results in eval.jsonl,
# best.pb, the dashboard):
#   deploy/make-base-image.sh                       # only where the engine reaches no registry
#   install -d -m 700 secrets && openssl rand -hex 24 > secrets/token && chmod 644 secrets/token
#   CFSNAV_DASHBOARD_TOKEN_FILE=$PWD/secrets/token \
#     docker-compose -f deploy/docker-compose.yml up -d --build --scale actor=3
#   open http://127.0.0.1:8080/#token=$(cat secrets/token)   # the dashboard (the fragment is never sent)
#   docker-compose -f deploy/docker-compose.yml --profile prometheus up -d   # also Prometheus on :9090
# The dashboard's token is a compose secret (/run/secrets/dashboard_token), never on a command
# line or in a written config; compose refuses to start without CFSNAV_DASHBOARD_TOKEN_FILE
# (an absolute path: compose reads a relative one from this file's directory).
# docker-compose (v1) mounts a secret's file as it is on the host: it must be readable by the
# containers' user (uid 10001), so keep it in a directory only you can enter (mode 700), the
# file itself 644.
# Every container runs as that unprivileged user, with no capabilities, a read-only root file
# system (/tmp a tmpfs) and no-new-privileges.
# DDS discovery: deploy/cyclonedds-containers.xml (mounted, chosen by CYCLONEDDS_URI): eth0 of the
# compose network, the learner's service name as the peer. CFSNAV_CONFIG picks the training
# config inside the image (default configs/quickstart.pbtxt).
version: "3.8"

x-cfsnav: &cfsnav
  image: cfsnav:latest
  environment:
    CYCLONEDDS_URI: file:///etc/cfsnav/cyclonedds.xml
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

services:
  learner:
    <<: *cfsnav
    build:
      context: ..
      dockerfile: deploy/Dockerfile
    hostname: learner
    command:
      - cfsnav-learner
      - --config
      - ${CFSNAV_CONFIG:-configs/quickstart.pbtxt}
      - --run-dir
      - /runs/learner
      # Listening beyond the container's loopback needs a token (the config check insists).
      - --set
      - dashboard.bind_address="0.0.0.0"
      - --set
      - dashboard.access_token_file="/run/secrets/dashboard_token"
    secrets:
      - dashboard_token
    ports:
      - "127.0.0.1:${CFSNAV_DASHBOARD_PORT:-8080}:8080"
    volumes:
      - ./cyclonedds-containers.xml:/etc/cfsnav/cyclonedds.xml:ro
      - runs:/runs
    stop_grace_period: 60s  # a final checkpoint before the container goes

  actor:
    <<: *cfsnav
    # Replicas of one service: each takes its actor id (and seed offset) from its host name,
    # which a container keeps across restarts.
    command: ["sh", "-c", "exec cfsnav-actor --config \"$${CFSNAV_CONFIG}\" --actor-id-from-host"]
    environment:
      CYCLONEDDS_URI: file:///etc/cfsnav/cyclonedds.xml
      CFSNAV_CONFIG: ${CFSNAV_CONFIG:-configs/quickstart.pbtxt}
    depends_on:
      - learner

  validator:
    <<: *cfsnav
    # cfsnav-launch --validate-only: what the local cluster's launcher does beside its training
    # (deploy/validation_runner.h), here in a container of its own on the learner's volume.
    # Restarted when it fails; a config without validation (eval.every_updates 0) ends it cleanly.
    restart: on-failure
    command:
      - sh
      - -c
      - exec cfsnav-launch --validate-only --config "$${CFSNAV_CONFIG}" --run-dir /runs/learner
    environment:
      CYCLONEDDS_URI: file:///etc/cfsnav/cyclonedds.xml
      CFSNAV_CONFIG: ${CFSNAV_CONFIG:-configs/quickstart.pbtxt}
    volumes:
      - ./cyclonedds-containers.xml:/etc/cfsnav/cyclonedds.xml:ro
      - runs:/runs
    depends_on:
      - learner

  prometheus:
    build:
      context: ..
      dockerfile: deploy/prometheus.Dockerfile
    image: cfsnav-prometheus:latest
    profiles: ["prometheus"]
    secrets:
      - dashboard_token
    ports:
      - "127.0.0.1:9090:9090"
    restart: unless-stopped
    read_only: true
    tmpfs:
      - /prometheus  # its time series: scraped again after a restart
    cap_drop:
      - ALL
    security_opt:
      - no-new-privileges:true

secrets:
  dashboard_token:
    file: ${CFSNAV_DASHBOARD_TOKEN_FILE:?set CFSNAV_DASHBOARD_TOKEN_FILE to a file holding the dashboard token (deploy/docker-compose.yml says how)}

volumes:
  runs:
