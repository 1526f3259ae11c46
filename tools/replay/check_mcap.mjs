// Reads an MCAP file with the independent reader @mcap/core and checks it:
//   - the stream reader (every record, CRCs on, zstd chunks through fzstd) and the indexed reader (summary, summary
//     CRC) both accept it;
//   - the file is chunked: every message is in a chunk the summary's Chunk Index records describe, and the indexed
//     reader, going through the chunk and message indexes, yields exactly the messages the stream reader saw;
//   - it seeks: reading from a time in the middle (and a 0.1 s window there) loads only the chunks that overlap the
//     requested time range (every read of the file is counted against the chunk indexes), and yields exactly the
//     stream reader's messages of that range;
//   - the data section's CRC-32 (Data End) equals the CRC-32 of the bytes before it (@foxglove/crc);
//   - the Statistics record's counts equal the messages actually in the file, per channel;
//   - every message is JSON valid against its channel's JSON Schema (types, required fields, nested);
//   - every message on a channel whose schema is one of Foxglove's (foxglove.*) is also valid against Foxglove's own
//     published JSON Schema of that name (@foxglove/schemas), with every field it defines present;
//   - log times never decrease on a channel;
//   - with --expect: exactly these channels, each with its schema name and message count.
//   - with --same-counts: every channel has the same number of messages; with --min-count N: each at least N.
//   - with --runs topic:field (repeatable): prints the field's values on that channel as runs in log order,
//     "runs /lifecycle safe_off: idle x1250 -> retrying x300 -> abandoned x1", for the caller to check.
// Usage: node check_mcap.mjs FILE.mcap [--expect topic=schema:count|*,...] [--same-counts] [--min-count N]
//                            [--runs topic:field]...
// Exit 0 and one summary line per channel when every check holds, 1 with the reason otherwise.
import { readFileSync } from "node:fs";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompressHandlers } from "./src/mcap_decompress.js";
import { crc32 } from "@foxglove/crc";
import { checkMessage } from "./json_schema_check.mjs";

function fail(message) {
  console.error(`check_mcap: FAIL: ${message}`);
  process.exit(1);
}

const args = process.argv.slice(2);
if (args.length < 1 || args[0].startsWith("--")) fail("usage: check_mcap.mjs FILE.mcap [--expect topic=schema:count,...]");
const file = args[0];
let expect = null;
let sameCounts = false;
let minCount = 0;
const runs = [];
for (let i = 1; i < args.length; ++i) {
  if (args[i] === "--expect") {
    expect = new Map();
    for (const item of args[++i].split(",")) {
      const m = /^([^=]+)=([^:]+):(\d+|\*)$/.exec(item);
      if (!m) fail(`bad --expect item '${item}' (topic=schema:count)`);
      expect.set(m[1], { schema: m[2], count: m[3] === "*" ? null : Number(m[3]) });
    }
  } else if (args[i] === "--same-counts") sameCounts = true;
  else if (args[i] === "--min-count") minCount = Number(args[++i]);
  else if (args[i] === "--runs") {
    const m = /^([^:]+):(.+)$/.exec(args[++i] ?? "");
    if (!m) fail("--runs takes topic:field");
    runs.push({ topic: m[1], field: m[2], values: [] });
  }
  else fail(`unknown argument ${args[i]}`);
}

let bytes;
try {
  bytes = readFileSync(file);
} catch (e) {
  fail(`${file}: ${e.message}`);
}

