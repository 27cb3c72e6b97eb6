#!/usr/bin/env bash
# The canonical walk on three emulated hosts (deploy/multihost/run-multihost.sh): completes,
# survives, every plant tick recorded on the recorder host, no multicast on the wire, traffic
# really crossed the switch, and nothing is left behind (namespaces, processes).
# usage: run_test.sh SOURCE_DIR BIN_DIR WORK_DIR
set -u
SRC=$1 BIN=$2 WORK=$3
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
[ "$(id -u)" = 0 ] || skip "needs root for ip netns (uid $(id -u))"
command -v ip >/dev/null || skip "ip (iproute2) not installed"
for t in unshare nsenter fast-discovery-server python3; do command -v $t >/dev/null || skip "$t not installed"; done
PROBE="wmhprobe$$"
ip netns add "$PROBE" 2>/dev/null || skip "ip netns add does not work here"
ip netns del "$PROBE"
rm -rf "$WORK"; mkdir -p "$WORK"

T0=$(date +%s.%N)
WALK_BUILD_DIR="$(dirname "$BIN")" "$SRC/deploy/multihost/run-multihost.sh" "$SRC/deploy/scenarios/canonical-qp.yaml" \
  --out "$WORK/run" --bin "$BIN" --timeout 150 > "$WORK/multihost.txt" 2>&1 &
RUN=$!
wait $RUN; RC=$?
T1=$(date +%s.%N)
cat "$WORK/multihost.txt"
TAG="wmh$RUN"

# Nothing left: namespaces of the run, processes it started.
LEFT_NS=$(ip netns list | awk '{print $1}' | grep "^$TAG-" || true)
if [ -n "$LEFT_NS" ]; then
  for ns in $LEFT_NS; do ip netns del "$ns" 2>/dev/null; done
  fail "namespaces left behind: $LEFT_NS"
fi
[ -s "$WORK/run/pids.txt" ] || fail "no pids.txt"
while read -r name pid; do
  if kill -0 "$pid" 2>/dev/null && [ "$(cat /proc/$pid/comm 2>/dev/null)" != "" ]; then
    kill -KILL "$pid" 2>/dev/null
    fail "$name (pid $pid) still running after the script ended"
  fi
done < "$WORK/run/pids.txt"
[ $RC = 0 ] || fail "run-multihost.sh exit code $RC"

python3 - "$WORK/run" <<'PY' || fail "checks on the recording and the network"
import json, sys
out = sys.argv[1]
s = json.load(open(out + "/summary.json"))
assert s["survived"], s["reason"]
assert not s["truncated"]
for t in ("plant/state", "plant/ground_truth", "estimator/com_state"):
    c = s["ticks"][t]
    assert (c["first"], c["last"], c["count"], c["missing"], c["duplicates"]) == (0, 10000, 10001, 0, 0), (t, c)
c = s["ticks"]["mpc/com_plan"]
assert (c["distinct"], c["missing"]) == (2001, 0), c
ports = {}
for line in open(out + "/network.jsonl"):
    p = json.loads(line); ports[p["host"]] = p
assert set(ports) == {"plant", "ctrl", "rec"}, ports
for h, p in ports.items():
    assert p["rx_multicast"] == 0, (h, p)
    assert "MULTICAST" not in p["flags"], (h, p)
# Every plant/state and ground-truth sample crossed the switch to the recorder host.
assert ports["rec"]["tx_packets"] >= 2 * 10001, ports["rec"]
assert ports["plant"]["rx_packets"] >= 10001, ports["plant"]
print("recording complete across hosts; switch ports:", {h: (p["rx_packets"], p["tx_packets"]) for h, p in ports.items()})
PY
for name in walk-recorder walk-lipm-plant walk-estimator walk-mpc walk-planner fast-discovery-server; do
  grep -q "^$name " "$WORK/run/pids.txt" || fail "$name was not started"
done
echo "OK: multihost walk in $(echo "$T1 - $T0" | bc) s"
