#!/usr/bin/env bash
# Round-trip latency and 600 KiB throughput through libs/mesh, next to Cyclone's ddsperf run
# the same way in the same invocation on the same machine, with the ratio mesh/ddsperf.
#
#   bench/transport_vs_ddsperf.sh [--build DIR] [--duration SECONDS] [--rounds N] [--domain ID]
#
# Both sides: separate ping and pong (pub and sub) processes, waitset-triggered takes, the
# loopback Cyclone config of deploy/cyclone, reliable QoS (keep-last 1 for ping/pong, keep-all
# for throughput, as ddsperf). Latency is one-way (RTT/2, ddsperf's convention), in us. Each
# process reports per-second windows; a run's figure is the median over its windows (max: the
# max), the first second being warm-up; mesh and ddsperf runs alternate, `--rounds` times
# (default 3), and the medians over the rounds are compared.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build="$here/build"
duration=10
domain=77
rounds=3
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "unknown argument: $1" >&2; exit 2 ;;
  esac
done
bench="$build/bin/mitori-bench-transport"
[ -x "$bench" ] || { echo "no $bench: build first (cmake --build $build)" >&2; exit 2; }
command -v ddsperf >/dev/null || { echo "ddsperf not found (Debian package cyclonedds-tools)" >&2; exit 2; }
export CYCLONEDDS_URI="file://$here/deploy/cyclone/loopback.xml"
export MITORI_QOS_DIR="$here/qos"
tmp=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$tmp"; }
trap cleanup EXIT

# Median of the window percentiles after skipping the first window; prints p50 p90 p99 max n.
summarise() {
  awk '
    /size [0-9]+ .*50% .*cnt/ {
      for (i = 1; i <= NF; i++) {
        if ($i == "50%") p50[w] = $(i+1) + 0; if ($i == "90%") p90[w] = $(i+1) + 0
        if ($i == "99%") p99[w] = $(i+1) + 0; if ($i == "max") mx[w] = $(i+1) + 0
        if ($i == "cnt") cnt[w] = $(i+1) + 0
      }
      w++
    }
    function median(a, n,   i, j, t, b) {
      for (i = 1; i < n; i++) b[i] = a[i]
      for (i = 1; i < n; i++) for (j = i + 1; j < n; j++) if (b[j] < b[i]) { t = b[i]; b[i] = b[j]; b[j] = t }
      return b[int((n) / 2)]
    }
    END {
      if (w < 2) { print "0 0 0 0 0"; exit }
      m = 0; n = 0
      for (i = 1; i < w; i++) { if (mx[i] > m) m = mx[i]; n += cnt[i] }
      printf "%.1f %.1f %.1f %.1f %d\n", median(p50, w), median(p90, w), median(p99, w), m, n
    }' "$1"
}

latency_pair() {  # size label outfile cmd-pong cmd-ping
  local out=$3
  $4 > "$tmp/pong.txt" 2>&1 & local pong=$!; pids+=("$pong")
  $5 > "$out" 2>&1 || true
  kill "$pong" 2>/dev/null || true; wait "$pong" 2>/dev/null || true
}

ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.2f", a / b; else printf "n/a" }'; }

echo "mitori mesh vs ddsperf on $(hostname), $(nproc) cores, Cyclone $(dpkg-query -W -f='${Version}' cyclonedds-tools 2>/dev/null || echo '?'), ${duration}s per run"
echo
printf "%-8s | %-31s | %-31s | %s\n" "size" "mesh p50/p90/p99/max (us)" "ddsperf p50/p90/p99/max (us)" "ratio p50 p90 p99"
run_s=$((duration + 1))
# Latency too is run alternately, `rounds` times per size, and each column is the median over
# the rounds of the per-run figures (max: the largest).
med() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
maxof() { printf '%s\n' "$@" | sort -g | tail -1; }
for size in 64 1024 65536 614400; do
  m50s=(); m90s=(); m99s=(); mmaxs=(); mns=0; d50s=(); d90s=(); d99s=(); dmaxs=(); dns=0
  for round in $(seq "$rounds"); do
    d=$((domain)); domain=$((domain + 1))
    latency_pair "$size" mesh "$tmp/mesh.txt" \
      "$bench pong --domain $d --duration $run_s" \
      "$bench ping --domain $d --size $size --duration $duration --warmup 1"
    d=$((domain)); domain=$((domain + 1))
    latency_pair "$size" ddsperf "$tmp/dds.txt" \
      "ddsperf -i $d pong waitset" \
      "ddsperf -i $d -D $run_s ping size $size waitset"
    read -r m50 m90 m99 mmax mn < <(summarise "$tmp/mesh.txt")
    read -r d50 d90 d99 dmax dn < <(summarise "$tmp/dds.txt")
    m50s+=("$m50"); m90s+=("$m90"); m99s+=("$m99"); mmaxs+=("$mmax"); mns=$((mns + mn))
    d50s+=("$d50"); d90s+=("$d90"); d99s+=("$d99"); dmaxs+=("$dmax"); dns=$((dns + dn))
  done
  m50=$(med "${m50s[@]}"); m90=$(med "${m90s[@]}"); m99=$(med "${m99s[@]}"); mmax=$(maxof "${mmaxs[@]}")
  d50=$(med "${d50s[@]}"); d90=$(med "${d90s[@]}"); d99=$(med "${d99s[@]}"); dmax=$(maxof "${dmaxs[@]}")
  printf "%-8s | %6s %6s %6s %8s (n=%-6s) | %6s %6s %6s %8s (n=%-6s) | %s %s %s\n" "$size" \
    "$m50" "$m90" "$m99" "$mmax" "$mns" "$d50" "$d90" "$d99" "$dmax" "$dns" \
    "$(ratio "$m50" "$d50")" "$(ratio "$m90" "$d90")" "$(ratio "$m99" "$d99")"
