#!/usr/bin/env bash
# Does the live Foxglove bridge slow the 1 kHz loop? Lockstep wall time per tick of one walk in
# five set-ups, interleaved, RUNS times each:
#   none  no bridge
#   idle  walk-launch --foxglove 0, no client
#   view  walk-launch --foxglove 0 and a client of the 3D scene and the CoM state only (viz/scene,
#         viz/tf, estimator/com_state), as a Foxglove layout with a 3D panel and a plot
#   fast  walk-launch --foxglove 0 and a client that subscribes to every channel and reads all
#   slow  walk-launch --foxglove 0, a client that subscribes to every channel and stops reading,
#         and a client that subscribes to every channel and disconnects mid-run three times
# (Foxglove's own client, @foxglove/ws-protocol, in node, under nice 19 like the bridge.)
#   deploy/foxglove/bench-bridge.sh [RUNS] [SCENARIO]   (default 3, deploy/scenarios/robot-canonical-qp.yaml)
# Prints each run (walk-plant's "N ticks in S s wall") and the medians. Output under out/bench-bridge-<time>/.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BIN="${WALK_BUILD_DIR:-$ROOT/build}/bin"
if [ "${1:-}" = "-h" ] || [ "${1:-}" = "--help" ]; then sed -n '2,13p' "$0"; exit 0; fi
RUNS="${1:-3}"
SCEN="${2:-$ROOT/deploy/scenarios/robot-canonical-qp.yaml}"
[[ "$RUNS" =~ ^[1-9][0-9]*$ ]] || { echo "bench-bridge.sh: RUNS must be a positive integer, got '$RUNS'" >&2; exit 2; }
[ -x "$BIN/walk-launch" ] || { echo "bench-bridge.sh: $BIN/walk-launch not found: run deploy/build.sh first" >&2; exit 2; }
OUT="$ROOT/out/bench-bridge-$(date +%Y%m%d-%H%M%S)"
SRC="$ROOT/tests/integration/foxglove_live"
WORK="${WALK_BUILD_DIR:-$ROOT/build}/foxglove-npm"
source "$SRC/npm_setup.sh"
mkdir -p "$OUT"
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null; done; for p in "${PIDS[@]}"; do wait "$p" 2>/dev/null; done; }
trap cleanup EXIT
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
run() {  # run SETUP I
  local setup=$1 i=$2 d="$OUT/$1-$2" L rc=0 args=()
  [ "$setup" != none ] && args=(--foxglove 0)
  "$BIN/walk-launch" "$SCEN" --bin "$BIN" --out "$d" "${args[@]}" > "$d.txt" 2>&1 &
  L=$!
  PIDS=("$L")
  if [ "$setup" != none ]; then
    if bridge_port "$d/logs/walk-foxglove-bridge.log" "$L"; then
      if [ "$setup" = idle ]; then
        :
      elif [ "$setup" = view ]; then
        nice -n 19 node "$SRC/clients.js" view "$PORT" viz/scene,viz/tf,estimator/com_state > "$d.view.out" 2>&1 &
        PIDS+=($!)
      elif [ "$setup" = fast ]; then
        nice -n 19 node "$SRC/clients.js" fast "$PORT" > "$d.fast.out" 2>&1 & PIDS+=($!)
      else
        nice -n 19 node "$SRC/clients.js" slow "$PORT" > "$d.slow.out" 2>&1 & PIDS+=($!)
        nice -n 19 node "$SRC/clients.js" drop "$PORT" 2000 3 > "$d.drop.out" 2>&1 & PIDS+=($!)
      fi
    fi
  fi
  wait "$L" || rc=$?
  sleep 1
  cleanup
  PIDS=()
  local line us
  line=$(grep -o '[0-9]* ticks in [0-9.]* s wall' "$d/logs/walk-plant.log" | tail -1)
  us=$(echo "$line" | awk '{printf "%.1f", 1e6 * $4 / $1}')
  echo "$us" >> "$OUT/$setup.us"
  local extra=""
  [ -f "$d/logs/walk-foxglove-bridge.log" ] && extra=$(grep "connections, .* messages sent" "$d/logs/walk-foxglove-bridge.log" | tail -1 | sed 's/^walk-foxglove-bridge: //')
  printf "%-5s %2d  %-32s %8s us/tick  exit %s  load %s  %s\n" "$setup" "$i" "$line" "$us" "$rc" \
    "$(cut -d' ' -f1 /proc/loadavg)" "$extra"
}
echo "setup run  walk-plant                      per tick"
for i in $(seq "$RUNS"); do
  for setup in none idle view fast slow; do run "$setup" "$i"; done
done
echo "medians (us per tick): none $(median < "$OUT/none.us"), idle bridge $(median < "$OUT/idle.us"), scene and CoM client $(median < "$OUT/view.us"), fast client $(median < "$OUT/fast.us"), slow + disconnecting clients $(median < "$OUT/slow.us")"
echo "output: $OUT"
