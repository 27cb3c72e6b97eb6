#!/usr/bin/env bash
# DDS Security end to end (deploy/security/make-security.sh, walk-launch --secure).
#   run_test.sh walk     SOURCE_DIR BIN_DIR WORK_DIR   the secure canonical walk survives, complete
#   run_test.sh intruder SOURCE_DIR BIN_DIR WORK_DIR   during a secure walk (lockstep paced by the
#       clock, so that it lasts and a loaded machine cannot make it miss a tick): no
#       credentials, credentials from another CA, and a valid identity without the permission
#       all fail to read plant/state or to push; an authorized walkctl can (the control)
set -u
MODE=$1 SRC=$2 BIN=$3 WORK=$4
fail() { echo "FAIL: $*"; exit 1; }
command -v openssl >/dev/null || { echo "SKIP: openssl not installed"; exit 77; }
rm -rf "$WORK"; mkdir -p "$WORK"
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null; done
  sleep 0.5
  for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null; wait "$p" 2>/dev/null; done
  fastdds shm clean >/dev/null 2>&1 || true
}
trap cleanup EXIT
SCEN="$SRC/deploy/scenarios/canonical-qp.yaml"
"$SRC/deploy/security/make-security.sh" "$WORK/sec" > "$WORK/make-security.txt" 2>&1 \
  || fail "make-security.sh: $(cat "$WORK/make-security.txt")"

check_summary() {  # check_summary DIR: survived, every tick of every stream recorded
  python3 - "$1/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["survived"], s["reason"]
for t in ("plant/state", "plant/ground_truth", "estimator/com_state"):
    c = s["ticks"][t]
    assert (c["first"], c["last"], c["distinct"], c["missing"]) == (0, 10000, 10001, 0), (t, c)
c = s["ticks"]["mpc/com_plan"]
assert (c["distinct"], c["missing"]) == (2001, 0), c
PY
}

if [ "$MODE" = walk ]; then
  T0=$(date +%s.%N)
  "$BIN/walk-launch" "$SCEN" --bin "$BIN" --out "$WORK/walk" --secure --security-dir "$WORK/sec" --timeout 120 \
    > "$WORK/walk.txt" 2>&1 &
  L=$!; PIDS+=("$L"); wait "$L"; RC=$?
  T1=$(date +%s.%N)
  if [ $RC != 0 ]; then
    for f in "$WORK"/walk/logs/*.log; do echo "--- $f"; tail -n 8 "$f"; done
    fail "secure walk exit $RC: $(grep -v '^{' "$WORK/walk.txt" | tail -n 20)"
  fi
  grep -q "DDS Security on, reusing $WORK/sec" "$WORK/walk.txt" || fail "walk-launch did not use $WORK/sec"
  check_summary "$WORK/walk" || fail "secure walk: summary"
  # Without --security-dir and without the folder, --secure makes one itself.
  echo "OK: secure walk survived, recording complete, $(echo "$T1 - $T0" | bc) s"
  exit 0
fi

[ "$MODE" = intruder ] || fail "mode: expected walk or intruder, got '$MODE'"
# The intruders' own credentials: a second CA with the same identity names.
"$SRC/deploy/security/make-security.sh" "$WORK/rogue" > /dev/null 2>&1 || fail "rogue make-security.sh"
# A domain no other run holds (tests/integration/lib/domain.sh), held by this shell until it exits.
source "$(dirname "${BASH_SOURCE[0]}")/../lib/domain.sh"
walk_reserve_domain || fail "no free DDS domain"
# The canonical walk, then standing until 30 s: a secure discovery on a loaded machine can take
# longer than the walk's 10 s before the authorized push is written (it was then acknowledged by a
# plant already past its last tick, and never applied).
# The preview scheme: qp's cost is the jerk alone, and standing for 20 s its CoM drifts off the
# feet (README, "Soak"; in real time this walk used to be let off as a missed-deadline fall).
sed 's/^duration: .*/duration: 30.0/; s/^name: .*/name: canonical-preview-long/' \
  "$SRC/deploy/scenarios/canonical-preview.yaml" > "$WORK/long.yaml"
