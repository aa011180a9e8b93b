// An independent client of the console's live monitor: @foxglove/ws-protocol's FoxgloveClient over
// the `ws` package, from the npm registry. Run by tests/cli/monitor_node_test.cpp against a
// cdhm-console running offscreen with --monitor:
//
//   node check_monitor.mjs URL TOKEN             the checks below, one JSON line of what was seen
//   node check_monitor.mjs URL TOKEN --load N S  N clients for S seconds, one of them never reading
//   node check_monitor.mjs URL TOKEN --max N     N clients served, the next one refused
//
// Checks: without the token and with a wrong one the connection is closed before any message;
// with it serverInfo has no capability (read-only), the channels include /arm/joints and
// /arm/scene, subscribed messages arrive and decode; a clientAdvertise, a published message and a
// service call are each answered with an error status and the stream goes on.

import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;

const [url, token] = process.argv.slice(2, 4);
const load = process.argv.indexOf("--load");
const fail = (why) => {
  console.error("check_monitor: " + why);
  process.exit(1);
};
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const decoder = new TextDecoder();

function connect(query) {
  const ws = new WebSocket(url + query, [FoxgloveClient.SUPPORTED_SUBPROTOCOL], { rejectUnauthorized: false });
  const client = new FoxgloveClient({ ws });
  const seen = { ws, client, closed: null, serverInfo: null, channels: [], messages: [], statuses: [], bytes: 0 };
  client.on("serverInfo", (i) => (seen.serverInfo = i));
  client.on("advertise", (c) => seen.channels.push(...c));
  client.on("status", (s) => seen.statuses.push(s));
  client.on("message", (m) => {
    seen.bytes += m.data.byteLength;
    seen.messages.push(m);
  });
  client.on("close", (e) => (seen.closed = { code: e.code, reason: e.reason }));
  client.on("error", () => {});
  return seen;
}

async function refused(query, what) {
  const s = connect(query);
  for (let k = 0; k < 100 && !s.closed; ++k) await sleep(50);
  if (!s.closed) fail(`${what}: the connection was not closed`);
  if (s.serverInfo || s.channels.length || s.messages.length) fail(`${what}: data before the close`);
  return s.closed;
}

const max = process.argv.indexOf("--max");
if (max > 0) {
  // N clients connected: the next one is refused.
  const n = Number(process.argv[max + 1]);
  const clients = [];
  for (let k = 0; k < n; ++k) clients.push(connect("?token=" + token));
  for (let k = 0; k < 100 && clients.some((c) => !c.serverInfo); ++k) await sleep(50);
  if (clients.some((c) => !c.serverInfo || c.closed)) fail("the first clients were not served");
  const extra = await refused("?token=" + token, "one client too many");
  console.log(JSON.stringify({ served: n, refused: extra }));
  for (const c of clients) c.ws.terminate();
  process.exit(0);
}

if (load > 0) {
  // N clients subscribed to every channel; the last one stops reading (its socket paused): the
  // server must drop its oldest messages, not grow, and the others go on at their rate.
  const n = Number(process.argv[load + 1]), seconds = Number(process.argv[load + 2]);
  const clients = [];
  for (let k = 0; k < n; ++k) clients.push(connect("?token=" + token));
  for (let k = 0; k < 100 && clients.some((c) => c.channels.length === 0); ++k) await sleep(50);
  for (const c of clients) {
    c.subs = {};
    for (const ch of c.channels) c.subs[c.client.subscribe(ch.id)] = ch.topic;
  }
  await sleep(300);
  if (n > 1) clients[n - 1].ws._socket.pause();  // never reads again
  const start = clients.map((c) => c.messages.length);
  await sleep(seconds * 1000);
  const counts = clients.map((c, k) => c.messages.length - start[k]);
  const states = clients[0].messages.filter((m) => clients[0].subs[m.subscriptionId] === "/arm/state");
  const last = JSON.parse(decoder.decode(states[states.length - 1].data));
  console.log(JSON.stringify({ clients: n, seconds, counts, state: last.state, loop: last.loop }));
  for (const c of clients) c.ws.terminate();
  process.exit(0);
}

const none = await refused("", "no token");
const wrong = await refused("?token=" + token + "x", "a wrong token");

