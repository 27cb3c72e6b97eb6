// Shared by the live bridge's test clients: a FoxgloveClient (@foxglove/ws-protocol) over the
// `ws` package, and Foxglove's OMG IDL decoders for the advertised schemas.
"use strict";
const WebSocket = require("ws");
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

// Connects to ws://127.0.0.1:PORT with the foxglove.websocket.v1 subprotocol. Returns
// { client, ws, channels: Map(id -> channel), byTopic: Map(topic -> channel) }.
function connect(port) {
  const ws = new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const state = { client, ws, channels: new Map(), byTopic: new Map(), serverInfo: null, statuses: [] };
  client.on("serverInfo", (info) => (state.serverInfo = info));
  client.on("advertise", (chs) => {
    for (const c of chs) {
      state.channels.set(c.id, c);
      state.byTopic.set(c.topic, c);
    }
  });
  client.on("status", (s) => state.statuses.push(s));
  return state;
}

// Resolves once every topic in `topics` is advertised, or rejects after `timeoutMs`.
function waitForTopics(state, topics, timeoutMs) {
  return new Promise((resolve, reject) => {
    const t0 = Date.now();
    const tick = () => {
      if (topics.every((t) => state.byTopic.has(t))) return resolve();
      if (Date.now() - t0 > timeoutMs) {
        return reject(new Error(`not advertised within ${timeoutMs} ms: ${topics.filter((t) => !state.byTopic.has(t)).join(", ")}` +
          ` (advertised: ${[...state.byTopic.keys()].join(", ")})`));
      }
      setTimeout(tick, 50);
    };
    tick();
  });
}

// A decoder for an advertised channel, from its own schema (omgidl) and schemaName.
function readerFor(channel) {
  if (channel.encoding !== "cdr" || channel.schemaEncoding !== "omgidl") {
    throw new Error(`${channel.topic}: encoding ${channel.encoding}, schemaEncoding ${channel.schemaEncoding}; want cdr, omgidl`);
  }
  return new MessageReader(channel.schemaName, parseIDL(channel.schema));
}

function bytes(dataView) {
  return new Uint8Array(dataView.buffer, dataView.byteOffset, dataView.byteLength);
}

module.exports = { connect, waitForTopics, readerFor, bytes };
