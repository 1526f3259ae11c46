// Connects to a live view (pat-firmware's or pat-sim's Foxglove WebSocket server) with Foxglove's own client
// library, @foxglove/ws-protocol (over the `ws` package), and checks it, then tries it with bad clients:
//   - the handshake answers with the subprotocol asked for (foxglove.websocket.v1; foxglove.sdk.v1 when only that is
//     offered), serverInfo comes first, then advertise with every channel: JSON messages, a JSON Schema
//     (schemaEncoding jsonschema) that parses; with --expect exactly these topics with these schema names;
//   - subscribed to every channel, each message decodes and is valid against its channel's schema and, for
//     Foxglove's schemas, against Foxglove's published one (the checks of check_mcap.mjs, json_schema_check.mjs);
//     its Message Data timestamp equals the message's own timestamp; timestamps never go back on a channel; with
//     --rates each channel's messages per second of the source's clock are within 10 % of the configured rate;
//   - after unsubscribe no more messages come;
//   - bad clients (--bad, comma-separated, or "all"), while a watcher subscribed to everything keeps receiving:
//       no-subprotocol  a WebSocket handshake offering no Foxglove subprotocol: HTTP 400 naming foxglove.websocket.v1
//       plain-http      a plain GET: HTTP 426 with a sentence saying what the server is
//       garbage-json    texts that are not requests (not JSON, no op, wrong types, 20,000-deep nesting), an op of a
//                       capability the server lacks, a binary message: one status each (error / warning), the
//                       connection stays and a subscribe afterwards still works
//       unknown-channel a subscription to a channel that does not exist, a subscription id in use, a second
//                       subscription to one channel, an unsubscribe of nothing: a status each, the connection stays
//       oversized       a 100,000-byte text message: closed with 1009
//       bad-frames      raw TCP after a correct handshake: an unmasked frame, a frame with a reserved opcode, bytes
//                       that are no frame at all: each connection closed with 1002
//       never-reads     raw TCP, subscribes to every channel and never reads for --stall-seconds (the server must
//                       drop its messages and disconnect it; the caller checks the server's side)
//       too-many        --max-clients connections are admitted, the next one is closed with 1013 "too many clients"
//     and afterwards the watcher's messages show no gap (none dropped while the bad clients ran).
// Usage: node check_live.mjs ws://HOST:PORT [--expect topic=schema,...] [--rates topic=hz,...] [--seconds S]
//                            [--min-count N] [--bad list|all] [--max-clients N] [--stall-seconds S]
//                            [--schemas-out FILE] (the advertised topics, schema names and schemas, as JSON)
// Exit 0 with "check_live: OK: ..." when every check holds, 1 with the reason otherwise.
import { randomBytes } from "node:crypto";
import { writeFileSync } from "node:fs";
import http from "node:http";
import net from "node:net";
import WebSocket from "ws";
import wsProtocol from "@foxglove/ws-protocol";
import { checkMessage } from "./json_schema_check.mjs";

const { FoxgloveClient } = wsProtocol;
const kSubprotocol = "foxglove.websocket.v1";
const kSdkSubprotocol = "foxglove.sdk.v1";
const decoder = new TextDecoder();

function fail(message) {
  console.error(`check_live: FAIL: ${message}`);
  process.exit(1);
}
const ok = (message) => console.log(`ok: ${message}`);
const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
async function waitFor(condition, ms, what) {
  const end = Date.now() + ms;
  while (!condition()) {
    if (Date.now() > end) fail(`timed out after ${ms} ms waiting for ${what}`);
    await sleep(20);
  }
}

