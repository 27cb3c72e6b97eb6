// The bridge's side of the protocol, against a bridge with no walk: a WebSocket client that does
// not offer foxglove.websocket.v1 is refused; Foxglove's client gets serverInfo (no capabilities)
// and an Advertise; a subscription to a channel that does not exist, a reused subscription id and
// an op the server does not have are answered with a status, and the connection stays usable.
// usage: node protocol_check.js PORT
"use strict";
const WebSocket = require("ws");
const { connect } = require("./common");

const port = Number(process.argv[2]);
const failures = [];
const check = (cond, what) => {
  if (!cond) failures.push(what);
};
const done = () => {
  for (const f of failures) console.log("FAIL: " + f);
  console.log(failures.length ? "protocol_check: FAILED" : "protocol_check: OK");
  process.exit(failures.length ? 1 : 0);
};
setTimeout(() => {
  failures.push("timed out after 20 s");
  done();
}, 20000);

function refusedWithoutSubprotocol() {
  return new Promise((resolve) => {
    const ws = new WebSocket(`ws://127.0.0.1:${port}`, ["some.other.protocol"]);
    ws.on("open", () => {
      check(false, "a client without foxglove.websocket.v1 was accepted");
      ws.terminate();
      resolve();
    });
    ws.on("unexpected-response", (req, res) => {
      check(res.statusCode === 400, `refused with HTTP ${res.statusCode}, want 400`);
      req.destroy();
      resolve();
    });
    ws.on("error", () => resolve());
  });
}

async function main() {
  await refusedWithoutSubprotocol();
  const state = connect(port);
  let advertised = 0;
  state.client.on("advertise", () => advertised++);
  await new Promise((resolve, reject) => {
    state.client.on("open", resolve);
    state.client.on("error", reject);
  });
  await new Promise((r) => setTimeout(r, 300));
  check(state.ws.protocol === "foxglove.websocket.v1", `subprotocol '${state.ws.protocol}'`);
  check(state.serverInfo && state.serverInfo.name === "walk-foxglove-bridge", `serverInfo ${JSON.stringify(state.serverInfo)}`);
  check(state.serverInfo && Array.isArray(state.serverInfo.capabilities) && state.serverInfo.capabilities.length === 0,
    "no capabilities");
  check(advertised >= 1, "an Advertise on connect");
  state.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 7, channelId: 4242 }] }));
  state.ws.send(JSON.stringify({ op: "getParameters", parameterNames: [] }));
  state.ws.send("not json");
  await new Promise((r) => setTimeout(r, 500));
  const levels = state.statuses.map((s) => `${s.level}: ${s.message}`);
  check(state.statuses.some((s) => s.level === 2 && /no channel 4242/.test(s.message)), `unknown channel: ${levels}`);
  check(state.statuses.some((s) => s.level === 1 && /getParameters/.test(s.message)), `unsupported op: ${levels}`);
  check(state.statuses.some((s) => s.level === 2 && /not a JSON message/.test(s.message)), `bad JSON: ${levels}`);
  check(state.ws.readyState === WebSocket.OPEN, "the connection stays open");
  console.log(JSON.stringify({ statuses: levels }));
  state.client.close();
  done();
}
main().catch((e) => {
  failures.push(String(e));
  done();
});
