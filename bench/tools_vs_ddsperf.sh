#!/usr/bin/env bash
# The live tools and the recorder measured, each beside ddsperf in the same run:
#   1. record throughput of 600 KiB samples (ddsperf's publisher, reliable keep-all) into MCAP
#      on tmpfs (split into --part-mib parts, the older ones removed as they close) and into
#      /dev/null, as a ratio of ddsperf's own subscriber on the same publisher, with the rate the
#      file's directory takes the same bytes at (dd, no network: in parts and as one file);
#   2. a mixed load held for --mixed seconds, recorded with zstd: depth 640x480 at 30 Hz,
#      arm_state at 1 kHz, object_poses at 30 Hz; loss per topic;
#   3. replay timing: published vs recorded inter-sample time at 1x, p50/p99/max;
#   4. `mitori hz` error at 1 kHz and 10 kHz against the publisher's true rate, with ddsperf's
#      subscriber reading the same ddsperf stream.
# Everything runs on loopback (deploy/cyclone/loopback.xml), on domains of its own.
#   bench/tools_vs_ddsperf.sh [--build DIR] [--duration S] [--mixed S] [--domain N] [--tmp DIR]
#                             [--sections 1,2,3,4]   (which of the four to run; all by default)
#                             [--rounds N]           (of the record throughput, 5 by default)
#                             [--part-mib N]         (size of the recording's parts on tmpfs, 512 by
#                                                     default; 0: one file, as large as the run makes it)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build="$here/build"
duration=10
mixed=60
domain=150
tmpbase=/dev/shm
sections=1,2,3,4
rounds=5
part_mib=512
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --mixed) mixed=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --tmp) tmpbase=$2; shift 2 ;;
    --sections) sections=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --part-mib) part_mib=$2; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) echo "unknown argument: $1" >&2; exit 2 ;;
  esac
done
mitori="$build/bin/mitori"
source_bin="$build/bin/mitori-frame-source"
for b in "$mitori" "$source_bin"; do [ -x "$b" ] || { echo "no $b: build first" >&2; exit 2; }; done
command -v ddsperf >/dev/null || { echo "ddsperf not found (Debian package cyclonedds-tools)" >&2; exit 2; }
command -v python3 >/dev/null || { echo "python3 is needed for the statistics" >&2; exit 2; }
export CYCLONEDDS_URI="file://$here/deploy/cyclone/loopback.xml"
export MITORI_QOS_DIR="$here/qos"
tmp=$(mktemp -d "$tmpbase/mitori-bench.XXXXXX")
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$tmp"; }
trap cleanup EXIT
next_domain() { domain=$((domain + 1)); }
wants() { [[ ",$sections," == *",$1,"* ]]; }

# Median of ddsperf's per-second subscriber rates (kS/s -> S/s), first and last second dropped.
ddsperf_rate() {
  awk '/size [0-9]+ total/ { for (i = 1; i <= NF; i++) if ($i == "rate") r[n++] = $(i+1) * 1000 }
    END { if (n < 3) { print 0; exit } m = 0; for (i = 1; i < n - 1; i++) b[m++] = r[i];
          for (i = 0; i < m; i++) for (j = i + 1; j < m; j++) if (b[j] < b[i]) { t = b[i]; b[i] = b[j]; b[j] = t }
          print b[int(m / 2)] }' "$1"
}
ddsperf_lost() { awk '/size [0-9]+ total/ { for (i = 1; i <= NF; i++) if ($i == "lost") l = $(i+1) } END { print l + 0 }' "$1"; }
bag_json() { "$mitori" bag info "$1" --json; }

# The depth frames of sections 2-4.
cat > "$tmp/source.yaml" <<EOF
rate_hz: 30
width: 640
height: 480
EOF

echo "mitori tools vs ddsperf on $(hostname), $(nproc) cores, Cyclone $(dpkg-query -W -f='${Version}' cyclonedds-tools 2>/dev/null || echo '?'), files in $tmpbase"