// ---- arguments
const args = process.argv.slice(2);
if (args.length < 1 || !args[0].startsWith("ws://")) fail("usage: check_live.mjs ws://HOST:PORT [options]");
const url = args[0];
const httpUrl = url.replace(/^ws:/, "http:");
const { hostname: host, port } = new URL(url);
let expect = null;
const rates = new Map();
let seconds = 3;
let minCount = 1;
let bad = [];
let maxClients = 4;
let stallSeconds = 8;
let schemasOut = null;
const allBad = ["no-subprotocol", "plain-http", "garbage-json", "unknown-channel", "oversized", "bad-frames", "never-reads", "too-many"];
for (let i = 1; i < args.length; ++i) {
  const value = () => args[++i] ?? fail(`${args[i - 1]} needs a value`);
  if (args[i] === "--expect") {
    expect = new Map(value().split(",").map((item) => {
      const m = /^([^=]+)=(.+)$/.exec(item);
      if (!m) fail(`bad --expect item '${item}' (topic=schema)`);
      return [m[1], m[2]];
    }));
  } else if (args[i] === "--rates") {
    for (const item of value().split(",")) {
      const m = /^([^=]+)=([0-9.]+)$/.exec(item);
      if (!m) fail(`bad --rates item '${item}' (topic=hz)`);
      rates.set(m[1], Number(m[2]));
    }
  } else if (args[i] === "--seconds") seconds = Number(value());
  else if (args[i] === "--min-count") minCount = Number(value());
  else if (args[i] === "--bad") {
    const v = value();
    bad = v === "all" ? allBad : v.split(",");
    for (const b of bad) if (!allBad.includes(b)) fail(`unknown bad client '${b}' (${allBad.join(", ")})`);
  } else if (args[i] === "--max-clients") maxClients = Number(value());
  else if (args[i] === "--stall-seconds") stallSeconds = Number(value());
  else if (args[i] === "--schemas-out") schemasOut = value();
  else fail(`unknown argument ${args[i]}`);
}

// ---- a client through @foxglove/ws-protocol
async function connect(protocols, what) {
  const ws = new WebSocket(url, protocols);
  const client = new FoxgloveClient({ ws });
  const s = { ws, client, serverInfo: null, channels: new Map(), statuses: [], messages: [], closed: null, errors: [], order: [] };
  client.on("serverInfo", (info) => { s.serverInfo = info; s.order.push("serverInfo"); });
  client.on("advertise", (channels) => { for (const c of channels) s.channels.set(c.id, c); s.order.push("advertise"); });
  client.on("status", (status) => s.statuses.push(status));
  client.on("message", (m) => s.messages.push(m));
  client.on("close", (event) => { s.closed = { code: event.code, reason: String(event.reason ?? "") }; });
  client.on("error", (e) => s.errors.push(e));
  await waitFor(() => (s.serverInfo && s.channels.size > 0) || s.closed, 10000, `${what}: serverInfo and advertise`);
  return s;
}
async function closeClient(s) {
  if (!s.closed) {
    s.client.close();
    await waitFor(() => s.closed, 5000, "the close handshake");
  }
}

// ---- the good client
const good = await connect([kSubprotocol], "client");
if (good.closed) fail(`the server closed the connection at once: ${JSON.stringify(good.closed)}`);
if (good.ws.protocol !== kSubprotocol) fail(`handshake answered subprotocol '${good.ws.protocol}', expected ${kSubprotocol}`);
if (good.order[0] !== "serverInfo") fail(`the first message was ${good.order[0]}, not serverInfo`);
if (!Array.isArray(good.serverInfo.capabilities)) fail("serverInfo has no capabilities array");
ok(`handshake ${good.ws.protocol}; serverInfo '${good.serverInfo.name}' (capabilities [${good.serverInfo.capabilities}]), then advertise`);
const channels = [...good.channels.values()];
const schemas = new Map();
for (const c of channels) {
  if (c.encoding !== "json") fail(`${c.topic}: encoding ${c.encoding}`);
  if (c.schemaEncoding !== "jsonschema") fail(`${c.topic}: schemaEncoding ${c.schemaEncoding}`);
  try {
    schemas.set(c.id, JSON.parse(c.schema));
  } catch (e) {
    fail(`${c.topic}: schema is not JSON: ${e.message}`);
  }
}
if (expect) {
  for (const [topic, schema] of expect) {
    const c = channels.find((x) => x.topic === topic);
    if (!c) fail(`channel ${topic} not advertised (advertised: ${channels.map((x) => x.topic).join(", ")})`);
    if (c.schemaName !== schema) fail(`${topic}: schema ${c.schemaName}, expected ${schema}`);
  }
  for (const c of channels) if (!expect.has(c.topic)) fail(`unexpected channel ${c.topic}`);
}
if (schemasOut) {
  // For same_schemas.mjs: the advertised channels, to compare with an MCAP log's Schema records.
  writeFileSync(schemasOut, JSON.stringify(Object.fromEntries(channels.map((c) => [c.topic, { schemaName: c.schemaName, schema: c.schema }])), null, 1));
}
ok(`advertised ${channels.length} channels with JSON Schemas: ${channels.map((c) => `${c.topic} [${c.schemaName}]`).join(", ")}`);

