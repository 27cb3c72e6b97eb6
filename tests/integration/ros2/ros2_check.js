// A ROS 2 node (Foxglove's @foxglove/ros2, the only ROS 2 implementation installable here) on a
// running walk started with --ros2: it must see our topics as ROS 2 topics of the right types and
// decode the CoM state with the generated walk_msgs definitions (build/ros2/walk_msgs/msg, made from
// idl/walk_types.idl by idl/idl_to_ros2.py).
// usage: node ros2_check.js DOMAIN SECONDS MSG_DIR
"use strict";
const fs = require("fs");
const path = require("path");
const { RosNode } = require("@foxglove/ros2");
const { UdpSocketNode } = require("@foxglove/ros2/nodejs");
const { parse } = require("@foxglove/rosmsg");

// ComState as rosbag2 would store it: ComState.msg, then the one message it uses.
function comStateDefinition(dir) {
  const read = (n) => fs.readFileSync(path.join(dir, n + ".msg"), "utf8");
  return read("ComState") + "=".repeat(80) + "\nMSG: walk_msgs/msg/Vec3\n" + read("Vec3");
}

async function main() {
  const domainId = Number(process.argv[2]);
  const seconds = Number(process.argv[3] || 20);
  const COM_STATE = comStateDefinition(process.argv[4]);
  const node = new RosNode({ name: "walk_ros2_check", domainId, udpSocketCreate: UdpSocketNode.Create,
                             addresses: ["127.0.0.1"] });
  await node.start();
  const want = {
    "/walk/estimator/com_state": "walk_msgs/msg/ComState",
    "/walk/plant/state": "walk_msgs/msg/PlantState",
    "/walk/mpc/com_plan": "walk_msgs/msg/ComPlan",
  };
  const deadline = Date.now() + seconds * 1000;
  let topics = [];
  while (Date.now() < deadline) {
    topics = node.getPublishedTopics();
    if (Object.entries(want).every(([t, ty]) => topics.some(([a, b]) => a === t && b === ty))) break;
    await new Promise((r) => setTimeout(r, 100));
  }
  const failures = [];
  for (const [t, ty] of Object.entries(want)) {
    if (!topics.some(([a, b]) => a === t && b === ty)) failures.push(`topic ${t} of type ${ty} not seen`);
  }
  const got = [];
  if (failures.length === 0) {
    const sub = node.subscribe({ topic: "/walk/estimator/com_state", dataType: "walk_msgs/msg/ComState",
                                 msgDefinition: parse(COM_STATE, { ros2: true }) });
    await new Promise((resolve) => {
      const timer = setInterval(() => { if (got.length >= 20 || Date.now() > deadline) { clearInterval(timer); resolve(); } }, 50);
      sub.on("message", (_ts, msg) => got.push(msg));
    });
    if (got.length < 20) failures.push(`only ${got.length} ComState samples decoded`);
    for (let i = 1; i < got.length; ++i) {
      const a = got[i - 1], b = got[i];
      // Consecutive samples: the tick advances and the time is tick / 1 kHz.
      if (!(Number(b.tick) > Number(a.tick))) failures.push(`tick ${b.tick} after ${a.tick}`);
      if (Math.abs(b.time - Number(b.tick) * 0.001) > 1e-9) failures.push(`time ${b.time} at tick ${b.tick}`);
      if (!(Math.abs(b.com_position.z - 0.8) < 0.05)) failures.push(`CoM height ${b.com_position.z}`);
    }
  }
  await node.shutdown();
  if (failures.length) {
    console.error(`FAIL: ${failures.length} problem(s); topics seen: ${JSON.stringify(topics)}`);
    for (const f of failures.slice(0, 10)) console.error("  " + f);
    process.exit(1);
  }
  const last = got[got.length - 1];
  console.log(`OK: ROS 2 topics ${Object.keys(want).join(", ")} seen with their types; ${got.length} ComState ` +
              `decoded (last tick ${last.tick}, CoM (${last.com_position.x.toFixed(4)}, ${last.com_position.y.toFixed(4)}, ` +
              `${last.com_position.z.toFixed(4)}))`);
  process.exit(0);
}

main().catch((e) => { console.error("FAIL: " + (e && e.stack ? e.stack : e)); process.exit(1); });
