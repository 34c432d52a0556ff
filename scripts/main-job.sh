#!/usr/bin/env bash
# The main job until the end-to-end pipeline exists: the smallest real pipeline of the mesh.
# A frame source publishes synthetic 280x200 depth frames at 15 Hz; a frame monitor receives
# them and reports rate, loss and latency on the stream_stats topic and in its log. Both run
# as separate processes on one DDS domain over loopback, then are stopped with SIGINT.
#
#   scripts/main-job.sh [--build DIR] [--seconds N] [--domain ID] [--rate HZ] [--size WxH]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build="$here/build"
seconds=10
domain=${MITORI_DOMAIN:-0}
rate=15
size=280x200
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --rate) rate=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "unknown argument: $1" >&2; exit 2 ;;
  esac
done
[[ "$build" = /* ]] || build="$here/$build"
source_bin="$build/services/frame_source/mitori-frame-source"
monitor_bin="$build/services/frame_monitor/mitori-frame-monitor"
for b in "$source_bin" "$monitor_bin"; do
  [ -x "$b" ] || { echo "missing $b: run scripts/bootstrap.sh setup first" >&2; exit 2; }
done
width=${size%x*}
height=${size#*x}

export CYCLONEDDS_URI=${CYCLONEDDS_URI:-"file://$here/deploy/cyclone/loopback.xml"}
work=$(mktemp -d)
cat > "$work/source.yaml" <<YAML
rate_hz: $rate
width: $width
height: $height
YAML
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT INT TERM

echo "frame source (${width}x${height} at ${rate} Hz) -> depth_frames -> frame monitor, domain $domain, ${seconds}s"
"$monitor_bin" --domain "$domain" --name frame_monitor & pids+=($!)
"$source_bin" --domain "$domain" --name frame_source --config "$work/source.yaml" & pids+=($!)
sleep "$seconds"
status=0
for p in "${pids[@]}"; do kill -INT "$p"; done
for p in "${pids[@]}"; do wait "$p" || status=$?; done
pids=()
if [ "$status" -eq 0 ]; then echo "main job: both services stopped cleanly"; else echo "main job: a service exited with $status" >&2; fi
exit "$status"
