#!/usr/bin/env bash
# The control path hand -> executor -> arm (mitori-bench-control-path, one process per role)
# at 500 Hz and 1 kHz, alone and with 640x480 depth frames at 30 fps flowing on the same
# machine (the real mitori-frame-source and mitori-frame-monitor), each next to ddsperf
# ping-pong of the same sample size (HandState's CDR size) at the same rate under the same
# conditions, in the same run. Prints every figure and PASS/FAIL against the goals:
#   1. control latency p99.9 within one period;
#   2. no run of 3 or more consecutive missed cycles;
#   3. control p99 with frames at most 1.2x the p99 alone (per rate).
#
#   bench/control_path_vs_ddsperf.sh [--build DIR] [--duration S] [--warmup S] [--domain ID]
#                                    [--realtime PRIO] [--cpus LIST]
#
# --realtime PRIO and --cpus LIST run hand, executor and arm (and ddsperf's ping and pong, so
# both sides are scheduled alike) under SCHED_FIFO PRIO and pinned to LIST (taskset syntax), as
# `mitori launch` does for a service with realtime_priority and cpu_affinity. The frame services
# stay unpinned on the normal scheduler. Defaults: 0 and none, the normal scheduler.
# Loopback only (deploy/cyclone/loopback.xml), on domains ID .. ID+8 (default 90).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build="$here/build"
duration=60
warmup=2
domain=90
realtime=0
cpus=""
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --warmup) warmup=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --realtime) realtime=$2; shift 2 ;;
    --cpus) cpus=$2; shift 2 ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) echo "unknown argument: $1" >&2; exit 2 ;;
  esac
done
bench="$build/bin/mitori-bench-control-path"
source_bin="$build/bin/mitori-frame-source"
monitor_bin="$build/bin/mitori-frame-monitor"
for b in "$bench" "$source_bin" "$monitor_bin"; do
  [ -x "$b" ] || { echo "no $b: build first (ninja -C $build mitori-bench-control-path mitori-frame-source mitori-frame-monitor)" >&2; exit 2; }
done
command -v ddsperf >/dev/null || { echo "ddsperf not found (Debian package cyclonedds-tools)" >&2; exit 2; }
export CYCLONEDDS_URI="file://$here/deploy/cyclone/loopback.xml"
export MITORI_QOS_DIR="$here/qos"
# ddsperf's writers have transport priority 0, so under loopback.xml (threshold 1) their samples
# would go through Cyclone's delivery queue thread while the control writers' are delivered on
# the receive thread; this overlay gives ddsperf the same synchronous delivery.
ddsperf_uri="$CYCLONEDDS_URI,file://$here/bench/sync-delivery.xml"
[ "$domain" -ge 0 ] && [ "$((domain + 8))" -le 232 ] || { echo "--domain $domain: needs ID .. ID+8 within 0 .. 232" >&2; exit 2; }
# The prefix every control-path process (and ddsperf) runs under.
rt=()
if [ -n "$cpus" ]; then
  taskset -c "$cpus" true 2>/dev/null || { echo "--cpus $cpus: not a CPU list taskset accepts here" >&2; exit 2; }
  rt+=(taskset -c "$cpus")
fi
if [ "$realtime" -gt 0 ]; then
  chrt -f "$realtime" true 2>/dev/null || { echo "--realtime $realtime: SCHED_FIFO not permitted here" >&2; exit 2; }
  rt+=(chrt -f "$realtime")
fi
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# start OUTFILE CMD...: runs CMD in the background, its pid in $started and in pids.
start() {
  local out=$1; shift
  "$@" > "$out" 2>&1 &
  started=$!
  pids+=("$started")
}
# reap PID: waits for it (its exit status is not the figure) and forgets it, so cleanup never
# signals a pid the system may have given to another process.
reap() {
  wait "$1" 2>/dev/null || true
  local keep=() p
  for p in "${pids[@]}"; do [ "$p" = "$1" ] || keep+=("$p"); done
  pids=("${keep[@]+"${keep[@]}"}")
}
stop() { kill "$1" 2>/dev/null || true; reap "$1"; }

# field NAME FILE: the value after the word NAME in FILE (the roles print "name value" pairs).
field() {
  awk -v k="$1" '{ for (i = 1; i < NF; i++) if ($i == k) v = $(i + 1) } END { print (v == "" ? "-" : v) }' "$2"
}

