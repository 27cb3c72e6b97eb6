// Misbehaving Foxglove clients (@foxglove/ws-protocol over `ws`) for the live bridge's tests:
//   node clients.js slow PORT        subscribes to every channel, then stops reading its socket
//                                    (TCP fills up; the bridge must drop, not wait); ends when the
//                                    server goes away
//   node clients.js fast PORT        subscribes to every channel and reads everything (a well-
//                                    behaved client, for comparison); ends when the server goes away
//   node clients.js view PORT TOPICS subscribes to these topics only (comma separated) and reads
//                                    everything, like a Foxglove layout showing a few panels
//   node clients.js drop PORT N K    K times: connects, subscribes to every channel, and after N
//                                    messages disconnects mid-run (abruptly, then cleanly, in turn)
// Each prints one JSON line of what it did; exit 1 if it could not do it.
"use strict";
const { connect } = require("./common");

const [mode, portArg, nArg, kArg] = process.argv.slice(2);
const port = Number(portArg);

// Subscribes to every channel advertised now and later; calls onMessage(count) per message.
function subscribeAll(state, onMessage) {
  const subscribed = new Set();
  let count = 0;
  const sub = () => {
    for (const ch of state.channels.values()) {
      if (subscribed.has(ch.id)) continue;
      subscribed.add(ch.id);
      state.client.subscribe(ch.id);
    }
  };
  state.client.on("advertise", sub);
  state.client.on("open", sub);
  state.client.on("message", () => onMessage(++count));
  return subscribed;
}

if (mode === "slow") {
  const state = connect(port);
  let paused = false, channels = null;
  channels = subscribeAll(state, (count) => {
    // After the first message this client reads nothing more: the kernel's socket buffers fill,
    // then the bridge's queue for it.
    if (!paused && count >= 1 && state.byTopic.has("plant/state")) {
      state.ws._socket.pause();
      paused = true;
      console.log(JSON.stringify({ slow: "paused", after_messages: count, channels: channels.size }));
    }
  });
  state.client.on("error", () => {});
  state.client.on("close", () => {
    console.log(JSON.stringify({ slow: "closed by the server", paused }));
    process.exit(paused ? 0 : 1);
  });
  // A paused socket does not keep node's event loop alive: this timer does. The socket stays
  // paused, so the server's close may never be read; the test stops this client by pid.
  setInterval(() => {}, 1000);
} else if (mode === "fast") {
  const state = connect(port);
  let received = 0;
  const channels = subscribeAll(state, (count) => (received = count));
  state.client.on("error", () => {});
  state.client.on("close", () => {
    console.log(JSON.stringify({ fast: "closed by the server", received, channels: channels.size }));
    process.exit(received > 0 ? 0 : 1);
  });
} else if (mode === "view") {
  const state = connect(port);
  const topics = (nArg || "").split(",");
  const subscribed = new Set();
  let received = 0;
  const sub = () => {
    for (const ch of state.channels.values()) {
      if (!topics.includes(ch.topic) || subscribed.has(ch.id)) continue;
      subscribed.add(ch.id);
      state.client.subscribe(ch.id);
    }
  };
  state.client.on("advertise", sub);
  state.client.on("message", () => received++);
  state.client.on("error", () => {});
  state.client.on("close", () => {
    console.log(JSON.stringify({ view: "closed by the server", received, channels: subscribed.size }));
    process.exit(received > 0 ? 0 : 1);
  });
} else if (mode === "drop") {
  const n = Number(nArg), k = Number(kArg);
  let done = 0;
  const once = () => {
    const state = connect(port);
    let gone = false;
    subscribeAll(state, (count) => {
      if (gone || count < n) return;
      gone = true;
      const abrupt = done % 2 === 0;
      if (abrupt) state.ws.terminate();  // TCP reset, no close handshake
      else state.client.close();
      console.log(JSON.stringify({ drop: done + 1, after_messages: count, abrupt, channels: state.channels.size }));
      if (++done >= k) setTimeout(() => process.exit(0), 100);
      else setTimeout(once, 50);
    });
    state.client.on("error", () => {});
    state.client.on("close", () => {
      if (!gone) {
        console.log(JSON.stringify({ drop: done + 1, error: "the server closed before the client left" }));
        process.exit(1);
      }
    });
  };
  once();
} else {
  console.log("usage: node clients.js slow PORT | fast PORT | view PORT TOPICS | drop PORT N K");
  process.exit(2);
}
