#!/usr/bin/env bash
# The docker-compose deployment on a real Docker engine (CTest label `docker`; .ci/run runs it
# when an engine answers): build the images (base image made locally if missing), a learner
# and 3 actors up; /api/status shows 3 live actors and a rising update count; one actor killed
# (SIGKILL): it comes back and training goes on; one actor cut off from the network for 25 s
# (iptables in its namespace): it is counted lost, training goes on, and healed it trains again
# with nothing stored lost; `down` then `up`: the learner resumes from
# the checkpoint on its volume; the validator's first result reaches the learner's status.
# Also: compose refuses to start without a token file; every container runs as uid 10001 with
# a read-only root file system and no capabilities; the token is on no command line and in no
# file of the run directory, and a token in the URL gets 401. Last, the secure profile
# (deploy/docker-compose.secure.yml): DDS Security on, certificates as secrets, three actors
# train and nothing is refused. Everything is removed afterwards, on failure too.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$repo"

project="cfsnavtest$$"
token="token-$$-$RANDOM"
# The token as a compose secret: a file the containers' user can read, in a directory only we
# can enter.
secrets=$(mktemp -d)
printf '%s\n' "$token" > "$secrets/token"
chmod 644 "$secrets/token"
export CFSNAV_DASHBOARD_TOKEN_FILE="$secrets/token"
export CFSNAV_DASHBOARD_PORT=0  # any free host port (on 127.0.0.1)
export CFSNAV_CONFIG=configs/quickstart.pbtxt
compose=(docker-compose -p "$project" -f deploy/docker-compose.yml)

log() { printf '[compose_test %s] %s\n' "$(date +%T)" "$*"; }
# Without an engine there is nothing to test here: CTest reports it skipped (SKIP_RETURN_CODE).
if ! command -v docker-compose >/dev/null 2>&1 || ! timeout 10 docker info >/dev/null 2>&1; then
  log "no Docker engine (or no docker-compose) answers: skipped"
  exit 77
fi
cleanup() {
  local rc=$?
  if [ $rc -ne 0 ]; then
    log "FAILED; the learner's last lines:"
    "${compose[@]}" logs --tail 30 learner validator 2>&1 || true
  fi
  "${compose[@]}" down -v --remove-orphans >/dev/null 2>&1 || true
  [ -d "$secrets/certs" ] && chown_certs "$(id -u):$(id -g)" >/dev/null 2>&1
  rm -rf "$secrets"
  exit $rc
}
trap cleanup EXIT

status() {
  local port
  port=$("${compose[@]}" port learner 8080 2>/dev/null | sed 's/.*://')
  [ -n "$port" ] && curl -sf -H "Authorization: Bearer $token" "http://127.0.0.1:$port/api/status" || true
}
updates() { status | grep -o '"update":[0-9]*' | sed -n 1p | cut -d: -f2; }
live_actors() { status | grep -o '"state":"live"' | wc -l; }
# What until_true (tests/docker/until_true.sh) says when it times out.
progress() { status; }
source "$repo/tests/docker/until_true.sh"
three_live() { [ "$(live_actors)" -eq 3 ] && [ -n "$(updates)" ]; }
updates_past() { local u; u=$(updates); [ -n "$u" ] && [ "$u" -gt "$1" ]; }
restarted() { [ "$(docker inspect -f '{{.RestartCount}}' "$1")" -gt "$2" ] && [ "$(docker inspect -f '{{.State.Running}}' "$1")" = true ]; }
resumed() { "${compose[@]}" logs learner 2>&1 | grep -c 'resumed from checkpoint at update' >/dev/null; }
validated() { local s; s=$(status); grep -q '"validation_update":' <<<"$s"; }

log "without a token file, compose refuses to start"
if out=$(env -u CFSNAV_DASHBOARD_TOKEN_FILE "${compose[@]}" config 2>&1); then
  log "compose accepted a deployment without CFSNAV_DASHBOARD_TOKEN_FILE"; exit 1
fi
grep -q CFSNAV_DASHBOARD_TOKEN_FILE <<<"$out" || { log "compose's refusal does not name the variable: $out"; exit 1; }

log "images"
deploy/make-base-image.sh
docker build -q -f deploy/Dockerfile -t cfsnav:latest . >/dev/null

