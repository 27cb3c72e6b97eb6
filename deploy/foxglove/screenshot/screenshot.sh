#!/usr/bin/env bash
# Screenshot of Foxglove showing a pushed walk: a recording of deploy/scenarios/main.yaml (the
# robot, a 2% side push at 2.5 s) opened with deploy/foxglove/walk-layout.json in Foxglove Studio
# 1.48 (the open-source web app, prebuilt in npm @foxglove/studio-base), seeked to the push, taken
# 1600x1000 by Debian's chromium (headless, through puppeteer-core).
#   deploy/foxglove/screenshot/screenshot.sh [--run DIR] [--work DIR] [--out PNG]
#     --run DIR   reuse DIR/run.mcap (default: a new run of main.yaml into WORK/run)
#     --work DIR  npm packages, the converted recording, logs (default: out/foxglove-screenshot)
#     --out PNG   the screenshot (default: WORK/foxglove-pushed-walk.png; the README's is
#                 deploy/foxglove/foxglove-pushed-walk.png)
# Needs root (a network namespace), node and npm. Installs chromium (apt) and the npm packages
# below if missing. The web server and chromium run in a network namespace with loopback only:
# the app and the browser cannot reach anything outside this machine. Everything started here is
# stopped on exit (by pid) and the namespace removed.
# Foxglove 1.48 reads CDR messages with ros2msg/ros2idl schemas only (omgidl came in later
# versions, not on npm), so the recording is first copied with its schemas rewritten
# (convert-mcap.js); the message bytes are the recorder's.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
HERE="$ROOT/deploy/foxglove/screenshot"
RUN="" WORK="$ROOT/out/foxglove-screenshot" OUT=""
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    --run) RUN="${2:?--run needs a folder}"; shift 2 ;;
    --work) WORK="${2:?--work needs a folder}"; shift 2 ;;
    --out) OUT="${2:?--out needs a file name}"; shift 2 ;;
    *) echo "screenshot.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ "$(id -u)" = 0 ] || { echo "screenshot.sh: needs root (ip netns)" >&2; exit 2; }
command -v node >/dev/null && command -v npm >/dev/null || { echo "screenshot.sh: needs node and npm" >&2; exit 2; }
mkdir -p "$WORK/www"
WORK="$(cd "$WORK" && pwd)"
OUT="${OUT:-$WORK/foxglove-pushed-walk.png}"
NS="walk-fgshot-$$" PORT=8080

# 1. Install: chromium from Debian, the npm packages at exact versions, no browser download.
command -v chromium >/dev/null || apt-get install -y chromium
if [ ! -d "$WORK/node_modules/@foxglove/studio-base/assets" ]; then
  echo '{ "name": "walk-foxglove-screenshot", "private": true, "version": "0.0.0" }' > "$WORK/package.json"
  (cd "$WORK" && PUPPETEER_SKIP_DOWNLOAD=1 npm install --ignore-scripts --no-audit --no-fund \
    @foxglove/studio-base@1.48.0 react@17.0.2 react-dom@17.0.2 puppeteer-core@24.43.1 \
    @mcap/core@2.2.2 @foxglove/rosmsg@4.2.1 @foxglove/rosmsg2-serialization@2.0.2)
fi
export NODE_PATH="$WORK/node_modules"

# 2. The recording: a pushed walk, unless one is given.
if [ -z "$RUN" ]; then
  RUN="$WORK/run"
  [ -f "$RUN/run.mcap" ] || "$ROOT/deploy/launch.sh" "$ROOT/deploy/scenarios/main.yaml" --out "$RUN"
fi
[ -f "$RUN/run.mcap" ] || { echo "screenshot.sh: no $RUN/run.mcap" >&2; exit 2; }

# 3. The copy for Foxglove 1.48, checked by decoding every channel; the push's moment.
cp "$HERE/www/index.html" "$HERE/www/main.js" "$WORK/www/"
cp "$ROOT/deploy/foxglove/walk-layout.json" "$WORK/www/walk-layout.json"
node "$HERE/convert-mcap.js" "$RUN/run.mcap" "$WORK/www/recording.mcap"
node "$HERE/check-decode.js" "$WORK/www/recording.mcap" > "$WORK/check-decode.txt"
TIME=$(node "$HERE/push-time.js" "$WORK/www/recording.mcap" |
  node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>console.log(JSON.parse(s).arrow))')
echo "screenshot.sh: seeking to $TIME (the first viz/scene frame with the push arrow)"

# 4. A loopback-only namespace, the server, chromium; cleanup of what was started here.
SERVER_PID=""
cleanup() {
  if [ -n "$SERVER_PID" ]; then kill "$SERVER_PID" 2>/dev/null || true; wait "$SERVER_PID" 2>/dev/null || true; fi
  ip netns del "$NS" 2>/dev/null || true
}
trap cleanup EXIT
trap 'exit 130' INT TERM
ip netns add "$NS"
ip netns exec "$NS" ip link set lo up
ip netns exec "$NS" node "$HERE/server.js" "$PORT" "$WORK" > "$WORK/server.log" 2>&1 &
SERVER_PID=$!
for _ in $(seq 50); do
  ip netns exec "$NS" curl -sf -o /dev/null "http://127.0.0.1:$PORT/index.html" && break
  sleep 0.2
done
enc() { node -e 'console.log(encodeURIComponent(process.argv[1]))' "$1"; }
URL="http://127.0.0.1:$PORT/index.html?ds=remote-file&ds.url=$(enc "http://127.0.0.1:$PORT/recording.mcap")&layoutId=walk-layout&time=$(enc "$TIME")"
ip netns exec "$NS" node "$HERE/shot.js" "$URL" "$OUT" 30
echo "screenshot.sh: wrote $OUT (and ${OUT%.png}-sidebar.png, with the data source's sidebar)"
