#!/usr/bin/env bash
# Every tracked C++ file is laid out as .clang-format says (clang-format 14, Debian's).
#   format_test.sh <source dir>
# Exits 77 (skipped) when clang-format is not installed or the tree is not a git checkout.
set -uo pipefail
cd "$1"
command -v clang-format >/dev/null || { echo "skipped: clang-format is not installed"; exit 77; }
files=$(git ls-files '*.cpp' '*.hpp' '*.h' 2>/dev/null) || { echo "skipped: not a git checkout"; exit 77; }
[ -n "$files" ] || { echo "skipped: no tracked C++ files"; exit 77; }
# shellcheck disable=SC2086
if ! clang-format --dry-run --Werror $files 2>/tmp/format_test.$$; then
  grep -E '^[^ ].*: error' /tmp/format_test.$$ | cut -d: -f1 | sort -u | sed 's/^/not formatted: /'
  echo "fix with: clang-format -i <file>"
  rm -f /tmp/format_test.$$
  exit 1
fi
rm -f /tmp/format_test.$$
echo "$(echo "$files" | wc -l) files laid out as .clang-format says"
