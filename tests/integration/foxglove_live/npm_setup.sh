# Sourced by the live bridge tests: installs Foxglove's WebSocket client and OMG IDL decoders
# (package.json in $SRC) into $WORK/npm once from the npm registry, and sets NPM_DIR. Node and
# npm are part of the project's dependencies (deploy/install-deps.sh): missing, the test fails.
: "${WORK:?npm_setup.sh needs WORK, the work folder}" "${SRC:?npm_setup.sh needs SRC, the folder of package.json}"
for c in node npm; do
  command -v "$c" >/dev/null || { echo "FAIL: $c not installed (deploy/install-deps.sh installs it)"; exit 1; }
done
mkdir -p "$WORK"
NPM_DIR="$WORK/npm"
if [ ! -d "$NPM_DIR/node_modules/@foxglove/ws-protocol" ] || ! cmp -s "$SRC/package.json" "$NPM_DIR/package.json"; then
  rm -rf "$NPM_DIR"
  mkdir -p "$NPM_DIR"
  cp "$SRC/package.json" "$NPM_DIR/package.json"
  (cd "$NPM_DIR" && timeout 300 npm install --no-audit --no-fund --prefix "$NPM_DIR") || {
    echo "FAIL: npm install of @foxglove/ws-protocol, ws, @foxglove/omgidl-* failed"; exit 1; }
fi
export NODE_PATH="$NPM_DIR/node_modules"

# bridge_port LOG PID: waits (up to 60 s, while PID lives) for walk-foxglove-bridge's
# "listening on ws://ADDR:PORT" line in LOG and sets PORT.
bridge_port() {
  local log=$1 pid=$2 i
  PORT=""
  for i in $(seq 1 600); do
    if [ -f "$log" ]; then
      PORT=$(sed -n 's/.*listening on ws:\/\/[0-9.]*:\([0-9]*\).*/\1/p' "$log" | head -1)
      [ -n "$PORT" ] && return 0
    fi
    kill -0 "$pid" 2>/dev/null || return 1
    sleep 0.1
  done
  return 1
}