# --- 1. record throughput ---------------------------------------------------------------------
if wants 1; then
echo
echo "1. record throughput, 600 KiB samples, ${duration}s, reliable keep-all publisher (ddsperf pub)"
size=614400
ratios=() dds_rates=() rec_rates=() dds_cpu=() rec_cpu=() null_ratios=() null_rates=() null_cpu=() dd_rates=() dd_cpu=() counts=()
# The recorder's summary line for a topic: "  TOPIC: N sample(s), SIZE, R Hz over S s, lost L".
summary_rate() { awk -v t="$2:" '$1 == t { for (i = 1; i <= NF; i++) if ($i == "Hz") print $(i-1) }' "$1"; }
summary_count() { awk -v t="$2:" '$1 == t { print $2 }' "$1"; }
summary_lost() { awk -v t="$2:" '$1 == t { print $NF }' "$1"; }
# A over B to two places (0 when B is 0).
ratio_of() { python3 -c "print(f'{$1/$2:.2f}' if $2 > 0 else '0')"; }
# CPU microseconds per sample from a `time` file ("user system" or "real user system") and a count.
cpu_per_sample() { awk -v n="$2" '{ if (n > 0) printf "%.0f", ($(NF-1) + $NF) * 1e6 / n; else print 0 }' "$1"; }
dd_time() { { TIMEFORMAT='%R %U %S'; time "$@"; } 2>&1 | tail -1; }
# One recorder run against a ddsperf publisher: record_round LOG CPU_FILE RECORD_ARGS...
record_round() {
  local log=$1 cpu=$2; shift 2
  next_domain
  ( TIMEFORMAT='%U %S'; time "$mitori" record --domain "$domain" "$@" DDSPerfRDataKS \
    --compression none --wait 0 --duration $((duration + 4)) -q > "$log" 2>&1 ) 2> "$cpu" & rec=$!
  pids+=("$rec")
  reaper=
  if [ -n "$parts_dir" ]; then
    ( while kill -0 "$rec" 2>/dev/null; do
        find "$parts_dir" -name 'rec_*.mcap' | sort | head -n -2 | xargs -r rm -f
        sleep 0.2
      done ) & reaper=$!; pids+=("$reaper")
  fi
  sleep 1
  ddsperf -i "$domain" -D "$duration" -k all pub size $size > "$tmp/dpub.txt" 2>&1 || true
  wait "$rec" || true
  if [ -n "$reaper" ]; then wait "$reaper" || true; fi
}
# The same bytes into the directory (no network), in parts as the recording was written (at
# most three on tmpfs); uses rec_count and per_part.
dd_parts() {
  local left=$rec_count i=0
  while [ "$left" -gt 0 ]; do
    local n=$(( left < per_part ? left : per_part ))
    dd if=/dev/zero of="$tmp/dd_$i.bin" bs=$size count="$n" 2>/dev/null
    rm -f "$tmp/dd_$((i - 2)).bin"
    left=$((left - n)) i=$((i + 1))
  done
  rm -f "$tmp"/dd_*.bin
}
per_part=$(( part_mib > 0 ? (part_mib << 20) / size : 0 ))
for round in $(seq 1 "$rounds"); do
  next_domain
  # Each subscriber's CPU time (user + system, bash's `time`) over the samples it got: what
  # the rates leave out, and steadier than they are on a shared machine.
  ( TIMEFORMAT='%U %S'; time ddsperf -i "$domain" -D $((duration + 2)) sub waitset > "$tmp/dsub.txt" 2>&1 ) \
    2> "$tmp/dsub.cpu" & sub=$!; pids+=("$sub")
  ddsperf -i "$domain" -D "$duration" -k all pub size $size > "$tmp/dpub.txt" 2>&1 || true
  wait "$sub" || true
  dds_rate=$(ddsperf_rate "$tmp/dsub.txt")
  # tmpfs is RAM, and a round writes several GB into it. On the development VM, a tmpfs file
  # past about 6.5 GB of newly written memory costs ten times as much per byte (the hypervisor
  # backs guest memory when it is first touched; the one-file dd figure shows it), which is the
  # VM, not the recorder. So the recording is split, as a long one would be, and the parts
  # before the last two are removed as they close: the directory never holds more than three.
  rm -rf "$tmp/rec" && mkdir "$tmp/rec"
  if [ "$part_mib" -gt 0 ]; then
    parts_dir="$tmp/rec" record_round "$tmp/rec.txt" "$tmp/rec.cpu" -o "$tmp/rec/rec.mcap" --split-size $((part_mib << 20))
  else
    parts_dir= record_round "$tmp/rec.txt" "$tmp/rec.cpu" -o "$tmp/rec/rec.mcap"
  fi
  rec_rate=$(summary_rate "$tmp/rec.txt" DDSPerfRDataKS) rec_count=$(summary_count "$tmp/rec.txt" DDSPerfRDataKS)
  rec_lost=$(summary_lost "$tmp/rec.txt" DDSPerfRDataKS)
  rec_rate=${rec_rate:-0} rec_count=${rec_count:-0} rec_lost=${rec_lost:-?}
  ratio=$(ratio_of "$rec_rate" "$dds_rate")
  ratios+=("$ratio") dds_rates+=("$dds_rate") rec_rates+=("$rec_rate")
  dds_total=$(awk '/size [0-9]+ total/ { for (i = 1; i <= NF; i++) if ($i == "total") t = $(i+1) } END { print t + 0 }' "$tmp/dsub.txt")
  dds_us=$(cpu_per_sample "$tmp/dsub.cpu" "$dds_total")
  rec_us=$(cpu_per_sample "$tmp/rec.cpu" "$rec_count")
  dds_cpu+=("$dds_us") rec_cpu+=("$rec_us")
  printf "   round %d: ddsperf sub %.0f samples/s (%.2f GB/s) | mitori record %.0f samples/s (%.2f GB/s), %s samples, lost %s | ratio %s | CPU per sample %s us vs %s us\n" \
    "$round" "$dds_rate" "$(python3 -c "print($dds_rate*$size/1e9)")" "$rec_rate" \
    "$(python3 -c "print($rec_rate*$size/1e9)")" "$rec_count" "$rec_lost" "$ratio" "$dds_us" "$rec_us"
  rm -rf "$tmp/rec"
  # The same recorder with nothing to store: the file's own copy into tmpfs left out.
  parts_dir= record_round "$tmp/null.txt" "$tmp/null.cpu" -o /dev/null
  null_rate=$(summary_rate "$tmp/null.txt" DDSPerfRDataKS) null_count=$(summary_count "$tmp/null.txt" DDSPerfRDataKS)
  null_rate=${null_rate:-0} null_count=${null_count:-0}
  null_us=$(cpu_per_sample "$tmp/null.cpu" "$null_count")
  null_ratio=$(ratio_of "$null_rate" "$dds_rate")
  null_ratios+=("$null_ratio") null_rates+=("$null_rate") null_cpu+=("$null_us")
  # The directory itself, for the bytes the tmpfs recording wrote: what bounds it, network aside.
  # Its CPU time is what the kernel's copy into the file costs, which ddsperf's subscriber never
  # pays.
  [ "$part_mib" -gt 0 ] || per_part=$rec_count
  read -r dd_s dd_user dd_sys < <(dd_time dd_parts)
  dd_rate=$(python3 -c "print(f'{$rec_count/$dd_s:.0f}' if $dd_s > 0 else '0')")
  dd_us=$(echo "$dd_user $dd_sys" | cpu_per_sample /dev/stdin "$rec_count")
  dd_rates+=("$dd_rate") dd_cpu+=("$dd_us") counts+=("$rec_count")
  printf "            mitori record -o /dev/null %.0f samples/s, %s samples, ratio %s, CPU per sample %s us | dd of %s samples into %s: %s samples/s, CPU per sample %s us\n" \
    "$null_rate" "$null_count" "$null_ratio" "$null_us" "$rec_count" "$tmpbase" "$dd_rate" "$dd_us"
