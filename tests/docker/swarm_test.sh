#!/usr/bin/env bash
# The Docker Swarm stack (deploy/stack.yml, deploy/swarm.sh) on a real swarm (CTest label
# `docker`; .ci/run runs it when an engine answers). This engine joins a swarm of its own
# (docker swarm init on loopback) and leaves it at the end, so it must not be in one already:
# then, as without an engine or without swarm support, the test reports itself skipped (77).
#   - bad input: no learner node label, no secret, more actors than DDS identities: one line
#     and exit 2 each, at once; docker stack deploy without the secret names it;
#   - deploy a learner, 2 actors and the validator; the learner trains;
#   - scale 2 -> 6 -> 2: the learner's status shows each actor arrive and leave;
#   - an actor task's process killed (SIGKILL): the swarm starts a new task in its slot;
#   - the learner's process killed: the swarm replaces it (a new task, a new address), and
#     the actors follow its name there (deploy/entry.sh) and train with the new learner;
#   - a rolling update of the actor image: one actor at a time, training never stops;
#   - stack removed: the volume keeps the checkpoint, and a second deploy resumes from it;
#   - --secure: an encrypted overlay and DDS Security, certificates as swarm secrets; actors
#     train, nothing is refused, and a third actor without an identity fails with one line.
# No batch is refused at any point. Everything is removed afterwards, on failure too.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$repo"

log() { printf '[swarm_test %s] %s\n' "$(date +%T)" "$*"; }
if ! command -v docker >/dev/null 2>&1 || ! timeout 10 docker info >/dev/null 2>&1; then
  log "no Docker engine answers: skipped"
  exit 77
fi
if [ "$(docker info -f '{{.Swarm.LocalNodeState}}')" != inactive ]; then
  log "this engine is already in a swarm ($(docker info -f '{{.Swarm.LocalNodeState}}')): the test makes and leaves its own: skipped"
  exit 77
fi
if ! out=$(timeout 60 docker swarm init --advertise-addr 127.0.0.1 2>&1); then
  log "docker swarm init failed, no swarm support here: skipped ($out)"
  exit 77
fi

stack=cfsnavswarm
work=$(mktemp -d)
token="token-$$-$RANDOM"
printf '%s\n' "$token" > "$work/token"
export CFSNAV_DASHBOARD_PORT=$((20000 + RANDOM % 20000))
export CFSNAV_CONFIG=configs/quickstart.pbtxt
cleanup() {
  local rc=$?
  if [ $rc -ne 0 ]; then
    log "FAILED; the services' tasks and the learner's last lines:"
    docker stack ps --no-trunc "$stack" 2>&1 | head -30 || true
    docker service logs --tail 30 "${stack}_learner" 2>&1 || true
  fi
  docker stack rm "$stack" >/dev/null 2>&1 || true
  # Leaving the swarm removes its services, networks and secrets; the volume is the engine's.
  docker swarm leave --force >/dev/null 2>&1 || true
  for _ in $(seq 60); do
    [ -z "$(docker ps -aq --filter "label=com.docker.stack.namespace=$stack")" ] && break
    sleep 1
  done
  docker volume rm "${stack}_runs" >/dev/null 2>&1 || true
  docker image rm cfsnav:rolled >/dev/null 2>&1 || true  # the rolling update's image, made here
  rm -rf "$work"
  exit $rc
}
trap cleanup EXIT

