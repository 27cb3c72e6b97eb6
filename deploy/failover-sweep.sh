#!/usr/bin/env bash
# Hot-standby failover at many moments of the main scenario (the canonical walk on the robot with
# the push at 2.5 s): for each kill time T the primary walk-mpc SIGKILLs itself at plant time T
# and the standby (lower ownership strength) must take over; prints, per T, whether the robot
# survived, the steps done, the failover (the longest wall-clock wait between two new plan ticks
# within 10 ms of plant time of T, from the recording) and the run's longest such wait anywhere.
#   deploy/failover-sweep.sh [--realtime] [--scenario FILE] [--out DIR] [T ...]
#     T: kill times in s of plant time (default 0.5 1.0 ... 9.5 and 2.55, 50 ms after the push)
# Needs a build (deploy/build.sh). Output folders DIR/T/ (default out/failover-<time>/).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN="${WALK_BUILD_DIR:-$ROOT/build}/bin"
SCENARIO="$ROOT/deploy/scenarios/main.yaml"
OUT=""
MODE=()
TIMES=()
while [ $# -gt 0 ]; do
  case "$1" in
    --realtime) MODE=(--realtime) ;;
    --scenario) SCENARIO="$2"; shift ;;
    --out) OUT="$2"; shift ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    -*) echo "failover-sweep.sh: unknown option $1" >&2; exit 2 ;;
    *)
      [[ "$1" =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "failover-sweep.sh: a kill time is a number of seconds >= 0, got '$1'" >&2; exit 2; }
      TIMES+=("$1") ;;
  esac
  shift
done
[ -x "$BIN/walk-launch" ] || { echo "failover-sweep.sh: $BIN/walk-launch not found: run deploy/build.sh first" >&2; exit 2; }
[ -f "$SCENARIO" ] || { echo "failover-sweep.sh: scenario $SCENARIO not found" >&2; exit 2; }
if [ ${#TIMES[@]} -eq 0 ]; then TIMES=(0.5 1.0 1.5 2.0 2.5 2.55 3.0 3.5 4.0 4.5 5.0 5.5 6.0 6.5 7.0 7.5 8.0 8.5 9.0 9.5); fi
OUT="${OUT:-$ROOT/out/failover-$(date +%Y%m%d-%H%M%S)}"
mkdir -p "$OUT"
CHILD=0
trap '[ "$CHILD" -gt 0 ] && kill -TERM "$CHILD" 2>/dev/null; wait 2>/dev/null; exit 130' INT TERM

echo "scenario $SCENARIO${MODE:+ (real time)}; ${#TIMES[@]} kill times; output $OUT"
printf "%8s  %-8s  %5s  %12s  %16s  %s\n" kill-at survived steps failover-ms longest-wait-ms "(after t)"
survived=0
for T in "${TIMES[@]}"; do
  d="$OUT/$T"
  rc=0
  "$BIN/walk-launch" "$SCENARIO" --bin "$BIN" --out "$d" --standby --mpc-die-at "$T" "${MODE[@]}" > "$d.txt" 2>&1 &
  CHILD=$!
  wait "$CHILD" || rc=$?
  CHILD=0
  [ "$rc" = 0 ] && survived=$((survived + 1))
  python3 - "$d" "$rc" "$T" <<'PY'
import json, sys, os
d, rc, T = sys.argv[1], int(sys.argv[2]), sys.argv[3]
steps, fo, gap, after = "-", "-", "-", "-"
try:
    r = json.load(open(os.path.join(d, "robot_summary.json")))
    steps = "%d/%d" % (r.get("steps_done", 0), r.get("steps_planned", 0))
except (OSError, ValueError):
    pass
try:
    s = json.load(open(os.path.join(d, "summary.json")))
    fo = "%.1f" % s["failover_ms"] if "failover_ms" in s else "-"
    p = s["ticks"]["mpc/com_plan"]
    gap = "%.1f" % p["max_gap_ms"]
    after = "(%.3f s)" % (p["max_gap_after_tick"] * 0.001)
except (OSError, ValueError, KeyError):
    pass
print("%8s  %-8s  %5s  %12s  %16s  %s" % (T, "yes" if rc == 0 else "no (%d)" % rc, steps, fo, gap, after))
PY
done
echo "survived $survived of ${#TIMES[@]}; logs in $OUT/<T>/logs, launcher output in $OUT/<T>.txt"
[ "$survived" = "${#TIMES[@]}" ]