done
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
printf "   median ratio record/ddsperf: %s\n" "$(median "${ratios[@]}")"
# ddsperf's own rate varies by a third from round to round here (its per-second rates do too),
# which each round's ratio inherits; the medians of the two rates are steadier.
dds_median=$(median "${dds_rates[@]}") rec_median=$(median "${rec_rates[@]}")
printf "   median rates: ddsperf sub %.0f, mitori record %.0f samples/s | ratio of the medians %s\n" \
  "$dds_median" "$rec_median" "$(ratio_of "$rec_median" "$dds_median")"
printf "   median CPU per sample (user + system, whole process): ddsperf sub %s us, mitori record %s us\n" \
  "$(median "${dds_cpu[@]}")" "$(median "${rec_cpu[@]}")"
null_median=$(median "${null_rates[@]}") dd_median=$(median "${dd_rates[@]}")
printf "   into /dev/null: median ratio %s, ratio of the medians %s, CPU per sample %s us\n" \
  "$(median "${null_ratios[@]}")" "$(ratio_of "$null_median" "$dds_median")" \
  "$(median "${null_cpu[@]}")"
layout=$([ "$part_mib" -gt 0 ] && echo "in $part_mib MiB parts" || echo "one file")
printf "   %s alone (dd, same bytes, $layout): median %s samples/s, %s of ddsperf's median, CPU per sample %s us\n" "$tmpbase" \
  "$dd_median" "$(ratio_of "$dd_median" "$dds_median")" "$(median "${dd_cpu[@]}")"
