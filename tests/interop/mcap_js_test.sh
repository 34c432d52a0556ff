#!/usr/bin/env bash
# Interoperability: files written by `mitori record` are read by the MCAP reference reader for
# JavaScript (@mcap/core + @mcap/nodejs + @mcap/support, from the npm registry) with CRC
# validation on, their omgidl schemas parse with Foxglove's parser, every message decodes with
# Foxglove's CDR reader, and the decoded count per topic is exactly what was published.
# Once per chunk compression mitori writes (zstd, lz4, none).
#
#   mcap_js_test.sh <build dir> <domain>
#
# Needs node and npm (scripts/bootstrap.sh installs them) and the npm registry the first time
# (the packages are installed with `npm ci` from tests/interop/package-lock.json into
# <build dir>/interop-npm, and reused while the lock file is unchanged). Files and logs are
# left in <build dir>/interop-out for a look after a failure.
set -euo pipefail

if [ $# -ne 2 ]; then
  echo "usage: $0 <build dir> <domain>" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
domain=$2
here=$(cd "$(dirname "$0")" && pwd)
mitori=$build/bin/mitori
npm_dir=$build/interop-npm
out=$build/interop-out

pids=()
# Only what this script started, by PID: the recorder and any publisher still running.
cleanup() {
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
}
trap cleanup EXIT
# Logs of the step that failed go to the CTest output, so a CI failure can be read there.
fail() {
  echo "FAIL: $*" >&2
  for f in "${logs[@]}"; do [ -f "$f" ] && { echo "--- $f" >&2; tail -n 40 "$f" >&2; }; done
  exit 1
}
logs=()

# A missing node is a broken set-up, not a reason to skip: the bootstrap installs it.
for tool in node npm; do
  command -v "$tool" >/dev/null || fail "'$tool' is not on PATH (scripts/bootstrap.sh installs Node.js and npm)"
done
node_major=$(node -p 'process.versions.node.split(".")[0]')
[ "$node_major" -ge 18 ] || fail "Node.js $(node --version) is too old: the MCAP packages need 18 or newer"
echo "node $(node --version), npm $(npm --version)"
[ -x "$mitori" ] || fail "$mitori is not built"
# ctest sets the loopback config; by hand the same file from the source tree is used, so a run
# never leaves lo.
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$here/../../deploy/cyclone/loopback.xml}

# --- The npm packages, pinned by the lock file. Copied only when changed, so an unchanged lock
# keeps its older time stamp and node_modules (stamped by npm) is reused.
mkdir -p "$npm_dir"
for f in package.json package-lock.json check_mcap.mjs; do
  cmp -s "$here/$f" "$npm_dir/$f" || cp "$here/$f" "$npm_dir/$f"
done
if [ ! -f "$npm_dir/node_modules/.package-lock.json" ] ||
   [ "$npm_dir/package-lock.json" -nt "$npm_dir/node_modules/.package-lock.json" ]; then
  echo "installing the npm packages into $npm_dir"
  # --ignore-scripts: none of these packages needs an install script to work.
  logs=("$npm_dir/npm-ci.log")
  # Node carries its own CA list; a lab behind a TLS-inspecting proxy trusts that proxy through
  # the system store, so npm is pointed at it too.
  if [ -z "${NODE_EXTRA_CA_CERTS:-}" ] && [ -r /etc/ssl/certs/ca-certificates.crt ]; then
    export NODE_EXTRA_CA_CERTS=/etc/ssl/certs/ca-certificates.crt
  fi
  if ! (cd "$npm_dir" && npm ci --no-audit --no-fund --ignore-scripts) > "$npm_dir/npm-ci.log" 2>&1; then
    # No way to the registry (no network, a proxy whose CA this machine does not trust) is
    # the environment, not mitori: reported as a skip (CTest shows it), with the reason.
    # Anything else npm fails on is a failure.
    if grep -qE 'ENOTFOUND|EAI_AGAIN|ECONNREFUSED|ECONNRESET|ETIMEDOUT|ENETUNREACH|CERT|certificate' "$npm_dir/npm-ci.log"; then
      echo "SKIPPED: the npm registry cannot be reached from here, so the JavaScript reader cannot be installed:" >&2
      grep -m 3 'npm ERR!' "$npm_dir/npm-ci.log" >&2 || true
      exit 77
    fi
    fail "npm ci could not install the packages of tests/interop/package-lock.json"
  fi
  logs=()
