// Crash safety of the run logs, checked with the independent reader @mcap/core:
//   cuts ORIGINAL.mcap PAT_LOG WORK SEED COUNT
//     cuts ORIGINAL at COUNT offsets drawn from SEED (half anywhere, half just after a chunk, where a killed writer
//     most often stops); for each cut file: McapStreamReader reads it without an error and yields exactly the
//     messages of the chunks that end before the cut (found by this script's own walk of the records); then
//     `PAT_LOG recover` writes a new file, which McapIndexedReader opens and reads through its indexes, holding
//     exactly those messages (channel, sequence, log time, bytes). A cut inside the header must be refused.
//   killed KILLED.mcap RECOVERED.mcap
//     a log whose writer was killed: the stream reader reads it without an error (and without reaching its end),
//     and the recovered file holds exactly the messages the stream reader found, through its indexes.
// Exit 0 with one summary line, 1 with the reason.
import { readFileSync, writeFileSync } from "node:fs";
import { execFileSync } from "node:child_process";
import { join } from "node:path";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompress } from "fzstd";
import { decompressHandlers } from "./src/mcap_decompress.js";

function fail(message) {
  console.error(`check_cuts: FAIL: ${message}`);
  process.exit(1);
}

// The stream reader over a whole (possibly cut) file: its messages in file order and whether it reached the end.
function streamRead(bytes, what) {
  const reader = new McapStreamReader({ validateCrcs: true, decompressHandlers });
  reader.append(bytes);
  const messages = [];
  try {
    for (let r; (r = reader.nextRecord()); ) {
      if (r.type === "Message") messages.push(r);
    }
  } catch (e) {
    fail(`${what}: McapStreamReader: ${e.message}`);
  }
  return { messages, done: reader.done() };
}

async function indexedRead(bytes, what) {
  const readable = { size: async () => BigInt(bytes.length), read: async (o, l) => bytes.subarray(Number(o), Number(o + l)) };
  try {
    const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    const messages = [];
    for await (const m of reader.readMessages()) messages.push(m);
    return { reader, messages };
  } catch (e) {
    fail(`${what}: McapIndexedReader: ${e.message}`);
  }
}

const id = (m) => `${m.channelId}/${m.sequence}/${m.logTime}`;
function sameMessages(got, want, what) {
  if (got.length !== want.length) fail(`${what}: ${got.length} messages, expected ${want.length}`);
  const order = (a, b) => (a.logTime < b.logTime ? -1 : a.logTime > b.logTime ? 1 : a.channelId - b.channelId || a.sequence - b.sequence);
  const x = [...got].sort(order), y = [...want].sort(order);
  for (let i = 0; i < x.length; ++i) {
    if (id(x[i]) !== id(y[i]) || Buffer.compare(Buffer.from(x[i].data), Buffer.from(y[i].data)) !== 0) {
      fail(`${what}: message ${i} is ${id(x[i])}, expected ${id(y[i])}`);
    }
  }
}

// This script's own walk of the top-level records: where each record ends and how many messages it carries (a
// Message: 1; a Chunk: the Message records inside, decompressed with fzstd). Also where the Header ends.
function recordEnds(bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const out = [];
  let at = 8, headerEnd = 0;
  while (at + 9 <= bytes.length) {
    const opcode = bytes[at];
    const end = at + 9 + Number(view.getBigUint64(at + 1, true));
    if (end > bytes.length) break;
    if (opcode === 0x01) headerEnd = end;
    let messages = opcode === 0x05 ? 1 : 0;
    if (opcode === 0x06) {
      let p = at + 9 + 8 + 8 + 8 + 4;
      const nameLength = view.getUint32(p, true);
      const compression = new TextDecoder().decode(bytes.subarray(p + 4, p + 4 + nameLength));
      p += 4 + nameLength;
      const size = Number(view.getBigUint64(p, true));
      let records = bytes.subarray(p + 8, p + 8 + size);
      if (compression === "zstd") records = decompress(records);
      else if (compression !== "") fail(`chunk compression ${compression}`);
      const inner = new DataView(records.buffer, records.byteOffset, records.byteLength);
      for (let q = 0; q + 9 <= records.length; q += 9 + Number(inner.getBigUint64(q + 1, true))) {
        if (records[q] === 0x05) ++messages;
      }
    }
    out.push({ opcode, end, messages });
    if (opcode === 0x0f) break; // Data End: the rest is the summary
    at = end;
  }
  return { records: out, headerEnd };
}

// A seeded generator (xorshift32): the same cuts on every run of the same seed.
function generator(seed) {
  let s = (seed >>> 0) || 1;
  return (n) => {
    s ^= s << 13;
    s >>>= 0;
    s ^= s >>> 17;
    s ^= s << 5;
    s >>>= 0;
    return s % n;
  };
}