grep -q '^duration: 30.0' "$WORK/long.yaml" || fail "could not lengthen $SCEN"
SCEN="$WORK/long.yaml"
"$BIN/walk-launch" "$SCEN" --bin "$BIN" --out "$WORK/walk" --secure --security-dir "$WORK/sec" --plant-arg=--pace \
  --domain "$DOMAIN" --timeout 90 > "$WORK/walk.txt" 2>&1 &
L=$!; PIDS+=("$L")
# Up to 150 s: walk-launch starts a secure run again when Fast DDS 2.9.1 left a pair unmatched
# (README, DDS Security), and the failed attempt alone takes the plant's 30 s startup timeout.
for _ in $(seq 1500); do
  grep -q "walk-launch: t =   [1-9]" "$WORK/walk.txt" && break
  kill -0 "$L" 2>/dev/null || fail "secure walk ended early: $(tail -n 20 "$WORK/walk.txt")"
  sleep 0.1
done
grep -q "walk-launch: t =   [1-9]" "$WORK/walk.txt" ||
  fail "secure walk did not start within 150 s: $(grep -c 'secure matching incomplete' "$WORK/walk.txt") attempts ended by incomplete secure matching; last lines: $(tail -n 12 "$WORK/walk.txt")"
CTL="$BIN/walkctl"
# 1. No credentials at all.
env -u WALK_SECURITY_DIR "$CTL" echo plant/state --domain "$DOMAIN" --count 1 --timeout 3 > "$WORK/anon-echo.txt" 2>&1 &
A1=$!
env -u WALK_SECURITY_DIR "$CTL" push --domain "$DOMAIN" --fraction 0.05 --wait 3 > "$WORK/anon-push.txt" 2>&1 &
A2=$!
# 2. Credentials from another CA (same names, forged authority).
WALK_SECURITY_DIR="$WORK/rogue" "$CTL" echo plant/state --domain "$DOMAIN" --count 1 --timeout 3 > "$WORK/rogue-echo.txt" 2>&1 &
A3=$!
WALK_SECURITY_DIR="$WORK/rogue" "$CTL" push --domain "$DOMAIN" --fraction 0.05 --wait 3 > "$WORK/rogue-push.txt" 2>&1 &
A4=$!
# 3. A valid identity (the planner's) without the permission to write perturbations.
WALK_SECURITY_DIR="$WORK/sec" WALK_SECURITY_IDENTITY=walk-planner "$CTL" push --domain "$DOMAIN" --fraction 0.05 \
  --wait 3 > "$WORK/planner-push.txt" 2>&1 &
A5=$!
PIDS+=("$A1" "$A2" "$A3" "$A4" "$A5")
wait "$A1"; R1=$?; wait "$A2"; R2=$?; wait "$A3"; R3=$?; wait "$A4"; R4=$?; wait "$A5"; R5=$?
# 4. The control: walkctl with its own identity reads the state and pushes.
# Fast DDS 2.9.1 now and then leaves a secure reader/writer pair unmatched for good (README,
# DDS Security): a second participant is then tried, once, and the retry is reported. A push is
# retried only when it found no reader (nothing was written).
RETRIES=0
for attempt in 1 2; do
  WALK_SECURITY_DIR="$WORK/sec" "$CTL" echo plant/state --domain "$DOMAIN" --count 3 --timeout 10 > "$WORK/ok-echo.txt" 2>&1
  R6=$?
  [ $R6 = 3 ] && grep -q "no writer on 'plant/state'" "$WORK/ok-echo.txt" && [ $attempt = 1 ] || break
  cp "$WORK/ok-echo.txt" "$WORK/ok-echo-attempt1.txt"; RETRIES=$((RETRIES + 1))
done
for attempt in 1 2; do
  WALK_SECURITY_DIR="$WORK/sec" "$CTL" push --domain "$DOMAIN" --fraction 0.02 --wait 10 > "$WORK/ok-push.txt" 2>&1
  R7=$?
  [ $R7 = 2 ] && grep -q "no reader of 'injector/perturbation' matched" "$WORK/ok-push.txt" && [ $attempt = 1 ] || break
  cp "$WORK/ok-push.txt" "$WORK/ok-push-attempt1.txt"; RETRIES=$((RETRIES + 1))
