// Pat's run replay: reads a pat-sim MCAP log (sim_host/scenarios/pat_run_log.hpp) with @mcap/core and plays it with
// three.js: the base box and the leg capsules (red while two overlap) from /scene and /tf, the foot paths with
// touchdown markers and planned footholds (/feet, /controller/status), the stepping region of the swing foot, the
// push as an arrow, the capsule distance in the heads-up display; a time slider and play/pause.
// The page's query: ?run=<url of the .mcap> (default run.mcap, what `pat-sim view` serves) &t=<s> (start time).
// For tests: window.replay = { ready, duration, setTime(t), project(x, y, z) -> {x, y} (CSS pixels), baseAt(t) }.
import * as THREE from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { McapStreamReader } from "@mcap/core";
import { decompressHandlers } from "./mcap_decompress.js";

const hud = document.getElementById("hud");
const slider = document.getElementById("time");
const clock = document.getElementById("clock");
const playButton = document.getElementById("play");
const view = document.getElementById("view");

const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
renderer.setClearColor(0xf4f4f4);
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(40, 1, 0.05, 50);
camera.up.set(0, 0, 1);
camera.position.set(1.9, -1.5, 0.9);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(0, 0, 0.3);
controls.update();
scene.add(new THREE.AmbientLight(0xffffff, 0.6));
const sun = new THREE.DirectionalLight(0xffffff, 0.9);
sun.position.set(2, -3, 4);
scene.add(sun);
const grid = new THREE.GridHelper(4, 40, 0xbbbbbb, 0xdddddd);
grid.rotation.x = Math.PI / 2; // the XY plane (z up)
scene.add(grid);

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h, true);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}
window.addEventListener("resize", () => { resize(); render(); });
resize();

const v3 = (p) => new THREE.Vector3(p.x, p.y, p.z);
const color = (c) => new THREE.Color(c.r, c.g, c.b);

// ---- the run ----
const run = { scene: [], tf: [], status: [], feet: [], duration: 0 };

function parse(bytes) {
  const reader = new McapStreamReader({ validateCrcs: true, decompressHandlers });
  reader.append(bytes);
  const channels = new Map();
  const decoder = new TextDecoder();
  let record;
  while ((record = reader.nextRecord())) {
    if (record.type === "Channel") channels.set(record.id, record.topic);
    if (record.type !== "Message") continue;
    const topic = channels.get(record.channelId);
    const t = Number(record.logTime) * 1e-9;
    if (topic === "/scene" || topic === "/tf" || topic === "/controller/status" || topic === "/feet") {
      const m = JSON.parse(decoder.decode(record.data));
      m.t = t;
      ({ "/scene": run.scene, "/tf": run.tf, "/controller/status": run.status, "/feet": run.feet })[topic].push(m);
    }
  }
  if (!reader.done()) throw new Error("the MCAP file ends early (truncated?)");
  if (run.scene.length === 0 || run.tf.length === 0) throw new Error("no /scene or /tf messages: not a pat-sim run log");
  run.duration = Math.max(run.scene[run.scene.length - 1].t, run.tf[run.tf.length - 1].t);
}

// The last message at or before t (messages sorted by time).
function at(list, t) {
  let lo = 0, hi = list.length - 1;
  if (t <= list[0].t) return list[0];
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (list[mid].t <= t + 1e-9) lo = mid; else hi = mid - 1;  // tolerance: ns log times in float seconds
  }
  return list[lo];
}

function basePose(t) {
  const m = at(run.tf, t);
  return m.transforms.find((x) => x.parent_frame_id === "world");
}

// ---- the drawing ----
const baseBox = new THREE.Mesh(new THREE.BoxGeometry(0.08, 0.09, 0.30), new THREE.MeshBasicMaterial({ color: 0xff8800 }));
scene.add(baseBox);
const capsules = [];
const capsuleMaterial = new THREE.MeshLambertMaterial({ color: 0x3373d9 });
const collisionMaterial = new THREE.MeshLambertMaterial({ color: 0xe01a1a });
const dynamic = new THREE.Group(); // footholds, regions, push: rebuilt per frame
scene.add(dynamic);

function buildStatic() {
  // Foot paths and touchdowns over the whole run.
  for (const [foot, c] of [[0, 0x2ca02c], [1, 0xd62728]]) {
    const pts = run.feet.map((m) => v3(m.position[foot]));
    const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts), new THREE.LineBasicMaterial({ color: c }));
    scene.add(line);
  }
  const touchdown = new THREE.SphereGeometry(0.012, 12, 8);
  const planned = new THREE.RingGeometry(0.015, 0.022, 24);
  let k = 0;
  for (const s of run.status) {
    while (k + 1 < run.feet.length && run.feet[k].t < s.t) ++k;
    for (const foot of [0, 1]) {
      if (!s.touchdown[foot]) continue;
      const landed = new THREE.Mesh(touchdown, new THREE.MeshBasicMaterial({ color: foot === 0 ? 0x145a14 : 0x7a1010 }));
      landed.position.copy(v3(run.feet[k].position[foot]));
      scene.add(landed);
      const target = new THREE.Mesh(planned, new THREE.MeshBasicMaterial({ color: 0xff9900, side: THREE.DoubleSide }));
      target.position.copy(v3(s.footstep_target[foot]));
      scene.add(target);
    }
  }
}