# Once, after the rounds (the RAM it frees goes back to the hypervisor, which later rounds
# would pay for): the most samples a round recorded, as one file, as unsplit recording writes it.
most=$(printf '%s\n' "${counts[@]}" | sort -g | tail -1)
read -r one_s one_user one_sys < <(dd_time dd if=/dev/zero of="$tmp/dd.bin" bs=$size count="$most")
rm -f "$tmp/dd.bin"
one_rate=$(python3 -c "print(f'{$most/$one_s:.0f}' if $one_s > 0 else '0')")
printf "   %s alone (dd, %s samples as one file): %s samples/s, %s of ddsperf's median, CPU per sample %s us\n" \
  "$tmpbase" "$most" "$one_rate" "$(ratio_of "$one_rate" "$dds_median")" \
  "$(echo "$one_user $one_sys" | cpu_per_sample /dev/stdin "$most")"
fi

# --- 2. mixed load ----------------------------------------------------------------------------
if wants 2; then
echo
echo "2. mixed load for ${mixed}s, recorded with zstd: depth 640x480@30Hz, arm_state@1kHz, object_poses@30Hz"
next_domain
"$mitori" record --domain "$domain" -o "$tmp/mixed.mcap" depth_frames arm_state object_poses \
  --compression zstd --wait 0 -q > "$tmp/mixed-rec.txt" 2>&1 & rec=$!; pids+=("$rec")
sleep 1
"$source_bin" --domain "$domain" --config "$tmp/source.yaml" --name bench_source > "$tmp/source.txt" 2>&1 & src=$!; pids+=("$src")
"$mitori" pub --domain "$domain" arm_state '{"arm_id": 0}' --rate 1000 --count $((mixed * 1000)) --wait-matched 5 > "$tmp/arm.txt" 2>&1 & arm=$!; pids+=("$arm")
"$mitori" pub --domain "$domain" object_poses '{"object_id": "peg"}' --rate 30 --count $((mixed * 30)) --wait-matched 5 > "$tmp/poses.txt" 2>&1 & poses=$!; pids+=("$poses")
wait "$arm" || true
wait "$poses" || true
kill -INT "$src"; wait "$src" || true
sleep 1
kill -INT "$rec"; wait "$rec" || true
arm_sent=$(awk '/published/ { print $2 }' "$tmp/arm.txt")
poses_sent=$(awk '/published/ { print $2 }' "$tmp/poses.txt")
bag_json "$tmp/mixed.mcap" > "$tmp/mixed.json" || echo "   (could not read $tmp/mixed.mcap)"
ARM="$arm_sent" POSES="$poses_sent" python3 - "$tmp/mixed.json" <<'EOF2'
import json, os, sys
j = json.load(open(sys.argv[1]))
sent = {"arm_state": int(os.environ["ARM"] or 0), "object_poses": int(os.environ["POSES"] or 0)}
meta = {}
for m in j.get("metadata", []):
    if m["name"] == "mitori.loss":
        meta = m["values"]
