#!/usr/bin/env bash
# usage: run_test.sh BIN_DIR TEST_BIN_DIR WORK_DIR SERVER_XML
set -u
BIN=$1
TBIN=$2
WORK=$3
XML=$4
command -v fast-discovery-server >/dev/null || { echo "SKIP: fast-discovery-server not installed"; exit 77; }
mkdir -p "$WORK"
source "$(dirname "$0")/../lib/domain.sh"
walk_reserve_domain || exit 1
PORT=$(( 20000 + ($$ % 20000) ))
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill -INT "$p" 2>/dev/null; done; sleep 0.3; for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null; done; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

# The deployment profile with this run's domain and port (still loopback only).
sed -e "s|<domainId>0</domainId>|<domainId>$DOMAIN</domainId>|" -e "s|<port>11811</port>|<port>$PORT</port>|" \
  "$XML" > "$WORK/server.xml"
fast-discovery-server -x "$WORK/server.xml" > "$WORK/server.log" 2>&1 &
DS=$!; PIDS+=("$DS")
sleep 0.5
kill -0 "$DS" 2>/dev/null || fail "discovery server did not start: $(cat "$WORK/server.log")"
export WALK_DISCOVERY_SERVER=127.0.0.1:$PORT

"$BIN/walk-recorder" --domain "$DOMAIN" --out "$WORK/ds.mcap" &
REC=$!; PIDS+=("$REC")
timeout 60 "$TBIN/walk-mcap-test-publisher" --domain "$DOMAIN" --count 5 --json "$WORK/ds.jsonl" --wait 20 \
  || fail "publisher: no match through the discovery server (exit $?)"
sleep 0.3
kill -INT "$REC"; wait "$REC" || fail "recorder exit $?"
"$BIN/walk-report" "$WORK/ds.mcap" --json "$WORK/ds.json" > /dev/null || fail "walk-report exit $?"
python3 -c "
import json; r = json.load(open('$WORK/ds.json'))
for t in ['plant/state', 'mpc/com_plan', 'foreign/blob']:
    assert r['topics'][t]['count'] == 5, (t, r['topics'].get(t))
" || fail "recording through the discovery server: $(cat "$WORK/ds.json")"
kill -INT "$DS"; wait "$DS"
# The control: with the server stopped, the same setting must leave a new recorder and publisher
# unmatched (were WALK_DISCOVERY_SERVER ignored, the default discovery would match them).
"$BIN/walk-recorder" --domain "$DOMAIN" --out "$WORK/none.mcap" > "$WORK/none-recorder.log" 2>&1 &
REC=$!; PIDS+=("$REC")
timeout 30 "$TBIN/walk-mcap-test-publisher" --domain "$DOMAIN" --count 5 --json "$WORK/none.jsonl" --wait 5 \
  > "$WORK/none-publisher.log" 2>&1
RC=$?
kill -INT "$REC"; wait "$REC"
[ $RC = 2 ] && grep -q "no reader matched" "$WORK/none-publisher.log" \
  || fail "with the discovery server stopped the publisher exited $RC (expected 2, no reader matched): $(cat "$WORK/none-publisher.log")"
echo OK
