#!/usr/bin/env bash
# Soak test: one launch of the whole system walking back and forth, with small pushes, for MINUTES.
#   deploy/soak.sh MINUTES [--realtime] [--lipm|--robot] [--out DIR] [--scheme S] [--steps N]
#                  [--push F] [--push-every S] [--sample-every S] [--launch-arg=ARG ...]
# MINUTES (up to 60) of plant time, which is wall time too: in lockstep (default) the plant is
# paced (walk-*-plant --pace: no faster than the clock, every answer still awaited); --realtime
# runs walk-launch --realtime. The reduced plant (--lipm) is the default, --robot runs walk-plant;
# --scheme (default preview: it brings the CoM back over the feet while standing, which qp's
# jerk-only cost does not) is the MPC's. walkctl drives the walk: legs of --steps steps (default
# 10), 0.2 m forward, then backward, and between two legs, standing, a push of --push (default
# 0.02, within every scheme's survivable pushes but qp's -y on the LIPM, README) of the mass
# toward +y, then -y, at most every --push-every plant seconds (default 20). Every --sample-every s (default 10) it reads
# each process's VmRSS (/proc/PID/status). At the end, to stdout and DIR/soak.json: per process
# the RSS after the first minute (of plant time) and at the end and the growth, per topic the samples published
# (what the writers print at exit, walkctl's own commands) against the samples recorded
# (summary.json), missed deadlines, fall and verdict. The goal (issue 11): RSS within 5% after
# the first minute, no sample lost, no missed deadline in lockstep, no fall.
# --launch-arg=ARG passes ARG to walk-launch (e.g. --launch-arg=--recorder-arg=--verbose).
# Exit codes: 0 goal met; 4 goal not met; 3 the run failed; 2 bad input; 130 interrupted.
# Every process it starts is stopped by pid when it exits, also when interrupted.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN="${WALK_BUILD_DIR:-$ROOT/build}/bin"

usage() { awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; }
die() { echo "soak.sh: $*" >&2; exit 2; }

MINUTES="" REALTIME=0 PLANT=lipm OUT="" SCHEME=preview STEPS=10 PUSH=0.02 PUSH_EVERY=20 SAMPLE_EVERY=10
LAUNCH_ARGS=()
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --realtime) REALTIME=1 ;;
    --robot) PLANT=robot ;;
    --lipm) PLANT=lipm ;;
    --out) [ $# -ge 2 ] || die "--out needs a folder"; OUT="$2"; shift ;;
    --out=*) OUT="${1#--out=}" ;;
    --scheme) [ $# -ge 2 ] || die "--scheme needs a name"; SCHEME="$2"; shift ;;
    --steps) [ $# -ge 2 ] || die "--steps needs a number"; STEPS="$2"; shift ;;
    --push) [ $# -ge 2 ] || die "--push needs a fraction"; PUSH="$2"; shift ;;
    --push-every) [ $# -ge 2 ] || die "--push-every needs seconds"; PUSH_EVERY="$2"; shift ;;
    --sample-every) [ $# -ge 2 ] || die "--sample-every needs seconds"; SAMPLE_EVERY="$2"; shift ;;
    --launch-arg=*) LAUNCH_ARGS+=("${1#--launch-arg=}") ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) [ -z "$MINUTES" ] || die "one MINUTES only, got '$MINUTES' and '$1'"; MINUTES="$1" ;;
  esac
  shift
done
[ -n "$MINUTES" ] || { usage >&2; exit 2; }
num() { [[ "$1" =~ ^[0-9]+([.][0-9]+)?$ ]]; }
num "$MINUTES" && awk "BEGIN{exit !($MINUTES > 0 && $MINUTES <= 60)}" || die "MINUTES: expected a number in (0, 60], got '$MINUTES'"
[[ "$SCHEME" =~ ^(tracking|preview|qp|adaptive)$ ]] || die "--scheme: expected tracking, preview, qp or adaptive, got '$SCHEME'"
[[ "$STEPS" =~ ^[0-9]+$ ]] && [ "$STEPS" -ge 1 ] && [ "$STEPS" -le 100 ] || die "--steps: expected an integer in [1, 100], got '$STEPS'"
num "$PUSH" && awk "BEGIN{exit !($PUSH <= 0.2)}" || die "--push: expected a fraction of the mass in [0, 0.2], got '$PUSH'"
num "$PUSH_EVERY" && awk "BEGIN{exit !($PUSH_EVERY >= 5)}" || die "--push-every: expected seconds >= 5, got '$PUSH_EVERY'"
num "$SAMPLE_EVERY" && awk "BEGIN{exit !($SAMPLE_EVERY >= 1)}" || die "--sample-every: expected seconds >= 1, got '$SAMPLE_EVERY'"
[ -x "$BIN/walk-launch" ] && [ -x "$BIN/walkctl" ] || die "$BIN/walk-launch or walkctl not found: run deploy/build.sh first"
MODE=$([ $REALTIME = 1 ] && echo realtime || echo lockstep)
[ -n "$OUT" ] || OUT="$ROOT/out/soak-$PLANT-$MODE-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$OUT" || die "cannot make $OUT"
OUT="$(cd "$OUT" && pwd)"
RUN="$OUT/run"
rm -rf "$RUN" "$OUT/soak.json" "$OUT/samples.tsv" "$OUT/commands.log"
DURATION=$(awk "BEGIN{print $MINUTES * 60}")

