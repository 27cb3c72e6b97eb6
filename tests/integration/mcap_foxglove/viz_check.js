// Reads walk-launch recordings with Foxglove's own libraries (@mcap/core, @foxglove/omgidl-*) and
// checks the 3D scene walk-viz published, the Foxglove layout's paths, and that walk-viz did not
// change the walk.
// usage: node viz_check.js WITH_VIZ.mcap WITHOUT_VIZ.mcap LAYOUT.json URDF
"use strict";
const fs = require("fs");
const { McapStreamReader } = require("@mcap/core");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

// topic -> { schemaName, messages: [decoded] } for every channel with a schema.
function readAll(file) {
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(new Uint8Array(fs.readFileSync(file)));
  const schemas = new Map();
  const channels = new Map();
  const readers = new Map();
  const topics = new Map();
  for (let rec; (rec = stream.nextRecord()); ) {
    if (rec.type === "Schema") schemas.set(rec.id, rec);
    else if (rec.type === "Channel") {
      channels.set(rec.id, rec);
      const s = schemas.get(rec.schemaId);
      // The summary section repeats every channel: keep the first.
      if (!topics.has(rec.topic)) topics.set(rec.topic, { schemaName: s ? s.name : "", encoding: s ? s.encoding : "", messages: [] });
    } else if (rec.type === "Message") {
      const ch = channels.get(rec.channelId);
      if (ch.schemaId === 0) continue;
      let reader = readers.get(ch.id);
      if (!reader) {
        const s = schemas.get(ch.schemaId);
        reader = new MessageReader(s.name, parseIDL(new TextDecoder().decode(s.data)));
        readers.set(ch.id, reader);
      }
      topics.get(ch.topic).messages.push(reader.readMessage(rec.data));
    }
  }
  return topics;
}

const failures = [];
function check(cond, what) {
  if (!cond) failures.push(what);
  return cond;
}

// A Foxglove message path (topic, then .field, [index], {field==value} filters) evaluated on the
// decoded messages of a topic: the values it reaches in the first message that has them.
function resolvePath(topics, path) {
  const m = /^("([^"]+)"|[A-Za-z0-9_/]+)(.*)$/.exec(path);
  if (!m) return { error: `cannot parse '${path}'` };
  const topic = m[2] || m[1];
  const t = topics.get(topic);
  if (!t) return { error: `topic '${topic}' not in the recording` };
  const parts = [];
  const re = /\.([A-Za-z_][A-Za-z0-9_]*)|\[(-?\d+)\]|\{([A-Za-z_][A-Za-z0-9_.]*)==("([^"]*)"|[^}]*)\}/y;
  let rest = m[3];
  re.lastIndex = 0;
  while (re.lastIndex < rest.length) {
    const p = re.exec(rest);
    if (!p) return { error: `cannot parse '${rest.slice(re.lastIndex)}' of '${path}'` };
    if (p[1]) parts.push({ field: p[1] });
    else if (p[2]) parts.push({ index: Number(p[2]) });
    else parts.push({ filter: p[3], value: p[5] !== undefined ? p[5] : Number(p[4]) });
  }
  for (const msg of t.messages) {
    let v = msg;
    let ok = true;
    for (const p of parts) {
      if (p.field !== undefined) {
        if (v === null || typeof v !== "object" || !(p.field in v)) return { error: `'${path}': no field '${p.field}'` };
        v = v[p.field];
      } else if (p.index !== undefined) {
        if (!v || v.length === undefined) return { error: `'${path}': not an array before [${p.index}]` };
        v = v[p.index < 0 ? v.length + p.index : p.index];
        if (v === undefined) { ok = false; break; }
      } else {
        let w = v;
        for (const f of p.filter.split(".")) w = w === undefined ? undefined : w[f];
        if (w === undefined) return { error: `'${path}': filter field '${p.filter}' missing` };
        if (w !== p.value) { ok = false; break; }
      }
    }
    if (ok) return { value: v, topic };
  }
  return { error: `'${path}': no message of '${topic}' reaches it` };
}

