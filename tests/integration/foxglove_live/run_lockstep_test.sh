#!/usr/bin/env bash
# A pushed robot walk launched twice in lockstep: once with everything for Foxglove on (walk-viz's
# 3D scene, the bridge, a slow client subscribed to every channel and then reading nothing, a
# client that disconnects mid-run three times); once with all of it off (no bridge, --viz off).
# The two walks must be the same (ground-truth CoM at every tick
# to 1e-9 m, walk-compare-com), the slow client must have lost messages (the bridge dropped them
# rather than wait), and every client must have done what it says. The lockstep wall time per tick
# of both runs is printed (a measurement, not a check: see deploy/foxglove/bench-bridge.sh).
# usage: run_lockstep_test.sh BIN_DIR WORK_DIR SCRIPT_DIR SOURCE_DIR TESTS_BIN_DIR
set -u
BIN=$1
WORK=$2
SRC=$3
ROOT=$4
TBIN=$5
source "$SRC/npm_setup.sh"
# The main scenario's push (2%, 2.5 s, 10 ms) on a short walk: one step, 4 s.
cat > "$WORK/bridge-walk.yaml" <<'YAML'
name: bridge-walk
duration: 4.0
mpc: {scheme: qp}
walk: {steps: 1, step_length: 0.2, step_width: 0.2, single_support: 0.7, double_support: 0.1,
       start_time: 2.5, end_time: 4.0}
push: {fraction: 0.02, time: 2.5, direction: 1, model: impulse, drop_height: 0.5, duration: 0.01}
plant: {type: robot, mode: lockstep, robot_mass: 58.0}
YAML
source "$SRC/../lib/domain.sh"
walk_reserve_domain || exit 1
rm -rf "$WORK/with" "$WORK/without"
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null; done; for p in "${PIDS[@]}"; do wait "$p" 2>/dev/null; done; }
trap cleanup EXIT
# A small queue per client (0.25 MiB) so that the slow client overflows it within the short walk.
"$BIN/walk-launch" "$WORK/bridge-walk.yaml" --out "$WORK/with" --domain "$DOMAIN" --foxglove 0 \
  --foxglove-arg=--client-queue-mb=0.25 > "$WORK/with.log" 2>&1 &
L=$!
PIDS+=("$L")
bridge_port "$WORK/with/logs/walk-foxglove-bridge.log" "$L" || {
  echo "FAIL: the bridge did not say which port it listens on"; tail -20 "$WORK/with.log"; exit 1; }
timeout 120 node "$SRC/clients.js" slow "$PORT" > "$WORK/slow.out" 2>&1 &
SLOW=$!
PIDS+=("$SLOW")
timeout 120 node "$SRC/clients.js" drop "$PORT" 2000 3 > "$WORK/drop.out" 2>&1 &
DROP=$!
PIDS+=("$DROP")
wait "$L"
RC=$?
wait "$DROP"
DRC=$?
# The slow client ends when the server's close reaches it; it reads nothing, so it may never.
sleep 1
kill "$SLOW" 2>/dev/null
wait "$SLOW" 2>/dev/null
PIDS=()
[ $RC -eq 0 ] || { echo "FAIL: walk-launch with the bridge exited $RC"; tail -20 "$WORK/with.log"; exit 1; }
"$BIN/walk-launch" "$WORK/bridge-walk.yaml" --out "$WORK/without" --domain "$DOMAIN" --viz off > "$WORK/without.log" 2>&1
RC=$?
[ $RC -eq 0 ] || { echo "FAIL: walk-launch without the bridge exited $RC"; tail -20 "$WORK/without.log"; exit 1; }
# The two runs are what they say: the scene recorded with, nothing of walk-viz without.
grep -q "walk-viz" "$WORK/with/pids.txt" || { echo "FAIL: walk-viz did not run with the bridge"; exit 1; }
if grep -q "walk-viz" "$WORK/without/pids.txt"; then echo "FAIL: walk-viz ran with --viz off"; exit 1; fi
FAIL=0
echo "slow client: $(cat "$WORK/slow.out")"
echo "disconnecting client: $(tr '\n' ' ' < "$WORK/drop.out")"
grep -q '"slow":"paused"' "$WORK/slow.out" || { echo "FAIL: the slow client never paused"; FAIL=1; }
[ $DRC -eq 0 ] && [ "$(grep -c '"drop":' "$WORK/drop.out")" -eq 3 ] || {
  echo "FAIL: the disconnecting client did not leave 3 times mid-run (exit $DRC)"; FAIL=1; }
BLOG="$WORK/with/logs/walk-foxglove-bridge.log"
SUMMARY=$(grep "connections, .* messages sent" "$BLOG" | tail -1)
echo "bridge: $SUMMARY"
CONNS=$(echo "$SUMMARY" | sed -n 's/.*: \([0-9]*\) connections.*/\1/p')
DROPPED=$(echo "$SUMMARY" | sed -n 's/.* \([0-9]*\) dropped for slow clients.*/\1/p')
[ "${CONNS:-0}" -ge 4 ] || { echo "FAIL: the bridge saw ${CONNS:-0} connections, want >= 4"; FAIL=1; }
[ "${DROPPED:-0}" -gt 0 ] || { echo "FAIL: the bridge dropped nothing for the slow client: it was not slowed"; FAIL=1; }
"$TBIN/walk-compare-com" "$WORK/with/run.mcap" "$WORK/without/run.mcap" --tol 1e-9 || {
  echo "FAIL: the walk with the bridge and its clients differs from the walk without"; FAIL=1; }
for run in with without; do
  echo "$run: $(grep -o '[0-9]* ticks in [0-9.]* s wall' "$WORK/$run/logs/walk-plant.log" |
    awk '{printf "%s ticks in %s s wall, %.1f us per tick", $1, $4, 1e6 * $4 / $1}')"
done
[ $FAIL -eq 0 ] && echo PASS
exit $FAIL
