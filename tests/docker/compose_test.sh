#!/usr/bin/env bash
# The docker-compose deployment on a real Docker engine (CTest label `docker`; .ci/run runs it
# when an engine answers): build the images (base image made locally if missing), a learner
# and 3 actors up; /api/status shows 3 live actors and a rising update count; one actor killed
# (SIGKILL): it comes back and training goes on; `down` then `up`: the learner resumes from
# the checkpoint on its volume; the validator's first result reaches the learner's status.
# Everything is removed afterwards, on failure too.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$repo"

project="cfsnavtest$$"
export CFSNAV_DASHBOARD_TOKEN="token-$$-$RANDOM"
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
  exit $rc
}
trap cleanup EXIT

status() {
  local port
  port=$("${compose[@]}" port learner 8080 2>/dev/null | sed 's/.*://')
  [ -n "$port" ] && curl -sf -H "Authorization: Bearer $CFSNAV_DASHBOARD_TOKEN" "http://127.0.0.1:$port/api/status" || true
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

log "images"
deploy/make-base-image.sh
docker build -q -f deploy/Dockerfile -t cfsnav:latest . >/dev/null

log "up: a learner and 3 actors"
"${compose[@]}" up -d --scale actor=3 >/dev/null
until_true 240 "3 live actors" three_live
first=$(updates)
until_true 120 "updates rising past $first" updates_past $((first + 20))
log "3 live actors, updates $first -> $(updates)"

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