// Decodes and checks one message; returns the parsed message.
const lastTimestamp = new Map();
function check(m, channel, who) {
  let msg;
  try {
    msg = JSON.parse(decoder.decode(m.data));
  } catch (e) {
    fail(`${who}: ${channel.topic}: a message is not JSON: ${e.message}`);
  }
  const err = checkMessage(msg, channel.schemaName, schemas.get(channel.id), channel.topic);
  if (err) fail(`${who}: a message ${err}`);
  if (msg.timestamp && typeof msg.timestamp.sec === "number") {
    const t = BigInt(msg.timestamp.sec) * 1000000000n + BigInt(msg.timestamp.nsec);
    if (t !== m.timestamp) fail(`${who}: ${channel.topic}: Message Data timestamp ${m.timestamp} != the message's ${t}`);
  }
  const key = `${who}/${channel.id}`;
  const previous = lastTimestamp.get(key);
  if (previous !== undefined && m.timestamp < previous) fail(`${who}: ${channel.topic}: timestamp goes back`);
  lastTimestamp.set(key, m.timestamp);
  return msg;
}

// Subscribes `s` to every channel; returns subscription id -> channel.
function subscribeAll(s) {
  const subscriptions = new Map();
  for (const c of channels) subscriptions.set(s.client.subscribe(c.id), c);
  return subscriptions;
}
function perChannel(s, subscriptions, from = 0) {
  const byChannel = new Map(channels.map((c) => [c.id, []]));
  for (const m of s.messages.slice(from)) {
    const c = subscriptions.get(m.subscriptionId);
    if (!c) fail(`a message for subscription ${m.subscriptionId}, which this client does not have`);
    byChannel.get(c.id).push(m);
  }
  return byChannel;
}

const goodSubscriptions = subscribeAll(good);
const started = Date.now();
await waitFor(() => {
  const counts = perChannel(good, goodSubscriptions);
  return Date.now() - started > seconds * 1000 && [...counts.values()].every((l) => l.length >= minCount);
}, seconds * 1000 + 20000, `at least ${minCount} messages on every channel`);
const received = perChannel(good, goodSubscriptions);
const summary = [];
for (const c of channels) {
  const list = received.get(c.id);
  for (const m of list) check(m, c, "client");
  let rate = "";
  if (list.length >= 2) {
    const span = Number(list[list.length - 1].timestamp - list[0].timestamp) / 1e9;
    const measured = (list.length - 1) / span;
    rate = `, ${measured.toFixed(1)}/s`;
    if (rates.has(c.topic)) {
      const want = rates.get(c.topic);
      if (Math.abs(measured - want) > 0.1 * want) fail(`${c.topic}: ${measured.toFixed(2)} messages per second of the source's clock, configured ${want}`);
    }
  }
  summary.push(`${c.topic} ${list.length}${rate}`);
}
ok(`subscribed to all: every message valid against its schema (and Foxglove's), timestamps consistent: ${summary.join(", ")}`);
if (rates.size > 0) ok(`rates within 10 % of the configured ones (${[...rates].map(([t, r]) => `${t} ${r}`).join(", ")})`);

// ---- the other subprotocol names
{
  const sdk = await connect([kSdkSubprotocol], "sdk client");
  if (sdk.closed || sdk.ws.protocol !== kSdkSubprotocol) fail(`offering only ${kSdkSubprotocol}: ${sdk.ws.protocol} ${JSON.stringify(sdk.closed)}`);
  await closeClient(sdk);
  const both = await connect([kSdkSubprotocol, kSubprotocol], "client offering both");
  if (both.ws.protocol !== kSubprotocol) fail(`offering both, the server chose ${both.ws.protocol}`);
  await closeClient(both);
  ok(`${kSdkSubprotocol} alone is accepted as such; offered both, the server answers ${kSubprotocol}`);
}

