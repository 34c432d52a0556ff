#!/usr/bin/env bash
# The main job: the whole thesis experiment on this machine, every service its own process.
# A person's demonstration is watched (the world plays it, the depth camera renders it,
# perception finds the poses), recognised into a task model (task recognition), planned into
# sub-skills (the planner) and executed by the robot (the executor against the arm and the
# hand) in the world's robot cell, which draws fresh initial errors: the hole and the peg in
# the fingers are off by up to 2 mm and 2 degrees. It prints the recognised sub-skills, the plan
# and the execution's result, and leaves the recording (MCAP), the pictures and every
# service's log in the run's folder. Whether it succeeded is read from the mesh (mitori outcome:
# plan_outcome, skill_status, peg_placement), never from the logs.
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
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) echo "unknown argument: $1 (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$build" = /* ]] || build="$here/$build"
bin="$build/bin"
for p in mitori mitori-run-pictures mitori-world mitori-sim-cell mitori-planner mitori-executor mitori-arm mitori-hand; do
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
sed -i "s/^seed: .*/seed: $seed                  # of this run's initial errors/" "$out/deploy/config/sim_cell.yaml"

pids=()          # the recorder, the pictures and the execution's launcher
observation=""   # the observation's launcher, stopped once the plan is made
askers=()        # the `mitori outcome` processes waiting on the mesh
stop_all() {
  for p in "${askers[@]}" $observation "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  for p in "${askers[@]}" $observation "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  pids=()
  observation=""
  askers=()
}
trap stop_all EXIT
trap "exit 130" INT TERM   # through the EXIT trap: every process started here is stopped

echo "== the thesis experiment, domain $domain, initial errors of seed $seed; the run's folder: $out"
"$bin/mitori" record --all --wait 0 --quiet --overwrite -o "$out/run.mcap" --domain "$domain" > "$out/record.log" 2>&1 &
pids+=($!)
"$bin/mitori-run-pictures" -o "$out/pictures" --domain "$domain" > "$out/pictures.log" 2>&1 &
pids+=($!)
"$bin/mitori" launch "$out/deploy/observation.yaml" --host local --domain "$domain" --log-dir "$out/logs/observation" \
  --no-color > "$out/launch-observation.log" 2>&1 &
observation=$!

# The run is judged from the mesh, not from the services' logs: `mitori outcome` waits for the
# task model (task_model), the plan (skill_plan) and the result (plan_outcome, skill_status,
# peg_placement) and exits 0, 3 or 1 as this job does.
deadline=$(( $(date +%s) + timeout ))
# Starts `mitori outcome ARGS...` in the background with what is left of the run's time, its
# report in FILE; $! is its pid.
ask_mesh() {
  local file=$1 left=$(( deadline - $(date +%s) ))
  shift
  [ "$left" -ge 1 ] || left=1
  "$bin/mitori" outcome --domain "$domain" --timeout "$left" "$@" > "$file" 2>&1 &
  askers+=($!)
}
# Waits for the `mitori outcome` of pid $1 to end and returns its exit code, or 0 at once when
# the one of pid $2 (if given) ends first (the run is over: a task model that cannot be planned
# has no plan); ends the job (1) when one of the processes started here stops first.
answer_of() {
  while kill -0 "$1" 2>/dev/null; do
    if [ $# -gt 1 ] && ! kill -0 "$2" 2>/dev/null; then
      kill -INT "$1" 2>/dev/null || true
      return 0
    fi
    for p in $observation "${pids[@]}"; do
      kill -0 "$p" 2>/dev/null || { echo "main job: a launcher or the recorder stopped early (see $out)" >&2; exit 1; }
    done
    sleep 0.5
  done
  local code=0
  wait "$1" || code=$?
  return "$code"
}
# Ends the job (1) with what `mitori outcome` said (report $1) when it did not get its answer.
gave_up() {
  echo "main job: $(tail -n 1 "$1") (logs in $out/logs)" >&2
  exit 1
}

echo "== watching the demonstration (about 15 s after a 3.5 s lead-in)"
ask_mesh "$out/task-model.txt" --task-model
answer_of $! || gave_up "$out/task-model.txt"
# Waiting for the result starts before the robot's services do, so it sees every skill_status.
ask_mesh "$out/result.txt" --result
result=$!
# The watching is over: the robot's services start now, so the observation had the machine's
# two cores to itself. The task model is latched: the planner gets it from task recognition.
echo "== planning and executing it"
"$bin/mitori" launch "$out/deploy/execution.yaml" --host local --domain "$domain" --log-dir "$out/logs/execution" \
  --no-color > "$out/launch-execution.log" 2>&1 &
pids+=($!)
ask_mesh "$out/plan.txt" --plan
answer_of $! "$result" || gave_up "$out/plan.txt"
# The planner holds the plan: the camera and perception are not needed while the robot works.
kill -INT "$observation"
wait "$observation" || { echo "main job: the observation services did not stop cleanly (see $out/logs/observation)" >&2; exit 1; }
observation=""
verdict=0
answer_of "$result" || verdict=$?
[ "$verdict" -eq 0 ] || [ "$verdict" -eq 3 ] || gave_up "$out/result.txt"
sleep 1  # the last states reach the recorder and the pictures
stop_all
trap - EXIT

echo
echo "== recognised sub-skills (task_model)"
cat "$out/task-model.txt"
echo
echo "== the plan (skill_plan)"
cat "$out/plan.txt"
echo
echo "== the execution (skill_status, plan_outcome, peg_placement)"
# For the reader only: the cell's errors are in its log, not on the mesh.
grep -E "initial errors" "$out/logs/execution/cell.log" | sed -E 's/^[0-9T:.-]+ +[a-z]+ +\[[a-z_]+\] //' || true
cat "$out/result.txt"
echo
echo "== left in $out"
echo "   run.mcap (every topic; mitori bag info $out/run.mcap), logs/, pictures/:"
ls "$out/pictures" | sed 's/^/     /' | head -8
[ "$(ls "$out/pictures" | wc -l)" -le 8 ] || echo "     ... $(ls "$out/pictures" | wc -l) files"
if [ "$verdict" -eq 0 ]; then
  echo "main job: the robot put the peg at the bottom of the hole"
  exit 0
fi
echo "main job: the execution did not end with the peg at the bottom of the hole" >&2
exit 3
