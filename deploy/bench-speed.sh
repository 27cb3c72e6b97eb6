#!/usr/bin/env bash
# Speed of the closed loop on the robot, every process, recorder on (the issue's goals: the closed
# loop in lockstep >= 1.5x real time, the plant alone >= 3x), and the real-time mode's late ticks.
#   deploy/bench-speed.sh [RUNS]     RUNS lockstep walks per scheme (default 3), then one real-time
#                                    walk per scheme; prints each run and the medians.
# Reads what walk-plant prints at the end of a run. Output folders under out/bench-speed-<time>/.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN="${WALK_BUILD_DIR:-$ROOT/build}/bin"
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then sed -n '2,6p' "$0"; exit 0; fi
RUNS="${1:-3}"
[[ "$RUNS" =~ ^[1-9][0-9]*$ ]] || { echo "bench-speed.sh: RUNS must be a positive integer, got '$RUNS'" >&2; exit 2; }
[ -x "$BIN/walk-launch" ] || { echo "bench-speed.sh: $BIN/walk-launch not found: run deploy/build.sh first" >&2; exit 2; }
OUT="$ROOT/out/bench-speed-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$OUT"
field() {  # field LOG WORDS_BEFORE: the number in walk-plant's summary line just before WORDS
  sed -n "s/.* \([0-9.]*\) $2.*/\1/p" "$1" | tail -n 1
}
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
echo "scheme    mode      run  closed-loop-x-real-time  plant-alone-x-real-time  late-ticks  survived"
for scheme in tracking preview qp; do
  : > "$OUT/$scheme.rtf"; : > "$OUT/$scheme.plant"
  for i in $(seq "$RUNS"); do
    d="$OUT/$scheme-lockstep-$i"
    rc=0; "$BIN/walk-launch" "$ROOT/deploy/scenarios/robot-canonical-$scheme.yaml" --bin "$BIN" --out "$d" \
      > "$d.txt" 2>&1 || rc=$?
    log="$d/logs/walk-plant.log"
    rtf=$(sed -n 's/.*real-time factor \([0-9.]*\),.*/\1/p' "$log" | tail -n 1)
    pl=$(field "$log" "x real time")
    echo "$rtf" >> "$OUT/$scheme.rtf"; echo "$pl" >> "$OUT/$scheme.plant"
    printf "%-9s %-9s %3d  %23s  %23s  %10s  %s\n" "$scheme" lockstep "$i" "$rtf" "$pl" - "$([ $rc = 0 ] && echo yes || echo "no ($rc)")"
  done
  d="$OUT/$scheme-realtime"
  rc=0; "$BIN/walk-launch" "$ROOT/deploy/scenarios/robot-canonical-$scheme.yaml" --bin "$BIN" --out "$d" --realtime \
    > "$d.txt" 2>&1 || rc=$?
  log="$d/logs/walk-plant.log"
  printf "%-9s %-9s %3d  %23s  %23s  %10s  %s\n" "$scheme" realtime 1 \
    "$(sed -n 's/.*real-time factor \([0-9.]*\),.*/\1/p' "$log" | tail -n 1)" "$(field "$log" "x real time")" \
    "$(field "$log" "missed deadlines")" "$([ $rc = 0 ] && echo yes || echo "no ($rc)")"
done
echo
echo "medians over $RUNS lockstep runs (goals: closed loop >= 1.5, plant alone >= 3):"
for scheme in tracking preview qp; do
  printf "  %-9s closed loop %sx real time, plant alone %sx\n" "$scheme" "$(median < "$OUT/$scheme.rtf")" \
    "$(median < "$OUT/$scheme.plant")"
done
echo "runs in $OUT"