# cdr_size DOMAIN: HandState's serialized size (called in a subshell: the caller moves on the domain).
cdr_size() { "$bench" --role cdr-size --domain "$1" | awk '/control-cdr-size/ { print $NF }'; }

# control RATE TAG: one run of the three roles; the arm's last (summary) line is the result.
control_run() {
  local rate=$1 tag=$2 d=$domain; domain=$((domain + 1))
  local args=(--rate-hz "$rate" --duration "$duration" --warmup "$warmup" --domain "$d")
  start "$tmp/$tag.arm" "${rt[@]}" "$bench" --role arm "${args[@]}"; local arm=$started
  start "$tmp/$tag.executor" "${rt[@]}" "$bench" --role executor "${args[@]}"; local executor=$started
  start "$tmp/$tag.hand" "${rt[@]}" "$bench" --role hand "${args[@]}"; local hand=$started
  reap "$hand"; reap "$executor"; reap "$arm"
}

# ddsperf RATE TAG: ping-pong at RATE with HandState's size; ddsperf prints RTT/2 per second.
ddsperf_run() {
  local rate=$1 tag=$2 d=$domain; domain=$((domain + 1))
  CYCLONEDDS_URI=$ddsperf_uri start "$tmp/$tag.pong" "${rt[@]}" ddsperf -i "$d" -u pong waitset
  local pong=$started
  CYCLONEDDS_URI=$ddsperf_uri start "$tmp/$tag.ping" "${rt[@]}" ddsperf -i "$d" -u -D "$((duration + warmup))" \
    ping "${rate}Hz" size "$size" waitset
  reap "$started"
  stop "$pong"
}

# ddsperf's per-second windows after the warm-up: median p50, median p99, largest max and the
# total count, all as round trips (2x what ddsperf prints), so they compare with the two hops
# hand -> executor -> arm.
ddsperf_summary() {
  awk -v skip="$warmup" '
    / size [0-9]+ mean .* 50% .* cnt / {
      w++; if (w <= skip) next
      for (i = 1; i <= NF; i++) {
        if ($i == "50%") p50[n] = $(i+1) * 2; if ($i == "99%") p99[n] = $(i+1) * 2
        if ($i == "max") { m = $(i+1) * 2; if (m > mx) mx = m }
        if ($i == "cnt") cnt += $(i+1)
      }
      n++
    }
    function median(a, k,   i, j, t) {
      for (i = 0; i < k; i++) for (j = i + 1; j < k; j++) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
      return a[int(k / 2)]
    }
    END { if (n == 0) { print "- - - 0"; exit } printf "%.1f %.1f %.1f %d\n", median(p50, n), median(p99, n), mx, cnt }' "$1"
}

frames_start() {
  local d=$1
  start "$tmp/frames.source" "$source_bin" --domain "$d" --name bench_camera --log-level warn \
    --config "$here/bench/frames_640x480.yaml"; frames_source=$started
  start "$tmp/frames.monitor" "$monitor_bin" --domain "$d" --name bench_frame_monitor --log-level info \
    --config "$here/deploy/config/frame_monitor.yaml"; frames_monitor=$started
  # Discovery, then a few frames, so they are flowing before the control path starts.
  sleep 3
}
frames_stop() { stop "$frames_source"; stop "$frames_monitor"; }

pass() { if [ "$1" = 1 ]; then echo PASS; else echo FAIL; fi; }

size=$(cdr_size "$domain"); domain=$((domain + 1))
[ -n "$size" ] || { echo "could not measure HandState's CDR size" >&2; exit 1; }
echo "control path (hand -> executor -> arm) vs ddsperf ping-pong on $(hostname), $(nproc) cores," \
  "Cyclone $(dpkg-query -W -f='${Version}' cyclonedds-tools 2>/dev/null || echo '?'), ${duration}s per run" \
  "after ${warmup}s warm-up, HandState ${size} B;" \
  "control path: $([ "$realtime" -gt 0 ] && echo "SCHED_FIFO $realtime" || echo "normal scheduler"), $([ -n "$cpus" ] && echo "CPUs $cpus" || echo "any CPU")"

