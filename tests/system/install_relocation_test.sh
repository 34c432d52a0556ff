#!/usr/bin/env bash
# `cmake --install` gives a tree that still works after it is copied elsewhere (another lab
# machine): the services find their QoS and deployment files relative to themselves, run and
# stop cleanly, and the CMake package builds a program against the mesh layer.
#   install_relocation_test.sh <build dir> <domain>
set -euo pipefail
build=$1
domain=$2
tmp=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$tmp"; }
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; for f in "$tmp"/*.log; do [ -f "$f" ] && { echo "--- $f"; cat "$f"; }; done; exit 1; }

cmake --install "$build" --prefix "$tmp/staged" > "$tmp/install.log" || fail "cmake --install"
mv "$tmp/staged" "$tmp/lab-machine"
prefix="$tmp/lab-machine"
unset MITORI_QOS_DIR   # the installed binaries must find their own files
export CYCLONEDDS_URI="file://$prefix/share/mitori/deploy/cyclone/loopback.xml"
for f in share/mitori/qos/profiles.yaml share/mitori/qos/topics.yaml bin/mitori-frame-source \
         bin/mitori-frame-monitor bin/mitori share/mitori/deploy/local.yaml share/mitori/deploy/lab.yaml \
         share/mitori/deploy/config/frame_source.yaml lib/cmake/mitori/mitoriConfig.cmake include/mitori/mesh/mesh.hpp \
         include/mitori/idl/sensing.h; do
  [ -e "$prefix/$f" ] || fail "$f missing from the installed tree"
done

# A lab machine runs its part of a deployment with the installed launcher, which finds the
# installed services next to itself and the deployment's config files relative to the file.
deployment="$prefix/share/mitori/deploy/local.yaml"
"$prefix/bin/mitori" deploy check "$prefix/share/mitori/deploy/lab.yaml" > "$tmp/check.log" 2>&1 \
  || fail "the installed lab.yaml does not validate"
"$prefix/bin/mitori" launch "$deployment" --host local --domain "$domain" --log-dir "$tmp/launch" --no-color \
  > "$tmp/launch.log" 2>&1 & pids+=($!)
# Wait (by condition) until the monitor has measured frames, at most 15 s.
for _ in $(seq 150); do
  grep -q "[1-9][0-9]* received" "$tmp/launch/frame_monitor.log" 2>/dev/null && break
  sleep 0.1
done
grep -q "[1-9][0-9]* received" "$tmp/launch/frame_monitor.log" || fail "the installed monitor received no frames"
kill -INT "${pids[0]}"
wait "${pids[0]}" || fail "the launcher exited with $? after SIGINT"
pids=()
# The systemd units run the relocated tree's programs, and nothing of the build tree.
lab="$prefix/share/mitori/deploy/lab.yaml"
"$prefix/bin/mitori" deploy systemd "$lab" --host arm-controller --output-dir "$tmp/units" > "$tmp/units.log" 2>&1 \
  || fail "mitori deploy systemd"
unit="$tmp/units/mitori-lab-arm.service"
grep -q "^ExecStart=$prefix/bin/mitori-arm --name arm " "$unit" \
  || fail "the systemd unit does not run the installed service: $(grep ExecStart "$unit")"
grep -q "^ExecStartPre=$prefix/bin/mitori deploy config $lab --host arm-controller " "$unit" \
  || fail "the systemd unit does not make the DDS config with the installed mitori: $(grep ExecStartPre "$unit")"
! grep -rq "$(realpath "$build")" "$tmp/units" || fail "a unit names the build tree: $(grep -r "$(realpath "$build")" "$tmp/units")"

# The CMake package: a program outside the tree builds against the installed mesh layer.
cmake -S "$(dirname "$0")/consumer" -B "$tmp/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
  > "$tmp/consumer-configure.log" 2>&1 || fail "configuring a consumer of the package"
cmake --build "$tmp/consumer" > "$tmp/consumer-build.log" 2>&1 || fail "building a consumer of the package"
MITORI_QOS_DIR="$prefix/share/mitori/qos" "$tmp/consumer/consumer" "$domain" > "$tmp/consumer.log" 2>&1 \
  || fail "running the consumer"
echo "installed tree works after relocation"
