#!/usr/bin/env bash
# `mitori deploy systemd` for every host of a deployment: the units pass `systemd-analyze
# verify` (which also checks that every program they run is there), every command runs from
# the given prefix, and a host without services gets no units and says so.
#   systemd_units_test.sh <mitori binary> <prefix with bin/: the build tree or an installed one> <deployment>
# Exit 77 (skipped) without systemd-analyze.
set -uo pipefail
mitori=$1
prefix=$(realpath "$2")
deployment=$3
command -v systemd-analyze >/dev/null || { echo "SKIP: systemd-analyze is not installed (apt-get install systemd)"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
status=0
fail() { echo "FAIL: $*"; status=1; }

hosts=$("$mitori" deploy check "$deployment" | sed -n 's/^  \([^ ]*\) (.*):.*/\1/p')
[ -n "$hosts" ] || { echo "FAIL: no hosts in $deployment"; exit 1; }
for host in $hosts; do
  out="$tmp/$host"
  if ! "$mitori" deploy systemd "$deployment" --host "$host" --prefix "$prefix" --output-dir "$out" \
       > "$tmp/$host.paths" 2> "$tmp/$host.err"; then
    fail "$host: mitori deploy systemd: $(cat "$tmp/$host.err")"; continue
  fi
  if "$mitori" deploy check "$deployment" | grep -q "^  $host (.*): no services"; then
    [ ! -e "$out" ] || fail "$host runs no services, yet $out was made: $(ls "$out")"
    grep -q "runs no services" "$tmp/$host.err" || fail "$host: no message for a host without services"
    echo "ok: $host runs no services: no units"
    continue
  fi
  mapfile -t units < "$tmp/$host.paths"
  [ ${#units[@]} -ge 2 ] || { fail "$host: expected a unit per service and a target, got: ${units[*]}"; continue; }
  for u in "${units[@]}"; do [ -f "$u" ] || fail "$host: printed $u, which is not there"; done
  # Every command of every unit from the prefix: nothing of the tree that generated them.
  while IFS= read -r line; do
    case "$line" in
      "ExecStart=$prefix/bin/"* | "ExecStartPre=$prefix/bin/mitori "*) ;;
      *) fail "$host: a command outside $prefix/bin: $line" ;;
    esac
  done < <(grep -h '^Exec' "${units[@]}")
  grep -q '^Type=notify$' "$out"/*.service || fail "$host: not Type=notify"
  # systemd-analyze verify exits non-zero on errors (a program that is not there, a bad
  # setting); an unknown key is only a warning, so any line about our units fails too.
  if ! systemd-analyze verify --man=no "${units[@]}" > "$tmp/$host.verify" 2>&1; then
    fail "$host: systemd-analyze verify:"; cat "$tmp/$host.verify"
  elif grep -q "mitori-" "$tmp/$host.verify"; then
    fail "$host: systemd-analyze verify warns:"; cat "$tmp/$host.verify"
  else
    echo "ok: $host: ${#units[@]} units verified: $(cd "$out" && echo *)"
  fi
done
# A unit of a service no longer in the file is named, not silently left to run.
first=$(echo "$hosts" | head -1)
mkdir -p "$tmp/stale" && echo "[Service]" > "$tmp/stale/mitori-lab-gone.service"
"$mitori" deploy systemd "$deployment" --host "$first" --prefix "$prefix" --output-dir "$tmp/stale" \
  > /dev/null 2> "$tmp/stale.err" || fail "regenerating into a folder with an old unit"
grep -q "mitori-lab-gone.service is not a service of host $first" "$tmp/stale.err" \
  && echo "ok: a unit left from an older file is named" || fail "an old unit not named: $(cat "$tmp/stale.err")"
[ $status -eq 0 ] && echo "every host's units verify"
exit $status
