#!/usr/bin/env bash
# The docker-compose deployment on a real Docker engine (CTest label `docker`; .ci/run runs it
# when an engine answers): build the images (base image made locally if missing), a learner
# and 3 actors up; /api/status shows 3 live actors and a rising update count; one actor killed
# (SIGKILL): it comes back and training goes on; `down` then `up`: the learner resumes from
# the checkpoint on its volume; the validator's first result reaches the learner's status.
# Also: compose refuses to start without a token file; every container runs as uid 10001 with
# a read-only root file system and no capabilities; the token is on no command line and in no
# file of the run directory, and a token in the URL gets 401. Everything is removed
# afterwards, on failure too.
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
# until_true SECONDS DESCRIPTION COMMAND...: polls COMMAND once a second.
until_true() {
  local limit=$1 what=$2
  shift 2
  for _ in $(seq "$limit"); do
    if "$@"; then return 0; fi
    sleep 1
  done
  log "timed out after ${limit}s waiting for: $what ($(status))"
  return 1
}
three_live() { [ "$(live_actors)" -eq 3 ] && [ -n "$(updates)" ]; }
updates_past() { local u; u=$(updates); [ -n "$u" ] && [ "$u" -gt "$1" ]; }
restarted() { [ "$(docker inspect -f '{{.RestartCount}}' "$1")" -gt "$2" ] && [ "$(docker inspect -f '{{.State.Running}}' "$1")" = true ]; }
resumed() { "${compose[@]}" logs learner 2>&1 | grep -q 'resumed from checkpoint at update'; }
validated() { status | grep -q '"validation_update":'; }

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
if docker inspect -f '{{json .Args}} {{json .Config.Env}}' "$learner_id" | grep -q "$token"; then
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
log "validated: $(status | grep -o '"validation_update":[0-9]*,"validation_success_rate":[0-9.e-]*' | head -1): passed"
