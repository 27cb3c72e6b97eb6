// Decodes the first message of every channel of a converted recording with the libraries Foxglove
// Studio 1.48 uses (@foxglove/rosmsg 4.2.1 parseRos2idl, @foxglove/rosmsg2-serialization 2.0.x).
const fs = require("fs");
const { McapStreamReader } = require("@mcap/core");
const { parseRos2idl } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");
const r = new McapStreamReader(); r.append(fs.readFileSync(process.argv[2]));
const schemas = new Map(), chans = new Map(), seen = new Set();
for (let rec; (rec = r.nextRecord()); ) {
  if (rec.type === "Schema") schemas.set(rec.id, rec);
  if (rec.type === "Channel") { const s = schemas.get(rec.schemaId); const defs = parseRos2idl(new TextDecoder().decode(s.data)); chans.set(rec.id, { topic: rec.topic, s, defs, reader: new MessageReader(defs) }); }
  if (rec.type === "Message" && !seen.has(rec.channelId)) {
    const c = chans.get(rec.channelId); seen.add(rec.channelId);
    const msg = c.reader.readMessage(rec.data);
    console.log(c.topic, c.s.name, c.s.encoding, "root:", c.defs[0].name, JSON.stringify(msg, (k, v) => typeof v === "bigint" ? Number(v) : (ArrayBuffer.isView(v) ? Array.from(v).slice(0, 4) : v)).slice(0, 300));
  }
}
