#!/usr/bin/env bash
# A pushed robot walk launched twice (lockstep), with walk-viz and without; Foxglove's decoders
# read the scene, the layout deploy/foxglove/walk-layout.json is checked against the recording, and
# the two walks must be the same.
# usage: run_viz_test.sh BIN_DIR WORK_DIR SCRIPT_DIR SOURCE_DIR
# Exit 77 (skipped) only if npm/node are missing.
set -u
BIN=$1
WORK=$2
SRC=$3
ROOT=$4
source "$(dirname "$0")/npm_setup.sh"
# The main scenario's push (2%, 2.5 s, 10 ms) on a short walk: one step, 4 s.
cat > "$WORK/viz-walk.yaml" <<'YAML'
name: viz-walk
duration: 4.0
mpc: {scheme: qp}
walk: {steps: 1, step_length: 0.2, step_width: 0.2, single_support: 0.7, double_support: 0.1,
       start_time: 2.5, end_time: 4.0}
push: {fraction: 0.02, time: 2.5, direction: 1, model: impulse, drop_height: 0.5, duration: 0.01}
plant: {type: robot, mode: lockstep, robot_mass: 58.0}
YAML
# A domain no other test holds (the launcher's own default, from its pid, can meet another run).
source "$(dirname "$0")/../lib/domain.sh"
walk_reserve_domain || exit 1
rm -rf "$WORK/with" "$WORK/without"
"$BIN/walk-launch" "$WORK/viz-walk.yaml" --out "$WORK/with" --viz on --domain "$DOMAIN" > "$WORK/with.log" 2>&1
RC=$?; [ $RC -eq 0 ] || { echo "FAIL: walk-launch with walk-viz exited $RC"; tail -20 "$WORK/with.log"; exit 1; }
"$BIN/walk-launch" "$WORK/viz-walk.yaml" --out "$WORK/without" --viz off --domain "$DOMAIN" > "$WORK/without.log" \
  2>&1
RC=$?; [ $RC -eq 0 ] || { echo "FAIL: walk-launch without walk-viz exited $RC"; tail -20 "$WORK/without.log"; exit 1; }
NODE_PATH="$NPM_DIR/node_modules" timeout 120 node "$SRC/viz_check.js" "$WORK/with/run.mcap" "$WORK/without/run.mcap" \
  "$ROOT/deploy/foxglove/walk-layout.json" "$ROOT/sim/models/hrp2like.urdf" || exit 1
# The recorded scene drawn from above (a picture without Foxglove).
"$BIN/walk-viz-render" "$WORK/with/run.mcap" --png "$WORK/scene-top.png" --time 2.0 2.5 3.0 || {
  echo "FAIL: walk-viz-render exited $?"; exit 1; }
[ -s "$WORK/scene-top.png" ] || { echo "FAIL: walk-viz-render wrote no PNG"; exit 1; }
echo "top views: $WORK/scene-top.png"