fi

rm -rf "$out"
mkdir -p "$out"

# --- What is published. Topics whose QoS is reliable and keeps every sample the recorder takes
# in time (state_stream: reliable, keep_last 64 per instance; bench_throughput: reliable,
# keep_all), so any difference from these counts is a fault, not loss the QoS allows.
# object_poses and contact_state carry a header (mitori pub numbers header.seq from 1, so the
# recorder's duplicate filter sees a sequence); bench_stream has none, and an unbounded
# sequence<octet>. Foxglove has to decode strings, enums, nested structs, keys, a bounded
# sequence of structs and an unbounded octet sequence.
pose_n=200
contact_n=150
bench_n=100
pose_json='{"object_id":"peg","header":{"frame_id":"world"},"role":"ROLE_GRASPED",
  "world_T_object":{"position_m":{"x":0.1,"y":-0.2,"z":0.3},"orientation":{"w":1}},
  "fit_error_m":0.0005,"inlier_count":1234}'
contact_json='{"grasped_object_id":"peg","environment_object_id":"block","header":{"frame_id":"world"},
  "state_index":2,"analysis":{"elements":[{"type":"CONTACT_VERTEX_FACE","grasped_feature_id":3,
  "environment_feature_id":7,"point_m":{"x":0.01,"y":0.02,"z":0.0},"normal":{"z":1}}],
  "translation":{"maintaining":2,"detaching":1},"rotation":{"maintaining":3},
  "motion":{"maintaining":5,"detaching":1},"singular":false}}'
bench_json="{\"key\":7,\"seq\":1,\"data\":[$(seq -s, 0 255)]}"
expected="{\"object_poses\":$pose_n,\"contact_state\":$contact_n,\"bench_stream\":$bench_n}"

failures=0
check() {  # check <name> <command...>: run a check, print PASS or FAIL, go on either way
  local name=$1; shift
  if "$@"; then echo "PASS: $name"; else echo "FAIL: $name"; failures=$((failures + 1)); fi
}

# pub_ok <log> <count>: the publisher saw the recorder's reader before its first sample (else
# samples went to nobody) and published them all.
pub_ok() {
  grep -q ", [1-9][0-9]* reader(s) matched)" "$1" || { echo "  no reader matched before publishing: $1" >&2; return 1; }
  grep -q "^published $2 sample(s)" "$1" || { echo "  did not publish $2 samples: $1" >&2; return 1; }
}

# js_ok <file>: check_mcap.mjs, run from the npm directory so its imports resolve there.
js_ok() {
  (cd "$npm_dir" && node check_mcap.mjs "$1" "$expected")
}

