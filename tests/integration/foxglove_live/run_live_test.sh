#!/usr/bin/env bash
# The walk on the reduced plant in real time (1 kHz of wall time) with walk-viz and the Foxglove
# bridge (walk-launch --foxglove 0: any free port on 127.0.0.1); Foxglove's own client
# (live_check.js) lists the channels, subscribes to the CoM state and the 3D scene, decodes them
# and counts what it received against what was published. Every process is stopped by pid.
# usage: run_live_test.sh BIN_DIR WORK_DIR SCRIPT_DIR SOURCE_DIR
set -u
BIN=$1
WORK=$2
SRC=$3
ROOT=$4
source "$SRC/npm_setup.sh"
source "$SRC/../lib/domain.sh"
walk_reserve_domain || exit 1
rm -rf "$WORK/live"
"$BIN/walk-launch" "$ROOT/deploy/scenarios/canonical-qp.yaml" --realtime --viz on --foxglove 0 --domain "$DOMAIN" \
  --out "$WORK/live" > "$WORK/live.log" 2>&1 &
L=$!
NODE_PID=""
cleanup() {
  [ -n "$NODE_PID" ] && kill "$NODE_PID" 2>/dev/null
  kill -INT "$L" 2>/dev/null
  wait "$L" 2>/dev/null
}
trap cleanup EXIT
if ! bridge_port "$WORK/live/logs/walk-foxglove-bridge.log" "$L"; then
  echo "FAIL: the bridge did not say which port it listens on"; tail -20 "$WORK/live.log"; exit 1
fi
echo "bridge on port $PORT (domain $DOMAIN)"
TOPICS="plant/state,plant/ground_truth,estimator/com_state,mpc/com_plan,planner/footstep_plan,system/status,viz/scene,viz/tf,viz/cop_limits"
timeout 150 node "$SRC/live_check.js" "$PORT" "$TOPICS" 120 &
NODE_PID=$!
wait "$NODE_PID"
RC=$?
NODE_PID=""
wait "$L"
LRC=$?
trap - EXIT
grep "walk-foxglove-bridge:" "$WORK/live/logs/walk-foxglove-bridge.log" | tail -3
grep "walk-lipm-plant:" "$WORK/live/logs/walk-lipm-plant.log" | tail -1
[ $LRC -eq 0 ] || { echo "FAIL: walk-launch exited $LRC"; tail -20 "$WORK/live.log"; exit 1; }
[ $RC -eq 0 ] || { echo "FAIL: live_check.js exited $RC"; exit 1; }
echo "PASS"
