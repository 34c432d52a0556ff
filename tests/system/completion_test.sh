#!/usr/bin/env bash
# The bash completion of mitori (deploy/completion/mitori.bash) as a shell would call it: verbs,
# a verb's options, bag's subcommands, and live topic names on the domain given on the line.
#   completion_test.sh <source dir> <mitori binary> <domain>
set -uo pipefail
src=$1
mitori=$2
domain=$3
command -v awk >/dev/null || { echo "SKIP: no awk"; exit 77; }
source "$src/deploy/completion/mitori.bash"
status=0
pub=""
trap '[ -n "$pub" ] && { kill "$pub" 2>/dev/null; wait "$pub" 2>/dev/null; }' EXIT
# complete WORDS...: COMPREPLY for the line, the cursor on its last word.
complete_line() {
  COMP_WORDS=("$mitori" "$@")
  COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
  COMPREPLY=()
  _mitori
  printf '%s\n' "${COMPREPLY[@]}"
}
expect() {  # expect WORD WHAT LINE...
  local word=$1 what=$2; shift 2
  # The offers are taken whole before they are searched: `complete_line | grep -q` under
  # pipefail fails when grep, done at the first match, closes the pipe on a later line.
  local offered
  offered=$(complete_line "$@")
  if grep -qx -- "$word" <<< "$offered"; then
    echo "ok: $what"
  else
    echo "FAIL: $what: '$word' not offered for '$*' (offered: $(tr '\n' ' ' <<< "$offered"))"; status=1
  fi
}
expect record "a verb" re
expect --overwrite "a verb's option" record --ov
expect recover "bag's subcommands" bag re
# A live topic: a publisher on this test's domain, then its name completes after echo.
"$mitori" pub --domain "$domain" object_poses '{"object_id": "peg"}' --rate 20 --count 0 -q > /dev/null 2>&1 &
pub=$!
# Wait for the publisher to be on the mesh (what completion then asks for), up to 10 s.
for _ in $(seq 1 20); do
  "$mitori" topics --domain "$domain" --settle 0.3 --wait 0.5 2>/dev/null | grep -qx object_poses && break
done
expect object_poses "a live topic's name" echo --domain "$domain" obj
exit $status