for c in j["channels"]:
    t = c["topic"]
    extra = "published %d" % sent[t] if t in sent else "sent count: from header.seq"
    print("   %-13s recorded %7d  (%s)  lost %s (dds status %s, sequence gaps %s)" % (
        t, c["count"], extra, meta.get(t + ".lost", "?"), meta.get(t + ".lost_dds_status", "?"),
        meta.get(t + ".lost_sequence_gaps", "?")))
print("   file %.1f MB for %.1f s, compression %s" % (j["size_bytes"] / 1e6, j["duration_s"], list(j.get("compression", {}))))
EOF2
rm -f "$tmp/mixed.mcap"

fi

# --- 3. replay timing -------------------------------------------------------------------------
if wants 3; then
echo
echo "3. replay timing at 1x: a 10 s recording of arm_state at 1 kHz and depth frames at 30 Hz"
next_domain
"$mitori" record --domain "$domain" -o "$tmp/timing.mcap" arm_state depth_frames --compression lz4 --wait 0 -q > /dev/null 2>&1 & rec=$!; pids+=("$rec")
sleep 1
"$source_bin" --domain "$domain" --config "$tmp/source.yaml" --name timing_source > /dev/null 2>&1 & src=$!; pids+=("$src")
"$mitori" pub --domain "$domain" arm_state '{"arm_id": 0}' --rate 1000 --count 10000 --wait-matched 5 -q > /dev/null 2>&1 || true
kill -INT "$src"; wait "$src" || true
sleep 0.5
kill -INT "$rec"; wait "$rec" || true
next_domain
# The replayed samples carry the time they were written (dds_writecdr stamps now); the echo
# prints that source timestamp, so the schedule is checked where the player wrote, not where
# a subscriber happened to be scheduled.
"$mitori" echo --domain "$domain" arm_state --info --field stamp.seq --wait 20 > "$tmp/echo-arm.txt" 2>/dev/null & e1=$!; pids+=("$e1")
"$mitori" echo --domain "$domain" depth_frames --info --field header.seq --wait 20 > "$tmp/echo-depth.txt" 2>/dev/null & e2=$!; pids+=("$e2")
sleep 1
"$mitori" play --domain "$domain" "$tmp/timing.mcap" --wait-subscribers 1 --no-keyboard -q > /dev/null 2>&1 || true
sleep 1
kill -INT "$e1" "$e2" 2>/dev/null || true; wait "$e1" "$e2" 2>/dev/null || true
"$mitori" bag cat "$tmp/timing.mcap" > "$tmp/recorded.jsonl"
python3 - "$tmp/recorded.jsonl" "$tmp/echo-arm.txt" "$tmp/echo-depth.txt" <<'EOF'
import json, sys
recorded = {}
for line in open(sys.argv[1]):
    m = json.loads(line)
    seq = m["data"].get("stamp", m["data"].get("header"))["seq"]
    recorded[(m["topic"], seq)] = m["log_time"]
played = {}
for topic, path in (("arm_state", sys.argv[2]), ("depth_frames", sys.argv[3])):
    for line in open(path):
        if line.startswith("{"):
            j = json.loads(line)
            played[(topic, j["data"])] = j["source_timestamp_ns"]
keys = sorted((k for k in played if k in recorded), key=lambda k: recorded[k])
if len(keys) < 10:
    print(f"   too few samples matched ({len(keys)})"); sys.exit(0)
r0, p0 = recorded[keys[0]], played[keys[0]]
errors = sorted(abs((played[k] - p0) - (recorded[k] - r0)) / 1e6 for k in keys)
gaps = []
for a, b in zip(keys, keys[1:]):
    gaps.append(abs((played[b] - played[a]) - (recorded[b] - recorded[a])) / 1e6)