status() { curl -sf -m 5 -H "Authorization: Bearer $token" "http://127.0.0.1:$CFSNAV_DASHBOARD_PORT/api/status" || true; }
# field EXPRESSION: a Python expression over the status `s` ("" when there is none yet).
field() {
  status | python3 -c 'import json, sys
try:
    s = json.load(sys.stdin)
    print(eval(sys.argv[1]))
except Exception:
    pass' "$1"
}
updates() { field 'int(s["status"]["update"])'; }
refused() { field 'int(s["status"]["refused"])'; }
live_actors() { field 'sum(a["state"] == "live" for a in s["actors"])'; }
live_hosts() { field '" ".join(sorted(a["host"] for a in s["actors"] if a["state"] == "live"))'; }
# What until_true (tests/docker/until_true.sh) says when it times out.
progress() {
  echo "live: $(live_hosts); tasks: $(docker stack ps "$stack" --format '{{.Name}} {{.CurrentState}} {{.Error}}' 2>&1 | head -12 | tr '\n' ';')"
}
source "$repo/tests/docker/until_true.sh"
live_is() { [ "$(live_hosts)" = "$1" ]; }
updates_past() { local u; u=$(updates); [ -n "$u" ] && [ "$u" -gt "$1" ]; }
nothing_refused() {
  local r
  r=$(refused)
  [ "${r:-0}" = 0 ] || { log "the learner refused $r batches: $(field '{k: v for k, v in s["status"].items() if k.startswith("refused_") and v}')"; exit 1; }
}
hosts() { local n=$1 out=""; for i in $(seq 1 "$n"); do out+="actor-$i "; done; echo "${out% }"; }
# expect_refusal DESCRIPTION TEXT COMMAND...: COMMAND fails within 60 s, exit 2, one line naming TEXT.
expect_refusal() {
  local what=$1 text=$2 out code=0
  shift 2
  out=$(timeout 60 "$@" 2>&1) || code=$?
  [ "$code" = 2 ] || { log "$what: exit $code, not 2: $out"; exit 1; }
  [ "$(wc -l <<<"$out")" = 1 ] && grep -qF -- "$text" <<<"$out" || { log "$what: not one line naming \"$text\": $out"; exit 1; }
  log "$what: $out"
}
container_of() {  # SERVICE SLOT: the running container of that task (named SERVICE.SLOT.TASK-ID)
  docker ps -q --filter "label=com.docker.swarm.service.name=${stack}_$1" --filter "name=${stack}_$1.$2." | head -1
}
learner_container() { docker ps -q --filter "label=com.docker.swarm.service.name=${stack}_learner" | head -1; }

log "images"
deploy/make-base-image.sh
docker build -q -f deploy/Dockerfile -t cfsnav:latest . >/dev/null
docker stack config -c deploy/stack.yml -c deploy/stack.secure.yml >/dev/null

log "bad input: each refused with one line before anything is deployed"
expect_refusal "no node labelled for the learner" "cfsnav.learner=true" deploy/swarm.sh deploy --name "$stack"
docker node update --label-add cfsnav.learner=true "$(docker info -f '{{.Swarm.NodeID}}')" >/dev/null
expect_refusal "no dashboard token secret" "no secret cfsnav_dashboard_token" deploy/swarm.sh deploy --name "$stack"
out=$(CFSNAV_ACTORS=1 timeout 60 docker stack deploy --resolve-image never -c deploy/stack.yml "$stack" 2>&1) &&
  { log "docker stack deploy went ahead without the secret: $out"; exit 1; }
grep -q 'cfsnav_dashboard_token' <<<"$out" || { log "docker stack deploy's refusal does not name the secret: $out"; exit 1; }
docker stack rm "$stack" >/dev/null 2>&1 || true  # what it made before it refused (the network)
expect_refusal "a token file that is not there" "no such file" deploy/swarm.sh secrets --token "$work/none"
deploy/swarm.sh secrets --token "$work/token"
expect_refusal "a secret made twice" "exists" deploy/swarm.sh secrets --token "$work/token"

log "deploy: a learner, 2 actors, the validator"
deploy/swarm.sh deploy --name "$stack" --actors 2 >/dev/null
until_true 300 "actors 1 and 2 live" live_is "$(hosts 2)"
first=$(updates)
until_true 180 "updates rising past $first" updates_past $((first + 20))
nothing_refused
log "training: live $(live_hosts), updates $first -> $(updates)"

# The token: a secret file of the learner's user, on no command line and in no environment.
learner=$(learner_container)
# Output captured before grep: grep -q would close the pipe early, and pipefail count the
# writer's SIGPIPE.
learner_spec=$(docker inspect -f '{{json .Args}} {{json .Config.Env}}' "$learner")
if grep -qF "$token" <<<"$learner_spec"; then
  log "the token is on the learner's command line or in its environment"; exit 1
