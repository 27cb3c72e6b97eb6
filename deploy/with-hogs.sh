#!/usr/bin/env bash
# Runs a command beside N CPU hogs (busy loops), to check behaviour on a loaded machine.
#   deploy/with-hogs.sh N COMMAND [ARGS...]
# The hogs are started before the command and stopped by pid when it ends (or on Ctrl-C);
# the command's exit code is returned.
set -uo pipefail
if [ $# -lt 2 ] || [ "$1" = "-h" ] || [ "$1" = "--help" ]; then
  sed -n '2,5p' "$0"; exit 2
fi
n="$1"; shift
case "$n" in ''|*[!0-9]*) echo "with-hogs.sh: N must be a whole number, got '$n'" >&2; exit 2 ;; esac
pids=()
stop() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done; }
trap 'stop; exit 130' INT TERM
for ((i = 0; i < n; i++)); do
  ( while :; do :; done ) &
  pids+=("$!")
done
echo "with-hogs.sh: $n hog(s): ${pids[*]}" >&2
"$@"
rc=$?
stop
exit "$rc"