done
kill -0 "$L" 2>/dev/null || fail "the walk ended before the intruders were done (too slow a machine?): $(tail -n 5 "$WORK/walk.txt")"
# A stuck process at the end: its threads, for the report.
for _ in $(seq 150); do grep -q "ticks in" "$WORK/walk/logs/walk-lipm-plant.log" 2>/dev/null && break; sleep 0.1; done
sleep 5
PLANT=$(awk '$1=="walk-lipm-plant"{print $2}' "$WORK/walk/pids.txt")
if kill -0 "$PLANT" 2>/dev/null && command -v gdb >/dev/null; then
  gdb -p "$PLANT" -batch -ex "thread apply all bt 15" > "$WORK/plant-stuck-threads.txt" 2>&1
fi
wait "$L"; RC=$?
# The paced lockstep walk survives whatever the load, intruders or not.
[ $RC = 0 ] || fail "secure walk exit $RC: $(grep -v '^{' "$WORK/walk.txt" | tail -n 20)"

[ $R1 = 3 ] && grep -q "no writer on 'plant/state'" "$WORK/anon-echo.txt" \
  || fail "no credentials: echo plant/state exit $R1 (expected 3, no writer): $(head -c 600 "$WORK/anon-echo.txt")"
[ $R2 = 2 ] && grep -q "no reader of 'injector/perturbation' matched" "$WORK/anon-push.txt" \
  || fail "no credentials: push exit $R2 (expected 2, no reader): $(head -c 600 "$WORK/anon-push.txt")"
[ $R3 = 3 ] || fail "rogue CA: echo plant/state exit $R3 (expected 3): $(head -c 600 "$WORK/rogue-echo.txt")"
[ $R4 = 2 ] || fail "rogue CA: push exit $R4 (expected 2): $(head -c 600 "$WORK/rogue-push.txt")"
[ $R5 = 1 ] && grep -q "injector/perturbation topic not found in allow rule" "$WORK/planner-push.txt" \
  && grep -q "cannot create writer" "$WORK/planner-push.txt" \
  || fail "planner identity: push exit $R5 (expected 1, refused by access control): $(head -c 800 "$WORK/planner-push.txt")"
[ $R6 = 0 ] && [ "$(grep -c '"tick"' "$WORK/ok-echo.txt")" -ge 3 ] \
  || fail "authorized walkctl: echo exit $R6: $(head -c 600 "$WORK/ok-echo.txt")"
[ $R7 = 0 ] || fail "authorized walkctl: push exit $R7: $(head -c 600 "$WORK/ok-push.txt")"

# Only the authorized push reached the plant. The recorder subscribes to a topic when it discovers
# a writer, so a walkctl that leaves quickly may be gone before it is recorded: at most that one.
grep -qE "(^|[^0-9])1 perturbations applied" "$WORK/walk/logs/walk-lipm-plant.log" \
  || fail "plant: expected exactly 1 perturbation applied: $(tail -n 3 "$WORK/walk/logs/walk-lipm-plant.log")"
# Distinct ids count (a writer's kept history can deliver a sample again).
"$BIN/walk-report" "$WORK"/walk/*.mcap --csv "$WORK/walk-csv" > /dev/null 2>&1 || fail "walk-report on the recording"
python3 - "$WORK/walk-csv/injector_perturbation.csv" <<'PY' || fail "recording: more than the authorized push"
import csv, os, sys
ids = set()
if os.path.exists(sys.argv[1]):
    with open(sys.argv[1]) as f:
        ids = {row["id"] for row in csv.DictReader(f)}
assert len(ids) <= 1, ids
PY
echo "OK: no credentials and a foreign CA saw no plant/state and reached no reader; the planner's identity was refused the perturbation writer; walkctl read and pushed ($RETRIES retried after an unmatched secure pair); exactly 1 perturbation applied"
