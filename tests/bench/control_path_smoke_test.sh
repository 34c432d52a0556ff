#!/usr/bin/env bash
# The control-path benchmark's three roles (hand -> executor -> arm) run together for two
# seconds and the arm applies the executor's setpoints: a functional check that the benchmark
# measures something, not a timing assertion (its figures come from bench/control_path_vs_ddsperf.sh).
#   control_path_smoke_test.sh <mitori-bench-control-path> <domain>
set -uo pipefail
bench=$1
domain=$2
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT
args=(--rate-hz 500 --duration 2 --warmup 0.5 --domain "$domain")
for role in arm executor hand; do
  "$bench" --role "$role" "${args[@]}" > "$tmp/$role.txt" 2>&1 &
  pids+=($!)
done
status=0
for i in 0 1 2; do
  wait "${pids[$i]}" || { echo "the ${i}th role exited with $?"; status=1; }
done
pids=()
arm=$(grep '^control-arm rate_hz' "$tmp/arm.txt")
executor=$(grep '^control-executor' "$tmp/executor.txt")
field() { echo "$2" | awk -v k="$1" '{ for (i = 1; i < NF; i++) if ($i == k) print $(i + 1) }'; }
samples=$(field samples "$arm")
applied=$(field applied "$arm")
restarts=$(field restarts "$executor")
echo "arm: ${applied:-?} of ${samples:-?} measured setpoints applied; executor: ${restarts:-?} restarts of its sub-skill"
# Most, not all: a loaded CI machine may lose a few cycles; none applied is the failure this catches.
if [ -z "$applied" ] || [ -z "$samples" ] || [ "$applied" -lt $((samples / 2)) ]; then
  echo "FAIL: the arm applied too few setpoints"; status=1
fi
[ "${restarts:-1}" = 0 ] || { echo "FAIL: the executor's sub-skill ended and restarted"; status=1; }
if [ $status -ne 0 ]; then
  for r in arm executor hand; do echo "---- $r ----"; cat "$tmp/$r.txt"; done
fi
exit $status
