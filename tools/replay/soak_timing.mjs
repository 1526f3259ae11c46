// The soak's tick timing from pat-firmware's own MCAP log (scripts/soak.sh): the /timing messages (one per tick) of
// the first and of the last minute of STEP, read through the log's indexes (@mcap/core's McapIndexedReader seeks to
// the two windows; the hour between is not read), and their percentiles.
// Usage: node soak_timing.mjs LOG.mcap STEP_TICK END_TICK [WINDOW_S] [--per-minute FILE.csv]
//   STEP_TICK: the tick of HOLD -> STEP; END_TICK: the tick STEP ended at (pat-firmware's lifecycle lines).
// Prints, per window, "window <first|last> (W s of STEP): ticks A..B (N messages): total_us p50 X p99 Y max Z; control_us p99 W;
// wake_latency_us p99 V; overruns K" and exits 0; 1 when a window holds no /timing message.
import { open } from "node:fs/promises";
import { McapIndexedReader } from "@mcap/core";
import { decompressHandlers } from "./src/mcap_decompress.js";

const argv = process.argv.slice(2);
let perMinute = null;
const pm = argv.indexOf("--per-minute");
if (pm >= 0) { perMinute = argv[pm + 1]; argv.splice(pm, 2); }
const [file, stepArg, endArg, windowArg] = argv;
if (!file || !stepArg || !endArg) {
  console.error("usage: soak_timing.mjs LOG.mcap STEP_TICK END_TICK [WINDOW_S]");
  process.exit(2);
}
const stepTick = BigInt(stepArg), endTick = BigInt(endArg);
// A run shorter than three windows (the soak's short version) gets windows of a third of its STEP each.
const stepTicks = BigInt(endArg) - BigInt(stepArg) + 1n;
let windowTicks = BigInt(Math.round(Number(windowArg ?? 60) / 0.002));
if (windowTicks * 3n > stepTicks) windowTicks = stepTicks / 3n;
const handle = await open(file, "r");
const { size } = await handle.stat();
const readable = {
  size: async () => BigInt(size),
  read: async (offset, length) => {
    const buffer = Buffer.alloc(Number(length));
    await handle.read(buffer, 0, Number(length), Number(offset));
    return new Uint8Array(buffer.buffer, buffer.byteOffset, buffer.length);
  },
};
const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
const timing = [...reader.channelsById.values()].find((c) => c.topic === "/timing");
if (!timing) { console.error("soak_timing: no /timing channel"); process.exit(1); }
const decoder = new TextDecoder();
// One tick's log time from the first /timing message (lockstep: one tick per 2 ms period of robot time).
let first = null;
for await (const m of reader.readMessages({ topics: ["/timing"] })) { first = m; break; }
const tick0 = BigInt(JSON.parse(decoder.decode(first.data)).tick);
const timeOf = (tick) => first.logTime + (tick - tick0) * 2000000n;

function percentile(sorted, p) {
  if (sorted.length === 0) return NaN;
  return sorted[Math.min(sorted.length - 1, Math.floor(p * sorted.length))];
}
async function windowStats(name, fromTick, toTick) {
  const values = { total_us: [], control_us: [], wake_latency_us: [] };
  let overruns = 0, n = 0, lo = null, hi = null;
  for await (const m of reader.readMessages({ topics: ["/timing"], startTime: timeOf(fromTick), endTime: timeOf(toTick) })) {
    const t = JSON.parse(decoder.decode(m.data));
    const tick = BigInt(t.tick);
    if (tick < fromTick || tick > toTick) continue;
    ++n;
    lo = lo === null || tick < lo ? tick : lo;
    hi = hi === null || tick > hi ? tick : hi;
    for (const k of Object.keys(values)) values[k].push(t[k]);
    if (t.overrun) ++overruns;
  }
  if (n === 0) { console.error(`soak_timing: no /timing message in ticks ${fromTick}..${toTick}`); process.exit(1); }
  for (const k of Object.keys(values)) values[k].sort((a, b) => a - b);
  const f = (x) => x.toFixed(1);
  const s = values.total_us;
  console.log(`window ${name} (${(Number(windowTicks) * 0.002).toFixed(1)} s of STEP): ticks ${lo}..${hi} (${n} messages): total_us p50 ${f(percentile(s, 0.5))} ` +
              `p99 ${f(percentile(s, 0.99))} max ${f(s[s.length - 1])}; control_us p99 ${f(percentile(values.control_us, 0.99))}; ` +
              `wake_latency_us p99 ${f(percentile(values.wake_latency_us, 0.99))}; overruns ${overruns}`);
}
await windowStats("first", stepTick, stepTick + windowTicks - 1n);
await windowStats("last", endTick - windowTicks + 1n, endTick);
// --per-minute FILE: every minute of STEP (the whole log read), one CSV row each.
if (perMinute) {
  const rows = ["minute,ticks,total_us_p50,total_us_p99,total_us_max,control_us_p50,control_us_p99,control_us_max"];
  const perTick = 30000n;
  let current = -1n, total = [], control = [];
  const flush = () => {
    if (total.length === 0) return;
    total.sort((a, b) => a - b); control.sort((a, b) => a - b);
    rows.push([current, total.length, percentile(total, 0.5), percentile(total, 0.99), total[total.length - 1],
               percentile(control, 0.5), percentile(control, 0.99), control[control.length - 1]].join(","));
    total = []; control = [];
  };
  for await (const m of reader.readMessages({ topics: ["/timing"], startTime: timeOf(stepTick), endTime: timeOf(endTick) })) {
    const t = JSON.parse(decoder.decode(m.data));
    const tick = BigInt(t.tick);
    if (tick < stepTick || tick > endTick) continue;
    const minute = (tick - stepTick) / perTick;
    if (minute !== current) { flush(); current = minute; }
    total.push(t.total_us); control.push(t.control_us);
  }
  flush();
  const { writeFile } = await import("node:fs/promises");
  await writeFile(perMinute, rows.join("\n") + "\n");
  console.log(`per minute: ${rows.length - 1} minutes in ${perMinute}`);
}
await handle.close();