// ---- raw WebSocket connections for the clients a library would not be
function rawConnect(protocol = kSubprotocol) {
  return new Promise((resolve) => {
    const socket = net.connect(Number(port), host);
    const s = { socket, data: Buffer.alloc(0), frames: [], handshake: null, ended: false };
    socket.on("data", (chunk) => {
      s.data = Buffer.concat([s.data, chunk]);
      if (!s.handshake) {
        const end = s.data.indexOf("\r\n\r\n");
        if (end < 0) return;
        s.handshake = s.data.subarray(0, end).toString();
        s.data = s.data.subarray(end + 4);
        resolve(s);
      }
      parseFrames(s);
    });
    socket.on("close", () => { s.ended = true; if (!s.handshake) resolve(s); });
    socket.on("error", () => {});
    socket.write(`GET / HTTP/1.1\r\nHost: ${host}:${port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n` +
                 `Sec-WebSocket-Key: ${randomBytes(16).toString("base64")}\r\nSec-WebSocket-Version: 13\r\n` +
                 `Sec-WebSocket-Protocol: ${protocol}\r\n\r\n`);
  });
}
// The server's frames (unmasked, as a server's are): opcode, payload.
function parseFrames(s) {
  while (s.data.length >= 2) {
    let length = s.data[1] & 0x7f;
    let at = 2;
    if (length === 126) { if (s.data.length < 4) return; length = s.data.readUInt16BE(2); at = 4; }
    else if (length === 127) { if (s.data.length < 10) return; length = Number(s.data.readBigUInt64BE(2)); at = 10; }
    if (s.data.length < at + length) return;
    s.frames.push({ opcode: s.data[0] & 0x0f, payload: s.data.subarray(at, at + length) });
    s.data = s.data.subarray(at + length);
  }
}
// A client frame: masked (as RFC 6455 requires of clients) unless told otherwise.
function frame(opcode, payload, { mask = true } = {}) {
  const body = Buffer.from(payload);
  const header = [0x80 | opcode];
  const m = mask ? 0x80 : 0;
  if (body.length < 126) header.push(m | body.length);
  else header.push(m | 126, body.length >> 8, body.length & 0xff);
  if (!mask) return Buffer.concat([Buffer.from(header), body]);
  const key = randomBytes(4);
  const masked = Buffer.from(body.map((b, i) => b ^ key[i % 4]));
  return Buffer.concat([Buffer.from(header), key, masked]);
}
const closeCode = (s) => {
  const close = s.frames.find((f) => f.opcode === 0x8);
  return close && close.payload.length >= 2 ? close.payload.readUInt16BE(0) : null;
};

// ---- a watcher that stays subscribed while the bad clients run
const watcher = await connect([kSubprotocol], "watcher");
const watcherSubscriptions = subscribeAll(watcher);
await waitFor(() => watcher.messages.length > 0, 10000, "the watcher's first messages");

