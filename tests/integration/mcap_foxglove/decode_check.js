// Reads an MCAP file with Foxglove's own libraries and compares every decoded message with the
// values the test publisher wrote as JSON lines.
// usage: node decode_check.js FILE.mcap EXPECTED.jsonl
"use strict";
const fs = require("fs");
const { McapStreamReader, McapIndexedReader } = require("@mcap/core");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

function normalize(v) {
  if (typeof v === "bigint") return Number(v);
  if (ArrayBuffer.isView(v)) return Array.from(v, normalize);
  if (Array.isArray(v)) return v.map(normalize);
  if (v !== null && typeof v === "object") {
    const o = {};
    for (const k of Object.keys(v).sort()) o[k] = normalize(v[k]);
    return o;
  }
  return v;
}

function diff(a, b, path) {
  if (typeof a !== typeof b) return `${path}: ${JSON.stringify(a)} vs ${JSON.stringify(b)}`;
  if (Array.isArray(a)) {
    if (!Array.isArray(b) || a.length !== b.length) return `${path}: length ${a.length} vs ${b && b.length}`;
    for (let i = 0; i < a.length; ++i) {
      const d = diff(a[i], b[i], `${path}[${i}]`);
      if (d) return d;
    }
    return null;
  }
  if (a !== null && typeof a === "object") {
    const ka = Object.keys(a).sort();
    const kb = Object.keys(b).sort();
    if (ka.join(",") !== kb.join(",")) return `${path}: keys ${ka} vs ${kb}`;
    for (const k of ka) {
      const d = diff(a[k], b[k], `${path}.${k}`);
      if (d) return d;
    }
    return null;
  }
  return a === b ? null : `${path}: ${JSON.stringify(a)} vs ${JSON.stringify(b)}`;
}

async function main() {
  const [file, expectedFile] = process.argv.slice(2);
  const bytes = new Uint8Array(fs.readFileSync(file));
  const failures = [];

  // 1. The indexed reader: footer, summary (CRC checked), statistics.
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
  const indexed = await McapIndexedReader.Initialize({ readable });
  if (!indexed.statistics) failures.push("no Statistics in the summary");

  // 2. The stream reader: every record, CRCs validated, messages decoded from the schemas.
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(bytes);
  const schemas = new Map();
  const channels = new Map();
  const readers = new Map();
  const decoded = new Map(); // topic -> [values]
  let messageCount = 0;
  let sawFooter = false;
  for (let rec; (rec = stream.nextRecord()); ) {
    if (rec.type === "Schema") schemas.set(rec.id, rec);
    else if (rec.type === "Channel") channels.set(rec.id, rec);
    else if (rec.type === "Footer") sawFooter = true;
    else if (rec.type === "Message") {
      ++messageCount;
      const ch = channels.get(rec.channelId);
      if (!ch) throw new Error(`message on unknown channel ${rec.channelId}`);
      if (!decoded.has(ch.topic)) decoded.set(ch.topic, []);
      if (ch.schemaId === 0) {
        decoded.get(ch.topic).push({ hex: Buffer.from(rec.data).toString("hex"), meta: ch.metadata });
        continue;
      }
      let reader = readers.get(ch.id);
      if (!reader) {
        const schema = schemas.get(ch.schemaId);
        if (schema.encoding !== "omgidl") throw new Error(`schema encoding ${schema.encoding}`);
        if (ch.messageEncoding !== "cdr") throw new Error(`message encoding ${ch.messageEncoding}`);
        const defs = parseIDL(new TextDecoder().decode(schema.data));
        reader = new MessageReader(schema.name, defs);
        readers.set(ch.id, reader);
      }
      if (rec.logTime < rec.publishTime - 1000000000n) failures.push(`${ch.topic}: log time before publish time`);
      decoded.get(ch.topic).push(normalize(reader.readMessage(rec.data)));
    }
  }
  if (!stream.done()) failures.push("stream reader did not reach the end of the file");
  if (!sawFooter) failures.push("no Footer");
  if (indexed.statistics && Number(indexed.statistics.messageCount) !== messageCount) {
    failures.push(`Statistics message_count ${indexed.statistics.messageCount} != ${messageCount} messages`);
  }

  // 3. Compare with what was published.
  const expected = new Map();
  for (const line of fs.readFileSync(expectedFile, "utf8").split("\n")) {
    if (!line.trim()) continue;
    const e = JSON.parse(line);
    if (!expected.has(e.topic)) expected.set(e.topic, []);
    expected.get(e.topic).push(e);
  }
  let compared = 0;
  for (const [topic, list] of expected) {
    const got = decoded.get(topic) || [];
    if (got.length !== list.length) {
      failures.push(`${topic}: ${got.length} messages recorded, ${list.length} published`);
      continue;
    }
    for (let i = 0; i < list.length; ++i) {
      if (list[i].hex !== undefined) {
        if (got[i].hex !== list[i].hex) failures.push(`${topic}[${i}]: bytes ${got[i].hex} vs ${list[i].hex}`);
        if (got[i].meta.get("dds.type_name") !== list[i].type) failures.push(`${topic}: dds.type_name metadata`);
      } else {
        const d = diff(got[i], normalize(list[i].value), `${topic}[${i}]`);
        if (d) failures.push(d);
      }
      ++compared;
    }
  }
  if (compared === 0) failures.push("nothing compared");
  if (failures.length) {
    console.error(`FAIL: ${failures.length} problem(s)`);
    for (const f of failures.slice(0, 20)) console.error("  " + f);
    process.exit(1);
  }
  console.log(`OK: ${compared} messages on ${expected.size} topics decoded by @mcap/core + ` +
              `@foxglove/omgidl-serialization and equal to the published values (${messageCount} in file)`);
}

main().catch((e) => {
  console.error("FAIL: " + (e && e.stack ? e.stack : e));
  process.exit(1);
});