const [mode, ...args] = process.argv.slice(2);
if (mode === "cuts") {
  const [original, patLog, work, seedText, countText] = args;
  if (!countText) fail("usage: check_cuts.mjs cuts ORIGINAL.mcap PAT_LOG WORK SEED COUNT");
  const bytes = readFileSync(original);
  const all = streamRead(bytes, original);
  if (!all.done) fail(`${original} is not complete`);
  const { records, headerEnd } = recordEnds(bytes);
  const chunkEnds = records.filter((r) => r.opcode === 0x06).map((r) => r.end);
  if (chunkEnds.length < 2) fail(`${original} has ${chunkEnds.length} chunks: too few to cut between`);
  const seed = Number(seedText);
  const next = generator(seed);
  let refused = 0, lastChunks = 0;
  // Two fixed cuts first, inside the magic and inside the header (pat-log must refuse both), then the seeded ones.
  const fixed = [5, headerEnd - 3];
  for (let n = 0; n < fixed.length + Number(countText); ++n) {
    const k = n - fixed.length;
    const cut = k < 0 ? fixed[n] : k % 2 === 0 ? next(bytes.length) : Math.min(bytes.length - 1, chunkEnds[next(chunkEnds.length)] + next(200));
    const what = `cut at byte ${cut} of ${bytes.length} (${k < 0 ? "fixed" : `seed ${seed}, cut ${k}`})`;
    const cutFile = join(work, `cut_${n}.mcap`), out = join(work, `cut_${n}_recovered.mcap`);
    writeFileSync(cutFile, bytes.subarray(0, cut));
    const expected = all.messages.slice(0, records.filter((r) => r.end <= cut).reduce((a, r) => a + r.messages, 0));
    const streamed = streamRead(bytes.subarray(0, cut), what);
    sameMessages(streamed.messages, expected, `${what}: the stream reader`);
    // Order too: the stream of a cut file is a prefix of the original's.
    for (let i = 0; i < expected.length; ++i) if (id(streamed.messages[i]) !== id(expected[i])) fail(`${what}: stream order at ${i}`);
    let output;
    try {
      output = execFileSync(patLog, ["recover", cutFile, out], { encoding: "utf8", stdio: ["ignore", "pipe", "pipe"] });
    } catch (e) {
      if (cut < headerEnd && e.status === 1 && /not a complete MCAP file|ends inside the magic/.test(e.stderr)) {
        ++refused;
        continue;
      }
      fail(`${what}: pat-log recover exited ${e.status}: ${e.stderr}${e.stdout}`);
    }
    if (cut < headerEnd) fail(`${what}: a cut inside the header was recovered: ${output}`);
    const recovered = readFileSync(out);
    const { reader, messages } = await indexedRead(recovered, `${what}: the recovered file`);
    sameMessages(messages, expected, `${what}: the recovered file through its indexes`);
    if (reader.statistics.messageCount !== BigInt(expected.length)) fail(`${what}: recovered statistics`);
    lastChunks += reader.chunkIndexes.length;
  }
  if (refused !== fixed.length) fail(`${refused} cuts refused, expected the ${fixed.length} inside the magic and the header`);
  console.log(`check_cuts: OK: ${countText} seeded cuts of ${original} (seed ${seed}) and ${fixed.length} inside its header: ` +
              `every cut file reads back its complete chunks with McapStreamReader; ${Number(countText) + fixed.length - refused} ` +
              `recovered into indexed files holding exactly those messages (${lastChunks} chunks in all), ${refused} cut ` +
              `inside the magic or the header refused`);
} else if (mode === "killed") {
  const [killed, recoveredFile] = args;
  if (!recoveredFile) fail("usage: check_cuts.mjs killed KILLED.mcap RECOVERED.mcap");
  const cut = streamRead(readFileSync(killed), killed);
  if (cut.done) fail(`${killed} is complete: the writer was not killed mid-run`);
  if (cut.messages.length === 0) fail(`${killed}: no complete chunk`);
  const { reader, messages } = await indexedRead(readFileSync(recoveredFile), recoveredFile);
  sameMessages(messages, cut.messages, `${recoveredFile} against what the stream reader read from ${killed}`);
  const last = cut.messages.reduce((a, m) => (m.logTime > a ? m.logTime : a), 0n);
  console.log(`check_cuts: OK: ${killed} (killed) reads back ${cut.messages.length} messages up to ${Number(last) * 1e-9} s; ` +
              `${recoveredFile} holds all of them in ${reader.chunkIndexes.length} indexed chunks`);
} else {
  fail("usage: check_cuts.mjs cuts ORIGINAL PAT_LOG WORK SEED COUNT | killed KILLED RECOVERED");
}