# The scenario: the canonical walk's first leg forward, standing until the end; walkctl does the rest.
SCEN="$OUT/scenario.yaml"
{
  echo "name: soak-$PLANT-$SCHEME"
  echo "duration: $DURATION"
  echo "mpc: {scheme: $SCHEME}"
  echo "walk: {steps: $STEPS, step_length: 0.2, step_width: 0.2, single_support: 0.7, double_support: 0.1,"
  echo "       start_time: 2.5, end_time: $DURATION}"
  if [ $PLANT = robot ]; then echo "plant: {type: robot, robot_mass: 58.0}"; else echo "plant: {type: lipm, robot_mass: 58.0}"; fi
} > "$SCEN"

ls /dev/shm > "$OUT/shm-before.txt" 2>/dev/null

LAUNCH="" SAMPLER="" WCPID="" DOMAIN="" INTERRUPTED=0
cleanup() {
  [ -n "$WCPID" ] && kill -TERM "$WCPID" 2>/dev/null
  [ -n "$SAMPLER" ] && kill -TERM "$SAMPLER" 2>/dev/null
  if [ -n "$LAUNCH" ] && kill -0 "$LAUNCH" 2>/dev/null; then
    kill -INT "$LAUNCH" 2>/dev/null  # walk-launch stops its children by pid and cleans /dev/shm
    for _ in $(seq 100); do kill -0 "$LAUNCH" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$LAUNCH" 2>/dev/null
  fi
  [ -n "$WCPID" ] && wait "$WCPID" 2>/dev/null
  [ -n "$SAMPLER" ] && wait "$SAMPLER" 2>/dev/null
  [ -n "$LAUNCH" ] && wait "$LAUNCH" 2>/dev/null
  WCPID="" SAMPLER="" LAUNCH=""
}
trap 'INTERRUPTED=1; cleanup; echo "soak.sh: interrupted" >&2; exit 130' INT TERM
trap cleanup EXIT

ARGS=("$SCEN" --bin "$BIN" --out "$RUN")
if [ $REALTIME = 1 ]; then ARGS+=(--realtime); else ARGS+=(--plant-arg=--pace); fi
ARGS+=("${LAUNCH_ARGS[@]}")
echo "soak.sh: walk-launch ${ARGS[*]}" >&2
"$BIN/walk-launch" "${ARGS[@]}" > "$OUT/launch.json" 2> "$OUT/launch.log" &
LAUNCH=$!
PLANT_NAME=$([ $PLANT = robot ] && echo walk-plant || echo walk-lipm-plant)

for _ in $(seq 300); do
  DOMAIN=$(sed -n 's/.* on domain \([0-9]*\), output .*/\1/p' "$OUT/launch.log" 2>/dev/null | head -n 1)
  [ -n "$DOMAIN" ] && break
  kill -0 "$LAUNCH" 2>/dev/null || break
  sleep 0.2
done
[ -n "$DOMAIN" ] || { echo "soak.sh: walk-launch did not start the system (see $OUT/launch.log)" >&2; tail -n 20 "$OUT/launch.log" >&2; exit 3; }
echo "soak.sh: system on domain $DOMAIN, $MINUTES min ($MODE, $PLANT), output $OUT" >&2

