#!/usr/bin/env bash
# usage: run_test.sh BIN_DIR WORK_DIR
set -u
BIN=$1
WORK=$2
mkdir -p "$WORK"
source "$(dirname "$0")/../lib/domain.sh"
walk_reserve_domain || exit 1
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null; done; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

# 1. push with nobody listening: clear error, exit 2.
timeout 20 "$BIN/walkctl" push --domain "$DOMAIN" --fraction 0.15 --wait 1 2> "$WORK/push.err"
RC=$?
[ $RC -eq 2 ] || fail "push without reader: exit $RC, expected 2"
grep -q "no reader" "$WORK/push.err" || fail "push without reader: message '$(cat "$WORK/push.err")'"

# 2. bad input: the message names the field, the value and the range.
timeout 20 "$BIN/walkctl" walk --domain "$DOMAIN" --steps 6 --single-support -0.5 2> "$WORK/bad.err"
RC=$?
[ $RC -eq 2 ] || fail "bad walk input: exit $RC, expected 2"
grep -q -- "--single-support.*-0.5" "$WORK/bad.err" || fail "bad walk input: message '$(cat "$WORK/bad.err")'"

# 3. echo waits for the command that walk publishes.
timeout 30 "$BIN/walkctl" echo walk/command --domain "$DOMAIN" --count 1 --timeout 20 > "$WORK/echo.jsonl" &
ECHO=$!; PIDS+=("$ECHO")
timeout 30 "$BIN/walkctl" walk --domain "$DOMAIN" --steps 4 --step-length 0.15 --wait 20 > "$WORK/walk.json" \
  || fail "walk exit $?"
wait "$ECHO" || fail "echo exit $?"
python3 - "$WORK/echo.jsonl" "$WORK/walk.json" <<'PY' || fail "echo output differs from the published command"
import json, sys
got = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
sent = json.load(open(sys.argv[2]))
assert len(got) == 1, got
assert got[0] == sent, (got[0], sent)
assert got[0]["steps"] == 4 and got[0]["step_length"] == 0.15 and got[0]["start"] is True
PY

# 4. push and status with a live reader (the recorder reads every topic).
"$BIN/walk-recorder" --domain "$DOMAIN" --out "$WORK/rec.mcap" &
REC=$!; PIDS+=("$REC")
timeout 30 "$BIN/walkctl" push --domain "$DOMAIN" --fraction 0.15 --dir -1 --wait 20 > "$WORK/push.json" \
  || fail "push with the recorder running: exit $?"
python3 -c "
import json, math
p = json.load(open('$WORK/push.json'))
assert abs(p['mass'] - 0.15 * 58) < 1e-12 and p['direction']['y'] == -1.0
assert abs(p['impulse'] - p['mass'] * math.sqrt(2 * 9.81 * 0.5)) < 1e-9
" || fail "push values"
timeout 20 "$BIN/walkctl" status --domain "$DOMAIN" --wait 3 > "$WORK/status.txt" || fail "status exit $?"
grep -qE "^walk-recorder +(ready|running)" "$WORK/status.txt" || fail "status: $(cat "$WORK/status.txt")"
timeout 20 "$BIN/walkctl" topics --domain "$DOMAIN" --wait 3 > "$WORK/topics.txt" || fail "topics exit $?"
grep -qE "^system/status +walk::msg::ServiceStatus +1 " "$WORK/topics.txt" || fail "topics: $(cat "$WORK/topics.txt")"
kill -INT "$REC"; wait "$REC" || fail "recorder exit $?"
echo OK
