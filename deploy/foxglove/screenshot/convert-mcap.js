// Rewrites a walk recording (schemas "omgidl", the recorder's default profile) into one Foxglove
// Studio 1.48 (the last open-source studio-base on npm) can decode: schema encoding "ros2idl"
// (same CDR bytes: the types are @final, plain XCDR1), enums as unsigned long, struct references
// fully scoped, the root struct first, Foxglove's types renamed foxglove_msgs/msg/<Type> (the
// names 1.48's 3D panel recognises). Output: chunked and indexed MCAP (seekable over HTTP).
// Usage: node convert-mcap.js in.mcap out.mcap
const fs = require("fs");
const { McapStreamReader, McapWriter } = require("@mcap/core");

function fixIdl(text, rootName /* "walk::msg::ComState" */) {
  let t = text.replace(/enum\s+(\w+)\s*\{[^}]*\};/g, (m, name) => { enums.add(name); return ""; });
  const enums2 = [...enums];
  for (const e of enums2) t = t.replace(new RegExp(`\\b${e}\\b(?=>?\\s+\\w+\\s*(\\[\\d+\\])?\\s*;)`, "g"), "unsigned long");
  // struct name -> scoped name
  const structs = new Map(); const scope = [];
  for (const line of t.split("\n")) {
    let m = line.match(/^\s*module\s+(\w+)/); if (m) scope.push(m[1]);
    if (/^\s*\};\s*\/\/\s*module/.test(line)) scope.pop();
    m = line.match(/^\s*struct\s+(\w+)/); if (m) structs.set(m[1], [...scope, m[1]].join("::"));
  }
  const lines = t.split("\n").map((line) => {
    if (/^\s+[\w<>:, ]+\s+\w+\s*(\[\d+\])?\s*;/.test(line) && !line.trim().startsWith("const")) {
      const semi = line.indexOf(";");
      return line.slice(0, semi).replace(/(?<![\w:])(\w+)(?=[\s>,])/g, (w) => structs.get(w) ?? w) + line.slice(semi);
    }
    return line;
  });
  t = lines.join("\n");
  // move the root struct (with its @final) into its own module block at the top
  const parts = rootName.split("::"); const leaf = parts.pop();
  const re = new RegExp(`(@final\\s*\\n)?struct\\s+${leaf}\\s*\\{[^}]*\\};`);
  const m = t.match(re);
  if (!m) throw new Error("root struct not found: " + rootName);
  t = t.replace(re, "");
  const head = parts.map((p) => `module ${p} {`).join("\n") + "\n" + m[0] + "\n" + parts.map(() => "};").join("\n") + "\n";
  return head + t;
}
const enums = new Set();

function newName(name) {
  if (name.startsWith("foxglove::")) return "foxglove_msgs/msg/" + name.slice("foxglove::".length);
  return name.replace(/::/g, "/");
}

async function main() {
  const [inPath, outPath] = process.argv.slice(2);
  const reader = new McapStreamReader({ validateCrcs: false });
  reader.append(fs.readFileSync(inPath));
  const fd = fs.openSync(outPath, "w"); let pos = 0n;
  const writable = { position: () => pos, write: async (buf) => { fs.writeSync(fd, buf); pos += BigInt(buf.byteLength); } };
  const writer = new McapWriter({ writable, useChunks: true, chunkSize: 1024 * 1024, useStatistics: true, useSummaryOffsets: true, useMessageIndex: true, useChunkIndex: true });
  const schemaMap = new Map(), chanMap = new Map(); let n = 0; let started = false;
  for (let rec; (rec = reader.nextRecord()); ) {
    if (rec.type === "Header") { await writer.start({ profile: rec.profile, library: rec.library + " (+convert-mcap.js ros2idl)" }); started = true; }
    else if (rec.type === "Schema") {
      if (schemaMap.has(rec.id)) continue;
      let data = rec.data, encoding = rec.encoding;
      if (rec.encoding === "omgidl") { data = new TextEncoder().encode(fixIdl(new TextDecoder().decode(rec.data), rec.name)); encoding = "ros2idl"; }
      schemaMap.set(rec.id, await writer.registerSchema({ name: newName(rec.name), encoding, data }));
    } else if (rec.type === "Channel") {
      if (chanMap.has(rec.id)) continue;
      chanMap.set(rec.id, await writer.registerChannel({ schemaId: rec.schemaId === 0 ? 0 : schemaMap.get(rec.schemaId), topic: rec.topic, messageEncoding: rec.messageEncoding, metadata: rec.metadata }));
    } else if (rec.type === "Message") {
      await writer.addMessage({ channelId: chanMap.get(rec.channelId), sequence: rec.sequence, logTime: rec.logTime, publishTime: rec.publishTime, data: rec.data }); n++;
    }
  }
  await writer.end(); fs.closeSync(fd);
  console.log(`wrote ${outPath}: ${n} messages, ${schemaMap.size} schemas, ${chanMap.size} channels`);
}
main().catch((e) => { console.error(e); process.exit(1); });