fi
[ "$(docker exec "$learner" id -u)" = 10001 ] || { log "the learner does not run as uid 10001"; exit 1; }
[ "$(docker exec "$learner" stat -c '%u %a' /run/secrets/dashboard_token)" = "10001 400" ] ||
  { log "the token's secret is not the learner user's alone"; exit 1; }
if docker exec "$learner" sh -c 'touch /opt/cfsnav/written' 2>/dev/null; then log "the learner can write its root"; exit 1; fi

log "scale 2 -> 6"
deploy/swarm.sh scale --name "$stack" 6 >/dev/null
until_true 300 "actors 1 to 6 live" live_is "$(hosts 6)"
nothing_refused
log "scale 6 -> 2"
deploy/swarm.sh scale --name "$stack" 2 >/dev/null
until_true 120 "actors 3 to 6 gone (lost), 1 and 2 live" live_is "$(hosts 2)"
lost=$(field '" ".join(sorted(a["host"] for a in s["actors"] if a["state"] == "lost"))')
[ "$lost" = "actor-3 actor-4 actor-5 actor-6" ] || { log "the learner's lost actors are \"$lost\""; exit 1; }
before=$(updates)
until_true 120 "training going on with 2 actors" updates_past $((before + 20))
nothing_refused
log "each actor arrived and left; updates $before -> $(updates)"

log "kill -9 the process of actor task 2"
victim=$(container_of actor 2)
kill -9 "$(docker inspect -f '{{.State.Pid}}' "$victim")"
replaced() { local c; c=$(container_of actor 2); [ -n "$c" ] && [ "$c" != "$victim" ]; }
until_true 120 "a new task in slot 2" replaced
steps_grow() { field '[a["env_steps"] for a in s["actors"] if a["host"] == "actor-2" and a["state"] == "live"][0]'; }
steps=$(steps_grow)
actor2_growing() { local n; n=$(steps_grow); [ -n "$n" ] && [ "$n" != "$steps" ]; }
until_true 180 "actor 2 stepping again" actor2_growing
nothing_refused
log "actor 2 replaced by the swarm and stepping"

log "kill -9 the learner's process"
old=$(learner_container)
address() { docker inspect -f "{{(index .NetworkSettings.Networks \"${stack}_cfsnav\").IPAddress}}" "$1"; }
old_address=$(address "$old")
old_incarnation=$(field 's["learner_incarnation"]')
kill -9 "$(docker inspect -f '{{.State.Pid}}' "$old")"
new_learner() {
  [ -n "$(learner_container)" ] && [ "$(learner_container)" != "$old" ] &&
    [ -n "$(field 's["learner_incarnation"]')" ] && [ "$(field 's["learner_incarnation"]')" != "$old_incarnation" ]
}
until_true 240 "a new learner answering" new_learner
on_new_policy() {
  [ "$(field 'sum(a["state"] == "live" and a["policy_of_this_learner"] for a in s["actors"])')" = 2 ]
}
until_true 300 "both actors live on the new learner's policy" on_new_policy
nothing_refused
new_address=$(address "$(learner_container)")
if [ "$new_address" != "$old_address" ]; then
  # Each actor was restarted in its task by its entry, as the learner's name moved.
  said=$(docker service logs "${stack}_actor" 2>&1 | grep 'cfsnav-entry: the DDS peer "learner" moved' || true)
  moved=$(grep -c -- "-> $new_address)" <<<"$said" || true)
  [ "$moved" -ge 2 ] || { log "the learner moved $old_address -> $new_address, and $moved actors said they followed: $said"; exit 1; }
fi
log "learner replaced ($old_address -> $new_address); actors 1 and 2 act with its policy"