# The sampler: every SAMPLE_EVERY s (wall) the VmRSS of walk-launch and of every process in
# pids.txt (the last pid of a name: a restarted recorder), with the wall time and the plant time
# (walk-launch's progress line, every second of plant time), until the plant is gone.
sampler() {
  local t0 now plant_t pid name kb plant_pid
  trap 'kill $! 2>/dev/null; exit 0' TERM
  t0=$(date +%s.%N)
  while :; do
    now=$(awk "BEGIN{printf \"%.1f\", $(date +%s.%N) - $t0}")
    plant_t=$(sed -n 's/^walk-launch: t = *\([0-9.]*\) \/.*/\1/p' "$OUT/launch.log" | tail -n 1)
    plant_pid=""
    while read -r name pid; do
      [ "$name" = "$PLANT_NAME" ] && plant_pid=$pid
    done < "$RUN/pids.txt"
    [ -n "$plant_pid" ] && kill -0 "$plant_pid" 2>/dev/null || exit 0
    { echo "walk-launch $LAUNCH"; awk '{last[$1]=$2} END {for (n in last) print n, last[n]}' "$RUN/pids.txt"; } |
      while read -r name pid; do
        kb=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null)
        [ -n "$kb" ] && printf '%s\t%s\t%s\t%s\t%s\n' "$now" "${plant_t:-0}" "$name" "$pid" "$kb"
      done >> "$OUT/samples.tsv"
    sleep "$SAMPLE_EVERY" & wait $!
  done
}
sampler &
SAMPLER=$!

# walkctl with a bound; its pid in WCPID so that an interrupt stops it too.
wctl() {
  timeout -k 3 30 "$BIN/walkctl" "$@" --domain "$DOMAIN" &
  WCPID=$!
  wait $WCPID
  local rc=$?
  WCPID=""
  return $rc
}
plant_time() {  # the plant's time [s] from its latest status
  wctl status --wait 0.6 2>/dev/null | awk -v n="$PLANT_NAME" '$1 == n && $2 == "running" {print $4}'
}
plan_summary() {  # plan_id and end of the last single support of the plan in force (nothing once the run is over)
  wctl echo planner/footstep_plan --count 1 --timeout 10 2>/dev/null | python3 -c '
import json, sys
line = sys.stdin.readline()
if not line.strip(): sys.exit(1)
p = json.loads(line)
ss = [ph["t_end"] for ph in p["phases"] if ph["stance"] != 2]
print(p["plan_id"], max(ss) if ss else 0.0)'
}

WALKS_SENT=0 WALKS_FAILED=0 PUSHES_SENT=0 PUSHES_FAILED=0 PLAN_ID=0 LEG=1 NEXT_PUSH=$PUSH_EVERY HOLD_UNTIL=0
STOP_AT=$(awk "BEGIN{print $DURATION - 25}")
log() { echo "$(date +%H:%M:%S) $*" >> "$OUT/commands.log"; }
plant_alive() {
  local pid
  pid=$(awk -v n="$PLANT_NAME" '$1 == n {p = $2} END {print p}' "$RUN/pids.txt" 2>/dev/null)
  [ -z "$pid" ] || kill -0 "$pid" 2>/dev/null
}
# Until the plant is done: no walkctl after that, whose participants would outlive walk-launch's
# clean-up of the domain's shared memory.
while kill -0 "$LAUNCH" 2>/dev/null && plant_alive; do
  t=$(plant_time)
  if [ -z "$t" ]; then sleep 1; continue; fi
  read -r id ss_end < <(plan_summary) || { sleep 1; continue; }
  [ "$id" -gt "$PLAN_ID" ] && PLAN_ID=$id
  # The last 25 s: no new leg (one starts 10 s after it is sent and lasts 8 s), so that the run
  # ends standing.
  awk "BEGIN{exit !($t >= $STOP_AT)}" && { sleep 5; continue; }
  # standing after the last step of the plan, and 2 s after the last push
  if awk "BEGIN{exit !($t > $ss_end + 0.5 && $t > $HOLD_UNTIL)}"; then
    if awk "BEGIN{exit !($PUSH > 0 && $t >= $NEXT_PUSH)}"; then
      # At a plant time 6 s ahead (walkctl takes 2-5 s), so that the recorded push says when it
      # hit and the evaluation leaves the impact out of the CoP check.
      dir=$([ $((PUSHES_SENT % 2)) = 0 ] && echo 1 || echo -1)
      at=$(awk "BEGIN{printf \"%.3f\", $t + 6}")
      if wctl push --fraction "$PUSH" --dir "$dir" --time "$at" --duration 0.01 > /dev/null 2>> "$OUT/commands.log"; then
        PUSHES_SENT=$((PUSHES_SENT + 1)); log "t=$t push $PUSH dir $dir at $at"
      else
        PUSHES_FAILED=$((PUSHES_FAILED + 1)); log "t=$t push failed"
      fi
      NEXT_PUSH=$(awk "BEGIN{print $t + $PUSH_EVERY}")
      HOLD_UNTIL=$(awk "BEGIN{print $at + 2}")
      continue
    fi
    len=$([ $((LEG % 2)) = 0 ] && echo 0.2 || echo -0.2)
    # 10 s ahead: walkctl takes 2-5 s on a loaded machine, and the MPC needs the plan 0.5 s or
    # more before the first lift-off to move the CoP onto the stance foot (the planner takes a
    # start 0.2 s ahead).
    start=$(awk "BEGIN{printf \"%.1f\", $t + 10}")
    end=$(awk "BEGIN{e = $start + $STEPS * 0.8 + 1; print (e > $DURATION ? e : $DURATION)}")
    if wctl walk --steps "$STEPS" --step-length "$len" --start-time "$start" --end-time "$end" \
         > /dev/null 2>> "$OUT/commands.log"; then
      WALKS_SENT=$((WALKS_SENT + 1)); LEG=$((LEG + 1)); log "t=$t walk $STEPS x $len from $start"
    else
      WALKS_FAILED=$((WALKS_FAILED + 1)); log "t=$t walk failed"
    fi
    sleep 3
    continue
  fi
  sleep 1
