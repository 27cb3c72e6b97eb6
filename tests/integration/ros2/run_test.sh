#!/usr/bin/env bash
# The walk on the reduced plant in real time with ROS 2 naming (walk-launch --ros2), seen by a
# ROS 2 node (@foxglove/ros2 in node.js). Everything runs in a private network namespace with only
# loopback (multicast routed there), so the node's RTPS discovery cannot leave the host; the
# namespace ends with its last process.
# usage: run_test.sh BIN_DIR WORK_DIR SCRIPT_DIR SOURCE_DIR
# Exit 77 (skipped) if npm/node, unshare or ip are missing.
set -u
BIN=$1
WORK=$2
SRC=$3
ROOT=$4
for c in npm node unshare ip; do
  command -v "$c" >/dev/null || { echo "SKIP: $c not installed"; exit 77; }
done
mkdir -p "$WORK"
NPM_DIR="$WORK/npm"
if [ ! -d "$NPM_DIR/node_modules/@foxglove/ros2" ]; then
  mkdir -p "$NPM_DIR"
  cp "$SRC/package.json" "$NPM_DIR/package.json"
  (cd "$NPM_DIR" && timeout 300 npm install --no-audit --no-fund --prefix "$NPM_DIR") || {
    echo "FAIL: npm install of @foxglove/ros2 failed"; exit 1; }
fi
source "$(dirname "$0")/../lib/domain.sh"
walk_reserve_domain || exit 1
export BIN WORK SRC ROOT DOMAIN NPM_DIR
timeout 120 unshare -n bash -c '
  set -u
  ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo || {
    echo "FAIL: cannot set up loopback multicast in the namespace"; exit 1; }
  "$BIN/walk-launch" "$ROOT/deploy/scenarios/canonical-qp.yaml" --realtime --ros2 --no-record --domain "$DOMAIN" \
    --out "$WORK/run" > "$WORK/launch.log" 2>&1 &
  L=$!
  NODE_PATH="$NPM_DIR/node_modules" node "$SRC/ros2_check.js" "$DOMAIN" 30 "$BIN/../ros2/walk_msgs/msg"
  RC=$?
  # Our own tools: with --ros2 they see the plain names, without it the ROS 2 wire names. Each
  # listing is retried until the topic shows (discovery takes longer on a loaded machine).
  listed() {
    for _ in 1 2 3 4 5; do
      "$BIN/walkctl" "$@" --domain "$DOMAIN" --wait 2 > "$WORK/topics.txt"
      grep -qE "$PATTERN" "$WORK/topics.txt" && return 0
    done
    return 1
  }
  PATTERN="^estimator/com_state +walk::msg::ComState "
  listed --ros2 topics || { echo "FAIL: walkctl --ros2 topics: $(cat "$WORK/topics.txt")"; RC=1; }
  PATTERN="^rt/walk/estimator/com_state +walk_msgs::msg::dds_::ComState_ "
  listed topics || { echo "FAIL: walkctl topics (wire names): $(cat "$WORK/topics.txt")"; RC=1; }
  kill -INT "$L"; wait "$L"
  exit $RC
'
