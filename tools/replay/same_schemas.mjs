// The live view advertises the MCAP log's schemas: every topic of an MCAP log (read by @mcap/core) is advertised
// with the same schema name and the same JSON Schema text (schemaEncoding jsonschema), and nothing else is.
// Usage: node same_schemas.mjs ADVERTISED.json LOG.mcap   (ADVERTISED.json: check_live.mjs --schemas-out)
import { open } from "node:fs/promises";
import { readFileSync } from "node:fs";
import { McapIndexedReader } from "@mcap/core";
import { decompressHandlers } from "./src/mcap_decompress.js";

const [advertisedFile, logFile] = process.argv.slice(2);
const fail = (m) => { console.error(`same_schemas: FAIL: ${m}`); process.exit(1); };
if (!advertisedFile || !logFile) fail("usage: same_schemas.mjs ADVERTISED.json LOG.mcap");
const advertised = JSON.parse(readFileSync(advertisedFile, "utf8"));
const handle = await open(logFile, "r");
const { size } = await handle.stat();
const readable = {
  size: async () => BigInt(size),
  read: async (offset, length) => {
    const b = Buffer.alloc(Number(length));
    await handle.read(b, 0, Number(length), Number(offset));
    return new Uint8Array(b.buffer, b.byteOffset, b.length);
  },
};
const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
const decoder = new TextDecoder();
const logged = new Map();
for (const c of reader.channelsById.values()) {
  const s = reader.schemasById.get(c.schemaId);
  if (!s) fail(`${c.topic}: no schema in the log`);
  if (s.encoding !== "jsonschema") fail(`${c.topic}: the log's schema encoding is ${s.encoding}`);
  logged.set(c.topic, { schemaName: s.name, schema: decoder.decode(s.data) });
}
for (const [topic, l] of logged) {
  const a = advertised[topic];
  if (!a) fail(`${topic} is in the log but not advertised`);
  if (a.schemaName !== l.schemaName) fail(`${topic}: advertised ${a.schemaName}, logged ${l.schemaName}`);
  if (JSON.stringify(JSON.parse(a.schema)) !== JSON.stringify(JSON.parse(l.schema))) fail(`${topic}: the advertised JSON Schema differs from the log's`);
}
for (const topic of Object.keys(advertised)) if (!logged.has(topic)) fail(`${topic} is advertised but not in the log`);
console.log(`same_schemas: OK: ${logged.size} channels, the same schema names and JSON Schemas live and in ${logFile}`);
await handle.close();