done
wait "$LAUNCH"
RC=$?
LAUNCH=""
kill -TERM "$SAMPLER" 2>/dev/null; wait "$SAMPLER" 2>/dev/null; SAMPLER=""
ls /dev/shm > "$OUT/shm-after.txt" 2>/dev/null
echo "soak.sh: walk-launch exited $RC" >&2

python3 - "$OUT" "$RC" "$MINUTES" "$MODE" "$PLANT" "$WALKS_SENT" "$WALKS_FAILED" "$PUSHES_SENT" "$PUSHES_FAILED" \
  "$PLAN_ID" "$PUSH" "$STEPS" "$SCHEME" "$DOMAIN" <<'EOF'
import json, os, re, sys
out, rc, minutes, mode, plant, walks, walks_failed, pushes, pushes_failed, plan_id, push, steps, scheme, domain = sys.argv[1:]
rc, minutes = int(rc), float(minutes)
run = os.path.join(out, "run")

def text(path):
    try:
        with open(path) as f: return f.read()
    except OSError: return ""

def number(pattern, s):
    m = re.findall(pattern, s)
    return int(m[-1]) if m else None

# RSS per process: the first sample after the first minute of plant time, the last one, the
# largest deviation from the first.
samples = {}
for line in text(os.path.join(out, "samples.tsv")).splitlines():
    wall, t, name, pid, kb = line.split("\t")
    samples.setdefault(name, {"pid": int(pid), "samples": []})
    samples[name]["pid"] = int(pid)
    samples[name]["samples"].append([float(wall), float(t), int(kb)])
processes = {}
for name, s in sorted(samples.items()):
    after = [(x[1], x[2]) for x in s["samples"] if x[1] >= 60.0]
    p = {"pid": s["pid"], "samples_wall_s_plant_s_kb": s["samples"]}
    if len(after) >= 2:
        start, end = after[0][1], after[-1][1]
        p.update(rss_start_kb=start, rss_end_kb=end, start_at_plant_s=after[0][0], end_at_plant_s=after[-1][0],
                 growth_pct=round(100.0 * (end - start) / start, 2),
                 max_deviation_pct=round(max(abs(100.0 * (x[1] - start) / start) for x in after), 2))
    processes[name] = p

# Published: what each writer prints at exit; recorded: summary.json.
logs = {n: text(os.path.join(run, "logs", n + ".log")) for n in
        ["walk-lipm-plant", "walk-plant", "walk-estimator", "walk-mpc", "walk-wbc", "walk-viz", "walk-recorder"]}
plant_log = logs["walk-plant"] or logs["walk-lipm-plant"]
states = number(r"(\d+) states published", plant_log)
ticks = number(r"(\d+) ticks in", plant_log)
if states is None and ticks is not None: states = ticks + 1
published = {}
def pub(topic, n, source):
    if n is not None: published[topic] = (n, source)
