// The walk_msgs package and the rosbag2-profile recording, checked with Foxglove's libraries.
//
// usage: node ros2_bag_check.js MSG_DIR ROS2.mcap OMGIDL.mcap [OMGIDL.mcap ...]
//   MSG_DIR      build/ros2/walk_msgs/msg, the generated .msg files
//   ROS2.mcap    a lockstep walk recorded with walk-recorder --profile ros2
//   OMGIDL.mcap  the same walk recorded with the default profile, then more default recordings
//
// 1. Layout: every message of every walk::msg type in the OMGIDL files, decoded twice from the
//    same bytes, by @foxglove/omgidl-serialization with the IDL schema and by
//    @foxglove/rosmsg2-serialization with the generated .msg files: the values must be equal.
// 2. The ROS2 file: header profile "ros2", schemas ros2msg named walk_msgs/msg/X whose text is
//    X.msg followed by every message it uses (rosbag2's form), channels cdr on /walk/... with
//    offered_qos_profiles; every message decoded with the schema in the file.
// 3. The ROS2 walk against the OMGIDL walk (lockstep, so the same run): the same ticks and values
//    on every state stream (solve times and status excepted).
"use strict";
const fs = require("fs");
const path = require("path");
const { McapStreamReader } = require("@mcap/core");
const { parseIDL } = require("@foxglove/omgidl-parser");
const omgidl = require("@foxglove/omgidl-serialization");
const { parse: parseMsg } = require("@foxglove/rosmsg");
const rosmsg2 = require("@foxglove/rosmsg2-serialization");

const SEPARATOR = "=".repeat(80);
const PRIMITIVES = new Set(["bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16",
  "int32", "uint32", "int64", "uint64", "string", "wstring"]);
const failures = [];
const fail = (m) => { if (failures.length < 50) failures.push(m); };

function normalize(v) {
  if (typeof v === "bigint") return v.toString() + "n";
  if (ArrayBuffer.isView(v)) return Array.from(v, normalize);
  if (Array.isArray(v)) return v.map(normalize);
  if (v !== null && typeof v === "object") {
    const o = {};
    for (const k of Object.keys(v).sort()) o[k] = normalize(v[k]);
    return o;
  }
  return v;
}

// The first difference between two normalized values, or null. Numbers are compared exactly
// (Object.is, so -0 and 0 differ as their bytes do).
function diff(a, b, at, skip) {
  if (typeof a !== typeof b) return `${at}: ${JSON.stringify(a)} vs ${JSON.stringify(b)}`;
  if (Array.isArray(a)) {
    if (!Array.isArray(b) || a.length !== b.length) return `${at}: length ${a.length} vs ${b && b.length}`;
    for (let i = 0; i < a.length; ++i) {
      const d = diff(a[i], b[i], `${at}[${i}]`, skip);
      if (d) return d;
    }
    return null;
  }
  if (a !== null && typeof a === "object") {
    const ka = Object.keys(a).filter((k) => !(skip && skip.has(k)));
    const kb = Object.keys(b).filter((k) => !(skip && skip.has(k)));
    if (ka.join(",") !== kb.join(",")) return `${at}: fields ${ka} vs ${kb}`;
    for (const k of ka) {
      const d = diff(a[k], b[k], `${at}.${k}`, skip);
      if (d) return d;
    }
    return null;
  }
  return Object.is(a, b) ? null : `${at}: ${JSON.stringify(a)} vs ${JSON.stringify(b)}`;
}

function records(file) {
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(new Uint8Array(fs.readFileSync(file)));
  const out = { header: null, schemas: new Map(), channels: new Map(), messages: [], footer: false };
  for (let r; (r = stream.nextRecord()); ) {
    if (r.type === "Header") out.header = r;
    else if (r.type === "Schema") out.schemas.set(r.id, r);
    else if (r.type === "Channel") out.channels.set(r.id, r);
    else if (r.type === "Message") out.messages.push(r);
    else if (r.type === "Footer") out.footer = true;
  }
  if (!stream.done()) fail(`${file}: the stream reader did not reach the end`);
  if (!out.footer) fail(`${file}: no footer`);
  return out;
}

// The generated package: X -> .msg text, and the messages X uses directly.
function loadPackage(dir) {
  const msgs = new Map();
  for (const f of fs.readdirSync(dir).filter((f) => f.endsWith(".msg")).sort()) {
    const text = fs.readFileSync(path.join(dir, f), "utf8");
    const deps = [];
    for (const line of text.split("\n")) {
      const code = line.split("#")[0].trim();
      if (!code) continue;
      const [type, name] = code.split(/\s+/);
      if (name && name.includes("=")) continue;  // a constant
      const base = type.replace(/\[.*\]$/, "").replace(/<=\d+$/, "");
      if (!PRIMITIVES.has(base) && !deps.includes(base)) deps.push(base.replace(/^walk_msgs\/(msg\/)?/, ""));
    }
    msgs.set(f.slice(0, -4), { text, deps });
  }
  return msgs;
}

