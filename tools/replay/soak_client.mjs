// The soak's live client (scripts/soak.sh): one Foxglove client (@foxglove/ws-protocol over `ws`, like
// check_live.mjs) that stays connected to a live view for the whole run, subscribed to every channel, and decodes
// and checks every message against its channel's schema (json_schema_check.mjs, the checks of check_mcap.mjs).
// It runs until the server closes the connection (pat-firmware's "server shutting down") or SIGTERM/SIGINT, then
// prints one summary line per channel and a last line
//   soak_client: OK: <messages> messages on <channels> channels, <invalid> invalid, <gaps> gaps, closed <code> <reason>
// and writes the same as JSON to --out FILE. A gap is two consecutive messages of one channel further apart on the
// source's clock than 1.5 periods of the channel's --rates rate (a message the server dropped for this client).
// Usage: node soak_client.mjs ws://HOST:PORT [--rates topic=hz,...] [--out FILE]
// Exit 0 when it connected, received messages on every channel and every message was valid; 1 otherwise.
import { writeFileSync } from "node:fs";
import WebSocket from "ws";
import wsProtocol from "@foxglove/ws-protocol";
import { checkMessage } from "./json_schema_check.mjs";

const { FoxgloveClient } = wsProtocol;
const decoder = new TextDecoder();
const args = process.argv.slice(2);
if (args.length < 1 || !args[0].startsWith("ws://")) {
  console.error("usage: soak_client.mjs ws://HOST:PORT [--rates topic=hz,...] [--out FILE]");
  process.exit(2);
}
const url = args[0];
const rates = new Map();
let out = null;
for (let i = 1; i < args.length; ++i) {
  if (args[i] === "--rates") {
    for (const item of (args[++i] ?? "").split(",")) {
      const m = /^([^=]+)=([0-9.]+)$/.exec(item);
      if (!m) { console.error(`soak_client: bad --rates item '${item}'`); process.exit(2); }
      rates.set(m[1], Number(m[2]));
    }
  } else if (args[i] === "--out") out = args[++i];
  else { console.error(`soak_client: unknown argument ${args[i]}`); process.exit(2); }
}

const ws = new WebSocket(url, ["foxglove.websocket.v1"]);
const client = new FoxgloveClient({ ws });
const channels = new Map();   // channel id -> { channel, schema, count, invalid, gaps, last, firstError }
const bySubscription = new Map();
let closed = null;
let serverName = "";
let firstTime = null;  // the first message's timestamp (ns of the source's clock)
const startedAt = Date.now();
client.on("serverInfo", (info) => { serverName = info.name; });
client.on("advertise", (list) => {
  for (const c of list) {
    if (channels.has(c.id)) continue;
    let schema = null;
    try { schema = JSON.parse(c.schema); } catch { /* counted as invalid below */ }
    const entry = { channel: c, schema, count: 0, invalid: 0, gaps: 0, maxGapMs: 0, last: null, firstError: null };
    channels.set(c.id, entry);
    bySubscription.set(client.subscribe(c.id), entry);
  }
});
client.on("message", (m) => {
  const e = bySubscription.get(m.subscriptionId);
  if (!e) return;
  e.count += 1;
  if (firstTime === null || m.timestamp < firstTime) firstTime = m.timestamp;
  let err = null;
  try {
    const msg = JSON.parse(decoder.decode(m.data));
    err = e.schema ? checkMessage(msg, e.channel.schemaName, e.schema, e.channel.topic) : "schema is not JSON";
  } catch (x) {
    err = `not JSON: ${x.message}`;
  }
  if (err) { e.invalid += 1; e.firstError ??= err; }
  const rate = rates.get(e.channel.topic);
  if (e.last !== null && rate) {
    const gap = Number(m.timestamp - e.last) / 1e6;
    e.maxGapMs = Math.max(e.maxGapMs, gap);
    if (gap > 1.5 * (1000 / rate) + 2) e.gaps += 1;
  }
  e.last = m.timestamp;
});
client.on("close", (event) => { closed = { code: event.code, reason: String(event.reason ?? "") }; finish(); });
client.on("error", () => { /* the close event follows */ });

let done = false;
function finish() {
  if (done) return;
  done = true;
  const list = [...channels.values()];
  const total = list.reduce((a, e) => a + e.count, 0);
  const invalid = list.reduce((a, e) => a + e.invalid, 0);
  const gaps = list.reduce((a, e) => a + e.gaps, 0);
  for (const e of list) {
    console.log(`soak_client: ${e.channel.topic} [${e.channel.schemaName}]: ${e.count} messages, ${e.invalid} invalid, ` +
                `${e.gaps} gaps (longest ${e.maxGapMs.toFixed(1)} ms)${e.firstError ? `; first error: ${e.firstError}` : ""}`);
  }
  if (firstTime !== null) console.log(`soak_client: first message at robot time ${(Number(firstTime) / 1e9).toFixed(3)} s`);
  const good = list.length > 0 && list.every((e) => e.count > 0) && invalid === 0;
  const summary = {
    url, server: serverName, seconds_connected: (Date.now() - startedAt) / 1000, channels: list.length,
    first_message_s: firstTime === null ? null : Number(firstTime) / 1e9, messages: total, invalid, gaps, closed,
    per_channel: Object.fromEntries(list.map((e) => [e.channel.topic, { schema: e.channel.schemaName, messages: e.count,
      invalid: e.invalid, gaps: e.gaps, longest_gap_ms: e.maxGapMs, first_error: e.firstError }])),
  };
  if (out) writeFileSync(out, JSON.stringify(summary, null, 2) + "\n");
  console.log(`soak_client: ${good ? "OK" : "FAIL"}: ${total} messages on ${list.length} channels, ${invalid} invalid, ` +
              `${gaps} gaps, closed ${closed ? `${closed.code} ${closed.reason}` : "by signal"}`);
  try { ws.close(); } catch { /* already closed */ }
  process.exit(good ? 0 : 1);
}
process.on("SIGTERM", finish);
process.on("SIGINT", finish);