const s = connect("?token=" + token);
for (let k = 0; k < 100 && s.channels.length === 0; ++k) await sleep(50);
if (!s.serverInfo) fail("no serverInfo");
if (s.serverInfo.capabilities.length !== 0) fail("capabilities: " + JSON.stringify(s.serverInfo.capabilities));
const topics = s.channels.map((c) => c.topic);
for (const t of ["/arm/joints", "/arm/cables", "/arm/tip", "/arm/state", "/arm/scene", "/arm/events", "/robot_description"])
  if (!topics.includes(t)) fail("not advertised: " + t);
for (const c of s.channels) {
  if (c.encoding !== "json" || c.schemaEncoding !== "jsonschema") fail(`${c.topic}: ${c.encoding} ${c.schemaEncoding}`);
  JSON.parse(c.schema);
}
const subs = {};
for (const c of s.channels) subs[s.client.subscribe(c.id)] = c.topic;
// Until the arm runs (the console pretensions first; an instrumented build takes longer), then 2 s.
const stateNow = () => {
  const m = s.messages.filter((x) => subs[x.subscriptionId] === "/arm/state").pop();
  return m ? JSON.parse(decoder.decode(m.data)).state : undefined;
};
for (let k = 0; k < 1200 && stateNow() !== "Running"; ++k) await sleep(100);
if (stateNow() !== "Running") fail("the arm did not run within 120 s (state " + stateNow() + ")");
const from = s.messages.length;
const t0 = Date.now();
await sleep(2000);
const window = (Date.now() - t0) / 1000;
const by = {};
for (const m of s.messages.slice(from)) (by[subs[m.subscriptionId]] ??= []).push(JSON.parse(decoder.decode(m.data)));
// The URDF came once, when subscribed.
by["/robot_description"] = s.messages.filter((m) => subs[m.subscriptionId] === "/robot_description").map((m) => JSON.parse(decoder.decode(m.data)));
for (const t of ["/arm/joints", "/arm/cables", "/arm/tip", "/arm/state", "/arm/scene", "/robot_description"])
  if (!by[t]?.length) fail("no message on " + t);
const joints = by["/arm/joints"], states = by["/arm/state"];
if (joints[0].measured_rad.length !== 24) fail("measured_rad has " + joints[0].measured_rad.length);
if (!by["/robot_description"][0].data.includes("<robot")) fail("/robot_description is no URDF");
const scene = by["/arm/scene"][0].entities[0];
if (!scene.cylinders.length || scene.lines.length !== 36) fail(`scene: ${scene.cylinders.length} cylinders, ${scene.lines.length} lines`);
const before = { state: states[states.length - 1].state, cycles: states[states.length - 1].loop.cycles, t_s: joints[joints.length - 1].t_s };

// Writing is refused: a channel advertised, a message published on it, a service call.
const statuses0 = s.statuses.length;
const ch = s.client.advertise({ topic: "/arm/targets", encoding: "json", schemaName: "x" });
s.ws.send(Buffer.concat([Buffer.from([1]), Buffer.from(new Uint32Array([ch]).buffer), Buffer.from('{"targets_rad":[0.4]}')]));
s.ws.send(Buffer.concat([Buffer.from([2]), Buffer.from(new Uint32Array([1, 1, 4]).buffer), Buffer.from("json{}")]));
s.ws.send(JSON.stringify({ op: "setParameters", parameters: [{ name: "k_theta", value: 99 }] }));
const m0 = s.messages.length;
await sleep(1000);
const refusals = s.statuses.slice(statuses0);
if (refusals.length < 4 || refusals.some((r) => r.level !== 2 || !r.message.includes("read-only")))
  fail("refusals: " + JSON.stringify(refusals));
if (s.closed) fail("the connection closed after the refusals");
if (s.messages.length === m0) fail("no message after the refusals");
const after = JSON.parse(decoder.decode(s.messages.filter((m) => subs[m.subscriptionId] === "/arm/state").pop().data));
console.log(
  JSON.stringify({
    refused: { none, wrong },
    capabilities: s.serverInfo.capabilities,
    topics,
    rate_hz: joints.length / window,
    counts: Object.fromEntries(Object.entries(by).map(([t, l]) => [t, l.length])),
    before,
    after: { state: after.state, cycles: after.loop.cycles },
    refusals: refusals.map((r) => r.message),
    last_joints: joints[joints.length - 1].measured_rad.slice(0, 2),
  }),
);
s.ws.close();
process.exit(0);