function poseToObject(obj, pose) {
  obj.position.copy(v3(pose.position));
  obj.quaternion.set(pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w);
}

let current = 0;
function setTime(t) {
  current = Math.min(Math.max(t, 0), run.duration);
  const b = basePose(current);
  baseBox.position.copy(v3(b.translation));
  baseBox.quaternion.set(b.rotation.x, b.rotation.y, b.rotation.z, b.rotation.w);

  const frame = at(run.scene, current);
  const robot = frame.entities.find((e) => e.id === "capsules");
  robot.cylinders.forEach((cyl, i) => {
    if (!capsules[i]) {
      const r = cyl.size.x / 2, length = cyl.size.z;
      const geometry = new THREE.CapsuleGeometry(r, length, 6, 16);
      geometry.rotateX(Math.PI / 2); // three's capsule stands along y; Foxglove's cylinders along z
      capsules[i] = new THREE.Mesh(geometry, capsuleMaterial);
      scene.add(capsules[i]);
    }
    poseToObject(capsules[i], cyl.pose);
    capsules[i].material = cyl.color.r > 0.5 ? collisionMaterial : capsuleMaterial;
  });

  dynamic.clear();
  for (const e of frame.entities) {
    if (e.id === "capsules") continue;
    for (const s of e.spheres) {
      const m = new THREE.Mesh(new THREE.SphereGeometry(s.size.x / 2, 16, 12), new THREE.MeshBasicMaterial({ color: color(s.color) }));
      poseToObject(m, s.pose);
      dynamic.add(m);
    }
    for (const l of e.lines) {
      const pts = l.points.map(v3);
      const g = new THREE.BufferGeometry().setFromPoints(pts);
      dynamic.add(l.type === 1 ? new THREE.LineLoop(g, new THREE.LineBasicMaterial({ color: color(l.color) }))
                               : new THREE.Line(g, new THREE.LineBasicMaterial({ color: color(l.color) })));
    }
    for (const a of e.arrows) {
      const q = new THREE.Quaternion(a.pose.orientation.x, a.pose.orientation.y, a.pose.orientation.z, a.pose.orientation.w);
      const dir = new THREE.Vector3(1, 0, 0).applyQuaternion(q);
      dynamic.add(new THREE.ArrowHelper(dir, v3(a.pose.position), a.shaft_length + a.head_length, color(a.color),
                                        a.head_length, a.head_diameter));
    }
  }

  const s = at(run.status, current);
  hud.textContent = `t ${current.toFixed(3)} s   phase ${s.phase}   contact L ${s.in_contact[0] ? 1 : 0} R ${s.in_contact[1] ? 1 : 0}\n` +
    `capsule distance ${s.min_capsule_distance === null ? "n/a (no pair evaluated)" : (s.min_capsule_distance * 100).toFixed(1) + " cm"}   active collision RMPs ${s.active_collision_rmps}\n` +
    `safety ${s.safety_state}${s.safety_state === "running" ? "" : " (" + s.safety_reason + ")"}` +
    (robot.cylinders.some((c) => c.color.r > 0.5) ? "   COLLISION" : "");
  slider.value = String(current);
  clock.textContent = `${current.toFixed(3)} s`;
  render();
}

function render() { renderer.render(scene, camera); }
controls.addEventListener("change", render);

let playing = false, last = 0;
function tick(now) {
  if (!playing) return;
  const dt = last ? (now - last) / 1000 : 0;
  last = now;
  if (current + dt >= run.duration) { setTime(run.duration); playing = false; playButton.textContent = "play"; return; }
  setTime(current + dt);
  requestAnimationFrame(tick);
}
playButton.addEventListener("click", () => {
  playing = !playing;
  playButton.textContent = playing ? "pause" : "play";
  if (playing) { if (current >= run.duration) current = 0; last = 0; requestAnimationFrame(tick); }
});
slider.addEventListener("input", () => setTime(Number(slider.value)));

function project(x, y, z) {
  const p = new THREE.Vector3(x, y, z).project(camera);
  const rect = renderer.domElement.getBoundingClientRect();
  return { x: rect.left + (p.x + 1) / 2 * rect.width, y: rect.top + (1 - p.y) / 2 * rect.height };
}

async function load(bytes, name) {
  run.scene = []; run.tf = []; run.status = []; run.feet = [];
  parse(bytes);
  buildStatic();
  slider.max = String(run.duration);
  const params = new URLSearchParams(location.search);
  setTime(Number(params.get("t") ?? 0));
  document.title = `Pat run replay: ${name}`;
}

document.getElementById("file").addEventListener("change", async (ev) => {
  const f = ev.target.files[0];
  if (f) location.hash = "", await load(new Uint8Array(await f.arrayBuffer()), f.name).catch(report);
});

function report(e) {
  hud.textContent = `could not load the run: ${e.message}`;
  console.error(`replay: ${e.message}`);
}

const url = new URLSearchParams(location.search).get("run") ?? "run.mcap";
window.replay = {
  ready: false,
  duration: 0,
  setTime,
  project,
  baseAt: (t) => { const b = basePose(t).translation; return [b.x, b.y, b.z]; },
};
fetch(url)
  .then((r) => { if (!r.ok) throw new Error(`${url}: HTTP ${r.status}`); return r.arrayBuffer(); })
  .then((b) => load(new Uint8Array(b), url))
  .then(() => { window.replay.duration = run.duration; window.replay.ready = true; })
  .catch(report);
