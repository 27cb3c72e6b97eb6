// Prints the log time (RFC3339) of the first viz/scene message that draws the push arrow, and of
// plant tick 2500 (t = 2.5 s), from a converted recording.
const fs = require("fs");
const { McapStreamReader } = require("@mcap/core");
const { parseRos2idl } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");
const r = new McapStreamReader(); r.append(fs.readFileSync(process.argv[2]));
const schemas = new Map(), chans = new Map(); let first, arrow, tick2500;
const rfc = (ns) => new Date(Number(ns / 1000000n)).toISOString().replace(/\.\d+Z$/, "." + String(ns % 1000000000n).padStart(9, "0") + "Z");
for (let rec; (rec = r.nextRecord()); ) {
  if (rec.type === "Schema") schemas.set(rec.id, rec);
  if (rec.type === "Channel") chans.set(rec.id, { topic: rec.topic, reader: new MessageReader(parseRos2idl(new TextDecoder().decode(schemas.get(rec.schemaId).data))) });
  if (rec.type === "Message") {
    first ??= rec.logTime;
    const c = chans.get(rec.channelId);
    if (c.topic === "viz/scene" && arrow == undefined) { const m = c.reader.readMessage(rec.data); if (m.entities.some((e) => e.arrows.length > 0)) arrow = rec.logTime; }
    if (c.topic === "plant/ground_truth" && tick2500 == undefined) { const m = c.reader.readMessage(rec.data); if (m.tick >= 2500n) tick2500 = rec.logTime; }
  }
}
console.log(JSON.stringify({ start: rfc(first), tick2500: rfc(tick2500), tick2500_s: Number(tick2500 - first) / 1e9, arrow: arrow && rfc(arrow), arrow_s: arrow && Number(arrow - first) / 1e9 }));