const statusesSince = (s, from) => s.statuses.slice(from);
for (const name of bad.filter((b) => b !== "too-many" && b !== "never-reads")) {
  if (name === "no-subprotocol") {
    const ws = new WebSocket(url);
    const result = await new Promise((resolve) => {
      ws.on("unexpected-response", (req, res) => {
        let body = "";
        res.on("data", (d) => (body += d));
        res.on("end", () => resolve({ status: res.statusCode, body }));
      });
      ws.on("open", () => resolve({ status: 101, body: "" }));
      ws.on("error", () => {});
    });
    if (result.status !== 400 || !result.body.includes(kSubprotocol)) fail(`no subprotocol: HTTP ${result.status} '${result.body}'`);
    ok(`no-subprotocol: refused with HTTP 400 '${result.body.trim()}'`);
  } else if (name === "plain-http") {
    const result = await new Promise((resolve) => {
      http.get(httpUrl, (res) => {
        let body = "";
        res.on("data", (d) => (body += d));
        res.on("end", () => resolve({ status: res.statusCode, body }));
      }).on("error", (e) => resolve({ status: 0, body: e.message }));
    });
    if (result.status !== 426 || !result.body.includes("Foxglove")) fail(`plain HTTP: ${result.status} '${result.body}'`);
    ok(`plain-http: HTTP 426 '${result.body.trim()}'`);
  } else if (name === "garbage-json") {
    const s = await connect([kSubprotocol], "garbage-json client");
    const texts = ["not json at all", "[1, 2, 3]", '{"op": 5}', '{"no_op": "subscribe"}',
                   '{"op": "subscribe", "subscriptions": "all"}', '{"op": "subscribe", "subscriptions": [{"id": 1.5, "channelId": 1}]}',
                   '{"op": "unsubscribe", "subscriptionIds": [-1]}', "[".repeat(20000) + "]".repeat(20000),
                   '{"op": "getParameters", "parameterNames": []}', '{"op": "advertise", "channels": []}'];
    for (const t of texts) s.ws.send(t);
    s.ws.send(Buffer.from([1, 0, 0, 0, 0, 42]));
    await waitFor(() => s.statuses.length >= texts.length + 1 || s.closed, 5000, "a status for each garbage message");
    if (s.closed) fail(`garbage-json: the server closed the connection: ${JSON.stringify(s.closed)}`);
    const errors = s.statuses.filter((x) => x.level === 2).length, warnings = s.statuses.filter((x) => x.level === 1).length;
    if (errors < texts.length - 1 || warnings < 2) fail(`garbage-json: ${errors} errors, ${warnings} warnings: ${JSON.stringify(s.statuses)}`);
    const id = s.client.subscribe(channels[0].id);
    await waitFor(() => s.messages.some((m) => m.subscriptionId === id), 10000, "a message after the garbage");
    ok(`garbage-json: ${s.statuses.length} statuses (${errors} errors, ${warnings} warnings, e.g. '${s.statuses[0].message}', '${s.statuses.find((x) => x.level === 1).message}'), still connected, a subscribe afterwards works`);
    await closeClient(s);
  } else if (name === "unknown-channel") {
    const s = await connect([kSubprotocol], "unknown-channel client");
    const ids = [...s.channels.values()].filter((c) => !c.topic.endsWith("robot_description")).map((c) => c.id);
    const missing = Math.max(...ids) + 1000;
    s.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 0, channelId: missing }] }));
    s.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 7, channelId: ids[0] }] }));
    s.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 7, channelId: ids[1] }] }));
    s.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 8, channelId: ids[0] }] }));
    s.ws.send(JSON.stringify({ op: "unsubscribe", subscriptionIds: [12345] }));
    await waitFor(() => s.statuses.length >= 4 || s.closed, 5000, "statuses for the bad subscriptions");
    const text = s.statuses.map((x) => x.message).join(" | ");
    if (s.closed) fail(`unknown-channel: closed ${JSON.stringify(s.closed)}`);
    for (const want of [`no channel with id ${missing}`, "subscription id 7 is in use", "is already subscribed", "no subscription 12345"]) {
      if (!text.includes(want)) fail(`unknown-channel: no status saying '${want}': ${text}`);
    }
    await waitFor(() => s.messages.some((m) => m.subscriptionId === 7), 10000, "messages of the valid subscription");
    if (s.messages.some((m) => m.subscriptionId !== 7)) fail("unknown-channel: messages for a refused subscription");
    ok(`unknown-channel: '${text}'; the valid subscription gets its messages, the refused ones none`);
    await closeClient(s);
  } else if (name === "oversized") {
    const s = await connect([kSubprotocol], "oversized client");
    s.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [], padding: "x".repeat(100000) }));
    await waitFor(() => s.closed, 5000, "the close of the oversized client");
    if (s.closed.code !== 1009) fail(`oversized: closed with ${s.closed.code}, expected 1009`);
    ok(`oversized: a 100,000-byte message closed the connection with ${s.closed.code} (message too big)`);
  } else if (name === "bad-frames") {
    const cases = [
      ["an unmasked text frame", frame(0x1, '{"op": "subscribe", "subscriptions": []}', { mask: false })],
      ["a frame with reserved opcode 0x3", frame(0x3, "abc")],
      ["bytes that are no frame", Buffer.alloc(32, 0xff)],
    ];
    const results = [];
    for (const [what, bytes] of cases) {
      const s = await rawConnect();
      if (!s.handshake || !s.handshake.startsWith("HTTP/1.1 101")) fail(`bad-frames: handshake failed: ${s.handshake}`);
      s.socket.write(bytes);
      await waitFor(() => s.ended || closeCode(s) !== null, 5000, `the server's answer to ${what}`);
      await waitFor(() => s.ended, 5000, `the server closing the connection after ${what}`);
      if (closeCode(s) !== 1002) fail(`bad-frames: ${what}: close code ${closeCode(s)}, expected 1002`);
      results.push(`${what} -> 1002`);
    }
    ok(`bad-frames: ${results.join(", ")}, connection closed`);
  }
}