log "up: a learner and 3 actors"
"${compose[@]}" up -d --scale actor=3 >/dev/null
until_true 240 "3 live actors" three_live
first=$(updates)
until_true 120 "updates rising past $first" updates_past $((first + 20))
log "3 live actors, updates $first -> $(updates)"

# Every container unprivileged, its root file system read-only; the token on no command line
# and in no file of the run directory; no data without it.
for service in learner actor validator; do
  uid=$("${compose[@]}" exec -T "$service" id -u | tr -d '\r')
  [ "$uid" = 10001 ] || { log "$service runs as uid $uid, not 10001"; exit 1; }
  if "${compose[@]}" exec -T "$service" sh -c 'touch /opt/cfsnav/written' 2>/dev/null; then
    log "$service can write its root file system"; exit 1
  fi
  caps=$("${compose[@]}" exec -T "$service" grep CapEff /proc/self/status | awk '{print $2}' | tr -d '\r')
  [ "$caps" = 0000000000000000 ] || { log "$service has capabilities $caps"; exit 1; }
done
learner_id=$("${compose[@]}" ps -q learner)
learner_spec=$(docker inspect -f '{{json .Args}} {{json .Config.Env}}' "$learner_id")
if grep -qF "$token" <<<"$learner_spec"; then
  log "the token is on the learner's command line or in its environment"; exit 1
fi
if "${compose[@]}" exec -T learner grep -rlF "$token" /runs/learner; then
  log "the token is in a file of the run directory (listed above)"; exit 1
fi
port=$("${compose[@]}" port learner 8080 | sed 's/.*://')
code=$(curl -s -o /dev/null -w '%{http_code}' "http://127.0.0.1:$port/api/status?token=$token")
[ "$code" = 401 ] || { log "/api/status with the token in the URL: $code, not 401"; exit 1; }
log "uid 10001, read-only, no capabilities; the token only in its secret; 401 without it"

victim=$("${compose[@]}" ps -q actor | sed -n 1p)
restarts=$(docker inspect -f '{{.RestartCount}}' "$victim")
# SIGKILL to the container's process from outside, as a crash is: Docker applies the restart
# policy to that, while `docker kill` counts as a manual stop and is never restarted.
log "kill -9 the process of actor container ${victim:0:12}"
kill -9 "$(docker inspect -f '{{.State.Pid}}' "$victim")"
until_true 120 "the killed actor restarted" restarted "$victim" "$restarts"
before=$(updates)
until_true 120 "training going on after the kill" updates_past $((before + 20))
until_true 60 "3 live actors again" three_live
log "actor back, updates $before -> $(updates)"

# A real partition: every packet into and out of one actor's network namespace dropped for
# 25 s (iptables inside the container's namespace, entered from the host: root only), then let
# through again. The learner counts the actor lost and trains on; healed, the actor is live
# again and its steps grow; the replay never shrinks and the learner never restarts.
if [ "$(id -u)" = 0 ] && command -v nsenter >/dev/null && command -v iptables >/dev/null; then
  victim=$("${compose[@]}" ps -q actor | sed -n 2p)
  victim_pid=$(docker inspect -f '{{.State.Pid}}' "$victim")
  victim_host=$(docker inspect -f '{{.Config.Hostname}}' "$victim")
  # actor_field HOST FIELD: that actor's field in /api/status ("" when it is not listed).
  actor_field() {
    status | python3 -c 'import json, sys
try:
    for a in json.load(sys.stdin)["actors"]:
        if a["host"] == sys.argv[1]: print(a[sys.argv[2]])
except ValueError: pass' "$1" "$2"
  }
  replay_size() { status | python3 -c 'import json, sys; print(int(json.load(sys.stdin)["status"]["replay_size"]))' 2>/dev/null; }
  cut_off() {  # -I: cut, -D: heal
    nsenter -t "$victim_pid" -n iptables -w "$1" INPUT -j DROP && nsenter -t "$victim_pid" -n iptables -w "$1" OUTPUT -j DROP
  }
  steps_before=$(actor_field "$victim_host" env_steps)
  replay_before=$(replay_size)
  learner_restarts=$(docker inspect -f '{{.RestartCount}}' "$("${compose[@]}" ps -q learner)")
  log "partition: actor $victim_host (container ${victim:0:12}) cut off for 25 s"
  cut_off -I
  is_lost() { [ "$(actor_field "$victim_host" state)" = lost ]; }
  until_true 30 "the learner counting the partitioned actor lost" is_lost
  during=$(updates)
  sleep 15
  updates_past "$during" || { log "training stopped while one actor was cut off"; exit 1; }
  cut_off -D
  steps_grew() { local n; n=$(actor_field "$victim_host" env_steps); [ -n "$n" ] && [ "${n%.*}" -gt "${steps_before%.*}" ] && [ "$(actor_field "$victim_host" state)" = live ]; }
  until_true 120 "the healed actor live again, its steps growing" steps_grew
  replay_after=$(replay_size)
  [ "$replay_after" -ge "$replay_before" ] || { log "the replay shrank: $replay_before -> $replay_after"; exit 1; }
  [ "$(docker inspect -f '{{.RestartCount}}' "$("${compose[@]}" ps -q learner)")" = "$learner_restarts" ] ||
    { log "the learner restarted during the partition"; exit 1; }
  # Cut off, the actor held its batch (no learner read it) instead of stepping into nothing.
  grep -q 'no learner reads transitions: holding batch' <<<"$(docker logs "$victim" 2>&1)" ||
    { log "the cut-off actor did not hold its batch"; exit 1; }
  log "partition healed: actor steps $steps_before -> $(actor_field "$victim_host" env_steps), replay $replay_before -> $replay_after"
