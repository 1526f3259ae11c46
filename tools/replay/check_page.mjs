// The replay page in headless Chromium: `pat-sim view RUN` serves it, the page must load the run without a
// console error, failed request or page exception, and at each given time the screenshot must show the robot
// where the log says it is: the base's position read from the MCAP by @mcap/core here (independently of the
// page) is projected with the page's camera, and the pixels there must be the base's colour (orange), while the
// pixels 0.6 m above the base must be the background. The page's own parse of the base position must equal ours.
// Usage: node check_page.mjs PAT_SIM RUN.mcap OUT_FOLDER t1,t2,...   (writes OUT_FOLDER/replay_<t>.png)
import { spawn } from "node:child_process";
import { existsSync, mkdirSync, readFileSync, writeFileSync } from "node:fs";
import net from "node:net";
import path from "node:path";
import puppeteer from "puppeteer-core";
import { PNG } from "pngjs";
import { McapStreamReader } from "@mcap/core";
import { decompressHandlers } from "./src/mcap_decompress.js";

const [patSim, runFile, outFolder, timesArg] = process.argv.slice(2);
const chromium = process.env.CHROMIUM ?? "/usr/bin/chromium";
let server = null;
let browser = null;
async function fail(message) {
  console.error(`check_page: FAIL: ${message}`);
  if (browser) await browser.close().catch(() => {});
  if (server) server.kill("SIGTERM");
  process.exit(1);
}
if (!timesArg) await fail("usage: check_page.mjs PAT_SIM RUN.mcap OUT_FOLDER t1,t2,...");
if (!existsSync(chromium)) await fail(`${chromium} not found: install Debian's chromium (scripts/install-deps.sh)`);
mkdirSync(outFolder, { recursive: true });
const times = timesArg.split(",").map(Number);

// The base positions from the log, read here independently of the page.
const tf = [];
{
  const reader = new McapStreamReader({ decompressHandlers });
  reader.append(readFileSync(runFile));
  const channels = new Map();
  let r;
  while ((r = reader.nextRecord())) {
    if (r.type === "Channel") channels.set(r.id, r.topic);
    if (r.type === "Message" && channels.get(r.channelId) === "/tf") {
      const m = JSON.parse(new TextDecoder().decode(r.data));
      const b = m.transforms.find((x) => x.parent_frame_id === "world");
      tf.push({ t: Number(r.logTime) * 1e-9, p: [b.translation.x, b.translation.y, b.translation.z] });
    }
  }
}
if (tf.length === 0) await fail(`${runFile}: no /tf messages`);
const baseAt = (t) => {
  let best = tf[0];
  for (const x of tf) if (x.t <= t + 1e-9) best = x;
  return best.p;
};

// A free port, then pat-sim view on it.
const port = await new Promise((resolve) => {
  const s = net.createServer().listen(0, "127.0.0.1", () => { const p = s.address().port; s.close(() => resolve(p)); });
});
server = spawn(patSim, ["view", runFile, "--port", String(port)], { stdio: ["ignore", "pipe", "inherit"] });
await new Promise((resolve, reject) => {
  let out = "";
  const timer = setTimeout(() => reject(new Error("pat-sim view did not start within 10 s")), 10000);
  server.stdout.on("data", (d) => { out += d; if (out.includes("serving")) { clearTimeout(timer); resolve(); } });
  server.on("exit", (code) => reject(new Error(`pat-sim view exited ${code}`)));
}).catch((e) => fail(e.message));
console.log(`pat-sim view serving on port ${port}`);

browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  args: ["--no-sandbox", "--headless=new", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--window-size=960,720", "--disable-gpu-sandbox"],
});
const page = await browser.newPage();
await page.setViewport({ width: 960, height: 720 });
const problems = [];
page.on("console", (m) => { if (m.type() === "error") problems.push(`console error: ${m.text()}`); });
page.on("pageerror", (e) => problems.push(`page exception: ${e.message}`));
page.on("requestfailed", (r) => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`));
page.on("response", (r) => { if (r.status() >= 400) problems.push(`HTTP ${r.status()} for ${r.url()}`); });
await page.goto(`http://127.0.0.1:${port}/`, { waitUntil: "load" });
await page.waitForFunction(() => window.replay && window.replay.ready, { timeout: 20000 })
  .catch(async () => fail(`the page did not finish loading the run: ${problems.join("; ") || await page.$eval("#hud", (e) => e.textContent)}`));
const duration = await page.evaluate(() => window.replay.duration);
console.log(`page loaded the run: ${duration.toFixed(3)} s`);

const isOrange = (c) => c[0] > 215 && c[1] > 100 && c[1] < 175 && c[2] < 70;
const isBackground = (c) => Math.abs(c[0] - 244) <= 3 && Math.abs(c[1] - 244) <= 3 && Math.abs(c[2] - 244) <= 3;
for (const t of times) {
  const expected = baseAt(t);
  const shown = await page.evaluate((tt) => { window.replay.setTime(tt); return window.replay.baseAt(tt); }, t);
  const error = Math.hypot(shown[0] - expected[0], shown[1] - expected[1], shown[2] - expected[2]);
  if (error > 1e-9) await fail(`t = ${t}: the page's base ${shown} differs from the log's ${expected}`);
  const file = path.join(outFolder, `replay_${t.toFixed(2)}.png`);
  const shot = await page.screenshot({ type: "png" });
  writeFileSync(file, shot);
  const png = PNG.sync.read(Buffer.from(shot));
  const pixel = (x, y) => {
    const i = (png.width * Math.round(y) + Math.round(x)) * 4;
    return [png.data[i], png.data[i + 1], png.data[i + 2]];
  };
  const count = async (p, test) => {
    const c = await page.evaluate((q) => window.replay.project(q[0], q[1], q[2]), p);
    let n = 0;
    for (let dx = -2; dx <= 2; ++dx) for (let dy = -2; dy <= 2; ++dy) n += test(pixel(c.x + dx, c.y + dy)) ? 1 : 0;
    return { n, c };
  };
  const base = await count(expected, isOrange);
  const above = await count([expected[0], expected[1], expected[2] + 0.6], isBackground);
  console.log(`t = ${t.toFixed(3)} s: base (${expected.map((v) => v.toFixed(3)).join(", ")}) m at pixel ` +
              `(${base.c.x.toFixed(0)}, ${base.c.y.toFixed(0)}): ${base.n}/25 orange; 0.6 m above: ${above.n}/25 background; ${file}`);
  if (base.n < 20) await fail(`t = ${t}: the base is not drawn where the log puts it (${base.n}/25 orange pixels)`);
  if (above.n < 20) await fail(`t = ${t}: no background 0.6 m above the base (${above.n}/25)`);
}
// Where the base was at the first time but is no longer at the last (it moved more than its own size): no orange.
{
  const a = baseAt(times[0]), b = baseAt(times[times.length - 1]);
  if (Math.hypot(a[0] - b[0], a[1] - b[1]) > 0.15) {
    const png = PNG.sync.read(readFileSync(path.join(outFolder, `replay_${times[times.length - 1].toFixed(2)}.png`)));
    const c = await page.evaluate((q) => window.replay.project(q[0], q[1], q[2]), a);
    const i = (png.width * Math.round(c.y) + Math.round(c.x)) * 4;
    const px = [png.data[i], png.data[i + 1], png.data[i + 2]];
    console.log(`the base moved ${Math.hypot(a[0] - b[0], a[1] - b[1]).toFixed(3)} m: its old place at the last time is ${px}`);
    if (isOrange(px)) await fail("the base is still drawn where it was at the first time");
  }
}
if (problems.length) await fail(problems.join("; "));
await browser.close();
server.kill("SIGTERM");
console.log("check_page: OK: loaded without console errors; the base is drawn where the log says at every time");
