#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (ctest: unit, integration, bench smoke).
#   deploy/test.sh [ctest arguments...]
# Tests run two at a time on a 2-core machine (WALK_TEST_JOBS, default the number of cores): the
# unit tests and the lockstep walks side by side, the real-time and timing tests alone
# (RUN_SERIAL in their CMakeLists).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/deploy/install-deps.sh"
"$ROOT/deploy/build.sh"
cd "${WALK_BUILD_DIR:-$ROOT/build}"
ctest --output-on-failure --timeout 900 --parallel "${WALK_TEST_JOBS:-$(nproc)}" "$@"