gaps.sort()
q = lambda v, p: v[min(len(v) - 1, int(p * len(v)))]
print(f"   {len(keys)} samples replayed of {len(recorded)} recorded")
print(f"   inter-sample error (ms): p50 {q(gaps, .5):.3f}  p99 {q(gaps, .99):.3f}  max {gaps[-1]:.3f}")
print(f"   drift from the schedule (ms): p50 {q(errors, .5):.3f}  p99 {q(errors, .99):.3f}  max {errors[-1]:.3f}")
EOF
echo "   (ddsperf has no replay; there is nothing of it to set beside this figure)"

fi

# --- 4. hz accuracy ---------------------------------------------------------------------------
if wants 4; then
echo
echo "4. mitori hz against the true rate, and ddsperf's subscriber on the same ddsperf stream"
# 600 KiB frames at 30 Hz: the frame source's own count over its run is the true rate.
next_domain
"$mitori" hz --domain "$domain" depth_frames --duration $((duration + 1)) --window 1000000 --json --wait 10 > "$tmp/hzf.txt" 2>&1 & hz=$!; pids+=("$hz")
"$mitori" bw --domain "$domain" depth_frames --duration $((duration + 1)) --window 1000000 --json --wait 10 > "$tmp/bwf.txt" 2>&1 & bw=$!; pids+=("$bw")
"$source_bin" --domain "$domain" --config "$tmp/source.yaml" --name hz_source > /dev/null 2>&1 & src=$!; pids+=("$src")
wait "$hz" "$bw" || true
kill -INT "$src"; wait "$src" || true
python3 - "$tmp/hzf.txt" "$tmp/bwf.txt" <<'EOF2'
import json, sys
last = lambda p: [json.loads(l) for l in open(p) if l.startswith("{")][-1]
h, b = last(sys.argv[1]), last(sys.argv[2])
print(f"   640x480 depth at 30 Hz (the source's timer): mitori hz {h['rate_hz']:.3f} Hz (error {abs(h['rate_hz'] - 30) / 30 * 100:.3f}%),"
      f" lost {h['lost']}; mitori bw {b['bytes_per_s'] / 1e6:.2f} MB/s of {b['size_mean'] / 1024:.0f} KiB samples")
EOF2
for rate in 1000 10000; do
  next_domain
  "$mitori" hz --domain "$domain" arm_state --duration $((duration + 1)) --window 1000000 --json --wait 10 > "$tmp/hz.txt" 2>&1 & hz=$!; pids+=("$hz")
  "$mitori" pub --domain "$domain" arm_state '{"arm_id": 0}' --rate "$rate" --count $((duration * rate)) --wait-matched 5 > "$tmp/hzpub.txt" 2>&1 || true
  wait "$hz" || true
  true_rate=$(awk '/published/ { gsub(/[(]/, "", $7); print $7 }' "$tmp/hzpub.txt")
  hz_rate=$(grep '^{' "$tmp/hz.txt" | tail -1 | python3 -c 'import json,sys; print(json.load(sys.stdin)["rate_hz"])')
  next_domain
  ddsperf -i "$domain" -D $((duration + 1)) sub waitset > "$tmp/hzsub.txt" 2>&1 & dsub=$!; pids+=("$dsub")
  "$mitori" hz --domain "$domain" DDSPerfRDataKS --duration "$duration" --window 1000000 --json --wait 10 > "$tmp/hz2.txt" 2>&1 & hz2=$!; pids+=("$hz2")
  ddsperf -i "$domain" -D "$duration" pub "${rate}Hz" size 64 > /dev/null 2>&1 || true
  wait "$dsub" "$hz2" || true
  dds_sub=$(ddsperf_rate "$tmp/hzsub.txt")
  hz2_rate=$(grep '^{' "$tmp/hz2.txt" | tail -1 | python3 -c 'import json,sys; print(json.load(sys.stdin)["rate_hz"])' 2>/dev/null || echo 0)
  python3 -c "
t, h, d, h2 = $true_rate, $hz_rate, $dds_sub, $hz2_rate
print(f'   {$rate:>5} Hz: mitori pub true rate {t:.2f}, mitori hz {h:.2f} (error {abs(h - t) / t * 100:.3f}%)')
print(f'            ddsperf pub {$rate} Hz: ddsperf sub {d:.0f}/s, mitori hz {h2:.2f}')"
done
fi
