// The paper's Fig. 4 figures drawn from pat-sim push logs (MCAP, read with @mcap/core), as SVG:
//   fig4b_snapshots.svg  one row per run: snapshots of the robot seen from the front (capsules from /scene, the
//                        base from /tf), around the push; capsules red and the panel marked where two overlap
//                        (the first colliding instant is always one of the snapshots), the push as an arrow;
//   fig4a_foot_paths.svg one top view per run (equal axis scales, shared by all panels): foot paths from just
//                        before the push, touchdowns, the planned footholds, and both stepping regions
//                        (conservative; extended with its keep-out rectangle) of the first step after the push
//                        around its stance foot, from the region parameters in /scene's channel metadata.
// Usage: node figures.mjs OUT_FOLDER label=run.mcap [label=run.mcap ...]
import { readFileSync, writeFileSync, mkdirSync } from "node:fs";
import path from "node:path";
import { McapStreamReader } from "@mcap/core";
import { decompressHandlers } from "./src/mcap_decompress.js";

function fail(m) { console.error(`figures: FAIL: ${m}`); process.exit(1); }
const [out, ...specs] = process.argv.slice(2);
if (!out || specs.length === 0) fail("usage: figures.mjs OUT_FOLDER label=run.mcap ...");
mkdirSync(out, { recursive: true });

function readRun(label, file) {
  const reader = new McapStreamReader({ decompressHandlers });
  try { reader.append(readFileSync(file)); } catch (e) { fail(`${file}: ${e.message}`); }
  const channels = new Map();
  const run = { label, file, scene: [], tf: [], feet: [], status: [], region: null };
  const dec = new TextDecoder();
  let r;
  while ((r = reader.nextRecord())) {
    if (r.type === "Channel") {
      channels.set(r.id, r.topic);
      if (r.topic === "/scene") run.region = Object.fromEntries(r.metadata);
    }
    if (r.type !== "Message") continue;
    const topic = channels.get(r.channelId);
    const list = { "/scene": run.scene, "/tf": run.tf, "/feet": run.feet, "/controller/status": run.status }[topic];
    if (!list) continue;
    const m = JSON.parse(dec.decode(r.data));
    m.t = Number(r.logTime) * 1e-9;
    list.push(m);
  }
  if (run.scene.length === 0 || !run.region) fail(`${file}: no /scene channel (not a pat-sim run log)`);
  const pushed = run.feet.filter((f) => Math.hypot(f.push_force.x, f.push_force.y) > 0);
  run.pushStart = pushed.length ? pushed[0].t : null;
  run.pushEnd = pushed.length ? pushed[pushed.length - 1].t : null;
  const hit = run.feet.find((f) => f.in_collision);
  run.collisionTime = hit ? hit.t : null;
  // The first /scene frame (every 5th tick) that shows the overlap: the snapshot of the collision.
  const shown = run.scene.find((m) => m.entities.find((e) => e.id === "capsules").cylinders.some((c) => c.color.r > 0.5));
  run.collisionFrameTime = shown ? shown.t : run.collisionTime;
  const low = run.tf.find((m) => m.transforms[0].translation.z < 0.25);
  run.fallTime = low ? low.t : null;
  const stop = run.status.find((s) => s.safety_state !== "running");
  run.stopTime = stop ? stop.t : null;
  run.outcome = run.collisionTime !== null ? `leg collision at ${run.collisionTime.toFixed(2)} s`
    : run.fallTime !== null ? `fell at ${run.fallTime.toFixed(2)} s`
    : run.stopTime !== null ? `safety stop at ${run.stopTime.toFixed(2)} s (${stop.safety_reason})` : "recovered";
  return run;
}

const at = (list, t) => { let b = list[0]; for (const m of list) { if (m.t <= t + 1e-9) b = m; else break; } return b; };
const f3 = (v) => v.toFixed(3);
const runs = specs.map((s) => {
  const i = s.indexOf("=");
  if (i < 1) fail(`bad run '${s}' (label=file.mcap)`);
  return readRun(s.slice(0, i), s.slice(i + 1));
});

