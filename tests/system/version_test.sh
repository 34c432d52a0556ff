#!/usr/bin/env bash
# Every program mitori builds answers --version with its name and the project's version, exit 0.
#   version_test.sh <bin dir> <version>
set -uo pipefail
bin=$1
version=$2
status=0
count=0
for p in "$bin"/mitori "$bin"/mitori-*; do
  name=$(basename "$p")
  case "$name" in mitori-test-*) continue ;; esac  # the tests' own helpers
  count=$((count + 1))
  out=$("$p" --version 2>&1); rc=$?
  if [ $rc -ne 0 ] || [[ "$out" != "$name $version"* ]]; then
    echo "FAIL: $name --version exited $rc and printed: $out"; status=1
  fi
done
echo "$count programs checked"
[ "$count" -gt 15 ] || { echo "FAIL: only $count programs in $bin"; status=1; }
exit $status
