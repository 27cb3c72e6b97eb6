// Foxglove's own WebSocket client (@foxglove/ws-protocol) against walk-foxglove-bridge on a
// running real-time walk: lists the channels, subscribes to the CoM state (1 kHz) and the 3D
// scene (50 Hz), decodes every message with Foxglove's OMG IDL decoders from the advertised
// schemas, checks the values, and counts what arrived against what was published over the
// subscription's window. Ends when the server closes (walk-launch stops the bridge at the end).
// usage: node live_check.js PORT EXPECTED_TOPICS(comma separated) [TIMEOUT_S]
"use strict";
const { connect, waitForTopics, readerFor, bytes } = require("./common");

const port = Number(process.argv[2]);
const expectedTopics = process.argv[3].split(",");
const timeoutS = Number(process.argv[4] || 120);
const COM = "estimator/com_state", SCENE = "viz/scene", PLAN = "planner/footstep_plan";
const SCENE_PERIOD_TICKS = 20;  // walk-viz: one scene per 20 ms of plant time
const failures = [];
const check = (cond, what) => {
  if (!cond) failures.push(what);
  return cond;
};

const state = connect(port);
const com = { ticks: [], firstWall: 0, lastWall: 0, badValues: 0, outOfOrder: 0, z: [] };
const scene = { ticks: [], firstWall: 0, lastWall: 0, noTick: 0 };
let plans = 0;
const subs = new Map();  // subscription id -> { topic, reader }

state.client.on("message", (m) => {
  const s = subs.get(m.subscriptionId);
  if (!s) return failures.push(`message for unknown subscription ${m.subscriptionId}`);
  const now = Date.now();
  const msg = s.reader.readMessage(bytes(m.data));
  if (s.topic === COM) {
    const t = Number(msg.tick);
    if (com.ticks.length === 0) com.firstWall = now;
    com.lastWall = now;
    if (com.ticks.length > 0 && t <= com.ticks[com.ticks.length - 1]) com.outOfOrder++;
    com.ticks.push(t);
    const p = msg.com_position;
    const ok = [p.x, p.y, p.z, msg.time].every(Number.isFinite) && Math.abs(msg.time - t * 0.001) < 1e-9;
    if (!ok) com.badValues++;
    com.z.push(p.z);
  } else if (s.topic === SCENE) {
    if (scene.ticks.length === 0) scene.firstWall = now;
    scene.lastWall = now;
    let tick = null;
    for (const e of msg.entities) for (const kv of e.metadata) if (kv.key === "tick") tick = Number(kv.value);
    if (tick === null) scene.noTick++;
    else scene.ticks.push(tick);
  } else if (s.topic === PLAN) {
    plans++;
    check(msg.phases.length > 0 && msg.footsteps !== undefined, "footstep plan decodes with phases");
  }
});

function ratio(ticks, period) {
  // Distinct samples received over the samples published from the first received to the last.
  const distinct = new Set(ticks).size;
  if (ticks.length < 2) return { distinct, expected: 0, ratio: 0 };
  const expected = Math.round((ticks[ticks.length - 1] - ticks[0]) / period) + 1;
  return { distinct, expected, ratio: distinct / expected };
}

function finish() {
  const c = ratio(com.ticks, 1), s = ratio(scene.ticks, SCENE_PERIOD_TICKS);
  const comRate = com.ticks.length / Math.max(1e-3, (com.lastWall - com.firstWall) / 1000);
  const sceneRate = scene.ticks.length / Math.max(1e-3, (scene.lastWall - scene.firstWall) / 1000);
  const zs = com.z.slice().sort((a, b) => a - b);
  const zMedian = zs.length ? zs[Math.floor(zs.length / 2)] : NaN;
  const topics = [...state.byTopic.keys()].sort();
  for (const t of expectedTopics) check(state.byTopic.has(t), `channel ${t} advertised (got ${topics.join(", ")})`);
  for (const ch of state.channels.values()) {
    check(ch.encoding === "cdr" && ch.schemaEncoding === "omgidl", `${ch.topic}: cdr/omgidl, got ${ch.encoding}/${ch.schemaEncoding}`);
    check(/^(walk::msg|foxglove)::[A-Za-z]+$/.test(ch.schemaName), `${ch.topic}: schemaName ${ch.schemaName}`);
  }
  check(state.serverInfo && state.serverInfo.name === "walk-foxglove-bridge", "serverInfo from walk-foxglove-bridge");
  check(state.ws.protocol === "foxglove.websocket.v1", `subprotocol negotiated: '${state.ws.protocol}'`);
  // The walk is 10 s at 1 kHz: the subscription must cover most of it.
  check(c.expected >= 5000, `${COM}: a window of ${c.expected} ticks (want >= 5000)`);
  check(c.ratio >= 0.95, `${COM}: received ${c.distinct} of ${c.expected} published (${(100 * c.ratio).toFixed(1)}%, want >= 95%)`);
  check(s.expected >= 250, `${SCENE}: a window of ${s.expected} scenes (want >= 250)`);
  check(s.ratio >= 0.95, `${SCENE}: received ${s.distinct} of ${s.expected} published (${(100 * s.ratio).toFixed(1)}%, want >= 95%)`);
  check(scene.noTick === 0, `${SCENE}: ${scene.noTick} scenes without the status entity's tick`);
  check(com.outOfOrder === 0, `${COM}: ${com.outOfOrder} ticks out of order`);
  check(com.badValues === 0, `${COM}: ${com.badValues} samples with non-finite values or time != tick x 1 ms`);
  check(Math.abs(zMedian - 0.8) < 0.05, `${COM}: median CoM height ${zMedian} m (want 0.8 +- 0.05)`);
  check(plans >= 1, `${PLAN}: the latest plan arrives on subscribing (got ${plans})`);
  check(state.statuses.filter((x) => x.level >= 2).length === 0,
    `no error status from the server: ${JSON.stringify(state.statuses)}`);
  const summary = {
    channels: topics,
    com_state: { received: com.ticks.length, distinct: c.distinct, published_in_window: c.expected,
      ratio: Number(c.ratio.toFixed(4)), rate_hz: Math.round(comRate), median_com_z: zMedian },
    scene: { received: scene.ticks.length, distinct: s.distinct, published_in_window: s.expected,
      ratio: Number(s.ratio.toFixed(4)), rate_hz: Number(sceneRate.toFixed(1)) },
    footstep_plans: plans,
  };
  console.log(JSON.stringify(summary));
  if (failures.length) {
    for (const f of failures) console.log("FAIL: " + f);
    process.exit(1);
  }
  console.log("live_check: OK");
  process.exit(0);
}

const killer = setTimeout(() => {
  failures.push(`the server did not close within ${timeoutS} s`);
  finish();
}, timeoutS * 1000);
state.client.on("close", () => {
  clearTimeout(killer);
  finish();
});
state.client.on("error", (e) => console.log(`client error: ${e && e.message}`));

waitForTopics(state, [COM, SCENE, PLAN], 60000).then(
  () => {
    for (const topic of [COM, SCENE, PLAN]) {
      const ch = state.byTopic.get(topic);
      const reader = readerFor(ch);
      subs.set(state.client.subscribe(ch.id), { topic, reader });
    }
    console.log(`live_check: subscribed to ${COM}, ${SCENE}, ${PLAN} of ${state.channels.size} channels`);
  },
  (e) => {
    console.log("FAIL: " + e.message);
    process.exit(1);
  });
