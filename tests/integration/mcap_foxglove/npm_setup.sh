# Sourced by the Foxglove decoder tests: installs @mcap/core and @foxglove/omgidl-serialization
# (package.json in $SRC) into $WORK/npm once, and sets NPM_DIR. Exits 77 (skipped) only if npm or
# node are missing, 1 if the install fails.
if ! command -v npm >/dev/null || ! command -v node >/dev/null; then
  echo "SKIP: npm or node not installed; cannot run Foxglove's MCAP decoders"
  exit 77
fi
mkdir -p "$WORK"
NPM_DIR="$WORK/npm"
if [ ! -d "$NPM_DIR/node_modules/@foxglove/omgidl-serialization" ]; then
  mkdir -p "$NPM_DIR"
  cp "$SRC/package.json" "$NPM_DIR/package.json"
  (cd "$NPM_DIR" && timeout 300 npm install --no-audit --no-fund --prefix "$NPM_DIR") || {
    echo "FAIL: npm install of @mcap/core / @foxglove/omgidl-serialization failed"; exit 1; }
fi
