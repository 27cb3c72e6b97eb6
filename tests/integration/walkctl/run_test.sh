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

# 5. echo on a running walk (the reduced plant in lockstep paced by the clock, at most 1 tick per
#    ms, so a loaded machine slows it but cannot make it miss a tick) starts from the newest
#    sample; --history replays the writer's 5000-sample history first. The live tick is bracketed
#    by the plant's own status (published every 200 ms) read before and after each echo.
ROOT="$(cd "$(dirname "$0")/../../.." && pwd)"
# A 30 s walk: the echoes below (each a new participant that has to discover the writers) must
# all happen while it runs; the launch is stopped as soon as they are done.
cat > "$WORK/long-walk.yaml" <<'YAML'
name: walkctl-echo
duration: 30.0
mpc: {scheme: qp}
walk: {steps: 6, start_time: 2.5, end_time: 30.0}
YAML
"$BIN/walk-launch" "$WORK/long-walk.yaml" --domain "$DOMAIN" --plant-arg=--pace --no-record \
  --out "$WORK/rt" > "$WORK/rt.log" 2>&1 &
LAUNCH=$!; PIDS+=("$LAUNCH")
plant_tick() {
  timeout 20 "$BIN/walkctl" status --domain "$DOMAIN" --wait 1 | awk '$1 == "walk-lipm-plant" {print $3}'
}
# The first status tick seen after now (a status read can miss the plant while discovery is slow).
next_plant_tick() {
  local t=""
  for _ in $(seq 1 10); do
    t=$(plant_tick)
    [ -n "$t" ] && [ "$t" -gt 0 ] && break
  done
  echo "${t:-0}"
}
BEFORE=0
for _ in $(seq 1 60); do
  BEFORE=$(plant_tick); BEFORE=${BEFORE:-0}
  [ "$BEFORE" -ge 3000 ] && break
  kill -0 "$LAUNCH" 2>/dev/null || fail "the walk ended before tick 3000: $(tail -5 "$WORK/rt.log")"
done
[ "$BEFORE" -ge 3000 ] || fail "the walk did not reach tick 3000 (last status tick $BEFORE)"
timeout 20 "$BIN/walkctl" echo estimator/com_state --domain "$DOMAIN" --count 1 --timeout 10 > "$WORK/now.jsonl" \
  || fail "echo (newest) exit $?"
AFTER=$(next_plant_tick)
timeout 20 "$BIN/walkctl" echo estimator/com_state --domain "$DOMAIN" --count 1 --timeout 10 --history \
  > "$WORK/hist.jsonl" || fail "echo --history exit $?"
AFTER2=$(next_plant_tick)
python3 - "$WORK/now.jsonl" "$WORK/hist.jsonl" "$BEFORE" "${AFTER:-0}" "${AFTER2:-0}" <<'PY' || fail "echo did not start where it should"
import json, sys
now = json.loads(open(sys.argv[1]).readline())["tick"]
hist = json.loads(open(sys.argv[2]).readline())["tick"]
before, after, after2 = int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
print(f"status tick before {before}, echoed {now}, status tick after {after}, --history first {hist}, "
      f"status tick after that {after2}")
# The plant's status lags the live tick by up to 200 ms; echo's first sample is live, so it
# lies between the tick seen before and the tick seen after (plus that lag).
assert before <= now <= after + 250, (before, now, after)
# The history starts at the writer's oldest kept sample (5000 behind the live tick, or the walk's
# start), far behind the live tick seen after it.
assert hist < after2 - 2000, (hist, after2)
PY
kill -INT "$LAUNCH"; wait "$LAUNCH"
echo OK
