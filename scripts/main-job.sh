#!/usr/bin/env bash
# The main job until the end-to-end pipeline exists: the local deployment (deploy/local.yaml)
# started by `mitori launch`, the way a lab machine runs its services. A frame source publishes
# synthetic 280x200 depth frames at 15 Hz; a frame monitor receives them in another process and
# reports rate, loss and latency on stream_stats and in its log. After N seconds the launcher
# gets SIGINT, stops both, and every process must have exited cleanly.
#
#   scripts/main-job.sh [--build DIR] [--seconds N] [--domain ID] [--log-dir DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build="$here/build"
seconds=10
domain=${MITORI_DOMAIN:-0}
log_dir=""
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --log-dir) log_dir=$2; shift 2 ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) echo "unknown argument: $1" >&2; exit 2 ;;
  esac
done
[[ "$build" = /* ]] || build="$here/$build"
mitori="$build/bin/mitori"
[ -x "$mitori" ] || { echo "missing $mitori: run scripts/bootstrap.sh setup first" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
log_dir=${log_dir:-$work/logs}

echo "mitori launch deploy/local.yaml (frame source -> depth_frames -> frame monitor), domain $domain, ${seconds}s; logs in $log_dir"
"$mitori" deploy check "$here/deploy/local.yaml"
status=0
"$mitori" launch "$here/deploy/local.yaml" --host local --domain "$domain" --log-dir "$log_dir" &
launcher=$!
trap 'kill -INT $launcher 2>/dev/null || true; wait $launcher 2>/dev/null || true; rm -rf "$work"' EXIT
sleep "$seconds"
kill -INT "$launcher"
wait "$launcher" || status=$?
trap 'rm -rf "$work"' EXIT
if [ "$status" -eq 0 ]; then
  echo "main job: the launcher and both services stopped cleanly"
  grep -h "depth_frames:.*received" "$log_dir/frame_monitor.log" | tail -1 | sed 's/^/last monitor report: /'
else
  echo "main job: the launcher exited with $status (see $log_dir)" >&2
fi
exit "$status"
