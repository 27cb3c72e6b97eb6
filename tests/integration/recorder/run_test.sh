#!/usr/bin/env bash
# usage: run_test.sh BIN_DIR TEST_BIN_DIR WORK_DIR
set -u
BIN=$1
TBIN=$2
WORK=$3
mkdir -p "$WORK"
source "$(dirname "$0")/../lib/domain.sh"
walk_reserve_domain || exit 1
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null; done; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

check_json() {  # check_json FILE PYTHON_EXPR
  python3 -c "import json,sys; r=json.load(open('$1')); sys.exit(0 if ($2) else 1)" || fail "$1: $2 does not hold: $(cat "$1")"
}

# 1. SIGKILL in the middle of a 1 kHz stream.
rm -f "$WORK/killed.mcap"
"$BIN/walk-recorder" --domain "$DOMAIN" --out "$WORK/killed.mcap" &
REC=$!; PIDS+=("$REC")
timeout 30 "$TBIN/walk-mcap-test-publisher" --domain "$DOMAIN" --stream 3 --json "$WORK/killed_pub.json" --wait 20 &
PUB=$!; PIDS+=("$PUB")
sleep 2
kill -KILL "$REC"
wait "$REC" 2>/dev/null
wait "$PUB" || fail "publisher exited $?"
# the killed process leaves its shared-memory segments behind
command -v fastdds >/dev/null && fastdds shm clean >/dev/null 2>&1
"$BIN/walk-report" "$WORK/killed.mcap" --json "$WORK/killed.json" > "$WORK/killed.txt"
RC=$?
[ $RC -eq 3 ] || fail "walk-report on a killed recording: exit $RC, expected 3 (truncated)"
check_json "$WORK/killed.json" "r['truncated'] and r['topics']['plant/state']['count'] > 300 and r['topics']['plant/state']['undecodable'] == 0"
echo "killed recording: $(python3 -c "import json; r=json.load(open('$WORK/killed.json')); print(r['topics']['plant/state']['count'], 'plant/state samples readable;', r['truncation'])")"

# 2. SIGTERM: clean stop, exit 0, summary present, nothing lost.
rm -f "$WORK/term.mcap"
"$BIN/walk-recorder" --domain "$DOMAIN" --out "$WORK/term.mcap" &
REC=$!; PIDS+=("$REC")
timeout 30 "$TBIN/walk-mcap-test-publisher" --domain "$DOMAIN" --stream 1 --json "$WORK/term_pub.json" --wait 20 \
  || fail "publisher failed"
sleep 0.5
kill -TERM "$REC"
wait "$REC"; RC=$?
[ $RC -eq 0 ] || fail "recorder exit $RC after SIGTERM, expected 0"
"$BIN/walk-report" "$WORK/term.mcap" --json "$WORK/term.json" > "$WORK/term.txt" || fail "walk-report exit $? on a clean recording"
N=$(python3 -c "import json; print(json.load(open('$WORK/term_pub.json'))['published'])")
check_json "$WORK/term.json" "not r['truncated'] and r['topics']['plant/state']['count'] == $N"
echo "clean recording: $N of $N plant/state samples"
echo OK
