#!/usr/bin/env bash
# Runs one scenario as separate processes over DDS (walk-launch) and evaluates the recording.
#   deploy/launch.sh SCENARIO.yaml [--out DIR] [--realtime] [--domain D] [--timeout S] [--secure [--security-dir DIR]]
#                    [--foxglove [PORT]]   (live in Foxglove: ws://localhost:PORT, default 8765, this machine only)
# Exit codes: 0 survived; 2 bad input; 3 a process failed or died; 4 did not survive; 130 interrupted.
# Every process it starts is stopped by pid before it returns, also when interrupted.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN="${WALK_BUILD_DIR:-$ROOT/build}/bin"
if [ $# -eq 0 ] || [ "$1" = "-h" ] || [ "$1" = "--help" ]; then
  sed -n '2,6p' "$0"
  [ -x "$BIN/walk-launch" ] && "$BIN/walk-launch" --help
  exit 0
fi
if [ ! -x "$BIN/walk-launch" ]; then
  echo "launch.sh: $BIN/walk-launch not found: run deploy/build.sh first" >&2
  exit 2
fi
exec "$BIN/walk-launch" --bin "$BIN" "$@"