# bag_counts_ok <file>: `mitori bag info` lists the expected count per topic with no loss, and
# `mitori bag cat --json` decodes and prints exactly that many lines per topic.
bag_counts_ok() {
  local file=$1 ok=0 topic want info_n cat_n
  "$mitori" bag info "$file" > "$file.info" 2>&1 || { echo "  mitori bag info failed" >&2; return 1; }
  "$mitori" bag cat --json "$file" > "$file.jsonl" 2> "$file.cat.err" ||
    { echo "  mitori bag cat failed: $(cat "$file.cat.err")" >&2; return 1; }
  for topic in object_poses contact_state bench_stream; do
    case $topic in
      object_poses) want=$pose_n ;; contact_state) want=$contact_n ;; bench_stream) want=$bench_n ;;
    esac
    # bag info's channel table: id topic schema encoding count rate_hz lost
    info_n=$(awk -v t="$topic" '/^channels:/ {c=1; next} /^[a-z]/ {c=0} c && $2 == t {print $5 "/" $7}' "$file.info")
    cat_n=$(grep -c "^{\"topic\":\"$topic\"," "$file.jsonl" || true)
    if [ "$info_n" != "$want/0" ] || [ "$cat_n" != "$want" ]; then
      echo "  $topic: bag info count/lost '$info_n', bag cat lines $cat_n, published $want" >&2
      ok=1
    fi
  done
  local total
  total=$(wc -l < "$file.jsonl")
  [ "$total" -eq $((pose_n + contact_n + bench_n)) ] || { echo "  bag cat printed $total lines in all" >&2; ok=1; }
  return $ok
}

for c in zstd lz4 none; do
  file=$out/rec-$c.mcap
  logs=("$out/record-$c.log" "$out/pub-poses-$c.log" "$out/pub-contact-$c.log" "$out/pub-bench-$c.log")
  # --wait 0: wait for the topics' writers for ever (they appear only once a publisher runs).
  # A small chunk size gives several chunks per file, so the chunk and message indexes and
  # the per-chunk CRCs are exercised, not one chunk alone.
  "$mitori" record --domain "$domain" --wait 0 -o "$file" --compression "$c" --chunk-size 16384 \
    object_poses contact_state bench_stream > "$out/record-$c.log" 2>&1 &
  rec=$!
  pids+=("$rec")
  # The recorder makes its reader only when it has seen a writer and resolved its type, so each
  # publisher waits (--wait-matched, up to 10 s) for that reader before its first sample;
  # pub_ok checks it did. The three run at once, as a mesh's services would.
  "$mitori" pub --domain "$domain" object_poses "$pose_json" --count $pose_n --rate 400 --wait-matched 10 \
    > "$out/pub-poses-$c.log" 2>&1 & p1=$!
  "$mitori" pub --domain "$domain" contact_state "$contact_json" --count $contact_n --rate 300 --wait-matched 10 \
    > "$out/pub-contact-$c.log" 2>&1 & p2=$!
  "$mitori" pub --domain "$domain" bench_stream "$bench_json" --count $bench_n --rate 200 --wait-matched 10 \
    > "$out/pub-bench-$c.log" 2>&1 & p3=$!
  pids+=("$p1" "$p2" "$p3")
  pub_rc=0
  for p in "$p1" "$p2" "$p3"; do wait "$p" || pub_rc=$?; done
  [ "$pub_rc" -eq 0 ] || fail "$c: a mitori pub exited with $pub_rc"
  check "$c: every publisher matched the recorder and published all its samples" \
    eval 'pub_ok "$out/pub-poses-$c.log" $pose_n && pub_ok "$out/pub-contact-$c.log" $contact_n &&
          pub_ok "$out/pub-bench-$c.log" $bench_n'
  # Each publisher waited for its samples' acks before exiting, so they are in the recorder's
  # reader now; SIGINT makes it take them, write the summary and exit 0.
  kill -INT "$rec"
  rec_rc=0
  wait "$rec" || rec_rc=$?
  pids=()
  [ "$rec_rc" -eq 0 ] || fail "$c: mitori record exited with $rec_rc after SIGINT"
  check "$c: mitori record reports no loss" eval '! grep -q "LOST" "$out/record-$c.log"'
  check "$c: @mcap/core reads and Foxglove decodes exactly what was published" js_ok "$file"
  check "$c: mitori bag info and bag cat agree on the counts" bag_counts_ok "$file"
done

logs=()
if [ "$failures" -gt 0 ]; then
  echo "mcap_js_test: $failures check(s) failed (files and logs in $out)"
  exit 1
fi
echo "mcap_js_test: every check passed"
