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
echo "  stability sweep            $OUT/stability-sweep.txt"

if [ -x "$BIN/walk-launch" ] && [ -f "$ROOT/deploy/launch.sh" ]; then
  echo "== Full system over DDS: $(basename "${WALK_MAIN_SCENARIO:-$ROOT/deploy/scenarios/main.yaml}")"
  "$ROOT/deploy/launch.sh" "${WALK_MAIN_SCENARIO:-$ROOT/deploy/scenarios/main.yaml}" --out "$OUT/system"
fi
echo "run: results in $OUT"
