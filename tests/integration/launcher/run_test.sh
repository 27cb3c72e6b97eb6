#!/usr/bin/env bash
# usage: run_test.sh SOURCE_DIR WORK_DIR
# A real-time walk on the reduced plant through deploy/launch.sh; once it has run 11 s, one child
# (walk-planner) is stopped with SIGSTOP, so it cannot act on SIGTERM, and the launcher gets
# SIGINT (Ctrl-C). README: the launcher sends SIGTERM, then SIGKILL after 5 s, removes stale Fast
# DDS shared memory and exits 130; no child outlives it.
set -u
SRC=$1 WORK=$2
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$WORK"; mkdir -p "$WORK"
source "$(dirname "$0")/../lib/domain.sh"
walk_reserve_domain || exit 1
L=
cleanup() {
  [ -n "$L" ] && kill -KILL "$L" 2>/dev/null
  if [ -f "$WORK/run/pids.txt" ]; then
    while read -r _ p; do kill -CONT "$p" 2>/dev/null; kill -KILL "$p" 2>/dev/null; done < "$WORK/run/pids.txt"
  fi
}
trap cleanup EXIT
cat > "$WORK/scenario.yaml" <<'YAML'
name: interrupted
duration: 30.0
mpc: {scheme: qp}
plant: {mode: realtime}
walk: {steps: 2, start_time: 1.5, end_time: 30.0}
YAML
"$SRC/deploy/launch.sh" "$WORK/scenario.yaml" --out "$WORK/run" --realtime --domain "$DOMAIN" > "$WORK/launch.txt" 2>&1 &
L=$!
# Running for 11 s of plant time (the launcher's shared-memory cleanup spares files younger than
# 10 s: one being created is not mapped yet).
for _ in $(seq 600); do
  grep -qE "walk-launch: t = +(1[1-9]|2[0-9])\." "$WORK/launch.txt" && break
  kill -0 "$L" 2>/dev/null || fail "the run ended early: $(tail -n 20 "$WORK/launch.txt")"
  sleep 0.1
done
grep -qE "walk-launch: t = +(1[1-9]|2[0-9])\." "$WORK/launch.txt" || fail "the run did not reach 11 s: $(tail -n 5 "$WORK/launch.txt")"
# Every child and the shared-memory files each maps or holds open.
PIDS=$(awk '{print $2}' "$WORK/run/pids.txt")
PLANNER=$(awk '$1=="walk-planner"{print $2}' "$WORK/run/pids.txt")
[ -n "$PLANNER" ] || fail "no walk-planner in pids.txt: $(cat "$WORK/run/pids.txt")"
: > "$WORK/shm.txt"
for p in $PIDS; do
  kill -0 "$p" 2>/dev/null || fail "child $p is not running before the interrupt"
  grep -o '/dev/shm/[^ ]*' "/proc/$p/maps" >> "$WORK/shm.txt" 2>/dev/null
  for fd in /proc/"$p"/fd/*; do readlink "$fd"; done 2>/dev/null | grep '^/dev/shm/' >> "$WORK/shm.txt"
done
sort -u -o "$WORK/shm.txt" "$WORK/shm.txt"
[ -s "$WORK/shm.txt" ] || fail "the children map no shared memory (nothing to check)"
kill -STOP "$PLANNER"
T0=$(date +%s.%N)
kill -INT "$L"
wait "$L"; RC=$?
T1=$(date +%s.%N)
L=
ELAPSED=$(echo "$T1 - $T0" | bc)
[ "$RC" = 130 ] || fail "launcher exit $RC after SIGINT (expected 130): $(tail -n 10 "$WORK/launch.txt")"
grep -q "interrupted" "$WORK/launch.txt" || fail "the launcher did not say interrupted: $(tail -n 10 "$WORK/launch.txt")"
# The stopped planner ignored SIGTERM: SIGKILL came 5 s later (and the services before the
# recorder, each group with its own 5 s, so at most about 10 s in all).
echo "$ELAPSED >= 5.0 && $ELAPSED < 15.0" | bc | grep -q 1 || fail "the launcher took $ELAPSED s after SIGINT (expected 5-15 s: SIGKILL after 5 s)"
for p in $PIDS; do
  ! kill -0 "$p" 2>/dev/null || fail "child $p ($(awk -v p="$p" '$2==p{print $1}' "$WORK/run/pids.txt")) outlived the launcher"
done
LEFT=$(while read -r f; do [ -e "$f" ] && echo "$f"; done < "$WORK/shm.txt")
[ -z "$LEFT" ] || fail "shared memory of the run left: $LEFT"
echo "OK: exit 130 after $ELAPSED s (SIGKILL for the stopped walk-planner after 5 s), $(echo $PIDS | wc -w) children gone, $(wc -l < "$WORK/shm.txt") shared-memory files of the run removed"
