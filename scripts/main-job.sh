#!/usr/bin/env bash
# The main job: the whole thesis experiment on this machine, every service its own process.
# A person's demonstration is watched (the world plays it, the depth camera renders it,
# perception finds the poses), recognised into a task model (task recognition), planned into
# sub-skills (the planner) and executed by the robot (the executor against the arm and the
# hand) in the world's robot cell, which draws fresh initial errors: the hole and the peg in
# the fingers are off by up to 2 mm and 2 degrees. It prints the recognised sub-skills, the plan
# and the execution's result, and leaves the recording (MCAP), the pictures and every
# service's log in the run's folder.
#
#   scripts/main-job.sh [--build DIR] [--out DIR] [--seed N] [--domain ID] [--timeout S]
#
#   --out      the run's folder (default: runs/<UTC time> in the source tree)
#   --seed     of the initial errors (default: a fresh one from the clock)
#   --timeout  seconds for the whole run before giving up (default 240)
# Exit code 0 when every sub-skill succeeded and the peg ended at the bottom of the hole; 3 when
# the experiment ran to its end but the robot did not get the peg there (the run's errors and
# the live recognition vary: see the README's figures); 1 when the pipeline itself failed.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build="$here/build"
out=""
seed=""
domain=${MITORI_DOMAIN:-0}
timeout=240
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --timeout) timeout=$2; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) echo "unknown argument: $1 (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$build" = /* ]] || build="$here/$build"
bin="$build/bin"
for p in mitori mitori-run-pictures mitori-world mitori-planner mitori-executor mitori-arm mitori-hand; do
  [ -x "$bin/$p" ] || { echo "missing $bin/$p: run scripts/bootstrap.sh setup first" >&2; exit 2; }
done
seed=${seed:-$(( $(date +%s) % 1000000 ))}
out=${out:-$here/runs/$(date -u +%Y%m%dT%H%M%SZ)}
mkdir -p "$out"
out=$(cd "$out" && pwd)
export CYCLONEDDS_URI="file://$here/deploy/cyclone/loopback.xml"
export MITORI_QOS_DIR="$here/qos"

# The shipped deployments and configs, with this run's seed of the initial errors.
rm -rf "$out/deploy" && mkdir -p "$out/deploy"
cp -r "$here/deploy/config" "$here/deploy/observation.yaml" "$here/deploy/execution.yaml" "$out/deploy/"
sed -i "s/^seed: .*/seed: $seed                  # of this run's initial errors/" "$out/deploy/config/cell.yaml"

pids=()          # the recorder, the pictures and the execution's launcher
observation=""   # the observation's launcher, stopped once the plan is made
stop_all() {
  for p in $observation "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  for p in $observation "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  pids=()
  observation=""
}
trap stop_all EXIT
trap "exit 130" INT TERM   # through the EXIT trap: every process started here is stopped

echo "== the thesis experiment, domain $domain, initial errors of seed $seed; the run's folder: $out"
"$bin/mitori" record --all --wait 0 --quiet -o "$out/run.mcap" --domain "$domain" > "$out/record.log" 2>&1 &
pids+=($!)
"$bin/mitori-run-pictures" -o "$out/pictures" --domain "$domain" > "$out/pictures.log" 2>&1 &
pids+=($!)
"$bin/mitori" launch "$out/deploy/observation.yaml" --host local --domain "$domain" --log-dir "$out/logs/observation" \
  --no-color > "$out/launch-observation.log" 2>&1 &
observation=$!

deadline=$(( $(date +%s) + timeout ))
# Waits until the file has a line matching the pattern; fails on the deadline or when one of
# the processes started here has stopped.
wait_for_line() {
  until grep -q "$2" "$1" 2>/dev/null; do
    if [ "$(date +%s)" -ge "$deadline" ]; then
      echo "main job: $3 within ${timeout}s (logs in $out/logs)" >&2
      exit 1
    fi
    for p in $observation "${pids[@]}"; do
      kill -0 "$p" 2>/dev/null || { echo "main job: a launcher or the recorder stopped early (see $out)" >&2; exit 1; }
    done
    sleep 0.5
  done
}

echo "== watching the demonstration (about 15 s after a 3.5 s lead-in)"
wait_for_line "$out/logs/observation/task_recognition.log" "task model .* with" "no task model"
# The watching is over: the robot's services start now, so the observation had the machine's
# two cores to itself. The task model is latched: the planner gets it from task recognition.
echo "== planning and executing it"
"$bin/mitori" launch "$out/deploy/execution.yaml" --host local --domain "$domain" --log-dir "$out/logs/execution" \
  --no-color > "$out/launch-execution.log" 2>&1 &
pids+=($!)
planner_log="$out/logs/execution/planner.log"
wait_for_line "$planner_log" "plan of" "no plan"
# The planner holds the plan: the camera and perception are not needed while the robot works.
kill -INT "$observation"
wait "$observation" || { echo "main job: the observation services did not stop cleanly (see $out/logs/observation)" >&2; exit 1; }
observation=""
wait_for_line "$planner_log" "plan finished" "the plan did not finish"
sleep 1  # the last states reach the recorder and the pictures
stop_all
trap - EXIT

strip() { sed -E 's/^[0-9T:.-]+ +[a-z]+ +\[[a-z_]+\] //'; }
echo
echo "== recognised sub-skills (task recognition)"
grep -E "task model|  [0-9]+ -> [0-9]+:" "$out/logs/observation/task_recognition.log" | strip
echo
echo "== the plan (planner)"
grep -E "plan of|^.*\]   [0-9]+\. " "$planner_log" | strip
echo
echo "== the execution"
grep -E "initial errors" "$out/logs/execution/cell.log" | strip
grep -E "sub-skill [0-9]+/[0-9]+ (succeeded|failed)|plan finished" "$planner_log" | strip
grep -E "final:" "$out/logs/execution/cell.log" | strip
echo
echo "== left in $out"
echo "   run.mcap (every topic; mitori bag info $out/run.mcap), logs/, pictures/:"
ls "$out/pictures" | sed 's/^/     /' | head -8
[ "$(ls "$out/pictures" | wc -l)" -le 8 ] || echo "     ... $(ls "$out/pictures" | wc -l) files"
if grep -q "plan finished: all" "$planner_log" && grep -q "final:.*(at the bottom)" "$out/logs/execution/cell.log"; then
  echo "main job: the robot put the peg at the bottom of the hole"
  exit 0
fi
echo "main job: the execution did not end with the peg at the bottom of the hole" >&2
exit 3