function main() {
  const [withFile, withoutFile, layoutFile, urdfFile] = process.argv.slice(2);
  const withViz = readAll(withFile);
  const withoutViz = readAll(withoutFile);

  // 1. The scene: Foxglove's schema names, one SceneUpdate per 20 ms of plant time.
  const scene = withViz.get("viz/scene");
  const tf = withViz.get("viz/tf");
  if (!check(scene, "no viz/scene in the recording") || !check(tf, "no viz/tf in the recording")) return report();
  check(scene.schemaName === "foxglove::SceneUpdate" && scene.encoding === "omgidl",
        `viz/scene schema ${scene.schemaName} (${scene.encoding})`);
  check(tf.schemaName === "foxglove::FrameTransforms", `viz/tf schema ${tf.schemaName}`);
  const truth = withViz.get("plant/ground_truth").messages;
  const byTick = new Map(truth.map((g) => [Number(g.tick), g]));
  const lastTick = Number(truth[truth.length - 1].tick);
  const expectedScenes = Math.floor(lastTick / 20) + 1;
  check(scene.messages.length >= 0.95 * expectedScenes && scene.messages.length <= expectedScenes,
        `${scene.messages.length} scenes for ${lastTick + 1} ticks (expected ${expectedScenes}, one per 20 ticks)`);

  // 2. Every scene: the same nine entities; the robot as one cube per <visual> box of the URDF.
  const urdf = fs.readFileSync(urdfFile, "utf8");
  const visualBoxes = (urdf.match(/<visual>[\s\S]*?<\/visual>/g) || []).filter((v) => v.includes("<box")).length;
  const ids = ["robot", "soles", "support_polygon", "com", "cop", "cop_limits", "footsteps", "push", "status"];
  const push = withViz.get("injector/perturbation").messages[0];
  let arrows = 0;
  let comChecked = 0;
  let onGrid = 0;
  let withRobot = 0;
  for (const u of scene.messages) {
    const got = u.entities.map((e) => e.id);
    if (!check(got.join() === ids.join(), `entities ${got}`)) break;
    const e = Object.fromEntries(u.entities.map((x) => [x.id, x]));
    const meta = Object.fromEntries(e.status.metadata.map((kv) => [kv.key, kv.value]));
    const tick = Number(meta.tick);
    const t = Number(meta.time);
    if (tick % 20 === 0) ++onGrid;
    if (e.robot.cubes.length === visualBoxes) ++withRobot;
    else check(e.robot.cubes.length === 0, `robot: ${e.robot.cubes.length} cubes, URDF has ${visualBoxes} visual boxes`);
    check(e.soles.lines.length === 2 && e.soles.lines.every((l) => l.points.length === 4), "soles: two outlines of 4 corners");
    check(e.footsteps.lines.length === withViz.get("planner/footstep_plan").messages.slice(-1)[0].footsteps.length,
          "footsteps: one outline per planned step");
    check(e.cop_limits.lines.length === 2, "cop_limits: feet and inset outlines");
    const g = byTick.get(tick);
    if (g) {
      const c = e.com.spheres[0].pose.position;
      check(c.x === g.com_position.x && c.y === g.com_position.y && c.z === g.com_position.z,
            `com sphere at tick ${tick} is not ground truth's CoM`);
      check(Math.abs(e.com.spheres[1].pose.position.z) < 0.01, "com projection not on the ground");
      ++comChecked;
    }
    // The push arrow during the impact [time, time + max(duration, 20 ms)), none outside.
    // Half a tick of tolerance: plant times are sums of 1 ms steps.
    const during = t >= push.time - 5e-4 && t < push.time + Math.max(push.duration, 0.02) - 5e-4;
    if (during) {
      if (check(e.push.arrows.length === 1, `no push arrow at t = ${t}`)) {
        const a = e.push.arrows[0];
        check(Math.abs(a.shaft_length + a.head_length - 0.05 * push.impulse) < 1e-9,
              `arrow length ${a.shaft_length + a.head_length} for ${push.impulse} N s`);
        ++arrows;
      }
    } else {
      check(e.push.arrows.length === 0, `a push arrow at t = ${t}, outside the impact`);
    }
  }
  check(arrows >= 1, "no scene showed the push");
  check(onGrid >= 0.95 * scene.messages.length, `only ${onGrid} of ${scene.messages.length} scenes on the 20-tick grid`);
  check(withRobot >= 0.95 * scene.messages.length, `only ${withRobot} of ${scene.messages.length} scenes drew the robot`);
  check(comChecked >= 0.9 * scene.messages.length, `only ${comChecked} scenes matched a ground-truth tick`);
  const lastTf = tf.messages[tf.messages.length - 1];
  check(lastTf.transforms.length >= 2 && lastTf.transforms[0].parent_frame_id === "world" &&
        lastTf.transforms[0].child_frame_id === "base", "viz/tf: world <- base first");

  // 3. The layout: every topic and message path it references exists in the recording.
  const layout = JSON.parse(fs.readFileSync(layoutFile, "utf8"));
  let paths = 0;
  for (const [id, cfg] of Object.entries(layout.configById)) {
    for (const topic of Object.keys(cfg.topics || {})) {
      ++paths;
      check(withViz.has(topic) && withViz.get(topic).messages.length > 0, `${id}: topic ${topic} not recorded`);
    }
    const list = (cfg.paths || []).map((p) => p.value);
    if (cfg.topicPath) list.push(cfg.topicPath);
    for (const p of list) {
      ++paths;
      const r = resolvePath(withViz, p);
      if (!check(!r.error, `${id}: ${r.error}`)) continue;
      if (id.startsWith("Plot!")) check(typeof r.value === "number", `${id}: '${p}' is not a number`);
    }
  }
  check(paths >= 10, `the layout references only ${paths} paths`);

  // 4. walk-viz did not change the walk: the same CoM at every tick as without it.
  const other = withoutViz.get("plant/ground_truth").messages;
  check(!withoutViz.has("viz/scene"), "the run without walk-viz has viz/scene");
  check(other.length === truth.length, `${truth.length} vs ${other.length} ground-truth ticks`);
  let maxDiff = 0;
  const otherByTick = new Map(other.map((g) => [Number(g.tick), g]));
  for (const g of truth) {
    const o = otherByTick.get(Number(g.tick));
    if (!o) { failures.push(`tick ${g.tick} missing without walk-viz`); break; }
    for (const k of ["x", "y", "z"]) maxDiff = Math.max(maxDiff, Math.abs(g.com_position[k] - o.com_position[k]));
  }
  check(maxDiff <= 1e-9, `CoM differs by ${maxDiff} m with and without walk-viz`);
  console.log(`scenes ${scene.messages.length} (expected ${expectedScenes}; ${onGrid} on the 20-tick grid, ` +
              `${withRobot} with the robot's ${visualBoxes} cubes), ` +
              `push arrows in ${arrows} scenes, layout paths ${paths}, max CoM difference with/without walk-viz ${maxDiff} m`);
  return report();
}

function report() {
  if (failures.length) {
    console.error(`FAIL: ${failures.length} problem(s)`);
    for (const f of failures.slice(0, 20)) console.error("  " + f);
    process.exit(1);
  }
  console.log("OK: viz/scene and viz/tf decoded by Foxglove's libraries; layout paths all present");
}

main();