// 1. Stream: every record in order, CRCs validated.
const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers });
const streamed = []; // every message, in file order: [logTime, channelId, sequence, data]
stream.append(bytes);
const schemas = new Map();
const channels = new Map();
const counts = new Map();
const lastTime = new Map();
let statistics = null;
let dataEnd = null;
let offset = 8; // after the magic: track record offsets to find Data End
let record;
try {
  while ((record = stream.nextRecord())) {
    switch (record.type) {
      case "Schema": {
        const text = new TextDecoder().decode(record.data);
        let parsed;
        try {
          parsed = JSON.parse(text);
        } catch (e) {
          fail(`schema ${record.name}: not JSON: ${e.message}`);
        }
        if (record.encoding !== "jsonschema") fail(`schema ${record.name}: encoding ${record.encoding}`);
        schemas.set(record.id, { name: record.name, schema: parsed });
        break;
      }
      case "Channel":
        if (!channels.has(record.id)) {
          if (record.schemaId !== 0 && !schemas.has(record.schemaId)) fail(`channel ${record.topic}: unknown schema ${record.schemaId}`);
          if (record.messageEncoding !== "json") fail(`channel ${record.topic}: message encoding ${record.messageEncoding}`);
          channels.set(record.id, record);
          counts.set(record.id, 0);
        }
        break;
      case "Message": {
        const ch = channels.get(record.channelId);
        if (!ch) fail(`message on unknown channel ${record.channelId}`);
        let msg;
        try {
          msg = JSON.parse(new TextDecoder().decode(record.data));
        } catch (e) {
          fail(`${ch.topic}: message ${counts.get(ch.id)} is not JSON: ${e.message}`);
        }
        const err = checkMessage(msg, schemas.get(ch.schemaId).name, schemas.get(ch.schemaId).schema, ch.topic);
        if (err) fail(`message ${counts.get(ch.id)} ${err}`);
        const prev = lastTime.get(ch.id);
        if (prev !== undefined && record.logTime < prev) fail(`${ch.topic}: log time goes back at message ${counts.get(ch.id)}`);
        lastTime.set(ch.id, record.logTime);
        counts.set(ch.id, counts.get(ch.id) + 1);
        streamed.push([record.logTime, record.channelId, record.sequence, record.data]);
        for (const r of runs) {
          if (r.topic !== ch.topic) continue;
          if (!(r.field in msg)) fail(`${ch.topic}: message ${counts.get(ch.id) - 1} has no field '${r.field}'`);
          const v = JSON.stringify(msg[r.field]);
          const last = r.values[r.values.length - 1];
          if (last && last.value === v) ++last.count;
          else r.values.push({ value: v, count: 1 });
        }
        break;
      }
      case "DataEnd":
        dataEnd = record;
        break;
      case "Statistics":
        statistics = record;
        break;
      default:
        break;
    }
  }
} catch (e) {
  fail(`McapStreamReader: ${e.message}`);
}
if (!stream.done()) fail("McapStreamReader did not reach the closing magic (truncated file?)");
if (!dataEnd) fail("no Data End record");

// 2. The data section CRC, independently: Data End is the first record with opcode 0x0F at a record boundary.
{
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  let at = 8;
  while (at < bytes.length && bytes[at] !== 0x0f) at += 9 + Number(view.getBigUint64(at + 1, true));
  if (at >= bytes.length) fail("Data End not found walking the records");
  const expected = crc32(bytes.subarray(0, at));
  if (dataEnd.dataSectionCrc !== expected) fail(`data section CRC ${dataEnd.dataSectionCrc} != computed ${expected}`);
}

// 3. The indexed reader: summary (Schema, Channel, Chunk Index, Statistics), footer and summary CRC. Every read it
// makes is recorded, to tell which chunks a query loaded.
const reads = [];
const readable = {
  size: async () => BigInt(bytes.length),
  read: async (o, l) => {
    reads.push([o, l]);
    return bytes.subarray(Number(o), Number(o + l));
  },
};
let indexed;
try {
  indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
} catch (e) {
  fail(`McapIndexedReader: ${e.message}`);
}
if (!indexed.statistics) fail("no Statistics record in the summary");
if (!statistics) fail("McapStreamReader saw no Statistics record");
let total = 0;
for (const [id, n] of counts) {
  total += n;
  const s = indexed.statistics.channelMessageCounts.get(id) ?? 0n;
  if (BigInt(n) !== s) fail(`${channels.get(id).topic}: statistics say ${s} messages, the file holds ${n}`);
}
if (BigInt(total) !== indexed.statistics.messageCount) fail(`statistics message count ${indexed.statistics.messageCount} != ${total}`);
if (indexed.channelsById.size !== channels.size) fail(`summary has ${indexed.channelsById.size} channels, data ${channels.size}`);
if (indexed.schemasById.size !== schemas.size) fail(`summary has ${indexed.schemasById.size} schemas, data ${schemas.size}`);
const chunkIndexes = indexed.chunkIndexes;
if (total > 0 && chunkIndexes.length === 0) fail("no Chunk Index records: the file is not chunked");
if (indexed.statistics.chunkCount !== chunkIndexes.length) fail(`statistics say ${indexed.statistics.chunkCount} chunks, the summary indexes ${chunkIndexes.length}`);