log "roll the actor image"
printf 'FROM cfsnav:latest\nLABEL cfsnav.swarm-test.roll="%s"\n' "$$" | docker build -q -t cfsnav:rolled - >/dev/null
learner=$(learner_container)
at_roll=$(updates)
docker service update --detach --image cfsnav:rolled "${stack}_actor" >/dev/null
rolled() { [ "$(docker service inspect -f '{{if .UpdateStatus}}{{.UpdateStatus.State}}{{end}}' "${stack}_actor")" = completed ]; }
until_true 420 "the rolling update completed" rolled
images=$(docker ps --filter "label=com.docker.swarm.service.name=${stack}_actor" --format '{{.Image}}' | sort -u)
[ "$images" = cfsnav:rolled ] || { log "the actors run \"$images\" after the update"; exit 1; }
[ "$(learner_container)" = "$learner" ] || { log "the learner was restarted by the actors' update"; exit 1; }
updates_past "$at_roll" || { log "no update during the roll"; exit 1; }
until_true 180 "actors 1 and 2 live after the roll" live_is "$(hosts 2)"
nothing_refused
log "rolled: updates $at_roll -> $(updates), the learner untouched"

at_rm=$(updates)
log "docker stack rm at update $at_rm, then deploy again"
docker stack rm "$stack" >/dev/null
gone() { [ -z "$(docker ps -aq --filter "label=com.docker.stack.namespace=$stack")" ] && ! docker network inspect "${stack}_cfsnav" >/dev/null 2>&1; }
until_true 120 "the stack's containers and network gone" gone
docker volume inspect "${stack}_runs" >/dev/null || { log "the run directory's volume went with the stack"; exit 1; }
deploy/swarm.sh deploy --name "$stack" --actors 2 --image cfsnav:rolled >/dev/null
resumed_at() { docker service logs "${stack}_learner" 2>&1 | grep -o 'resumed from checkpoint at update [0-9]*' | tail -1 | awk '{print $NF}'; }
resumed() { [ -n "$(resumed_at)" ]; }
until_true 300 "the learner resumed from its volume" resumed
from=$(resumed_at)
[ "$from" -gt 0 ] || { log "resumed at update $from"; exit 1; }
until_true 300 "updates past the resume point $from" updates_past "$from"
nothing_refused
log "resumed at update $from (removed at $at_rm), now $(updates)"

log "secure: a fresh run with an encrypted overlay and DDS Security"
docker stack rm "$stack" >/dev/null
until_true 120 "the stack gone" gone
docker volume rm "${stack}_runs" >/dev/null
deploy/make-certs.sh --out "$work/certs" --actors 2 >/dev/null
docker secret rm cfsnav_dashboard_token >/dev/null
deploy/swarm.sh secrets --token "$work/token" --certs "$work/certs" >/dev/null
expect_refusal "3 actors with 2 identities" "cfsnav_dds_actors holds 2" deploy/swarm.sh deploy --name "$stack" --secure --actors 3
deploy/swarm.sh deploy --name "$stack" --secure --actors 2 >/dev/null
[ "$(docker network inspect -f '{{index .Options "encrypted"}}' "${stack}_cfsnav")" = true ] ||
  { log "the secure stack's overlay is not encrypted"; exit 1; }
until_true 300 "actors 1 and 2 live under DDS Security" live_is "$(hosts 2)"
first=$(updates)
until_true 180 "updates rising past $first under DDS Security" updates_past $((first + 20))
learner_log=$(docker service logs "${stack}_learner" 2>&1)
grep -q 'DDS Security on' <<<"$learner_log" || { log "the learner does not say DDS Security is on"; exit 1; }
nothing_refused
expect_refusal "scaling past the identities" "cfsnav_dds_actors holds 2" deploy/swarm.sh scale --name "$stack" 3
# Past the check, a third task has no identity: it says so in one line and never joins.
docker service scale --detach "${stack}_actor=3" >/dev/null
said() { local out; out=$(docker service logs "${stack}_actor" 2>&1); grep -q 'actor 2 needs the DDS identity actor-2' <<<"$out"; }
until_true 120 "the third actor saying it has no identity" said
[ "$(live_hosts)" = "$(hosts 2)" ] || { log "live actors under DDS Security: $(live_hosts)"; exit 1; }
nothing_refused
log "secure: actors 1 and 2 train, updates $first -> $(updates), nothing refused; a third has no identity: passed"