else
  log "partition: skipped (needs root, nsenter and iptables)"
fi

at_down=$(updates)
log "down at update $at_down (keeping the volume), then up"
"${compose[@]}" down >/dev/null
"${compose[@]}" up -d --scale actor=3 >/dev/null
until_true 240 "the learner resumed" resumed
from=$("${compose[@]}" logs learner 2>&1 | grep -o 'resumed from checkpoint at update [0-9]*' | tail -1 | awk '{print $NF}')
[ "$from" -gt 0 ] || { log "resumed at update $from"; exit 1; }
until_true 180 "updates past the resume point $from" updates_past "$from"
log "resumed at update $from (down at $at_down), now $(updates)"

# The quick start validates every 1000 updates: the validator's line in eval.jsonl shows in
# the learner's metrics line.
until_true 600 "a validation in the learner's status" validated
log "validated: $(status | grep -o '"validation_update":[0-9]*,"validation_success_rate":[0-9.e-]*' | head -1)"

# The secure profile: DDS Security on, each process with its own certificate as a compose
# secret, readable by the containers' user only; three actors of fixed ids train.
log "secure profile (deploy/docker-compose.secure.yml): a fresh run with DDS Security"
"${compose[@]}" down -v >/dev/null
deploy/make-certs.sh --out "$secrets/certs" --actors 3 >/dev/null
chown_certs() {  # to the containers' user, or back to ours (cleanup): through a container, as root
  docker run --rm --user 0 -v "$secrets/certs:/certs" cfsnav:latest chown -R "$1" /certs
}
chown_certs 10001:10001
export CFSNAV_CERTS="$secrets/certs"
secure=(docker-compose -p "$project" -f deploy/docker-compose.yml -f deploy/docker-compose.secure.yml)
"${secure[@]}" up -d >/dev/null
until_true 240 "3 live actors under DDS Security" three_live
first=$(updates)
until_true 120 "updates rising past $first under DDS Security" updates_past $((first + 20))
for service in actor-0 learner; do
  uid=$("${secure[@]}" exec -T "$service" id -u | tr -d '\r')
  [ "$uid" = 10001 ] || { log "$service runs as uid $uid, not 10001"; exit 1; }
done
# Captured first: grep -q would close the pipe early, and pipefail count the writer's SIGPIPE.
learner_log=$("${secure[@]}" logs learner 2>&1)
grep -q 'DDS Security on' <<<"$learner_log" || { log "the learner does not say it runs with DDS Security"; exit 1; }
refused=$(status | grep -o '"refused":[0-9.e+]*' | head -1 | cut -d: -f2)
[ "${refused%.*}" = 0 ] || { log "the secure run refused $refused batches"; exit 1; }
log "secure: 3 live actors, updates $first -> $(updates), nothing refused: passed"
