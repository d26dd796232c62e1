#!/usr/bin/env bash
# cfsnav-entry learner|actor|validator|probe [ARG...]: a process of an orchestrated deployment
# (deploy/stack.yml on Docker Swarm, deploy/k8s/ on Kubernetes), in the image as
# /opt/cfsnav/bin/cfsnav-entry. ARGs go to the process. CFSNAV_CONFIG is the training config,
# and CFSNAV_SET config overrides for every process alike (FIELD=VALUE ..., split at white
# space, each given as --set FIELD=VALUE: e.g. learner.max_updates=0; no secrets, they would
# be on a command line).
#   learner: run directory /runs/learner (the volume), the dashboard on every address of the
#     task with the token of /run/secrets/dashboard_token (listening beyond loopback needs one).
#   actor: its actor id is CFSNAV_ACTOR_ID, else its task slot minus one (CFSNAV_TASK_SLOT, the
#     stack's {{.Task.Slot}}: 1, 2, ... in a replicated service; a restarted or updated task
#     keeps its slot, so its id and seed), else a hash of its host name (a Kubernetes
#     Deployment's pod: cfsnav-actor --actor-id-from-host). It starts once the DDS peer's name
#     (CFSNAV_DDS_PEER, default learner: deploy/cyclonedds-containers.xml) resolves.
#   validator: cfsnav-launch --validate-only on /runs/learner (deploy/validation_runner.h); a
#     config without validation ends it cleanly.
#   probe: exit 0 when the learner's /api/status answers 200 on this task's loopback with the
#     token (bash's /dev/tcp: the image has no HTTP client; the token is never on an argv).
#     The stack's health check and the Kubernetes probes.
# With CFSNAV_DDS_CERTS (deploy/stack.secure.yml: the secrets' directory, make-certs.sh's
# layout), DDS Security is on. The learner's identity is there; the actors' are one tar,
# actors.tar, of make-certs.sh's actor-<i>/ directories, from which this task's actor-<id> is
# unpacked into /tmp/certs (a tmpfs). A slot without an identity in the tar (more replicas
# than certificates) is one line and exit 2.
set -euo pipefail
me=cfsnav-entry
fail() { echo "$me: $*" >&2; exit 2; }
token_file=/run/secrets/dashboard_token
role=${1:-}
[ $# -gt 0 ] && shift

# The actor (the array `actor`) run while the DDS peer's addresses stay what they were at its
# start. Cyclone resolves a peer's name once: when the learner's task or pod is replaced, its
# name (the swarm's DNS round robin, a headless Service) points to a new address that the
# running actor would never send to. So when the addresses change, the actor is stopped
# (SIGTERM: it flushes its batch) and started again, in this container, with the same id. A
# SIGTERM or SIGINT to this script goes to the actor; the actor's own exit ends the script
# with its status.
watch_peer() {
  local addresses now child
  addresses=$(getent hosts "$peer" | awk '{print $1}' | sort || true)
  while true; do
    "${actor[@]}" &
    child=$!
    trap 'kill -TERM "$child" 2>/dev/null; wait "$child"; exit $?' TERM INT
    while kill -0 "$child" 2>/dev/null; do
      sleep 5 &
      wait $! || true
      now=$(getent hosts "$peer" | awk '{print $1}' | sort || true)  # "" while it resolves to nothing
      if [ -n "$now" ] && [ "$now" != "$addresses" ]; then
        echo "$me: the DDS peer \"$peer\" moved ($(echo $addresses) -> $(echo $now)): restarting the actor so that it finds the learner there" >&2
        addresses=$now
        kill -TERM "$child" 2>/dev/null || true
        wait "$child" || true
        continue 2
      fi
    done
    wait "$child"
    exit $?
  done
}
[ "$role" = probe ] || [ -n "${CFSNAV_CONFIG:-}" ] || fail "CFSNAV_CONFIG is not set (the training config)"
dds=${CFSNAV_DDS_CERTS:-}
read -r -a fields <<<"${CFSNAV_SET:-}"  # split at white space, never globbed
overrides=()
for field in "${fields[@]}"; do overrides+=(--set "$field"); done
set -- "${overrides[@]}" "$@"
case "$role" in
  learner)
    if [ -n "$dds" ]; then
      set -- --set transport.security.enabled=true --set "transport.security.certs_dir=\"$dds\"" "$@"
    fi
    exec cfsnav-learner --config "$CFSNAV_CONFIG" --run-dir /runs/learner \
      --set 'dashboard.bind_address="0.0.0.0"' --set "dashboard.access_token_file=\"$token_file\"" "$@" ;;
  actor)
    # Cyclone resolves its peer's name once, at start, and an unknown name is dropped for good:
    # wait until the learner's name resolves (an orchestrator may start actors before the
    # learner's service has its DNS entry); not within 5 minutes, exit 1 (restarted).
    peer=${CFSNAV_DDS_PEER:-learner}
    told=-10
    until getent hosts "$peer" >/dev/null; do
      waited=$SECONDS
      [ "$waited" -ge 300 ] && { echo "$me: the DDS peer \"$peer\" (CFSNAV_DDS_PEER) did not resolve in 300 s" >&2; exit 1; }
      if [ $((waited - told)) -ge 10 ]; then
        echo "$me: waiting for the DDS peer \"$peer\" to resolve (${waited} s)" >&2
        told=$waited
      fi
      sleep 1
    done
    if [ -n "${CFSNAV_ACTOR_ID:-}" ]; then
      id=$CFSNAV_ACTOR_ID
    elif [ -n "${CFSNAV_TASK_SLOT:-}" ]; then
      slot=$CFSNAV_TASK_SLOT
      [[ "$slot" =~ ^[1-9][0-9]{0,4}$ ]] ||
        fail "CFSNAV_TASK_SLOT \"$slot\": must be the task's slot, 1 or more ({{.Task.Slot}} of a replicated service)"
      id=$((slot - 1))
    else
      [ -z "$dds" ] || fail "DDS Security needs a fixed actor id (CFSNAV_ACTOR_ID or CFSNAV_TASK_SLOT) for its identity"
      actor=(cfsnav-actor --config "$CFSNAV_CONFIG" --actor-id-from-host "$@")
      watch_peer
    fi
    if [ -n "$dds" ]; then
      identities=$dds/actors.tar certs=/tmp/certs
      [ -r "$identities" ] || fail "$identities: not readable (the secret cfsnav_dds_actors: deploy/swarm.sh secrets --certs DIR)"
      mkdir -p "$certs" && chmod 700 "$certs"
      if ! tar -xf "$identities" -C "$certs" "actor-$id" 2>/dev/null; then
        held=$(tar -tf "$identities" 2>/dev/null | grep -c '^actor-[0-9]*/$' || true)
        fail "actor $id needs the DDS identity actor-$id, and $identities holds $held (actor-0 to actor-$((held - 1))): scale the actors to at most $held, or make more (deploy/make-certs.sh --actors N) and remake the secrets (deploy/swarm.sh secrets)"
      fi
      set -- --set transport.security.enabled=true --set "transport.security.certs_dir=\"$certs\"" \
        --set "transport.security.identity_ca=\"$dds/ca.pem\"" --set "transport.security.permissions_ca=\"$dds/ca.pem\"" \
        --set "transport.security.governance=\"$dds/governance.p7s\"" "$@"
    fi
    actor=(cfsnav-actor --config "$CFSNAV_CONFIG" --actor-id "$id" "$@")
    watch_peer ;;
  validator)
    exec cfsnav-launch --validate-only --config "$CFSNAV_CONFIG" --run-dir /runs/learner "$@" ;;
  probe)
    exec 3<>/dev/tcp/127.0.0.1/8080 || exit 1  # dashboard.port's default, which both deployments keep
    printf 'GET /api/status HTTP/1.0\r\nAuthorization: Bearer %s\r\n\r\n' "$(<"$token_file")" >&3
    read -r -t 5 _ code _ <&3 || exit 1
    [ "$code" = 200 ] ;;
  *) fail "the role \"$role\": must be learner, actor, validator or probe" ;;
esac
