# cfsnav on Docker Swarm (`docker stack deploy`): one learner placed on the node labelled
# cfsnav.learner=true (its run directory on that node's volume), actors as a replicated
# service you scale while training runs, the validator beside the learner, Prometheus as an
# option, all on one overlay network. deploy/swarm.sh checks what the stack needs and deploys:
#   deploy/make-base-image.sh && docker build -f deploy/Dockerfile -t cfsnav:latest .   # on every node
#   docker swarm init --advertise-addr ADDR                      # or join an existing swarm
#   docker node update --label-add cfsnav.learner=true NODE      # where the run directory lives
#   deploy/swarm.sh secrets --token secrets/token                # the dashboard token, a swarm secret
#   deploy/swarm.sh deploy --actors 3                            # docker stack deploy -c deploy/stack.yml cfsnav
#   docker service scale cfsnav_actor=6                          # more actors while it trains
#   docker service update --image cfsnav:NEW cfsnav_actor        # rolled one actor at a time
#   docker stack rm cfsnav                                       # the volume keeps the run
# With --secure (deploy/stack.secure.yml over this file): an encrypted overlay and DDS Security,
# each process with its own certificate from swarm secrets.
# Secrets are swarm secrets, made beforehand (deploy/swarm.sh secrets): nothing secret is on a
# command line, in the environment or in this file. The dashboard is published on the
# learner's node only (mode host: no routing mesh, so the overlay stays each task's eth0),
# on every interface of that node: the token guards it.
# Docker ignores `restart`, `tmpfs` and `security_opt` in a stack: restarts are deploy's
# restart_policy, /tmp a tmpfs mount; no-new-privileges is not a service option (README).
version: "3.8"

x-cfsnav: &cfsnav
  image: ${CFSNAV_IMAGE:-cfsnav:latest}
  environment: &environment
    # deploy/cyclonedds-containers.xml: the overlay's eth0, the learner's name as the peer.
    CYCLONEDDS_URI: file:///opt/cfsnav/deploy/cyclonedds-containers.xml
    CFSNAV_CONFIG: ${CFSNAV_CONFIG:-configs/quickstart.pbtxt}
    # Config overrides for every process (deploy/swarm.sh deploy --set FIELD=VALUE).
    CFSNAV_SET: ${CFSNAV_SET:-}
  networks: [cfsnav]
  read_only: true
  cap_drop: [ALL]

x-tmp: &tmp
  type: tmpfs
  target: /tmp

services:
  learner:
    <<: *cfsnav
    hostname: learner
    # deploy/entry.sh: the run directory on the volume, the dashboard on the task's
    # addresses with the token's secret (listening beyond loopback needs one).
    command: ["cfsnav-entry", "learner"]
    secrets:
      - source: dashboard_token
        target: dashboard_token
        uid: "10001"
        gid: "10001"
        mode: 0400
    volumes:
      - runs:/runs
      - *tmp
    ports:
      - target: 8080
        published: ${CFSNAV_DASHBOARD_PORT:-8080}
        protocol: tcp
        mode: host
    stop_grace_period: 60s  # a final checkpoint before the task goes
    # /api/status with the token, from inside the task (deploy/entry.sh probe); a learner that
    # stops answering is replaced. The start period covers restoring a large replay.
    healthcheck:
      test: ["CMD", "cfsnav-entry", "probe"]
      interval: 10s
      timeout: 5s
      retries: 3
      start_period: 120s
    deploy:
      replicas: 1
      # DNS round robin: "learner" resolves to the task's own address. (A virtual IP needs the
      # kernel's IPVS, which some hosts lack; the actors follow a replaced learner's new
      # address: deploy/entry.sh.)
      endpoint_mode: dnsrr
      placement:
        constraints: [node.labels.cfsnav.learner == true]
      # A crash, a kill or a failed health check starts a new task; a run that reached
      # learner.max_updates and exited 0 stays finished.
      restart_policy:
        condition: on-failure
        delay: 5s
      # Never two learners on one run directory: the old task stops (and checkpoints) first.
      update_config:
        order: stop-first
        failure_action: rollback

  actor:
    <<: *cfsnav
    # Each task's actor id is its slot minus one ({{.Task.Slot}}: 1, 2, ...); a restarted or
    # updated task keeps its slot, so its id and seed.
    hostname: "actor-{{.Task.Slot}}"
    command: ["cfsnav-entry", "actor"]
    environment:
      <<: *environment
      CFSNAV_TASK_SLOT: "{{.Task.Slot}}"
    volumes:
      - *tmp
    deploy:
      replicas: ${CFSNAV_ACTORS:-2}
      restart_policy:
        condition: any
        delay: 2s
      # A rolling update replaces one actor at a time, so the others keep the learner fed; an
      # actor that does not stay up for 20 s rolls the update back.
      update_config:
        parallelism: 1
        delay: 5s
        order: stop-first
        monitor: 20s
        failure_action: rollback
      rollback_config:
        parallelism: 1
        order: stop-first

  validator:
    <<: *cfsnav
    # cfsnav-launch --validate-only on the learner's volume (deploy/validation_runner.h); a
    # config without validation (eval.every_updates 0) ends it cleanly.
    command: ["cfsnav-entry", "validator"]
    volumes:
      - runs:/runs
      - *tmp
    deploy:
      replicas: 1
      placement:
        constraints: [node.labels.cfsnav.learner == true]
      restart_policy:
        condition: on-failure
        delay: 10s

  prometheus:
    image: ${CFSNAV_PROMETHEUS_IMAGE:-cfsnav-prometheus:latest}
    networks: [cfsnav]
    secrets:
      - source: dashboard_token
        target: dashboard_token
        uid: "0"
        mode: 0444
    read_only: true
    cap_drop: [ALL]
    volumes:
      - type: tmpfs  # its time series: scraped again after a restart
        target: /prometheus
    ports:
      - target: 9090
        published: ${CFSNAV_PROMETHEUS_PORT:-9090}
        mode: host
    deploy:
      replicas: ${CFSNAV_PROMETHEUS_REPLICAS:-0}  # deploy/swarm.sh deploy --prometheus: 1
      restart_policy:
        condition: any

networks:
  cfsnav:
    driver: overlay

secrets:
  dashboard_token:
    external: true
    name: cfsnav_dashboard_token

volumes:
  runs:
