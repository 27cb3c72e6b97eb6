#!/usr/bin/env bash
# Runs one libFuzzer target: first on every regression input (inputs that crashed it once: each
# must now pass), then a fixed number of runs from a fixed random seed over a fresh corpus grown
# from the committed seeds, so that every CI run executes the same inputs; optionally a longer
# time-bounded run from a random seed.
#   run_fuzz.sh FUZZER WORKDIR RUNS [--seeds DIR...] [--regressions DIR...]
#               [--make-regression GENERATOR ARG] [--dict FILE] [--seconds S]
# Exit 0 if the target survived; 1 with the crashing input (hex, first 512 bytes) otherwise.
set -euo pipefail
fuzzer="$1"; work="$2"; runs="$3"; shift 3
seed_dirs=(); regression_dirs=(); gen=""; gen_arg=""; dict=""; seconds=0
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) shift; while [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; do seed_dirs+=("$1"); shift; done; continue ;;
    --regressions) shift; while [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; do regression_dirs+=("$1"); shift; done; continue ;;
    --make-regression) gen="$2"; gen_arg="$3"; shift 2 ;;
    --dict) dict="$2"; shift ;;
    --seconds) seconds="$2"; shift ;;
    *) echo "run_fuzz.sh: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
if [ ! -x "$fuzzer" ]; then
  echo "run_fuzz.sh: $fuzzer not built" >&2
  exit 2
fi
rm -rf "$work"
mkdir -p "$work/corpus" "$work/seeds" "$work/regressions" "$work/artifacts"
for d in "${seed_dirs[@]}"; do
  [ -d "$d" ] && find "$d" -maxdepth 1 -type f -exec cp {} "$work/seeds/" \;
done
for d in "${regression_dirs[@]}"; do
  [ -d "$d" ] && find "$d" -maxdepth 1 -type f -exec cp {} "$work/regressions/" \;
done
# A regression input too large to keep in the tree is written by its generator, always the same.
if [ -n "$gen" ]; then "$gen" "$gen_arg" "$work/regressions"; fi
name=$(basename "$fuzzer")
report() {  # report RC LOG
  echo "$name FAILED (exit $1):"
  grep -v "^#[0-9]" "$2" | tail -60
  for a in "$work"/artifacts/*; do
    [ -f "$a" ] || continue
    echo "input $a:"
    head -c 512 "$a" | od -A d -t x1z | head -40
  done
  exit 1
}
n_reg=$(find "$work/regressions" -type f | wc -l)
n_seeds=$(find "$work/seeds" -type f | wc -l)
[ "$n_seeds" -gt 0 ] || { echo "run_fuzz.sh: no seed inputs" >&2; exit 2; }
common=(-timeout=10 -rss_limit_mb=2048 -artifact_prefix="$work/artifacts/")
[ -n "$dict" ] && common+=(-dict="$dict")
# The same inputs every run: libFuzzer's seed fixed, no periodic corpus reload (a timer), and
# address-space randomization off (coverage of the targets depends on addresses otherwise:
# measured, two runs from seed 1 diverged after 128 inputs with it, none without).
fixed=(-seed=1 -reload=0)
norand=()
if setarch "$(uname -m)" -R true 2>/dev/null; then
  norand=(setarch "$(uname -m)" -R)
else
  echo "$name: setarch -R unavailable: address-space randomization stays on, the runs may differ"
fi
set +e
if [ "$n_reg" -gt 0 ]; then
  # Given files, libFuzzer runs each once.
  "$fuzzer" "${common[@]}" "$work"/regressions/* > "$work/regressions.log" 2>&1
  rc=$?
  [ $rc -eq 0 ] || { set -e; report $rc "$work/regressions.log"; }
fi
echo "$name: $n_reg regression inputs pass"
echo "$name: $runs runs from seed 1 over $n_seeds committed seeds"
"${norand[@]}" "$fuzzer" "${common[@]}" "${fixed[@]}" -runs="$runs" -print_final_stats=1 "$work/corpus" "$work/seeds" \
  > "$work/fuzz.log" 2>&1
rc=$?
[ $rc -eq 0 ] || { set -e; report $rc "$work/fuzz.log"; }
grep -E "^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss_mb)|Done [0-9]+ runs" "$work/fuzz.log" || true
echo "corpus: $(find "$work/corpus" -type f | wc -l) inputs, digest $(ls "$work/corpus" | sort | md5sum | cut -c1-12) (the same every run)"
if [ "$seconds" -gt 0 ]; then
  echo "$name: $seconds s more from a random seed"
  "$fuzzer" "${common[@]}" -max_total_time="$seconds" -print_final_stats=1 "$work/corpus" > "$work/long.log" 2>&1
  rc=$?
  [ $rc -eq 0 ] || { set -e; report $rc "$work/long.log"; }
  grep -E "Done [0-9]+ runs|stat::number_of_executed_units" "$work/long.log" || true
fi