pub("plant/state", states, "plant log (ticks + 1)")
pub("plant/ground_truth", states, "plant log (ticks + 1)")
pub("estimator/com_state", number(r"published (\d+) com states", logs["walk-estimator"]), "walk-estimator log")
plans = number(r"published (\d+) plans", logs["walk-mpc"])
repeats = number(r"(\d+) repeats", logs["walk-mpc"])
if plans is not None: pub("mpc/com_plan", plans + (repeats or 0), "walk-mpc log (plans + repeats)")
pub("wbc/joint_command", number(r"published (\d+) commands", logs["walk-wbc"]), "walk-wbc log")
pub("viz/scene", number(r"published (\d+) scenes", logs["walk-viz"]), "walk-viz log")
pub("walk/command", int(walks), "walkctl (acknowledged)")
pub("injector/perturbation", int(pushes), "walkctl (acknowledged)")
if int(plan_id) > 0: pub("planner/footstep_plan", int(plan_id), "latest plan_id seen")
summary = {}
try:
    summary = json.loads(text(os.path.join(run, "summary.json")) or "{}")
except ValueError:
    pass
recorded = dict(summary.get("messages", {}))
# A command is recorded if one copy of it is (a writer's kept history can deliver it again):
# distinct ids (each type's first CDR field) read straight from the recording's records
# (walk-report would decode every stream of a 2.5 GB recording).
import mmap, struct
def recorded_ids(path, topics):
    out = {t: set() for t in topics}
    chans = {}
    def scan(buf, pos, end):
        while pos + 9 <= end:
            op = buf[pos]
            (n,) = struct.unpack_from("<Q", buf, pos + 1)
            body = pos + 9
            if body + n > end: return  # a truncated tail
            if op == 0x04:  # Channel: id, schema id, topic
                (cid,) = struct.unpack_from("<H", buf, body)
                (tl,) = struct.unpack_from("<I", buf, body + 4)
                chans[cid] = bytes(buf[body + 8:body + 8 + tl]).decode()
            elif op == 0x05:  # Message: channel, sequence, log and publish time, then CDR
                (cid,) = struct.unpack_from("<H", buf, body)
                if chans.get(cid) in out and n >= 30:
                    out[chans[cid]].add(struct.unpack_from("<I", buf, body + 26)[0])
            elif op == 0x06:  # Chunk, uncompressed
                (cl,) = struct.unpack_from("<I", buf, body + 28)
                inner = body + 32 + cl
                (rl,) = struct.unpack_from("<Q", buf, inner)
                if cl == 0: scan(buf, inner + 8, inner + 8 + rl)
            pos = body + n
    with open(path, "rb") as f, mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ) as m:
        scan(m, 8, len(m))
    return out
ids = {"walk/command": set(), "injector/perturbation": set()}
for name in sorted(os.listdir(run)) if os.path.isdir(run) else []:
    if name.endswith(".mcap"):
        for t, s in recorded_ids(os.path.join(run, name), list(ids)).items(): ids[t] |= s
for t, s in ids.items():
    if t in recorded or s: recorded[t] = len(s)
applied = number(r"(\d+) perturbations applied", plant_log)
tick_counts = summary.get("ticks", {})
topics = {}
for topic in sorted(set(recorded) | set(published)):
    t = {"recorded": recorded.get(topic)}
    if topic in published:
        t["published"], t["published_from"] = published[topic]
        if t["recorded"] is not None: t["lost"] = t["published"] - t["recorded"]
    if topic in tick_counts:
        tc = tick_counts[topic]
        t["ticks"] = {k: tc.get(k) for k in ["first_tick", "last_tick", "distinct_ticks", "missing_ticks", "duplicates"]}
    topics[topic] = t
dropped = number(r"\((\d+) samples dropped", logs["walk-recorder"]) or 0
missed = number(r"(\d+) missed deadlines", plant_log)
robot = {}
try:
    robot = json.loads(text(os.path.join(run, "robot_summary.json")) or "{}")
except ValueError:
    pass
fell = bool(summary.get("fell", False)) or bool(robot.get("fell", False)) or "FALL" in plant_log
mcaps = [f for f in os.listdir(run) if f.endswith(".mcap")] if os.path.isdir(run) else []
size = sum(os.path.getsize(os.path.join(run, f)) for f in mcaps)
shm_before = set(text(os.path.join(out, "shm-before.txt")).split())
# New in /dev/shm: ours if its port is one of our domain's (7400 + 250 D ... + 249) or, without a
# port, if no live process maps or holds it (other runs on the machine make theirs meanwhile).
def ours(name):
    port = re.search(r"port(\d+)", name)
    if port: return 0 <= int(port.group(1)) - (7400 + 250 * int(domain)) < 250
    return name not in held