// Messages through the indexes, compared with the stream's as sets ordered by (log time, channel, sequence): the
// indexed reader merges chunks by log time, the stream is in file order.
const key = (m) => `${m[0]}/${m[1]}/${m[2]}`;
const sortKey = (a, b) => (a[0] < b[0] ? -1 : a[0] > b[0] ? 1 : a[1] - b[1] || a[2] - b[2]);
async function viaIndex(args) {
  const out = [];
  try {
    for await (const m of indexed.readMessages(args)) out.push([m.logTime, m.channelId, m.sequence, m.data]);
  } catch (e) {
    fail(`McapIndexedReader.readMessages(${JSON.stringify(args, (k, v) => (typeof v === "bigint" ? `${v}` : v))}): ${e.message}`);
  }
  return out;
}
function sameMessages(a, b, what) {
  if (a.length !== b.length) fail(`${what}: ${a.length} messages through the indexes, ${b.length} in the stream`);
  const x = [...a].sort(sortKey), y = [...b].sort(sortKey);
  for (let i = 0; i < x.length; ++i) {
    if (key(x[i]) !== key(y[i]) || Buffer.compare(Buffer.from(x[i][3]), Buffer.from(y[i][3])) !== 0) {
      fail(`${what}: message ${i} differs (${key(x[i])} through the indexes, ${key(y[i])} in the stream)`);
    }
  }
}
// Which chunks a query loaded: the reads that fall inside a chunk record (message index reads lie outside).
function chunksRead(from) {
  const loaded = new Set();
  for (const [o, l] of reads.slice(from)) {
    for (const c of chunkIndexes) {
      if (o >= c.chunkStartOffset && o + l <= c.chunkStartOffset + c.chunkLength) loaded.add(c.chunkStartOffset);
    }
  }
  return loaded;
}
sameMessages(await viaIndex({}), streamed, "all messages");
let seekSummary = "";
if (chunkIndexes.length >= 2) {
  const first = indexed.statistics.messageStartTime, last = indexed.statistics.messageEndTime;
  const t = first + ((last - first) * 6n) / 10n;
  for (const [start, end] of [[t, undefined], [t, t + 100000000n]]) {
    const before = reads.length;
    const got = await viaIndex(end === undefined ? { startTime: start } : { startTime: start, endTime: end });
    const hi = end ?? last;
    sameMessages(got, streamed.filter((m) => m[0] >= start && m[0] <= hi), `messages in [${start}, ${hi}] ns`);
    const loaded = chunksRead(before);
    const overlapping = chunkIndexes.filter((c) => c.messageEndTime >= start && c.messageStartTime <= hi);
    for (const c of chunkIndexes) {
      if (loaded.has(c.chunkStartOffset) && !overlapping.includes(c)) fail(`reading from ${start} ns loaded the chunk at ${c.chunkStartOffset}, which ends before`);
    }
    if (loaded.size !== overlapping.length) fail(`reading [${start}, ${hi}] ns loaded ${loaded.size} chunks, ${overlapping.length} overlap it`);
    seekSummary += `, [${start}, ${end === undefined ? "end" : hi}] ns loads ${loaded.size} of ${chunkIndexes.length} chunks`;
  }
}

// 4. Expectations.
if (expect) {
  const topics = new Map([...channels.values()].map((c) => [c.topic, c]));
  for (const [topic, e] of expect) {
    const c = topics.get(topic);
    if (!c) fail(`expected channel ${topic} is missing (channels: ${[...topics.keys()].join(", ")})`);
    const schema = schemas.get(c.schemaId).name;
    if (schema !== e.schema) fail(`${topic}: schema ${schema}, expected ${e.schema}`);
    if (e.count !== null && counts.get(c.id) !== e.count) fail(`${topic}: ${counts.get(c.id)} messages, expected ${e.count}`);
  }
  for (const topic of topics.keys()) if (!expect.has(topic)) fail(`unexpected channel ${topic}`);
}

if (sameCounts && new Set(counts.values()).size > 1) fail(`channels differ in message counts: ${[...counts.values()].join(", ")}`);
for (const [id, n] of counts) if (n < minCount) fail(`${channels.get(id).topic}: ${n} messages, fewer than ${minCount}`);
for (const [id, c] of channels) console.log(`${c.topic} [${schemas.get(c.schemaId).name}]: ${counts.get(id)} messages`);
for (const r of runs) {
  if (![...channels.values()].some((c) => c.topic === r.topic)) fail(`--runs: no channel ${r.topic}`);
  console.log(`runs ${r.topic} ${r.field}: ${r.values.map((v) => `${v.value} x${v.count}`).join(" -> ")}`);
}
const compressed = chunkIndexes.reduce((a, c) => a + c.compressedSize, 0n);
const uncompressed = chunkIndexes.reduce((a, c) => a + c.uncompressedSize, 0n);
const compressions = [...new Set(chunkIndexes.map((c) => c.compression || "none"))].join("+");
const ratio = compressed > 0n ? (Number(uncompressed) / Number(compressed)).toFixed(1) : "-";
console.log(`check_mcap: OK: ${file}: ${total} messages on ${channels.size} channels, CRCs and statistics agree; ` +
            `${chunkIndexes.length} chunks (${compressions}, ratio ${ratio}), read through the indexes${seekSummary}`);