function closure(msgs, name) {
  const seen = new Set();
  const visit = (n) => {
    for (const d of msgs.get(n).deps) {
      if (!msgs.has(d)) throw new Error(`${n}.msg uses ${d}, which is not in the package`);
      if (!seen.has(d)) { seen.add(d); visit(d); }
    }
  };
  visit(name);
  return seen;
}

// The complete definition of X as rosbag2 stores it, assembled here from the .msg files.
function fullText(msgs, name) {
  let t = msgs.get(name).text;
  for (const d of closure(msgs, name)) t += `${SEPARATOR}\nMSG: walk_msgs/msg/${d}\n${msgs.get(d).text}`;
  return t;
}

function rosReader(text) { return new rosmsg2.MessageReader(parseMsg(text, { ros2: true })); }

function main() {
  const [msgDir, ros2File, ...omgFiles] = process.argv.slice(2);
  if (!msgDir || !ros2File || omgFiles.length === 0) throw new Error("usage: ros2_bag_check.js MSG_DIR ROS2.mcap OMGIDL.mcap...");
  const msgs = loadPackage(msgDir);
  if (msgs.size < 10) fail(`only ${msgs.size} .msg files in ${msgDir}`);
  const pkgReaders = new Map();
  const pkgReader = (n) => {
    if (!pkgReaders.has(n)) pkgReaders.set(n, rosReader(fullText(msgs, n)));
    return pkgReaders.get(n);
  };

  // 1. The same bytes through both layouts.
  const layoutCount = new Map();
  let omgWalk = null;
  for (const file of omgFiles) {
    const f = records(file);
    if (f.header.profile !== "") fail(`${file}: header profile '${f.header.profile}', expected none`);
    const omgReaders = new Map();
    const byTopic = new Map();
    for (const m of f.messages) {
      const ch = f.channels.get(m.channelId);
      const schema = f.schemas.get(ch.schemaId);
      if (!schema || !schema.name.startsWith("walk::msg::")) continue;
      if (schema.encoding !== "omgidl") fail(`${file}: schema ${schema.name} encoding ${schema.encoding}`);
      const type = schema.name.slice("walk::msg::".length);
      if (!omgReaders.has(ch.id)) {
        omgReaders.set(ch.id, new omgidl.MessageReader(schema.name, parseIDL(new TextDecoder().decode(schema.data))));
      }
      if (!msgs.has(type)) { fail(`${type}: no ${type}.msg in the package`); continue; }
      const a = normalize(omgReaders.get(ch.id).readMessage(m.data));
      const b = normalize(pkgReader(type).readMessage(m.data));
      const d = diff(a, b, `${path.basename(file)} ${ch.topic} #${m.sequence} (omgidl vs ${type}.msg)`);
      if (d) fail(d);
      layoutCount.set(type, (layoutCount.get(type) || 0) + 1);
      if (!byTopic.has(ch.topic)) byTopic.set(ch.topic, []);
      byTopic.get(ch.topic).push(a);
    }
    if (omgWalk === null) omgWalk = byTopic;
  }

  // 2. The rosbag2-profile file.
  const r = records(ros2File);
  if (!r.header || r.header.profile !== "ros2") fail(`${ros2File}: header profile '${r.header && r.header.profile}', expected ros2`);
  for (const s of r.schemas.values()) {
    const m = /^walk_msgs\/msg\/([A-Z][A-Za-z0-9]*)$/.exec(s.name);
    if (s.encoding !== "ros2msg") fail(`schema ${s.name}: encoding '${s.encoding}', expected ros2msg`);
    if (!m || !msgs.has(m[1])) { fail(`schema name '${s.name}' is not walk_msgs/msg/<a generated message>`); continue; }
    const got = new TextDecoder().decode(s.data);
    // Dependencies in any order: compare the sections as a set.
    const parts = got.split(`${SEPARATOR}\nMSG: `);
    if (parts[0] !== msgs.get(m[1]).text) fail(`schema ${s.name}: the top-level text is not ${m[1]}.msg`);
    const want = closure(msgs, m[1]);
    const seen = new Set();
    for (const p of parts.slice(1)) {
      const nl = p.indexOf("\n");
      const dep = p.slice(0, nl).replace(/^walk_msgs\/msg\//, "");
      if (!want.has(dep)) fail(`schema ${s.name}: section ${p.slice(0, nl)} is not a dependency`);
      else if (p.slice(nl + 1) !== msgs.get(dep).text) fail(`schema ${s.name}: section ${dep} differs from ${dep}.msg`);
      seen.add(dep);
    }
    if (seen.size !== want.size) fail(`schema ${s.name}: ${seen.size} dependency sections, ${want.size} expected`);
  }
  for (const c of r.channels.values()) {
    if (c.messageEncoding !== "cdr") fail(`${c.topic}: message encoding ${c.messageEncoding}`);
    if (!/^\/walk\/[a-z_]+\/[a-z_]+$/.test(c.topic)) fail(`channel topic '${c.topic}' is not a ROS 2 name /walk/...`);
    if (!r.schemas.has(c.schemaId)) fail(`${c.topic}: no schema`);
    const q = c.metadata.get("offered_qos_profiles");
    if (!q || !/^- history: \d+\n  depth: \d+\n  reliability: [12]\n  durability: [12]\n  deadline:\n    sec: \d+\n    nsec: \d+\n/.test(q) ||
        !q.includes("  avoid_ros_namespace_conventions: false\n")) {
      fail(`${c.topic}: offered_qos_profiles ${JSON.stringify(q)}`);
    } else if (!q.includes("reliability: 1\n") || !q.includes("durability: 1\n")) {
      fail(`${c.topic}: offered QoS not RELIABLE TRANSIENT_LOCAL as our writers offer: ${JSON.stringify(q)}`);
    } else if (c.topic === "/walk/mpc/com_plan" &&
               !q.includes("  deadline:\n    sec: 0\n    nsec: 50000000\n  lifespan:") ||
               c.topic === "/walk/mpc/com_plan" && !q.includes("  liveliness_lease_duration:\n    sec: 5\n    nsec: 0\n")) {
      fail(`${c.topic}: not the 50 ms deadline and 5 s lease of deploy/qos/walk_qos.xml: ${JSON.stringify(q)}`);
    }
  }
  const fileReaders = new Map();
  const ros2Walk = new Map();
  for (const m of r.messages) {
    const ch = r.channels.get(m.channelId);
    if (!fileReaders.has(ch.id)) fileReaders.set(ch.id, rosReader(new TextDecoder().decode(r.schemas.get(ch.schemaId).data)));
    const topic = ch.topic.slice("/walk/".length);
    if (!ros2Walk.has(topic)) ros2Walk.set(topic, []);
    ros2Walk.get(topic).push(normalize(fileReaders.get(ch.id).readMessage(m.data)));
  }
  for (const t of ["estimator/com_state", "plant/state", "plant/ground_truth", "mpc/com_plan"]) {
    const list = ros2Walk.get(t) || [];
    if (list.length < 1000) { fail(`ros2 profile: ${t}: ${list.length} messages`); continue; }
    let last = -1;
    for (const v of list) {
      const tick = Number(v.tick.slice(0, -1));
      if (!(tick >= last)) { fail(`ros2 profile: ${t}: tick ${tick} after ${last}`); break; }
      last = tick;
    }
  }
  const com = ros2Walk.get("estimator/com_state") || [];
  for (let i = 0; i < com.length; ++i) {
    if (Number(com[i].tick.slice(0, -1)) !== i) { fail(`ros2 profile: com_state #${i} has tick ${com[i].tick}`); break; }
    if (Math.abs(com[i].com_position.z - 0.8) > 1e-9) { fail(`ros2 profile: CoM height ${com[i].com_position.z} at tick ${i}`); break; }
  }
  const lastCom = com.length ? com[com.length - 1].com_position : { x: 0 };
  if (!(lastCom.x > 0.8)) fail(`ros2 profile: the CoM ends at x = ${lastCom.x} m, expected past 0.8 m (6 steps of 0.2 m)`);

  // 3. The same lockstep walk in both profiles.
  const skip = new Set(["solve_time_us"]);
  let compared = 0;
  for (const [topic, list] of omgWalk) {
    if (topic === "system/status") continue;
    const other = ros2Walk.get(topic) || [];
    const byTick = (l) => { const m = new Map(); for (const v of l) if (!m.has(v.tick)) m.set(v.tick, v); return m; };
    const a = byTick(list), b = byTick(other);
    if (a.size !== b.size) fail(`${topic}: ${a.size} ticks in the default profile, ${b.size} in ros2`);
    for (const [tick, v] of a) {
      if (!b.has(tick)) { fail(`${topic}: tick ${tick} missing in the ros2 profile`); break; }
      const d = diff(v, b.get(tick), `${topic} tick ${tick} (default vs ros2 profile)`, skip);
      if (d) { fail(d); break; }
      ++compared;
    }
  }
  for (const t of ["estimator/com_state", "plant/state", "plant/ground_truth", "mpc/com_plan", "planner/footstep_plan",
                   "injector/perturbation"]) {
    if (!ros2Walk.has(t)) fail(`ros2 profile: no ${t}`);
  }

  const types = [...layoutCount.keys()].sort();
  for (const t of ["ComPlan", "ComState", "FootstepPlan", "GroundTruth", "JointCommand", "Perturbation", "PlantState",
                   "ServiceStatus", "WalkCommand", "WbcDiagnostics"]) {
    if (!layoutCount.has(t)) fail(`layout: no ${t} message in the default-profile recordings`);
  }
  if (failures.length) {
    console.error(`FAIL: ${failures.length} problem(s)`);
    for (const f of failures) console.error("  " + f);
    process.exit(1);
  }
  const total = [...layoutCount.values()].reduce((s, n) => s + n, 0);
  console.log(`OK: layout: ${total} messages of ${types.length} types (${types.join(" ")}) decode equal with omgidl ` +
              `and the generated .msg; ros2 profile: ${r.messages.length} messages on ${r.channels.size} topics ` +
              `decoded with their ros2msg schemas; ${compared} ticks equal to the default-profile run`);
}

try {
  main();
} catch (e) {
  console.error("FAIL: " + (e && e.stack ? e.stack : e));
  process.exit(1);
}
