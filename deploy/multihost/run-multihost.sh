#!/usr/bin/env bash
# Runs one scenario on three emulated hosts: network namespaces joined by veth pairs to a bridge
# in a fourth namespace (the switch), addresses in 10.250.0.0/24 that exist only inside them,
# multicast off on every link, discovery through a Fast DDS Discovery Server.
#   plant host        10.250.0.1   walk-lipm-plant (or walk-plant)
#   controllers host  10.250.0.2   fast-discovery-server, walk-planner, walk-estimator, walk-mpc,
#                                  walk-injector (when the scenario pushes), walk-wbc (robot plant)
#   recorder host     10.250.0.3   walk-recorder
# Each host also has its own /dev/shm (a private tmpfs), as separate machines would.
#
#   deploy/multihost/run-multihost.sh SCENARIO.yaml --out DIR [--bin BIN] [--timeout S]
#
# Needs root (ip netns). Waits for the plant to finish, stops every process by pid, evaluates
# the recording with walk-launch --evaluate-only (DIR/summary.json), deletes the namespaces
# (also on error, Ctrl-C or SIGTERM). Exit codes: 0 survived and the recording is complete;
# 2 bad arguments or not root; 3 a process failed or timed out; 4 the robot did not survive;
# 5 the recording is incomplete.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BIN="${WALK_BUILD_DIR:-$ROOT/build}/bin"
usage() { sed -n '2,17p' "$0"; }
SCENARIO="" OUT="" TIMEOUT=120
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT="$2"; shift ;;
    --bin) BIN="$2"; shift ;;
    --timeout) TIMEOUT="$2"; shift ;;
    --secure) echo "run-multihost.sh: --secure is not supported: the discovery server is not a secure participant, so secure clients never match through it (deploy/multihost/README.md)" >&2; exit 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "run-multihost.sh: unknown option $1" >&2; exit 2 ;;
    *) [ -z "$SCENARIO" ] || { echo "run-multihost.sh: one scenario expected, got also $1" >&2; exit 2; }
       SCENARIO="$1" ;;
  esac
  shift
done
[ -n "$SCENARIO" ] && [ -f "$SCENARIO" ] || { echo "run-multihost.sh: expected a scenario YAML file, got '${SCENARIO}'" >&2; exit 2; }
[ -n "$OUT" ] || { echo "run-multihost.sh: --out DIR is required" >&2; exit 2; }
[[ "$TIMEOUT" =~ ^[0-9]+$ ]] || { echo "run-multihost.sh: --timeout expects whole seconds, got '$TIMEOUT'" >&2; exit 2; }
[ "$(id -u)" = 0 ] || { echo "run-multihost.sh: needs root for ip netns (uid is $(id -u))" >&2; exit 2; }
command -v ip >/dev/null || { echo "run-multihost.sh: ip (iproute2) not found" >&2; exit 2; }
command -v fast-discovery-server >/dev/null || { echo "run-multihost.sh: fast-discovery-server not found (fastdds-tools)" >&2; exit 2; }
for e in walk-lipm-plant walk-planner walk-estimator walk-mpc walk-injector walk-recorder walk-launch; do
  [ -x "$BIN/$e" ] || { echo "run-multihost.sh: $BIN/$e not found: build first (deploy/build.sh)" >&2; exit 2; }
done
SCENARIO="$(cd "$(dirname "$SCENARIO")" && pwd)/$(basename "$SCENARIO")"
mkdir -p "$OUT/logs"
OUT="$(cd "$OUT" && pwd)"
# plant=<exe> push=0|1 duration=<s> ticks=<n> require=<list> expect=<list>, from the scenario as
# walk-launch reads it (the plant's --require, the recorder's --expect).
DESC="$("$BIN/walk-launch" "$SCENARIO" --describe)" || { echo "run-multihost.sh: bad scenario $SCENARIO" >&2; exit 2; }
eval "$(echo "$DESC" | grep -E '^plant=[a-z-]+ push=[01] duration=[0-9.e+-]+ ticks=[0-9]+ require=[a-z,-]+ expect=[a-z/_,-]+$')"
PLANT_EXE=$plant PUSH=$push TICKS=$ticks REQUIRE=$require EXPECT=$expect

TAG="wmh$$"
NS_SW="$TAG-sw" NS_PLANT="$TAG-plant" NS_CTRL="$TAG-ctrl" NS_REC="$TAG-rec"
NET=10.250.0
IP_PLANT=$NET.1 IP_CTRL=$NET.2 IP_REC=$NET.3
DS_PORT=11811
DOMAIN=0   # fast-discovery-server -i 0 serves domain 0; nothing else shares these namespaces
PIDS=()    # every process started, in start order
declare -A ANCHOR=()

log() { echo "run-multihost: $*" >&2; }

cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  local p
  for ((i=${#PIDS[@]}-1; i>=0; i--)); do kill -TERM "${PIDS[i]}" 2>/dev/null || true; done
  for _ in $(seq 50); do
    local alive=0
    for p in "${PIDS[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ $alive = 0 ] && break
    sleep 0.1
  done
  for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
  for p in "${ANCHOR[@]}"; do kill -KILL "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
  for ns in "$NS_PLANT" "$NS_CTRL" "$NS_REC" "$NS_SW"; do ip netns del "$ns" 2>/dev/null || true; done
  exit $rc
}
trap cleanup EXIT
trap 'log "interrupted"; exit 130' INT TERM

# --- network -----------------------------------------------------------------------------
ip netns add "$NS_SW"
ip -n "$NS_SW" link add br0 type bridge
ip -n "$NS_SW" link set br0 multicast off
ip -n "$NS_SW" link set br0 up
host_net() {  # host_net NS IP
  local ns=$1 addr=$2
  ip netns add "$ns"
  ip -n "$NS_SW" link add "p-${ns##*-}" type veth peer name "h-${ns##*-}"
  ip -n "$NS_SW" link set "h-${ns##*-}" netns "$ns"
  ip -n "$NS_SW" link set "p-${ns##*-}" master br0 multicast off up
  ip -n "$ns" link set "h-${ns##*-}" name eth0
  ip -n "$ns" link set eth0 multicast off
  ip -n "$ns" addr add "$addr/24" dev eth0
  ip -n "$ns" link set eth0 up
  ip -n "$ns" link set lo up
}
host_net "$NS_PLANT" "$IP_PLANT"
host_net "$NS_CTRL" "$IP_CTRL"
host_net "$NS_REC" "$IP_REC"
for ns in "$NS_PLANT" "$NS_CTRL" "$NS_REC"; do
  if ip -n "$ns" link show eth0 | grep -q MULTICAST; then log "multicast still on in $ns"; exit 3; fi
done

# --- hosts: one process per host holds a private mount namespace with its own /dev/shm -------
for h in plant ctrl rec; do
  ns="$TAG-$h"
  ip netns exec "$ns" unshare --mount --propagation private -- \
    sh -c 'mount -t tmpfs -o size=512m,mode=1777 tmpfs /dev/shm && exec sleep 100000' &
  ANCHOR[$h]=$!
done
sleep 0.3
for h in plant ctrl rec; do kill -0 "${ANCHOR[$h]}" 2>/dev/null || { log "host $h did not start"; exit 3; }; done


# start HOST IP NAME ARGV...: runs ARGV on HOST with its network and /dev/shm; pid in $LAST_PID.
start() {
  local h=$1 addr=$2 name=$3; shift 3
  nsenter --target "${ANCHOR[$h]}" --mount --net -- \
    env -u WALK_SECURITY_DIR WALK_DDS_INTERFACE="$addr" WALK_DISCOVERY_SERVER="$IP_CTRL:$DS_PORT" "$@" \
    > "$OUT/logs/$name.log" 2>&1 < /dev/null &
  LAST_PID=$!
  PIDS+=("$LAST_PID")
  echo "$name $LAST_PID" >> "$OUT/pids.txt"
  log "started $name on $h ($addr), pid $LAST_PID"
}
: > "$OUT/pids.txt"
T0=$(date +%s.%N)
nsenter --target "${ANCHOR[ctrl]}" --mount --net -- \
  fast-discovery-server -i 0 -l "$IP_CTRL" -p "$DS_PORT" > "$OUT/logs/discovery-server.log" 2>&1 < /dev/null &
DS_PID=$!; PIDS+=("$DS_PID"); echo "fast-discovery-server $DS_PID" >> "$OUT/pids.txt"
sleep 0.5
kill -0 "$DS_PID" 2>/dev/null || { log "discovery server died: $(cat "$OUT/logs/discovery-server.log")"; exit 3; }

D=(--domain "$DOMAIN")
start rec "$IP_REC" walk-recorder "$BIN/walk-recorder" "${D[@]}" --out "$OUT/run.mcap" --expect "$EXPECT"
REC_PID=$LAST_PID
sleep 0.3
start ctrl "$IP_CTRL" walk-planner "$BIN/walk-planner" "${D[@]}" --scenario "$SCENARIO"
start ctrl "$IP_CTRL" walk-estimator "$BIN/walk-estimator" "${D[@]}" --scenario "$SCENARIO"
start ctrl "$IP_CTRL" walk-mpc "$BIN/walk-mpc" "${D[@]}" --scenario "$SCENARIO" --strength 100
if [ $PUSH = 1 ]; then
  start ctrl "$IP_CTRL" walk-injector "$BIN/walk-injector" "${D[@]}" --scenario "$SCENARIO"
fi
if [[ ",$REQUIRE," == *,walk-wbc,* ]]; then
  start ctrl "$IP_CTRL" walk-wbc "$BIN/walk-wbc" "${D[@]}" --scenario "$SCENARIO"
fi
start plant "$IP_PLANT" "$PLANT_EXE" "$BIN/$PLANT_EXE" "${D[@]}" --scenario "$SCENARIO" --require "$REQUIRE"
PLANT_PID=$LAST_PID

# --- run: wait for the plant; any other process dying first is a failure ---------------------
DEADLINE=$(( $(date +%s) + TIMEOUT ))
while kill -0 "$PLANT_PID" 2>/dev/null; do
  for p in "${PIDS[@]}"; do
    [ "$p" = "$PLANT_PID" ] && continue
    if ! kill -0 "$p" 2>/dev/null; then
      name=$(awk -v p="$p" '$2==p {print $1}' "$OUT/pids.txt")
      log "FAILED: $name (pid $p) ended before the plant (log $OUT/logs/$name.log)"; exit 3
    fi
  done
  [ "$(date +%s)" -lt "$DEADLINE" ] || { log "FAILED: timed out after $TIMEOUT s"; exit 3; }
  sleep 0.1
done
set +e
wait "$PLANT_PID"; PLANT_RC=$?
set -e
WALL=$(echo "$(date +%s.%N) - $T0" | bc 2>/dev/null || echo "?")
[ $PLANT_RC = 0 ] || { log "FAILED: $PLANT_EXE exit code $PLANT_RC (log $OUT/logs/$PLANT_EXE.log)"; exit 3; }
log "plant finished: $(tail -n1 "$OUT/logs/$PLANT_EXE.log")"
sleep 0.3
# Services first, the recorder last, the discovery server after everything.
stop_pid() {  # stop_pid PID: SIGTERM, 5 s grace, SIGKILL; returns the exit code
  local p=$1
  kill -TERM "$p" 2>/dev/null || true
  for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
  kill -KILL "$p" 2>/dev/null || true
  local rc=0; wait "$p" 2>/dev/null || rc=$?
  return $rc
}
BAD=0
for p in "${PIDS[@]}"; do
  case "$p" in "$PLANT_PID"|"$REC_PID"|"$DS_PID") continue ;; esac
  stop_pid "$p" || { log "$(awk -v p="$p" '$2==p {print $1}' "$OUT/pids.txt") (pid $p) ended with $?"; BAD=1; }
done
stop_pid "$REC_PID" || { log "walk-recorder (pid $REC_PID) ended with $?"; BAD=1; }
stop_pid "$DS_PID" || true
PIDS=()
# Traffic: per switch port packets each way and multicast received; per host UDP errors.
for h in plant ctrl rec; do
  ip -n "$NS_SW" -s -j link show "p-$h" > "$OUT/logs/port-$h.json"
  ip netns exec "$TAG-$h" cat /proc/net/snmp > "$OUT/logs/snmp-$h.txt"
done
python3 - "$OUT" > "$OUT/network.jsonl" <<'PY'
import json, sys
out = sys.argv[1]
for h in ("plant", "ctrl", "rec"):
    l = json.load(open(f"{out}/logs/port-{h}.json"))[0]
    st = l["stats64"]
    rows = [r.split() for r in open(f"{out}/logs/snmp-{h}.txt") if r.startswith("Udp:")]
    udp = dict(zip(rows[0][1:], map(int, rows[1][1:])))
    print(json.dumps({"host": h, "port": l["ifname"], "flags": l["flags"], "rx_packets": st["rx"]["packets"],
                      "tx_packets": st["tx"]["packets"], "rx_multicast": st["rx"]["multicast"],
                      "udp_in": udp["InDatagrams"], "udp_rcvbuf_errors": udp["RcvbufErrors"],
                      "udp_sndbuf_errors": udp["SndbufErrors"]}))
PY
while read -r line; do log "traffic $line"; done < "$OUT/network.jsonl"
[ $BAD = 0 ] || exit 3
log "run finished in $WALL s wall"

# --- evaluation ---------------------------------------------------------------------------
set +e
"$BIN/walk-launch" "$SCENARIO" --out "$OUT" --evaluate-only "$OUT/run.mcap" > "$OUT/evaluate.txt" 2> "$OUT/logs/evaluate.log"
EVAL_RC=$?
set -e
cat "$OUT/logs/evaluate.log" >&2
[ -f "$OUT/summary.json" ] || { log "FAILED: no summary.json"; exit 3; }
python3 - "$OUT/summary.json" "$TICKS" <<'PY' || exit 5
import json, sys
s = json.load(open(sys.argv[1]))
want = int(sys.argv[2])
bad = []
for t in ("plant/state", "plant/ground_truth", "estimator/com_state"):
    c = s["ticks"].get(t)
    if not c: bad.append(f"{t}: not recorded"); continue
    if c["missing"] or c["first"] != 0 or c["last"] != want or c["count"] != want + 1:
        bad.append(f"{t}: first {c['first']} last {c['last']} missing {c['missing']} (expected 0..{want}, none missing)")
if s.get("truncated"): bad.append("recording truncated")
if bad:
    print("run-multihost: recording INCOMPLETE: " + "; ".join(bad), file=sys.stderr); sys.exit(1)
print(f"run-multihost: recording complete: plant/state ticks 0..{s['ticks']['plant/state']['last']}, none missing", file=sys.stderr)
PY
exit $EVAL_RC
