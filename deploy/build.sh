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
cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE="$BUILD_TYPE" -DWALK_BUILD_TESTS="$TESTS" >/dev/null
cmake --build "$BUILD_DIR" -j "$JOBS"
echo "build: executables in $BUILD_DIR/bin"
