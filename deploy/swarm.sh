#!/usr/bin/env bash
# The Docker Swarm stack (deploy/stack.yml), checked before it is deployed: what it needs is
# said in one line, exit 2, instead of tasks that wait for ever ("no suitable node", a missing
# secret) or fail one by one.
#
#   deploy/swarm.sh secrets --token FILE [--certs DIR]
#       the swarm secrets: cfsnav_dashboard_token from FILE; with --certs (deploy/make-certs.sh's
#       directory) the CA, the governance, the learner's identity and one tar of the actors'
#       (cfsnav_dds_*, the tar labelled with how many identities it holds)
#   deploy/swarm.sh deploy [--name cfsnav] [--actors N] [--secure] [--prometheus]
#       [--config configs/quickstart.pbtxt] [--set FIELD=VALUE ...] [--image cfsnav:latest]
#       [--dashboard-port 8080]
#       docker stack deploy -c deploy/stack.yml [-c deploy/stack.secure.yml] NAME
#   deploy/swarm.sh scale [--name cfsnav] N
#       docker service scale NAME_actor=N (detached), within the identities under --secure
#
# deploy checks: this engine is a swarm manager; the image is here; a node has the label
# cfsnav.learner=true; every secret the stack names exists; under --secure, N is within the
# actors' identities. Each task's process is the image's cfsnav-entry (deploy/entry.sh).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
me=swarm.sh
fail() { echo "$me: $*" >&2; exit 2; }
usage() { sed -n '2,19p' "${BASH_SOURCE[0]}"; }

command=${1:-}
[ $# -gt 0 ] && shift
case "$command" in -h | --help) usage; exit 0 ;; esac
name=cfsnav actors=2 secure=0 prometheus=0 token= certs=
export CFSNAV_CONFIG=${CFSNAV_CONFIG:-configs/quickstart.pbtxt} CFSNAV_IMAGE=${CFSNAV_IMAGE:-cfsnav:latest}
export CFSNAV_DASHBOARD_PORT=${CFSNAV_DASHBOARD_PORT:-8080} CFSNAV_SET=${CFSNAV_SET:-}
positive() { [[ "$2" =~ ^[1-9][0-9]*$ ]] || fail "$1 \"$2\": must be a whole number, 1 or more"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --name) name=${2:-}; shift 2 ;;
    --actors) actors=${2:-}; positive --actors "$actors"; shift 2 ;;
    --secure) secure=1; shift ;;
    --prometheus) prometheus=1; shift ;;
    --config) CFSNAV_CONFIG=${2:-}; shift 2 ;;
    --set)
      [[ "${2:-}" =~ ^[a-z_.]+=[^[:space:]]+$ ]] || fail "--set \"${2:-}\": must be FIELD=VALUE, no white space"
      CFSNAV_SET="${CFSNAV_SET:+$CFSNAV_SET }$2"; shift 2 ;;
    --image) CFSNAV_IMAGE=${2:-}; shift 2 ;;
    --dashboard-port) CFSNAV_DASHBOARD_PORT=${2:-}; positive --dashboard-port "$CFSNAV_DASHBOARD_PORT"; shift 2 ;;
    --token) token=${2:-}; shift 2 ;;
    --certs) certs=${2:-}; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    [0-9]*) [ "$command" = scale ] || fail "unexpected argument \"$1\" (see --help)"; actors=$1; positive N "$actors"; shift ;;
    *) fail "unknown argument \"$1\" (see --help)" ;;
  esac
done
[[ "$name" =~ ^[a-zA-Z0-9][a-zA-Z0-9_.-]*$ ]] || fail "--name \"$name\": letters, digits, '_', '.' and '-' only"

docker info >/dev/null 2>&1 || fail "no Docker engine answers (docker info)"
[ "$(docker info -f '{{.Swarm.ControlAvailable}}' 2>/dev/null)" = true ] ||
  fail "this engine is not a swarm manager (docker swarm init, or run this on a manager)"

dds_secrets=(cfsnav_dds_ca cfsnav_dds_governance cfsnav_dds_learner_cert cfsnav_dds_learner_key
  cfsnav_dds_learner_permissions cfsnav_dds_actors)
secret_exists() { docker secret inspect "$1" >/dev/null 2>&1; }
# The identities in the actors' tar (its label), under --secure.
identities() { docker secret inspect -f '{{index .Spec.Labels "cfsnav.actors"}}' cfsnav_dds_actors 2>/dev/null; }
check_identities() {
  local held
  held=$(identities) || fail "no secret cfsnav_dds_actors (deploy/swarm.sh secrets --certs DIR)"
  [ "$actors" -le "${held:-0}" ] ||
    fail "$actors actors need $actors DDS identities, and cfsnav_dds_actors holds ${held:-0}: deploy/make-certs.sh --actors $actors, then remake the secrets (docker secret rm the cfsnav_dds_* ones, deploy/swarm.sh secrets --certs DIR)"
}