// ---------- Fig. 4(b): snapshots from the front ----------
{
  const scale = 260; // px per m
  const yRange = [-0.40, 0.50], zRange = [0.0, 0.62];
  const pw = (yRange[1] - yRange[0]) * scale, ph = (zRange[1] - zRange[0]) * scale;
  const offsets = [-0.04, 0.01, 0.10, 0.18, 0.26, 0.34, 0.46]; // s from the push; 0.01: during it
  const left = 150, top = 40, gap = 8, rowGap = 34;
  const cols = offsets.length;
  const width = left + cols * (pw + gap) + 10, height = top + runs.length * (ph + rowGap) + 20;
  const s = [];
  s.push(`<svg xmlns="http://www.w3.org/2000/svg" width="${width.toFixed(0)}" height="${height.toFixed(0)}" font-family="sans-serif" font-size="12">`);
  s.push(`<rect width="100%" height="100%" fill="white"/>`);
  s.push(`<text x="${left}" y="20" font-size="14">Pat around the push (magenta arrow), seen from the front (the robot's left on the right): left leg blue, right leg teal, red while two capsules overlap</text>`);
  runs.forEach((run, row) => {
    const t0 = run.pushStart ?? 2.14;
    let times = offsets.map((o) => t0 + o);
    if (run.collisionTime !== null) {
      // The first colliding instant replaces the nearest snapshot.
      const tc = run.collisionFrameTime;
      let k = 0;
      times.forEach((t, i) => { if (Math.abs(t - tc) < Math.abs(times[k] - tc)) k = i; });
      times[k] = tc;
      times.sort((a, b) => a - b);
    }
    const y0 = top + row * (ph + rowGap);
    s.push(`<text x="8" y="${(y0 + ph / 2 - 6).toFixed(1)}" font-size="13" font-weight="bold">${run.label}</text>`);
    s.push(`<text x="8" y="${(y0 + ph / 2 + 10).toFixed(1)}" fill="${run.outcome === "recovered" ? "#1a7f1a" : "#c00000"}">${run.outcome}</text>`);
    times.forEach((t, c) => {
      const x0 = left + c * (pw + gap);
      const X = (y) => x0 + (y - yRange[0]) * scale;
      const Y = (z) => y0 + ph - (z - zRange[0]) * scale;
      const frame = at(run.scene, t);
      const caps = frame.entities.find((e) => e.id === "capsules");
      const colliding = caps.cylinders.some((cy) => cy.color.r > 0.5);
      s.push(`<rect x="${f3(x0)}" y="${f3(y0)}" width="${f3(pw)}" height="${f3(ph)}" fill="#fafafa" stroke="${colliding ? "#d00000" : "#999"}" stroke-width="${colliding ? 3 : 1}"/>`);
      s.push(`<line x1="${f3(x0)}" y1="${f3(Y(0))}" x2="${f3(x0 + pw)}" y2="${f3(Y(0))}" stroke="#555"/>`);
      // Base: a bar along the body's z axis, 0.09 m wide (its lateral size), centred at the base origin.
      const b = at(run.tf, t).transforms[0];
      const q = b.rotation;
      const zAxis = [2 * (q.x * q.z + q.w * q.y), 2 * (q.y * q.z - q.w * q.x), 1 - 2 * (q.x * q.x + q.y * q.y)];
      const p = b.translation;
      s.push(`<line x1="${f3(X(p.y - 0.15 * zAxis[1]))}" y1="${f3(Y(p.z - 0.15 * zAxis[2]))}" x2="${f3(X(p.y + 0.15 * zAxis[1]))}" y2="${f3(Y(p.z + 0.15 * zAxis[2]))}" stroke="#ff8800" stroke-width="${f3(0.09 * scale)}"/>`);
      // Capsules (left leg first: 0 thigh, 1 shank, then the right leg), the nearer (larger x) drawn last.
      const list = caps.cylinders.map((cy, i) => ({ cy, i, a: caps.spheres[2 * i].pose.position, e: caps.spheres[2 * i + 1].pose.position }));
      list.sort((u, v) => (u.a.x + u.e.x) - (v.a.x + v.e.x));
      for (const { cy, i, a, e } of list) {
        const colour = cy.color.r > 0.5 ? "#e01a1a" : i < 2 ? "#2f6fd6" : "#17a2b8";
        s.push(`<line x1="${f3(X(a.y))}" y1="${f3(Y(a.z))}" x2="${f3(X(e.y))}" y2="${f3(Y(e.z))}" stroke="${colour}" stroke-width="${f3(cy.size.x * scale)}" stroke-linecap="round" opacity="0.9"/>`);
      }
      const fe = at(run.feet, t);
      if (Math.hypot(fe.push_force.x, fe.push_force.y) > 0) {
        const len = 0.0025 * fe.push_force.y;
        s.push(`<line x1="${f3(X(p.y - len))}" y1="${f3(Y(p.z))}" x2="${f3(X(p.y) - 6 * Math.sign(len))}" y2="${f3(Y(p.z))}" stroke="#cc00cc" stroke-width="4"/>`);
        s.push(`<polygon points="${f3(X(p.y))},${f3(Y(p.z))} ${f3(X(p.y) - 10 * Math.sign(len))},${f3(Y(p.z) - 6)} ${f3(X(p.y) - 10 * Math.sign(len))},${f3(Y(p.z) + 6)}" fill="#cc00cc"/>`);
      }
      s.push(`<text x="${f3(x0 + 4)}" y="${f3(y0 + 14)}" fill="${colliding ? "#d00000" : "#333"}">t = ${t.toFixed(2)} s${colliding ? " collision" : ""}</text>`);
    });
  });
  s.push(`</svg>`);
  writeFileSync(path.join(out, "fig4b_snapshots.svg"), s.join("\n") + "\n");
}