// never-reads: subscribes to everything over raw TCP and stops reading; the server must drop and disconnect it.
if (bad.includes("never-reads")) {
  const s = await rawConnect();
  if (!s.handshake.startsWith("HTTP/1.1 101")) fail(`never-reads: handshake failed: ${s.handshake}`);
  s.socket.write(frame(0x1, JSON.stringify({ op: "subscribe", subscriptions: channels.map((c, i) => ({ id: i, channelId: c.id })) })));
  s.socket.pause();
  await sleep(stallSeconds * 1000);
  ok(`never-reads: subscribed to ${channels.length} channels and read nothing for ${stallSeconds} s`);
  s.socket.destroy();
}

// The watcher was subscribed throughout: no gaps on any channel (a gap would be a dropped message).
await sleep(300);
const watched = perChannel(watcher, watcherSubscriptions);
for (const c of channels) {
  const list = watched.get(c.id);
  for (const m of list) check(m, c, "watcher");
  const want = rates.get(c.topic);
  if (!want || list.length < 2) continue;
  const period = 1e9 / want;
  for (let i = 1; i < list.length; ++i) {
    const gap = Number(list[i].timestamp - list[i - 1].timestamp);
    if (gap > 1.5 * period + 2e6) fail(`watcher: ${c.topic}: a gap of ${(gap / 1e6).toFixed(1)} ms at message ${i} (period ${(period / 1e6).toFixed(1)} ms): messages lost`);
  }
}
if (bad.length > 0) {
  ok(`watcher subscribed throughout: ${watcher.messages.length} messages, all valid, no gap on any channel${rates.size ? "" : " (no --rates: gaps not checked)"}`);
}

// ---- unsubscribe: nothing after it (beyond what was already on its way)
for (const s of [good, watcher]) {
  for (const id of (s === good ? goodSubscriptions : watcherSubscriptions).keys()) s.client.unsubscribe(id);
}
await sleep(500);
const after = [good.messages.length, watcher.messages.length];
await sleep(1000);
if (good.messages.length !== after[0] || watcher.messages.length !== after[1]) {
  fail(`messages kept coming after unsubscribe (${good.messages.length - after[0]} and ${watcher.messages.length - after[1]} more)`);
}
ok("unsubscribed: no message in the second after");
if (good.closed || watcher.closed) fail(`a good client was disconnected: ${JSON.stringify(good.closed ?? watcher.closed)}`);
await closeClient(good);
await closeClient(watcher);

// too-many: alone now, max_clients are admitted and the next is refused with 1013.
if (bad.includes("too-many")) {
  await sleep(500);
  const open = [];
  for (let i = 0; i < maxClients; ++i) {
    const s = await connect([kSubprotocol], `client ${i + 1} of ${maxClients}`);
    if (s.closed) fail(`too-many: client ${i + 1} of max_clients ${maxClients} was refused: ${JSON.stringify(s.closed)}`);
    open.push(s);
  }
  const extra = new WebSocket(url, [kSubprotocol]);
  const closed = await new Promise((resolve) => {
    extra.on("close", (code, reason) => resolve({ code, reason: reason.toString() }));
    extra.on("error", () => {});
  });
  if (closed.code !== 1013 || !closed.reason.includes("too many clients")) fail(`too-many: the extra client got ${JSON.stringify(closed)}`);
  ok(`too-many: ${maxClients} admitted, the next one closed with ${closed.code} '${closed.reason}'`);
  for (const s of open) await closeClient(s);
}

console.log(`check_live: OK: ${url}: ${channels.length} channels, ${good.messages.length + watcher.messages.length} messages checked` +
            (bad.length ? `, bad clients: ${bad.join(", ")}` : ""));
process.exit(0);