case "$command" in
  secrets)
    [ -n "$token" ] || fail "secrets needs --token FILE (the dashboard's access token)"
    [ -s "$token" ] || fail "--token \"$token\": no such file, or empty"
    made=(cfsnav_dashboard_token)
    [ -n "$certs" ] && made+=("${dds_secrets[@]}")
    for s in "${made[@]}"; do
      ! secret_exists "$s" || fail "the secret $s exists (swarm secrets cannot change: docker stack rm the stack using it, docker secret rm $s)"
    done
    if [ -n "$certs" ]; then
      for f in ca.pem governance.p7s learner/cert.pem learner/key.pem learner/permissions.p7s; do
        [ -r "$certs/$f" ] || fail "--certs \"$certs\": no $f (make the directory with deploy/make-certs.sh --out DIR --actors N)"
      done
      mapfile -t ids < <(cd "$certs" && ls -d actor-[0-9]* 2>/dev/null | sort -t- -k2 -n)
      [ ${#ids[@]} -gt 0 ] || fail "--certs \"$certs\": no actor-<i> identity (deploy/make-certs.sh --actors N)"
      for i in $(seq 0 $((${#ids[@]} - 1))); do
        [ -d "$certs/actor-$i" ] || fail "--certs \"$certs\": actor-$i is missing among ${#ids[@]} identities (the slots need actor-0 to actor-$((${#ids[@]} - 1)))"
      done
    fi
    docker secret create cfsnav_dashboard_token "$token" >/dev/null
    if [ -n "$certs" ]; then
      docker secret create cfsnav_dds_ca "$certs/ca.pem" >/dev/null
      docker secret create cfsnav_dds_governance "$certs/governance.p7s" >/dev/null
      docker secret create cfsnav_dds_learner_cert "$certs/learner/cert.pem" >/dev/null
      docker secret create cfsnav_dds_learner_key "$certs/learner/key.pem" >/dev/null
      docker secret create cfsnav_dds_learner_permissions "$certs/learner/permissions.p7s" >/dev/null
      tar -C "$certs" -cf - "${ids[@]}" |
        docker secret create --label "cfsnav.actors=${#ids[@]}" cfsnav_dds_actors - >/dev/null
    fi
    echo "$me: made the secrets ${made[*]}" ;;

  deploy)
    docker image inspect "$CFSNAV_IMAGE" >/dev/null 2>&1 ||
      fail "no image $CFSNAV_IMAGE here (docker build -f deploy/Dockerfile -t $CFSNAV_IMAGE . on every node)"
    [ -n "$(docker node ls -q --filter node.label=cfsnav.learner=true)" ] ||
      fail "no node has the label cfsnav.learner=true, so the learner could not be placed: docker node update --label-add cfsnav.learner=true NODE (the node that keeps the run directory's volume)"
    needed=(cfsnav_dashboard_token)
    [ $secure = 1 ] && needed+=("${dds_secrets[@]}")
    for s in "${needed[@]}"; do
      secret_exists "$s" || fail "no secret $s (deploy/swarm.sh secrets --token FILE$([ $secure = 1 ] && echo ' --certs DIR'))"
    done
    [ $secure = 1 ] && check_identities
    files=(-c "$here/stack.yml")
    [ $secure = 1 ] && files+=(-c "$here/stack.secure.yml")
    export CFSNAV_ACTORS=$actors CFSNAV_PROMETHEUS_REPLICAS=$prometheus
    if [ $prometheus = 1 ]; then
      docker image inspect "${CFSNAV_PROMETHEUS_IMAGE:-cfsnav-prometheus:latest}" >/dev/null 2>&1 ||
        fail "no image ${CFSNAV_PROMETHEUS_IMAGE:-cfsnav-prometheus:latest} (docker build -f deploy/prometheus.Dockerfile -t cfsnav-prometheus:latest .)"
    fi
    # --resolve-image never: images are built on the nodes, there is no registry to ask.
    docker stack deploy --resolve-image never "${files[@]}" "$name" ;;

  scale)
    docker service inspect "${name}_actor" >/dev/null 2>&1 || fail "no service ${name}_actor (deploy/swarm.sh deploy first)"
    environment=$(docker service inspect -f '{{range .Spec.TaskTemplate.ContainerSpec.Env}}{{println .}}{{end}}' "${name}_actor")
    if grep -q '^CFSNAV_DDS_CERTS=' <<<"$environment"; then check_identities; fi
    docker service scale --detach "${name}_actor=$actors" ;;

  *) usage >&2; fail "the command \"$command\": must be secrets, deploy or scale" ;;
esac
