#!/usr/bin/env bash
# walk-foxglove-bridge alone (no walk): the protocol's refusals and status answers (protocol_check.js),
# a second bridge on a port in use fails naming it, walk-launch --foxglove on a port in use is a
# configuration error (exit 2) before anything starts, SIGTERM stops the bridge cleanly, and a
# real-time walk whose bridge is killed (SIGKILL) goes on and survives (supervision: degrade).
# usage: run_protocol_test.sh BIN_DIR WORK_DIR SCRIPT_DIR SOURCE_DIR
set -u
BIN=$1
WORK=$2
SRC=$3
ROOT=$4
source "$SRC/npm_setup.sh"
source "$SRC/../lib/domain.sh"
walk_reserve_domain || exit 1
"$BIN/walk-foxglove-bridge" --domain "$DOMAIN" --port 0 > "$WORK/bridge.log" 2>&1 &
B=$!
trap 'kill "$B" 2>/dev/null; wait "$B" 2>/dev/null' EXIT
bridge_port "$WORK/bridge.log" "$B" || { echo "FAIL: the bridge did not start"; cat "$WORK/bridge.log"; exit 1; }
FAIL=0
timeout 60 node "$SRC/protocol_check.js" "$PORT" || FAIL=1
"$BIN/walk-foxglove-bridge" --domain "$DOMAIN" --port "$PORT" > "$WORK/second.log" 2>&1
RC=$?
grep -q "cannot listen on 127.0.0.1:$PORT: Address already in use" "$WORK/second.log" && [ $RC -eq 1 ] || {
  echo "FAIL: a second bridge on port $PORT: exit $RC, $(cat "$WORK/second.log")"; FAIL=1; }
"$BIN/walk-launch" "$ROOT/deploy/scenarios/canonical-qp.yaml" --foxglove "$PORT" --domain "$DOMAIN" \
  --out "$WORK/in-use" > "$WORK/launch.log" 2>&1
RC=$?
grep -q -- "--foxglove $PORT: cannot listen on 127.0.0.1:$PORT: Address already in use" "$WORK/launch.log" &&
  [ $RC -eq 2 ] || { echo "FAIL: walk-launch --foxglove on a port in use: exit $RC, $(cat "$WORK/launch.log")"; FAIL=1; }
[ ! -e "$WORK/in-use/logs" ] || { echo "FAIL: walk-launch started something before refusing the port"; FAIL=1; }
kill -TERM "$B"
wait "$B"
RC=$?
trap - EXIT
[ $RC -eq 0 ] || { echo "FAIL: the bridge exited $RC on SIGTERM"; FAIL=1; }
# A bridge that dies during a run degrades it: the walk goes on and survives.
rm -rf "$WORK/killed"
"$BIN/walk-launch" "$ROOT/deploy/scenarios/canonical-qp.yaml" --realtime --foxglove 0 --domain "$DOMAIN" \
  --out "$WORK/killed" > "$WORK/killed.log" 2>&1 &
L=$!
trap 'kill -INT "$L" 2>/dev/null; wait "$L" 2>/dev/null' EXIT
if bridge_port "$WORK/killed/logs/walk-foxglove-bridge.log" "$L"; then
  BPID=$(awk '$1 == "walk-foxglove-bridge" {print $2}' "$WORK/killed/pids.txt" | tail -1)
  sleep 2
  [ -n "$BPID" ] && kill -KILL "$BPID"
else
  echo "FAIL: the bridge of the walk did not start"; FAIL=1
fi
wait "$L"
RC=$?
trap - EXIT
grep -q "DEGRADED: walk-foxglove-bridge (pid $BPID) died (killed by signal 9" "$WORK/killed.log" && [ $RC -eq 0 ] || {
  echo "FAIL: the walk whose bridge was killed: exit $RC"; tail -5 "$WORK/killed.log"; FAIL=1; }
[ $FAIL -eq 0 ] && echo PASS
exit $FAIL