done

echo
# Throughput on this machine swings by tens of percent from one run to the next (2 cores
# shared with everything else), so the two are run alternately, `rounds` times each, and the
# median of the rounds is compared. ddsperf always enables write batching; the mesh publisher
# gets the same Cyclone setting (bench/write-batch.xml).
size=614400
mesh_rates=()
dds_rates=()
mesh_lost_total=0
dds_lost_total=0
for round in $(seq "$rounds"); do
  d=$((domain)); domain=$((domain + 1))
  "$bench" sub --domain "$d" --size $size --duration "$duration" > "$tmp/msub.txt" 2>&1 & sub=$!; pids+=("$sub")
  CYCLONEDDS_URI="$CYCLONEDDS_URI,file://$here/bench/write-batch.xml" \
    "$bench" pub --domain "$d" --size $size --duration "$duration" --warmup 1 > "$tmp/mpub.txt" 2>&1 || true
  wait "$sub" || true
  mesh_rates+=("$(awk '/mesh-sub/ { for (i = 1; i <= NF; i++) if ($i == "rate") print $(i+1) }' "$tmp/msub.txt")")
  mesh_lost_total=$((mesh_lost_total + $(awk '/mesh-sub/ { for (i = 1; i <= NF; i++) if ($i == "lost") print $(i+1) }' "$tmp/msub.txt")))
  d=$((domain)); domain=$((domain + 1))
  ddsperf -i "$d" -D $((run_s + 2)) sub waitset > "$tmp/dsub.txt" 2>&1 & sub=$!; pids+=("$sub")
  ddsperf -i "$d" -D "$run_s" -k all pub size $size > "$tmp/dpub.txt" 2>&1 || true
  wait "$sub" || true
  # ddsperf sub: "... lost M rate R kS/s ..." once a second; median of the windows with data.
  dds_rates+=("$(awk '/size [0-9]+ total/ { for (i = 1; i <= NF; i++) if ($i == "rate") { r[n++] = $(i+1) * 1000 } }
    END { if (n < 3) { print 0; exit } m = 0; for (i = 1; i < n - 1; i++) b[m++] = r[i];
          for (i = 0; i < m; i++) for (j = i + 1; j < m; j++) if (b[j] < b[i]) { t = b[i]; b[i] = b[j]; b[j] = t }
          print b[int(m / 2)] }' "$tmp/dsub.txt")")
  dds_lost_total=$((dds_lost_total + $(awk '/size [0-9]+ total/ { for (i = 1; i <= NF; i++) if ($i == "lost") { l = $(i+1); break } } END { print l + 0 }' "$tmp/dsub.txt")))
  echo "  round $round: mesh ${mesh_rates[-1]} samples/s, ddsperf ${dds_rates[-1]} samples/s"
done
mesh_rate=$(med "${mesh_rates[@]}")
dds_rate=$(med "${dds_rates[@]}")
printf "throughput %d B, median of %d rounds: mesh %.0f samples/s (%.0f Mb/s, lost %s), ddsperf %.0f samples/s (%.0f Mb/s, lost %s), ratio %s\n" \
  $size "$rounds" "$mesh_rate" "$(awk -v r="$mesh_rate" -v s=$size 'BEGIN{print r*s*8/1e6}')" "$mesh_lost_total" \
  "$dds_rate" "$(awk -v r="$dds_rate" -v s=$size 'BEGIN{print r*s*8/1e6}')" "$dds_lost_total" \
  "$(ratio "$mesh_rate" "$dds_rate")"
