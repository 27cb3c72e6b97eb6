#!/usr/bin/env bash
# The paper's push figures (Figs. 5, 6, 8, 9) side by side: the LIPM (walk-lipm) next to the
# whole system on the Simbody robot with both perturbation models (deploy/scenarios/robot-fig*),
# two runs at a time, then walk-figures draws DIR/figs-5-6-8-9.png. Fig. 8 for the fourth scheme
# (adaptive) at its limit: DIR/fig8-adaptive-lipm.png (18% toward +y) and
# DIR/fig8-adaptive-robot-{impulse,impactor}.png (10% and 7%), with the walk's feet and the adapted ones.
#   deploy/figures.sh [--out DIR] [--bin BIN]      (builds nothing: run deploy/build.sh first)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN="${WALK_BUILD_DIR:-$ROOT/build}/bin"
OUT=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT="$2"; shift ;;
    --bin) BIN="$2"; shift ;;
    -h|--help) sed -n '2,7p' "$0"; exit 0 ;;
    *) echo "figures.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
[ -x "$BIN/walk-figures" ] || { echo "figures.sh: $BIN/walk-figures not found: run deploy/build.sh" >&2; exit 2; }
OUT="${OUT:-$ROOT/out/figures-$(date +%Y%m%d-%H%M%S)}"
mkdir -p "$OUT"

echo "== LIPM (walk-lipm, fixed footsteps)"
"$BIN/walk-lipm" --scheme tracking --push-fraction 0.04 --inset 0 --csv "$OUT/fig5-lipm.csv" > /dev/null
"$BIN/walk-lipm" --scheme preview --push-fraction 0.20 --csv "$OUT/fig6-lipm.csv" > /dev/null
"$BIN/walk-lipm" --scheme qp --push-fraction 0.33 --csv "$OUT/fig8-lipm.csv" > /dev/null
# The fourth scheme 1 point below its LIPM limit toward +y (18.9%, README).
"$BIN/walk-lipm" --scheme adaptive --push-fraction 0.18 --csv "$OUT/fig8-adaptive-lipm.csv" \
  --plot "$OUT/fig8-adaptive-lipm.png" > /dev/null

echo "== robot (deploy/launch.sh, every service its own process; 2 runs at a time)"
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT INT TERM
runs=(fig5-tracking fig6-preview fig8-qp fig8-adaptive)
i=0
for r in "${runs[@]}"; do
  for m in impulse impactor; do
    fig="${r%%-*}"
    [ "$r" = fig8-adaptive ] && fig=fig8-adaptive
    dir="$OUT/$fig-$m"
    (
      rc=0
      "$BIN/walk-launch" --bin "$BIN" "$ROOT/deploy/scenarios/robot-$r-$m.yaml" --out "$dir" > "$dir.txt" 2>&1 || rc=$?
      case $rc in
        0) verdict="survived" ;;
        4) verdict="fell" ;;
        *) verdict="run failed (exit $rc, $dir.txt)" ;;
      esac
      printf '  %-22s %s\n' "$fig $m" "$verdict"
    ) &
    PIDS+=("$!")
    i=$((i + 1))
    if [ $((i % 2)) = 0 ]; then wait "${PIDS[@]}" 2>/dev/null || true; PIDS=(); fi
  done
done
wait "${PIDS[@]}" 2>/dev/null || true
PIDS=()
"$BIN/walk-figures" --dir "$OUT"
for m in impulse impactor; do
  [ -f "$OUT/fig8-adaptive-$m/run.png" ] && cp "$OUT/fig8-adaptive-$m/run.png" "$OUT/fig8-adaptive-robot-$m.png"
done
echo "figures: results in $OUT"
