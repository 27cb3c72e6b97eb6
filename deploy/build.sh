#!/usr/bin/env bash
# Configures and builds the project into build/ (Release by default); executables in build/bin/.
#   deploy/build.sh [--debug] [--jobs N] [--no-tests]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_TYPE=Release
JOBS="$(nproc)"
TESTS=ON
while [ $# -gt 0 ]; do
  case "$1" in
    --debug) BUILD_TYPE=Debug ;;
    --jobs) JOBS="$2"; shift ;;
    --no-tests) TESTS=OFF ;;
    -h|--help) sed -n '2,3p' "$0"; exit 0 ;;
    *) echo "build.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
BUILD_DIR="${WALK_BUILD_DIR:-$ROOT/build}"
# A compiler cache when the machine has one (deploy/install-deps.sh installs ccache), with paths
# taken relative to the checkout, so that another clone of the same sources (a fresh CI clone)
# compiles from the cache: WALK_CCACHE=0 builds without it.
LAUNCHER=()
if [ "${WALK_CCACHE:-1}" != 0 ] && command -v ccache >/dev/null 2>&1; then
  export CCACHE_BASEDIR="$ROOT"
  LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE="$BUILD_TYPE" -DWALK_BUILD_TESTS="$TESTS" "${LAUNCHER[@]}" >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS"
echo "build: executables in $BUILD_DIR/bin"