# One table row per run; the same format for the header.
row_format='%-12s %7s %7s %7s %8s  %13s %7s %7s  %6s %6s %7s %7s  %7s %7s %8s %6s  %-8s %-8s\n'
declare -A p99
verdict=0
rows=()
details=""
for rate in 500 1000; do
  for load in alone frames; do
    tag="${rate}-${load}"
    if [ "$load" = frames ]; then
      # The frame services share the control run's domain: one mesh, as deployed.
      frames_start "$domain"
    fi
    control_run "$rate" "$tag"
    ddsperf_run "$rate" "$tag"
    arm="$tmp/$tag.arm"; hand="$tmp/$tag.hand"; exe="$tmp/$tag.executor"
    details+="$(grep -h '^control-' "$hand" "$exe" "$arm" | sed "s/^/  $tag  /")"$'\n'
    if [ "$load" = frames ]; then
      frames_stop
      # The monitor's last report: what really flowed while the control path ran.
      details+="  $tag  frames (frame monitor's last report): $(awk '/depth_frames: .* Hz/ { l = $0 } END { sub(/.*depth_frames: /, "", l); print l }' "$tmp/frames.monitor")"$'\n'
    fi
    if ! grep -q '^control-arm rate_hz' "$arm"; then
      echo "$tag: the arm reported nothing; the roles' output:" >&2; cat "$arm" "$exe" "$hand" >&2
      verdict=1; continue
    fi
    period=$(field period_us "$arm")
    l999=$(field latency_p999_us "$arm"); runs3=$(field runs3 "$arm")
    p99[$tag]=$(field latency_p99_us "$arm")
    read -r d50 d99 dmax dcnt < <(ddsperf_summary "$tmp/$tag.ping")
    g1=$(awk -v a="$l999" -v p="$period" 'BEGIN { print (a != "-" && a <= p) ? 1 : 0 }')
    g2=$([ "$runs3" = 0 ] && echo 1 || echo 0)
    [ "$g1$g2" = 11 ] || verdict=1
    rows+=("$(printf "$row_format" "$tag" "$(field latency_p50_us "$arm")" "${p99[$tag]}" "$l999" \
      "$(field latency_max_us "$arm")" "$(field missed "$arm")/$(field samples "$arm")" \
      "$(field longest_miss_run "$arm")" "$runs3" "$(field jitter_p50_us "$hand")" "$(field jitter_p99_us "$hand")" \
      "$(field jitter_max_us "$hand")" "$(field skipped "$hand")" "$d50" "$d99" "$dmax" "$dcnt" \
      "$(pass "$g1")" "$(pass "$g2")")")
  done
done

echo
echo "latency: hand sample stamped -> setpoint applied by the arm; missed: cycles not applied within one"
echo "period (lost, late, rejected or skipped by the hand); jitter: hand wake-up - deadline; ddsperf: round"
echo "trip (2x what it prints) = two hops like hand -> executor -> arm, medians of its 1 s windows. All in us."
printf "$row_format" "" "latency" "" "" "" "missed/cycles" "longest" "runs" "jitter" "" "" "hand" \
  "ddsperf" "" "" "" "goal 1" "goal 2"
printf "$row_format" "run" "p50" "p99" "p99.9" "max" "" "run" ">=3" "p50" "p99" "max" "skipped" \
  "p50" "p99" "max" "n" "p99.9<=T" "no 3"
for r in "${rows[@]}"; do printf '%s\n' "$r"; done
echo
for rate in 500 1000; do
  a=${p99[$rate-alone]:-}; f=${p99[$rate-frames]:-}
  if [ -z "$a" ] || [ -z "$f" ]; then echo "goal 3, $rate Hz: p99 with frames / alone: n/a  FAIL"; verdict=1; continue; fi
  ok=$(awk -v a="$a" -v f="$f" 'BEGIN { print (a > 0 && f <= 1.2 * a) ? 1 : 0 }')
  [ "$ok" = 1 ] || verdict=1
  echo "goal 3, $rate Hz: p99 with frames / alone: $f / $a = $(awk -v a="$a" -v f="$f" 'BEGIN { printf "%.2f", (a > 0 ? f / a : 0) }') (at most 1.20)  $(pass "$ok")"
done
echo
echo "per process (executor hop: hand's write -> executor's take; arm hop: executor's write -> arm's take;"
echo "work: take -> setpoint written / applied):"
printf '%s' "$details"
echo
echo "overall: $(pass $((1 - verdict)))"
exit "$verdict"
