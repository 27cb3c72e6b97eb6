#!/usr/bin/env bash
# Runs one libFuzzer target for a bounded time on a fresh corpus grown from seeds.
#   run_fuzz.sh FUZZER WORKDIR SECONDS [--seeds DIR...] [--make-seeds GENERATOR IDL] [--dict FILE]
# Exit 0 if the target survived; 1 with the crashing input (hex, first 512 bytes) otherwise.
set -euo pipefail
fuzzer="$1"; work="$2"; seconds="$3"; shift 3
seed_dirs=(); gen=""; idl=""; dict=""
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) shift; while [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; do seed_dirs+=("$1"); shift; done; continue ;;
    --make-seeds) gen="$2"; idl="$3"; shift 2 ;;
    --dict) dict="$2"; shift ;;
    *) echo "run_fuzz.sh: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
if [ ! -x "$fuzzer" ]; then
  echo "run_fuzz.sh: $fuzzer not built" >&2
  exit 2
fi
rm -rf "$work"
mkdir -p "$work/corpus" "$work/seeds" "$work/artifacts"
for d in "${seed_dirs[@]}"; do
  [ -d "$d" ] && find "$d" -maxdepth 1 -type f -exec cp {} "$work/seeds/" \;
done
if [ -n "$gen" ]; then
  "$gen" "$idl" "$work/seeds"
fi
n_seeds=$(find "$work/seeds" -type f | wc -l)
echo "fuzzing $(basename "$fuzzer") for ${seconds} s from $n_seeds seeds"
args=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
      -artifact_prefix="$work/artifacts/")
[ -n "$dict" ] && args+=(-dict="$dict")
set +e
"$fuzzer" "${args[@]}" "$work/corpus" "$work/seeds" > "$work/fuzz.log" 2>&1
rc=$?
set -e
grep -E "^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss_mb)|Done [0-9]+ runs" "$work/fuzz.log" || true
if [ $rc -ne 0 ]; then
  echo "$(basename "$fuzzer") FAILED (exit $rc):"
  grep -v "^#[0-9]" "$work/fuzz.log" | tail -60
  for a in "$work"/artifacts/*; do
    [ -f "$a" ] || continue
    echo "input $a:"
    head -c 512 "$a" | od -A d -t x1z | head -40
  done
  exit 1
fi
echo "corpus: $(find "$work/corpus" -type f | wc -l) inputs"
