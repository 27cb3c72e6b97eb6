#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the canonical walk and writes the
# recordings, summaries and figures into an output folder named at the end.
#   deploy/run.sh [--out DIR]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT="$2"; shift ;;
    -h|--help) sed -n '2,4p' "$0"; exit 0 ;;
    *) echo "run.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
"$ROOT/deploy/install-deps.sh"
"$ROOT/deploy/build.sh"
BIN="${WALK_BUILD_DIR:-$ROOT/build}/bin"
OUT="${OUT:-$ROOT/out/run-$(date +%Y%m%d-%H%M%S)}"
mkdir -p "$OUT"

echo "== LIPM: the paper's figures on the cart-table model (walk-lipm)"
lipm() {  # name, args...
  local name="$1"; shift
  "$BIN/walk-lipm" "$@" --csv "$OUT/$name.csv" --plot "$OUT/$name.png" | tail -n 1 > "$OUT/$name.json"
  printf '  %-28s %s\n' "$name" "$(cat "$OUT/$name.json")"
}
lipm fig1-lipm-preview       --scheme preview --T 0.005 --N 300 --inset 0
lipm fig7-lipm-qp            --scheme qp --T 0.1 --N 16
lipm fig5-lipm-tracking-4pct --scheme tracking --push-fraction 0.04 --inset 0
lipm fig6-lipm-preview-20pct --scheme preview --push-fraction 0.20
lipm fig8-lipm-qp-33pct      --scheme qp --push-fraction 0.33
"$BIN/walk-lipm" --stability-sweep > "$OUT/stability-sweep.txt"
"$BIN/walk-lipm" --push-sweep "$OUT" 2>/dev/null > /dev/null
echo "  LIPM push sweep            $OUT/lipm-sweep.md"
echo "  stability sweep            $OUT/stability-sweep.txt"

MAIN="${WALK_MAIN_SCENARIO:-$ROOT/deploy/scenarios/main.yaml}"
[ -f "$MAIN" ] || MAIN="$ROOT/deploy/scenarios/canonical-qp.yaml"
echo "== Full system over DDS: $(basename "$MAIN") (every service its own process)"
rc=0
"$ROOT/deploy/launch.sh" "$MAIN" --out "$OUT/system" > /dev/null || rc=$?
case $rc in
  0) echo "  survived: recording $OUT/system/run.mcap, summary $OUT/system/summary.json, figure $OUT/system/run.png" ;;
  4) echo "  the walk did not survive (see $OUT/system/summary.json)" ;;
  *) echo "  the run failed (exit $rc): logs in $OUT/system/logs" ;;
esac
if [ -f "$OUT/system/run.mcap" ]; then
  "$BIN/walk-report" "$OUT/system/run.mcap" --json "$OUT/system/report.json" > "$OUT/system/report.txt" 2>&1 || true
  echo "  pipeline report            $OUT/system/report.txt"
  if "$BIN/walk-viz-render" "$OUT/system/run.mcap" --png "$OUT/system/scene-top.png" > /dev/null 2>&1; then
    echo "  3D scene, top views        $OUT/system/scene-top.png (open run.mcap in Foxglove with deploy/foxglove/walk-layout.json)"
  fi
fi
echo "== The paper's pushes on the robot, side by side with the LIPM (deploy/figures.sh)"
"$ROOT/deploy/figures.sh" --out "$OUT/figures" --bin "$BIN" || echo "  figures.sh failed (see above)"
echo "run: results in $OUT"
exit $rc
