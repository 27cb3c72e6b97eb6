#!/usr/bin/env bash
# walk_msgs and walk-recorder --profile ros2, read by Foxglove's libraries in node.js:
#   1. a recording of the test publisher's known samples (default profile): every type of it;
#   2. one lockstep walk recorded in rosbag2's profile (walk-launch --recorder-arg=--profile=ros2);
#   3. the same walk recorded in the default profile;
# then ros2_bag_check.js (layout, profile, both runs equal).
# usage: run_test.sh BIN_DIR WORK_DIR SCRIPT_DIR SOURCE_DIR BUILD_DIR
# Exit 77 (skipped) only if npm/node are missing.
set -u
BIN=$1
WORK=$2
SRC=$3
ROOT=$4
BUILD=$5
source "$ROOT/tests/integration/mcap_foxglove/npm_setup.sh"
[ -d "$NPM_DIR/node_modules/@foxglove/rosmsg2-serialization" ] || {
  (cd "$NPM_DIR" && timeout 300 npm install --no-audit --no-fund --prefix "$NPM_DIR") || {
    echo "FAIL: npm install of @foxglove/rosmsg2-serialization failed"; exit 1; }
}
MSG_DIR="$BUILD/ros2/walk_msgs/msg"
[ -f "$MSG_DIR/ComState.msg" ] && [ -f "$BUILD/ros2/walk_msgs/package.xml" ] && \
  [ -f "$BUILD/ros2/walk_msgs/CMakeLists.txt" ] || { echo "FAIL: no generated walk_msgs package in $BUILD/ros2"; exit 1; }

source "$ROOT/tests/integration/lib/domain.sh"
walk_reserve_domain || exit 1
rm -rf "$WORK/pub.mcap" "$WORK/pub.jsonl" "$WORK/ros2" "$WORK/default"
REC_PID=""
cleanup() {
  if [ -n "$REC_PID" ] && kill -0 "$REC_PID" 2>/dev/null; then kill -KILL "$REC_PID"; wait "$REC_PID" 2>/dev/null; fi
}
trap cleanup EXIT

"$BIN/walk-recorder" --domain "$DOMAIN" --out "$WORK/pub.mcap" > "$WORK/pub-recorder.log" 2>&1 &
REC_PID=$!
timeout 60 "$BUILD/tests/walk-mcap-test-publisher" --domain "$DOMAIN" --count 5 --json "$WORK/pub.jsonl" --wait 20 || {
  echo "FAIL: test publisher exited $?"; exit 1; }
sleep 0.3
kill -INT "$REC_PID"
for _ in $(seq 1 100); do kill -0 "$REC_PID" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$REC_PID" 2>/dev/null; then echo "FAIL: recorder did not stop on SIGINT within 10 s"; exit 1; fi
wait "$REC_PID"; RC=$?; REC_PID=""
[ $RC -eq 0 ] || { echo "FAIL: recorder exited $RC"; exit 1; }

# The walk in both profiles; each run's evaluation reads its own recording (exit 0: survived).
timeout 200 "$BIN/walk-launch" "$SRC/walk-push.yaml" --domain "$DOMAIN" --out "$WORK/ros2" \
  --recorder-arg=--profile=ros2 > "$WORK/launch-ros2.log" 2>&1
RC=$?
[ $RC -eq 0 ] || { echo "FAIL: walk-launch --recorder-arg=--profile=ros2 exited $RC"; tail -5 "$WORK/launch-ros2.log"; exit 1; }
timeout 200 "$BIN/walk-launch" "$SRC/walk-push.yaml" --domain "$DOMAIN" --out "$WORK/default" \
  > "$WORK/launch-default.log" 2>&1
RC=$?
[ $RC -eq 0 ] || { echo "FAIL: walk-launch (default profile) exited $RC"; tail -5 "$WORK/launch-default.log"; exit 1; }
grep -q '"estimator/com_state":10001' "$WORK/ros2/summary.json" || {
  echo "FAIL: the evaluation of the ros2-profile recording did not see 10001 com_state samples"; exit 1; }

NODE_PATH="$NPM_DIR/node_modules" timeout 120 node "$SRC/ros2_bag_check.js" "$MSG_DIR" "$WORK/ros2/run.mcap" \
  "$WORK/default/run.mcap" "$WORK/pub.mcap"