// ---------- Fig. 4(a): foot paths from above with the stepping regions ----------
{
  const panels = runs.map((run) => {
    const t0 = (run.pushStart ?? 2.14) - 0.25, t1 = (run.pushStart ?? 2.14) + 0.8;
    const feet = run.feet.filter((f) => f.t >= t0 && f.t <= t1);
    const touchdowns = [];
    for (const st of run.status) {
      if (st.t < t0 || st.t > t1) continue;
      for (const foot of [0, 1]) if (st.touchdown[foot]) touchdowns.push({ foot, t: st.t, at: at(run.feet, st.t).position[foot], target: st.footstep_target[foot], other: at(run.feet, st.t).position[1 - foot] });
    }
    // The first step after the push: its swing foot and the stance foot it stepped around.
    const first = touchdowns.find((d) => d.t > (run.pushStart ?? 0));
    return { run, feet, touchdowns, first };
  });
  // One scale for every panel and both axes.
  let xs = [], ys = [];
  for (const p of panels) for (const f of p.feet) for (const foot of [0, 1]) { xs.push(f.position[foot].x); ys.push(f.position[foot].y); }
  const r = runs[0].region;
  const reg = Object.fromEntries(Object.entries(r).filter(([k]) => k !== "region_type").map(([k, v]) => [k, Number(v)]));
  for (const p of panels) if (p.first) { xs.push(p.first.other.x + reg.min_forward, p.first.other.x + reg.max_forward); ys.push(p.first.other.y - reg.max_outward, p.first.other.y + reg.max_outward); }
  const xr = [Math.min(...xs) - 0.03, Math.max(...xs) + 0.03], yr = [Math.min(...ys) - 0.03, Math.max(...ys) + 0.03];
  const scale = 560 / Math.max(yr[1] - yr[0], xr[1] - xr[0]);
  const pw = (yr[1] - yr[0]) * scale, ph = (xr[1] - xr[0]) * scale;
  const left = 60, top = 50, gap = 70;
  const width = left + panels.length * (pw + gap), height = top + ph + 110;
  const s = [];
  s.push(`<svg xmlns="http://www.w3.org/2000/svg" width="${width.toFixed(0)}" height="${height.toFixed(0)}" font-family="sans-serif" font-size="12">`);
  s.push(`<rect width="100%" height="100%" fill="white"/>`);
  s.push(`<text x="${left}" y="20" font-size="14">Foot paths from above (forward up, the robot's left on the left; equal axis scales), from 0.25 s before to 0.8 s after the push</text>`);
  panels.forEach((p, i) => {
    const x0 = left + i * (pw + gap), y0 = top;
    const X = (y) => x0 + (yr[1] - y) * scale; // +y (left) to the left
    const Y = (x) => y0 + (xr[1] - x) * scale; // +x (forward) up
    s.push(`<text x="${f3(x0)}" y="${f3(y0 - 8)}" font-size="13" font-weight="bold">${p.run.label}: ${p.run.outcome}</text>`);
    s.push(`<rect x="${f3(x0)}" y="${f3(y0)}" width="${f3(pw)}" height="${f3(ph)}" fill="#fcfcfc" stroke="#999"/>`);
    // Grid every 0.1 m, labelled.
    for (let g = Math.ceil(yr[0] * 10) / 10; g <= yr[1]; g += 0.1) {
      s.push(`<line x1="${f3(X(g))}" y1="${f3(y0)}" x2="${f3(X(g))}" y2="${f3(y0 + ph)}" stroke="#eee"/>`);
      s.push(`<text x="${f3(X(g))}" y="${f3(y0 + ph + 14)}" text-anchor="middle" fill="#555">${g.toFixed(1)}</text>`);
    }
    for (let g = Math.ceil(xr[0] * 10) / 10; g <= xr[1]; g += 0.1) {
      s.push(`<line x1="${f3(x0)}" y1="${f3(Y(g))}" x2="${f3(x0 + pw)}" y2="${f3(Y(g))}" stroke="#eee"/>`);
      s.push(`<text x="${f3(x0 - 4)}" y="${f3(Y(g) + 4)}" text-anchor="end" fill="#555">${g.toFixed(1)}</text>`);
    }
    s.push(`<text x="${f3(x0 + pw / 2)}" y="${f3(y0 + ph + 30)}" text-anchor="middle">lateral y [m]</text>`);
    s.push(`<text x="${f3(x0 - 40)}" y="${f3(y0 + ph / 2)}" transform="rotate(-90 ${f3(x0 - 40)} ${f3(y0 + ph / 2)})" text-anchor="middle">forward x [m]</text>`);
    // Both stepping regions of the first step after the push, around its stance foot (heading frame = world).
    if (p.first) {
      const o = p.first.other;
      const side = p.first.foot === 0 ? 1 : -1; // the swing foot's own side
      const rect = (xa, xb, ya, yb, style) => {
        const yl = Math.min(o.y + ya, o.y + yb), yh = Math.max(o.y + ya, o.y + yb);
        s.push(`<rect x="${f3(X(yh))}" y="${f3(Y(o.x + xb))}" width="${f3((yh - yl) * scale)}" height="${f3((xb - xa) * scale)}" ${style}/>`);
      };
      rect(reg.min_forward, reg.max_forward, side * reg.conservative_min_width, side * reg.max_outward, `fill="#1f77b4" fill-opacity="0.10" stroke="#1f77b4" stroke-dasharray="6 3"`);
      rect(reg.min_forward, reg.max_forward, -side * reg.max_crossing, side * reg.max_outward, `fill="none" stroke="#1a9c3e" stroke-width="2"`);
      rect(-reg.crossing_clearance, reg.crossing_clearance, -side * reg.max_crossing, side * reg.side_by_side_min_width, `fill="#d62728" fill-opacity="0.10" stroke="#d62728" stroke-dasharray="3 2"`);
    }
    const poly = (pts, colour, w) => s.push(`<polyline fill="none" stroke="${colour}" stroke-width="${w}" points="${pts.map((q) => `${f3(X(q.y))},${f3(Y(q.x))}`).join(" ")}"/>`);
    poly(p.feet.map((f) => f.position[0]), "#2ca02c", 2);
    poly(p.feet.map((f) => f.position[1]), "#d62728", 2);
    for (const d of p.touchdowns) {
      const c = d.foot === 0 ? "#145a14" : "#7a1010";
      s.push(`<line x1="${f3(X(d.target.y))}" y1="${f3(Y(d.target.x))}" x2="${f3(X(d.at.y))}" y2="${f3(Y(d.at.x))}" stroke="#ff9900" stroke-width="1"/>`);
      s.push(`<circle cx="${f3(X(d.target.y))}" cy="${f3(Y(d.target.x))}" r="6" fill="none" stroke="#ff9900" stroke-width="2"/>`);
      s.push(`<circle cx="${f3(X(d.at.y))}" cy="${f3(Y(d.at.x))}" r="4" fill="${c}"/>`);
    }
  });
  // Legend.
  const ly = top + ph + 48;
  const items = [["#2ca02c", "left foot path"], ["#d62728", "right foot path"], ["#333", "touchdown (dot)"], ["#ff9900", "planned foothold (ring)"],
                 ["#1f77b4", "conservative region (dashed)"], ["#1a9c3e", "extended region"], ["#d62728", "extended: keep-out (dashed)"]];
  items.forEach(([c, t], k) => {
    const x = left + (k % 4) * 230, y = ly + Math.floor(k / 4) * 18;
    s.push(`<rect x="${x}" y="${y - 9}" width="14" height="10" fill="${c}"/><text x="${x + 20}" y="${y}">${t}</text>`);
  });
  s.push(`<text x="${left}" y="${ly + 44}" fill="#555">regions of the first step after the push, around its stance foot (${runs.map((r) => r.label).join(", ")} panels alike); scale ${scale.toFixed(0)} px/m on both axes</text>`);
  s.push(`</svg>`);
  writeFileSync(path.join(out, "fig4a_foot_paths.svg"), s.join("\n") + "\n");
}
for (const run of runs) console.log(`${run.label}: ${run.outcome} (push from ${run.pushStart?.toFixed(3)} s)`);
console.log(`figures: wrote ${path.join(out, "fig4b_snapshots.svg")} and ${path.join(out, "fig4a_foot_paths.svg")}`);
