#!/usr/bin/env bash
# MCAP written by walk-recorder, read by Foxglove's decoders (@mcap/core, @foxglove/omgidl-*).
# usage: run_test.sh BIN_DIR WORK_DIR SCRIPT_DIR
# Exit 77 (skipped) only if npm/node are missing.
set -u
BIN=$1
WORK=$2
SRC=$3
source "$(dirname "$0")/npm_setup.sh"

source "$(dirname "$0")/../lib/domain.sh"
walk_reserve_domain || exit 1
MCAP="$WORK/recording.mcap"
EXPECTED="$WORK/expected.jsonl"
rm -f "$MCAP" "$EXPECTED"
REC_PID=""
cleanup() {
  if [ -n "$REC_PID" ] && kill -0 "$REC_PID" 2>/dev/null; then kill -KILL "$REC_PID"; fi
}
trap cleanup EXIT

"$BIN/walk-recorder" --domain "$DOMAIN" --out "$MCAP" &
REC_PID=$!
timeout 60 walk-mcap-test-publisher --domain "$DOMAIN" --count 20 --json "$EXPECTED" --wait 20
PUB_RC=$?
if [ $PUB_RC -ne 0 ]; then echo "FAIL: test publisher exited $PUB_RC"; exit 1; fi
sleep 0.3
kill -INT "$REC_PID"
for _ in $(seq 1 100); do kill -0 "$REC_PID" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$REC_PID" 2>/dev/null; then echo "FAIL: recorder did not stop on SIGINT within 10 s"; exit 1; fi
wait "$REC_PID"
REC_RC=$?
REC_PID=""
if [ $REC_RC -ne 0 ]; then echo "FAIL: recorder exited $REC_RC"; exit 1; fi

NODE_PATH="$NPM_DIR/node_modules" timeout 60 node "$SRC/decode_check.js" "$MCAP" "$EXPECTED"