held = set()
for pid in filter(str.isdigit, os.listdir("/proc")):
    held.update(re.findall(r"/dev/shm/(\S+)", text(f"/proc/{pid}/maps")))
    try:
        for fd in os.listdir(f"/proc/{pid}/fd"):
            link = os.readlink(f"/proc/{pid}/fd/{fd}")
            if link.startswith("/dev/shm/"): held.add(link[len("/dev/shm/"):])
    except OSError:
        pass
new_shm = sorted(set(text(os.path.join(out, "shm-after.txt")).split()) - shm_before)
new_shm = [n for n in new_shm if os.path.exists("/dev/shm/" + n)]
shm_left = [n for n in new_shm if ours(n)]

services = [p for n, p in processes.items() if n != "walk-launch"]
rss_ok = bool(services) and all(p.get("max_deviation_pct", 1e9) <= 5.0 for p in services)
lost = sum(max(t.get("lost", 0), 0) for t in topics.values()) + dropped
# A push the plant never applied is lost too (sent before the run's last 25 s, so each is due).
if applied is not None: lost += max(int(pushes) - applied, 0)
goal = {"rss_within_5pct": rss_ok, "no_sample_lost": lost == 0 and bool(recorded),
        "no_missed_deadline": mode != "lockstep" or missed == 0, "no_fall": not fell}
report = {"minutes": minutes, "mode": mode, "plant": plant, "scheme": scheme, "launch_exit": rc, "domain_output": run,
          "steps_per_leg": int(steps), "push_fraction": float(push),
          "walk_commands": {"acknowledged": int(walks), "failed": int(walks_failed)},
          "pushes": {"acknowledged": int(pushes), "failed": int(pushes_failed), "applied_by_plant": applied},
          "plant_ticks": ticks, "missed_deadlines": missed, "fell": fell,
          "survived": summary.get("survived"), "reason": summary.get("reason"),
          "recorder_dropped": dropped, "recording_bytes": size, "recordings": sorted(mcaps),
          "shm_left": shm_left, "shm_new_of_other_runs": [n for n in new_shm if not ours(n)], "processes": processes, "topics": topics, "goal": goal,
          "goal_met": all(goal.values()) and rc == 0}
with open(os.path.join(out, "soak.json"), "w") as f:
    json.dump(report, f, indent=1)

print(f"soak: {minutes:g} min, {mode}, {plant}, {scheme}; walk-launch exit {rc}; {walks} walk commands, {pushes} pushes "
      f"({walks_failed} and {pushes_failed} failed)")
print(f"{'process':<20}{'pid':>8}{'RSS@1min kB':>13}{'RSS end kB':>12}{'growth %':>10}{'max dev %':>11}")
for n, p in processes.items():
    f = lambda k: "-" if k not in p else p[k]
    print(f"{n:<20}{p['pid']:>8}{f('rss_start_kb'):>13}{f('rss_end_kb'):>12}{f('growth_pct'):>10}{f('max_deviation_pct'):>11}")
print(f"{'topic':<24}{'published':>11}{'recorded':>11}{'lost':>7}  published from")
for n, t in topics.items():
    g = lambda k: "-" if t.get(k) is None else t[k]
    print(f"{n:<24}{g('published'):>11}{g('recorded'):>11}{g('lost'):>7}  {t.get('published_from', '')}")
print(f"pushes applied by the plant {applied} of {pushes}; plant ticks {ticks}, missed deadlines {missed}, recorder dropped {dropped}, fell {'yes' if fell else 'no'}, "
      f"verdict {'survived' if summary.get('survived') else 'did not survive'}"
      f"{'' if summary.get('survived') else ': ' + str(summary.get('reason'))}")
print(f"recording {size / 1e6:.1f} MB ({', '.join(sorted(mcaps))}); /dev/shm left behind: {shm_left or 'none'}")
print("goal: " + ", ".join(f"{k} {'yes' if v else 'NO'}" for k, v in goal.items()) +
      f" -> {'MET' if report['goal_met'] else 'NOT MET'}; {os.path.join(out, 'soak.json')}")
sys.exit(0 if report["goal_met"] else (3 if rc not in (0, 4) else 4))
EOF
