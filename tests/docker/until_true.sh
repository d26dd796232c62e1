# Sourced by the docker-labelled tests (compose_test.sh, swarm_test.sh).
# until_true SECONDS DESCRIPTION COMMAND...: polls COMMAND once a second until it succeeds; past
# SECONDS, logs DESCRIPTION with what the test's own progress() says, and fails. The test
# defines log() and progress().
until_true() {
  local limit=$1 what=$2
  shift 2
  for _ in $(seq "$limit"); do
    if "$@"; then return 0; fi
    sleep 1
  done
  log "timed out after ${limit}s waiting for: $what ($(progress))"
  return 1
}
