#!/usr/bin/env bash
# Sets up a Debian 12 machine for mitori, builds it, and runs the main job or every test.
#
#   scripts/bootstrap.sh run    install what is missing, build, run the main job
#   scripts/bootstrap.sh test   install what is missing, build, run every test
#   scripts/bootstrap.sh setup  install what is missing and build, nothing else
#
# Works on a bare machine (no compiler, CMake or sudo assumed): as root it calls apt-get
# directly, otherwise through sudo. When every package is already there it does not touch
# apt at all, so a second run goes straight to the (incremental) build.
#
# Environment: MITORI_BUILD_DIR (default: build), MITORI_JOBS (default: nproc),
# MITORI_BUILD_TYPE (default: RelWithDebInfo).
set -euo pipefail

cd "$(dirname "$0")/.."
mode=${1:-run}
case "$mode" in
  run|test|setup) ;;
  -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
  *) echo "usage: scripts/bootstrap.sh run|test|setup" >&2; exit 2 ;;
esac
build_dir=${MITORI_BUILD_DIR:-build}
jobs=${MITORI_JOBS:-$(nproc 2>/dev/null || echo 2)}

# Debian packages: the toolchain, then the libraries (scripts/packages.txt, one per line).
mapfile -t packages < <(grep -v '^\s*#' scripts/packages.txt | awk 'NF { print $1 }')

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# The MCAP interoperability test reads recordings with the reference JavaScript reader. Node and
# npm go by command, not package: a NodeSource nodejs already brings its own npm and conflicts
# with Debian's npm package.
if [ "$mode" = test ] && { ! command -v node >/dev/null || ! command -v npm >/dev/null; }; then
  missing+=(nodejs npm)
fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "== installing ${#missing[@]} Debian packages: ${missing[*]}"
  if [ "$(id -u)" -eq 0 ]; then
    apt_get=(apt-get)
  elif command -v sudo >/dev/null; then
    apt_get=(sudo apt-get)
  else
    echo "error: not root and no sudo; install as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${apt_get[@]}" update -qq
  "${apt_get[@]}" install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "== all ${#packages[@]} Debian packages present"
fi

echo "== building in $build_dir ($jobs jobs)"
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="${MITORI_BUILD_TYPE:-RelWithDebInfo}" >/dev/null
cmake --build "$build_dir" -j "$jobs"

case "$mode" in
  setup) ;;
  run)
    echo "== main job"
    exec scripts/main-job.sh --build "$build_dir"
    ;;
  test)
    echo "== tests"
    exec ctest --test-dir "$build_dir" -j 2 --output-on-failure --no-tests=error
    ;;
esac
