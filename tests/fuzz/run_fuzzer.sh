#!/usr/bin/env bash
# Runs one libFuzzer target:  run_fuzzer.sh LIMIT BINARY SCRATCH_CORPUS REGRESSIONS_DIR [SEED_DIR...]
#   LIMIT: -max_total_time=S or -runs=N (libFuzzer's flags).
# First every input of REGRESSIONS_DIR (crashes found before, fixed since) is replayed: any
# crash fails. Then it fuzzes from SCRATCH_CORPUS (written, under the build tree), the
# regressions and the seed directories (read only) until LIMIT, and prints the executions and
# coverage reached. A crash input is left in SCRATCH_CORPUS/../crashes/: copy it into
# REGRESSIONS_DIR once fixed.
set -euo pipefail
limit=$1 binary=$2 scratch=$3 regressions=$4
shift 4
name=$(basename "$binary")
crashes=$(dirname "$scratch")/crashes/$name
mkdir -p "$scratch" "$crashes"
seeds=()
for d in "$regressions" "$@"; do
  [ -d "$d" ] && seeds+=("$d")
done

shopt -s nullglob
replay=("$regressions"/*)
if [ ${#replay[@]} -gt 0 ]; then
  echo "== $name: replaying ${#replay[@]} regression inputs from $regressions"
  "$binary" -rss_limit_mb=4096 -timeout=30 "${replay[@]}"
fi

echo "== $name: fuzzing ($limit) from $scratch ${seeds[*]}"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
status=0
"$binary" "$limit" -rss_limit_mb=4096 -timeout=30 -max_len=65536 -print_final_stats=1 \
  -artifact_prefix="$crashes/" "$scratch" "${seeds[@]}" 2>"$log" || status=$?
grep -E '^#[0-9]+[[:space:]]+(INITED|DONE)|stat::number_of_executed_units|stat::peak_rss_mb' "$log" || true
if [ "$status" -ne 0 ]; then
  tail -n 60 "$log"
  echo "== $name: FAILED (exit $status); the input is in $crashes/" >&2
  exit "$status"
fi
echo "== $name: ok"
