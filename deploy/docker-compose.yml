# cfsnav on docker-compose: one learner (dashboard published on the host's loopback, run
# directory on a named volume), actors you scale, and a validator (the config's eval section:
# each eval.every_updates checkpoint on the learner's volume validated, results in eval.jsonl,
# best.pb, the dashboard):
#   deploy/make-base-image.sh                       # only where the engine reaches no registry
#   CFSNAV_DASHBOARD_TOKEN=... docker-compose -f deploy/docker-compose.yml up -d --build --scale actor=3
#   open http://127.0.0.1:8080/?token=...           # the dashboard
#   docker-compose -f deploy/docker-compose.yml --profile prometheus up -d   # also Prometheus on :9090
# DDS discovery: deploy/cyclonedds-compose.xml (mounted, chosen by CYCLONEDDS_URI): eth0 of the
# compose network, the learner's service name as the peer. CFSNAV_CONFIG picks the training
# config inside the image (default configs/quickstart.pbtxt).
version: "3.8"

x-cfsnav: &cfsnav
  image: cfsnav:latest
  environment:
    CYCLONEDDS_URI: file:///etc/cfsnav/cyclonedds.xml
  volumes:
    - ./cyclonedds-compose.xml:/etc/cfsnav/cyclonedds.xml:ro
  restart: unless-stopped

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
      - dashboard.access_token="${CFSNAV_DASHBOARD_TOKEN:-change-me}"
    ports:
      - "127.0.0.1:${CFSNAV_DASHBOARD_PORT:-8080}:8080"
    volumes:
      - ./cyclonedds-compose.xml:/etc/cfsnav/cyclonedds.xml:ro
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
      - ./cyclonedds-compose.xml:/etc/cfsnav/cyclonedds.xml:ro
      - runs:/runs
    depends_on:
      - learner

  prometheus:
    build:
      context: ..
      dockerfile: deploy/prometheus.Dockerfile
    image: cfsnav-prometheus:latest
    profiles: ["prometheus"]
    environment:
      CFSNAV_DASHBOARD_TOKEN: ${CFSNAV_DASHBOARD_TOKEN:-change-me}
    ports:
      - "127.0.0.1:9090:9090"
    restart: unless-stopped

volumes:
  runs:
