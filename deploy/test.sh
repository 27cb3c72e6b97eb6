#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (ctest: unit, integration, bench smoke).
#   deploy/test.sh [ctest arguments...]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/deploy/install-deps.sh"
"$ROOT/deploy/build.sh"
cd "${WALK_BUILD_DIR:-$ROOT/build}"
ctest --output-on-failure --timeout 900 "$@"
