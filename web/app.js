// The page of `gmi serve` (docs/serve.md): a synthesized motion drawn as bones and joints on a floor
// with shadows, played back; one slider per control axis and a 2D pad over the reliability map
// that re-synthesize live; the kernel weights per sample, rho with a warning colour, the nearest
// sample's motion overlaid translucent on it, a marker where the control asks the motion to go
// (the reach target, the walk's end point), a camera that follows the body root, and a BVH
// download. Everything is computed in the page, by gmi's runtime compiled to WebAssembly
// (runtime.js): the model is the file at ?model=URL, one opened or dropped on the page, or else
// api/model.gmi (gmi serve's model; `make page` puts the demo model there), so the page needs no
// server beyond one that hands out its files. window.gmi exposes the state for the browser tests
// (web/tests/e2e.mjs).

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { Runtime } from './runtime.js';

let runtime = null;  // the WebAssembly runtime (one model open at a time)

// ---------------------------------------------------------------- state

// rho below these is shown as fair / low (docs/serve.md).
const RHO_GOOD = 0.8, RHO_FAIR = 0.5;

const state = {
  model: null,
  control: [],          // current control vector, axes' units
  motion: null,         // the motion shown (Runtime.synthesize)
  frame: 0,             // output frame shown
  time: 0,              // playback clock, seconds
  playing: true,
  speed: 1,
  padAxes: [0, 1],
  grid: null,           // the reliability map (Runtime.grid)
  latencies: [],        // ms from an input event to its pose rendered
  inputs: 0,            // slider and pad inputs
  superseded: 0,        // inputs replaced by a newer one within the same displayed frame
  synthMs: [],          // ms of each synthesis (the WebAssembly call and copying its arrays out)
  dispatchMs: [],       // ms from an input event's time stamp to the page's handler seeing it
  renderMs: 0,          // ms of the last render call
  draws: 0,             // scenes drawn (at most one per animation frame)
  gridMs: 0,            // ms of the last reliability map
  requests: 0,          // syntheses made for inputs
  source: '',           // where the model came from (a URL or a file name)
  ghost: { sample: -1, motion: null },
};

const $ = (id) => document.getElementById(id);

function showError(e) {
  const box = $('error');
  box.hidden = !e;
  box.textContent = e ? String(e.message || e) : '';
}

// ---------------------------------------------------------------- scene

const view = $('view');
// A software WebGL (SwiftShader: headless browsers, machines without a GPU) renders on the CPU
// that also parses the replies: there the page draws at pixel ratio 1 with a smaller shadow map.
function softwareGl() {
  const gl = document.createElement('canvas').getContext('webgl2');
  const info = gl && gl.getExtension('WEBGL_debug_renderer_info');
  const name = info ? String(gl.getParameter(info.UNMASKED_RENDERER_WEBGL)) : '';
  return /swiftshader|llvmpipe|software/i.test(name);
}
const software = softwareGl();
// The drawing buffer is not preserved: nothing reads the canvas back, and keeping it costs a copy
// per frame (software WebGL: input to pose p50 24 ms against 56 with it, N = 12).
const renderer = new THREE.WebGLRenderer({ antialias: !software, preserveDrawingBuffer: false });
renderer.setPixelRatio(software ? 1 : (window.devicePixelRatio || 1));
renderer.shadowMap.enabled = true;
// Software WebGL: hard-edged shadows (one shadow map tap per pixel) and a Lambert floor (below):
// a presented frame of N = 69's scene 241 ms against 467 to 661 at load 14 (experiments/page_latency).
renderer.shadowMap.type = software ? THREE.BasicShadowMap : THREE.PCFSoftShadowMap;
view.appendChild(renderer.domElement);

const scene = new THREE.Scene();
scene.background = new THREE.Color(0xe9edf2);
const camera = new THREE.PerspectiveCamera(40, 1, 1, 10000);
const controls = new OrbitControls(camera, renderer.domElement);
controls.enableDamping = false;
controls.addEventListener('change', () => render());

scene.add(new THREE.HemisphereLight(0xffffff, 0x8d8d8d, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 2.2);
sun.castShadow = true;
sun.shadow.mapSize.set(software ? 1024 : 2048, software ? 1024 : 2048);
scene.add(sun, sun.target);

const world = new THREE.Group();  // everything in the model's units, Y up
scene.add(world);

let floor = null, grid = null;
let figure = null, ghostFigure = null;
let pathLine = null;
let targetMarker = null;  // where the control asks the motion to go (reply.target), or hidden
const followPrev = new THREE.Vector3();  // the body root's floor point the camera last followed
const contactGroup = new THREE.Group();
world.add(contactGroup);
let unit = 100;  // the character's height in model units, set from the first motion

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = w + 'px';
  renderer.domElement.style.height = h + 'px';
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
  render();
}
window.addEventListener('resize', resize);

// Model coordinates -> scene (Y up). Z-up models have their floor in x-y.
function toScene(p, i, out) {
  const x = p[3 * i], y = p[3 * i + 1], z = p[3 * i + 2];
  if (state.model.skeleton.up === 'z') out.set(x, z, -y);
  else out.set(x, y, z);
  return out;
}

// Bones and joints of one skeleton: a sphere per joint, a cylinder per bone. The joints above the
// body root (static, e.g. the Bandai clips' joint_Root at the origin) and their bones are not
// drawn: the body is the body root and below, and a bone from a still root to a walking body
// would cross the scene.
class Figure {
  constructor(parents, size, opacity, bodyRoot = 0) {
    this.parents = parents;
    this.above = parents.map(() => false);
    for (let j = parents[bodyRoot]; j !== undefined && j >= 0; j = parents[j]) this.above[j] = true;
    this.group = new THREE.Group();
    const transparent = opacity < 1;
    const jointMat = new THREE.MeshStandardMaterial({ color: 0xd9482b, roughness: 0.5, transparent, opacity });
    const boneMat = new THREE.MeshStandardMaterial({ color: 0x3c4a63, roughness: 0.6, transparent, opacity });
    const sphere = new THREE.SphereGeometry(size * 0.018, 16, 12);
    const cyl = new THREE.CylinderGeometry(size * 0.011, size * 0.011, 1, 10);
    cyl.translate(0, 0.5, 0);
    this.joints = parents.map((p, j) => {
      const m = new THREE.Mesh(sphere, jointMat);
      m.castShadow = !transparent;
      m.visible = !this.above[j];
      this.group.add(m);
      return m;
    });
    this.bones = parents.map((p) => {
      if (p < 0 || this.above[p]) return null;
      const m = new THREE.Mesh(cyl, boneMat);
      m.castShadow = !transparent;
      this.group.add(m);
      return m;
    });
    this.a = new THREE.Vector3();
    this.b = new THREE.Vector3();
    this.up = new THREE.Vector3(0, 1, 0);
  }
  pose(positions, offset) {
    for (let j = 0; j < this.parents.length; ++j) {
      toScene(positions, j, this.a).add(offset);
      this.joints[j].position.copy(this.a);
      const p = this.parents[j];
      if (p < 0 || this.above[p]) continue;
      toScene(positions, p, this.b).add(offset);
      const bone = this.bones[j];
      const d = this.a.clone().sub(this.b);
      const len = d.length();
      bone.position.copy(this.b);
      bone.scale.set(1, Math.max(len, 1e-6), 1);
      if (len > 1e-9) bone.quaternion.setFromUnitVectors(this.up, d.divideScalar(len));
    }
  }
}

const ZERO = new THREE.Vector3();

// The nearest sample is overlaid on the synthesized motion: both start on the same floor origin
// and heading (the model's canonical frame), so the translucent ghost shows where they differ.
function ghostOffset() {
  return ZERO;
}

// The camera, its orbit target and the sun move with the body root's floor point, so a walking
// character stays in view; the user's orbit (the camera's offset from the target) is kept.
function follow(frame) {
  const m = state.motion;
  if (!m) return;
  const r = toScene(m.positions[frame], state.model.skeleton.body_root, new THREE.Vector3());
  const dx = r.x - followPrev.x, dz = r.z - followPrev.z;
  if (dx === 0 && dz === 0) return;
  for (const v of [camera.position, controls.target, sun.position, sun.target.position]) {
    v.x += dx;
    v.z += dz;
  }
  followPrev.set(r.x, 0, r.z);
  controls.update();
}

// A ring on the floor and a sphere on a thin post at reply.target (model coordinates).
function buildTargetMarker() {
  const g = new THREE.Group();
  const mat = new THREE.MeshBasicMaterial({ color: 0xe8331c });
  const ball = new THREE.Mesh(new THREE.SphereGeometry(unit * 0.025, 16, 12), mat);
  ball.name = 'ball';
  const ring = new THREE.Mesh(new THREE.RingGeometry(unit * 0.04, unit * 0.055, 32),
    new THREE.MeshBasicMaterial({ color: 0xe8331c, side: THREE.DoubleSide }));
  ring.rotation.x = -Math.PI / 2;
  ring.name = 'ring';
  const post = new THREE.Mesh(new THREE.CylinderGeometry(unit * 0.003, unit * 0.003, 1, 6),
    new THREE.MeshBasicMaterial({ color: 0xe8331c, transparent: true, opacity: 0.5 }));
  post.name = 'post';
  g.add(ball, ring, post);
  g.visible = false;
  return g;
}

function placeTarget(reply) {
  if (!targetMarker) return;
  const t = reply.target;
  if (!t) { targetMarker.visible = false; return; }
  const p = toScene(t, 0, new THREE.Vector3());
  const ball = targetMarker.getObjectByName('ball');
  const ring = targetMarker.getObjectByName('ring');
  const post = targetMarker.getObjectByName('post');
  ball.position.copy(p);
  ring.position.set(p.x, unit * 0.004, p.z);
  const h = Math.max(p.y, 1e-6);
  post.scale.set(1, h, 1);
  post.position.set(p.x, h / 2, p.z);
  ball.visible = p.y > unit * 0.03;  // a floor target (a walk's end point) is the ring alone
  post.visible = ball.visible;
  targetMarker.visible = true;
}

function buildScene(motion) {
  const parents = state.model.skeleton.joints.map((j) => j.parent);
  // Size from the first frame's vertical extent.
  const v = new THREE.Vector3();
  let lo = Infinity, hi = -Infinity;
  for (let j = 0; j < parents.length; ++j) {
    toScene(motion.positions[0], j, v);
    lo = Math.min(lo, v.y);
    hi = Math.max(hi, v.y);
  }
  unit = Math.max(hi - lo, 1e-3);
  const bodyRoot = state.model.skeleton.body_root;
  figure = new Figure(parents, unit, 1, bodyRoot);
  world.add(figure.group);
  ghostFigure = new Figure(parents, unit, 0.28, bodyRoot);
  ghostFigure.group.visible = false;
  world.add(ghostFigure.group);
  targetMarker = buildTargetMarker();
  world.add(targetMarker);

  const extent = unit * 12;
  floor = new THREE.Mesh(new THREE.PlaneGeometry(extent, extent),
    software ? new THREE.MeshLambertMaterial({ color: 0xf4f5f7 })
      : new THREE.MeshStandardMaterial({ color: 0xf4f5f7, roughness: 0.95 }));
  floor.rotation.x = -Math.PI / 2;
  floor.receiveShadow = true;
  world.add(floor);
  const step = niceStep(unit / 4);
  grid = new THREE.GridHelper(step * Math.round(extent / step), Math.round(extent / step), 0xb8c0cc, 0xd5dae2);
  grid.position.y = unit * 0.0005;
  world.add(grid);

  const root = toScene(motion.positions[0], state.model.skeleton.body_root, new THREE.Vector3());
  controls.target.set(root.x, lo + 0.5 * unit, root.z);
  camera.position.set(root.x + 1.25 * unit, lo + 0.95 * unit, root.z + 1.75 * unit);
  camera.near = unit * 0.01;
  camera.far = unit * 100;
  camera.updateProjectionMatrix();
  controls.update();
  followPrev.set(root.x, 0, root.z);
  sun.position.set(root.x + unit, lo + 3 * unit, root.z + 1.5 * unit);
  sun.target.position.set(root.x, lo, root.z);
  const sc = sun.shadow.camera;
  sc.left = sc.bottom = -2 * unit;
  sc.right = sc.top = 2 * unit;
  sc.near = unit * 0.1;
  sc.far = unit * 8;
  sc.updateProjectionMatrix();
}

// Everything buildScene added, removed (another model was opened).
function clearScene() {
  for (const o of [figure && figure.group, ghostFigure && ghostFigure.group, targetMarker, floor, grid, pathLine]) {
    if (o) world.remove(o);
  }
  figure = ghostFigure = targetMarker = floor = grid = pathLine = null;
  contactGroup.clear();
}

function niceStep(x) {
  const p = Math.pow(10, Math.floor(Math.log10(x)));
  const m = x / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

// The body root's floor path over the motion, and a disc under each foot contact.
function buildPathAndContacts(motion) {
  const root = state.model.skeleton.body_root;
  const pts = [];
  const v = new THREE.Vector3();
  const lift = unit * 0.002;
  for (const p of motion.positions) {
    toScene(p, root, v);
    pts.push(new THREE.Vector3(v.x, lift, v.z));
  }
  if (pathLine) {
    world.remove(pathLine);
    pathLine.geometry.dispose();
  }
  pathLine = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts),
    new THREE.LineBasicMaterial({ color: 0x1f6fd1 }));
  world.add(pathLine);

  contactGroup.clear();
  const colours = { left: 0x2b7bd8, right: 0xe0842b };
  for (const side of ['left', 'right']) {
    const c = motion.contacts[side];
    if (!c) continue;
    for (const [start, end] of c.runs) {
      let x = 0, z = 0;
      for (let f = start; f < end; ++f) {
        toScene(motion.positions[f], c.joint, v);
        x += v.x;
        z += v.z;
      }
      const n = Math.max(1, end - start);
      const disc = new THREE.Mesh(new THREE.CircleGeometry(unit * 0.05, 24),
        new THREE.MeshBasicMaterial({ color: colours[side], transparent: true, opacity: 0.55 }));
      disc.rotation.x = -Math.PI / 2;
      disc.position.set(x / n, lift * 2, z / n);
      disc.userData = { side, start, end };
      contactGroup.add(disc);
    }
  }
}

// The scene is drawn at most once per animation frame (tick), however many changes came in it: a
// frame drawn twice costs the GPU twice and shows only the last (software WebGL: each draw is
// hundreds of milliseconds of the page's thread, docs/serve.md).
let needsRender = false;
const undrawn = [];  // input time stamps of the poses set but not drawn yet
function render() {
  needsRender = true;
}

function draw() {
  needsRender = false;
  state.draws++;
  const t0 = performance.now();
  renderer.render(scene, camera);
  const now = performance.now();
  state.renderMs = now - t0;
  if (!undrawn.length) return;
  for (const t of undrawn) state.latencies.push(now - t);
  undrawn.length = 0;
  showLatency();
}

// ---------------------------------------------------------------- playback

function showFrame(f) {
  const m = state.motion;
  if (!m) return;
  state.frame = Math.max(0, Math.min(m.frames - 1, f));
  figure.pose(m.positions[state.frame], ZERO);
  follow(state.frame);
  const g = state.ghost.motion;
  if (g && $('ghost').checked) {
    const gf = Math.round(state.frame * (g.frames - 1) / Math.max(1, m.frames - 1));
    ghostFigure.pose(g.positions[gf], ghostOffset());
    ghostFigure.group.visible = true;
  } else {
    ghostFigure.group.visible = false;
  }
  for (const disc of contactGroup.children) {
    const { start, end } = disc.userData;
    disc.material.opacity = state.frame >= start && state.frame < end ? 0.95 : 0.4;
  }
  $('scrub').value = String(state.frame);
  $('frame-label').textContent =
    `frame ${state.frame + 1}/${m.frames} · ${(state.frame * m.frame_time).toFixed(2)} of ${((m.frames - 1) * m.frame_time).toFixed(2)} s`;
  drawWeights();
  render();
}

let lastTick = performance.now();
function tick(now) {
  const dt = Math.min(0.1, (now - lastTick) / 1000);
  lastTick = now;
  posedThisFrame = false;
  if (pending) posePending();
  const m = state.motion;
  if (m && state.playing) {
    state.time += dt * state.speed;
    const length = m.frames * m.frame_time;
    state.time %= length;
    const f = Math.floor(state.time / m.frame_time);
    if (f !== state.frame) showFrame(f);
  }
  if (needsRender) draw();
  requestAnimationFrame(tick);
}

function setPlaying(on) {
  state.playing = on;
  $('play').textContent = on ? 'Pause' : 'Play';
  if (on && state.motion) state.time = state.frame * state.motion.frame_time;
}

// ---------------------------------------------------------------- synthesis

// Pose changes are coalesced to one per displayed frame: the first input of a frame is
// synthesized at once (a few milliseconds in WebAssembly; drawn by the next animation frame), any later one in the same
// frame waits for the next animation frame, where only the newest is synthesized. When frames
// come late (a software renderer under load), a frame interval (1/60 s) after the last pose
// counts as the next frame, so a slow display does not hold input back.
const FRAME_MS = 1000 / 60;
let posedThisFrame = false;
let posedAt = -Infinity;  // performance.now() of the last pose
let pending = null;  // {control, t0}: the newest input waiting for the next frame
let pendingTimer = 0;

// Re-synthesizes for `control`; t0 = the input event's time stamp (performance.now() clock).
function synthesize(control, t0) {
  state.dispatchMs.push(performance.now() - t0);
  if (posedThisFrame && performance.now() - posedAt < FRAME_MS) {
    if (pending) state.superseded++;
    pending = { control: control.slice(), t0 };
    if (!pendingTimer) pendingTimer = setTimeout(posePending, Math.max(0, posedAt + FRAME_MS - performance.now()));
    return;
  }
  posedThisFrame = true;
  pose(control, t0);
}

function posePending() {
  if (pendingTimer) clearTimeout(pendingTimer);
  pendingTimer = 0;
  if (!pending) return;
  const p = pending;
  pending = null;
  posedThisFrame = true;
  pose(p.control, p.t0);
}

function pose(control, t0) {
  state.requests++;
  posedAt = performance.now();
  const ts = performance.now();
  let motion;
  try {
    motion = runtime.synthesize(control);
  } catch (e) {
    showError(e);
    return;
  }
  state.synthMs.push(performance.now() - ts);
  applyMotion(motion);
  showError(null);
  undrawn.push(t0);  // its latency ends when the next animation frame draws it
}

function applyMotion(reply) {
  const first = !state.motion;
  const phase = first ? 0 : state.frame / Math.max(1, state.motion.frames - 1);
  state.motion = reply;
  refreshGhost();
  if (first) buildScene(reply);
  buildPathAndContacts(reply);
  placeTarget(reply);
  $('scrub').max = String(reply.frames - 1);
  showRho(reply.rho);
  // Same phase of the new motion (lengths differ between control vectors).
  const f = Math.round(phase * (reply.frames - 1));
  state.time = f * reply.frame_time;
  showFrame(f);
  drawPad();
}

function showRho(rho) {
  const el = $('rho');
  el.textContent = rho.toFixed(3);
  const level = rho >= RHO_GOOD ? 'good' : rho >= RHO_FAIR ? 'fair' : 'low';
  el.dataset.level = level;
  $('rho-note').textContent = level === 'good' ? 'the samples around this control agree'
    : level === 'fair' ? 'few samples near this control: check the motion'
      : 'low: far from the samples, the blend is a guess';
}

function showLatency() {
  const l = state.latencies;
  const sorted = l.slice().sort((a, b) => a - b);
  const med = sorted[Math.floor(sorted.length / 2)];
  $('latency').textContent = `input → pose ${l[l.length - 1].toFixed(1)} ms (median ${med.toFixed(1)} of ${l.length})`;
}

// The sample with the largest mean weight, its own motion overlaid translucent on the synthesized one.
function updateGhost() {
  refreshGhost();
  showFrame(state.frame);
}

// The ghost's motion for the motion shown (synthesized when its nearest sample changed); drawn by
// the next showFrame.
function refreshGhost() {
  if (!$('ghost').checked || !state.motion) return;
  const w = state.motion.weights;
  const n = state.model.samples;
  let best = 0, bestW = -Infinity;
  for (let i = 0; i < n; ++i) {
    let s = 0;
    for (const row of w) s += row[i];
    if (s > bestW) { bestW = s; best = i; }
  }
  if (best === state.ghost.sample && state.ghost.motion) return;
  try {
    state.ghost = { sample: best, motion: runtime.synthesize(state.model.sample_list[best].control) };
  } catch (e) {
    showError(e);
  }
}

// ---------------------------------------------------------------- sliders

function buildSliders() {
  const m = state.model;
  const box = $('sliders');
  box.innerHTML = '';
  m.axes.forEach((name, d) => {
    const row = document.createElement('label');
    row.className = 'slider';
    const unitText = m.units[d] ? ` [${m.units[d]}]` : '';
    row.innerHTML = `<span>${escapeHtml(name)}${escapeHtml(unitText)}</span>` +
      `<input type="range" data-axis="${d}"><output></output>`;
    const input = row.querySelector('input');
    const lo = m.lower[d], hi = m.upper[d];
    input.min = String(lo);
    input.max = String(hi);
    input.step = String((hi - lo) / 500 || 1);
    input.value = String(state.control[d]);
    row.querySelector('output').textContent = fmt(state.control[d]);
    input.addEventListener('input', (ev) => {
      state.inputs++;
      const t0 = ev.timeStamp || performance.now();
      state.control[d] = Number(input.value);
      row.querySelector('output').textContent = fmt(state.control[d]);
      synthesize(state.control, t0);
      drawPad();
    });
    // Another axis than the pad's changed the slice: its map is recomputed.
    input.addEventListener('change', () => {
      if (!state.padAxes.includes(d)) loadGrid();
    });
    box.appendChild(row);
  });
}

function syncSliders() {
  for (const input of document.querySelectorAll('#sliders input')) {
    const d = Number(input.dataset.axis);
    input.value = String(state.control[d]);
    input.parentElement.querySelector('output').textContent = fmt(state.control[d]);
  }
}

function fmt(x) {
  return Math.abs(x) >= 100 ? x.toFixed(1) : x.toFixed(2);
}

function escapeHtml(s) {
  return String(s).replace(/[&<>"']/g, (ch) => `&#${ch.charCodeAt(0)};`);
}

// ---------------------------------------------------------------- pad and reliability map

const pad = $('pad');
const padCtx = pad.getContext('2d');
const PAD_MARGIN = 8;  // px between the canvas edge and the bounds

function padRect() {
  return { x0: PAD_MARGIN, y0: PAD_MARGIN, w: pad.width - 2 * PAD_MARGIN, h: pad.height - 2 * PAD_MARGIN };
}

// Pad pixel (canvas coordinates) <-> values on the pad's two axes (y up).
function padToControl(px, py) {
  const m = state.model, [ax, ay] = state.padAxes, r = padRect();
  const fx = Math.min(1, Math.max(0, (px - r.x0) / r.w));
  const fy = Math.min(1, Math.max(0, 1 - (py - r.y0) / r.h));
  return [m.lower[ax] + fx * (m.upper[ax] - m.lower[ax]), m.lower[ay] + fy * (m.upper[ay] - m.lower[ay])];
}
function controlToPad(cx, cy) {
  const m = state.model, [ax, ay] = state.padAxes, r = padRect();
  return [r.x0 + (cx - m.lower[ax]) / (m.upper[ax] - m.lower[ax]) * r.w,
    r.y0 + (1 - (cy - m.lower[ay]) / (m.upper[ay] - m.lower[ay])) * r.h];
}

// viridis, 9 stops
const VIRIDIS = [[68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141],
  [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37]];
function viridis(t) {
  t = Math.min(1, Math.max(0, t)) * (VIRIDIS.length - 1);
  const i = Math.min(VIRIDIS.length - 2, Math.floor(t)), f = t - i;
  const a = VIRIDIS[i], b = VIRIDIS[i + 1];
  return [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])];
}

let mapImage = null;  // offscreen canvas of the grid's cells
function buildMapImage(g) {
  const nx = g.xs.length, ny = g.ys.length;
  const c = document.createElement('canvas');
  c.width = nx;
  c.height = ny;
  const ctx = c.getContext('2d');
  const img = ctx.createImageData(nx, ny);
  for (let j = 0; j < ny; ++j) {
    for (let i = 0; i < nx; ++i) {
      const [r, gg, b] = viridis(g.rho[j][i]);
      const k = 4 * ((ny - 1 - j) * nx + i);  // row 0 of the image is the top (largest y)
      img.data[k] = r;
      img.data[k + 1] = gg;
      img.data[k + 2] = b;
      img.data[k + 3] = 255;
    }
  }
  ctx.putImageData(img, 0, 0);
  mapImage = c;
}

// The map is computed in a worker (grid_worker.js, its own runtime and copy of the model), so
// that it never holds up input or playback: one grid in flight at a time, a request arriving
// meanwhile is sent when it comes back (with the control of that moment).
let gridWorker = null;
let gridId = 0, gridBusy = false, gridWanted = false;

function startGridWorker() {
  gridWorker = new Worker(new URL('./grid_worker.js', import.meta.url), { type: 'module' });
  gridWorker.onmessage = (ev) => {
    const g = ev.data;
    gridBusy = false;
    if (g.id === gridId) {
      if (g.error) {
        state.grid = null;
        mapImage = null;
        showError(new Error(g.error));
      } else {
        const nx = g.xs.length;
        const rho = [];
        for (let j = 0; j < g.ys.length; ++j) rho.push(g.rho.subarray(j * nx, (j + 1) * nx));
        state.gridMs = g.ms;
        state.grid = { axis_x: g.axisX, axis_y: g.axisY, xs: g.xs, ys: g.ys, fixed: g.fixed, rhoFlat: g.rho, rho };
        buildMapImage(state.grid);
      }
      drawPad();
    }
    if (gridWanted) loadGrid();
  };
  gridWorker.onerror = (e) => showError(new Error(`reliability map: ${e.message}`));
}

function loadGrid() {
  const m = state.model;
  if (!m || m.dimension < 2) return;
  if (gridBusy) {
    gridWanted = true;
    return;
  }
  gridBusy = true;
  gridWanted = false;
  const [ax, ay] = state.padAxes;
  gridWorker.postMessage({ id: ++gridId, axisX: ax, axisY: ay, fixed: state.control.slice(), nx: 64, ny: 64 });
}

function drawPad() {
  const m = state.model;
  if (!m || m.dimension < 2) return;
  const ctx = padCtx, r = padRect();
  ctx.clearRect(0, 0, pad.width, pad.height);
  ctx.fillStyle = '#dfe3e9';
  ctx.fillRect(0, 0, pad.width, pad.height);
  if (mapImage) {
    ctx.imageSmoothingEnabled = true;
    ctx.drawImage(mapImage, r.x0, r.y0, r.w, r.h);
  }
  ctx.strokeStyle = 'rgba(0,0,0,0.35)';
  ctx.strokeRect(r.x0 - 0.5, r.y0 - 0.5, r.w + 1, r.h + 1);
  const [ax, ay] = state.padAxes;
  // Samples: white dots; the heavier their weight now, the larger.
  const w = state.motion ? state.motion.weights[state.motion.aligned_frame[state.frame]] : null;
  m.sample_list.forEach((s, i) => {
    const [x, y] = controlToPad(s.control[ax], s.control[ay]);
    const rad = 3 + (w ? 5 * Math.min(1, Math.max(0, w[i])) : 0);
    ctx.beginPath();
    ctx.arc(x, y, rad, 0, 2 * Math.PI);
    ctx.fillStyle = 'rgba(255,255,255,0.92)';
    ctx.fill();
    ctx.lineWidth = 1;
    ctx.strokeStyle = '#1d2430';
    ctx.stroke();
  });
  const [cx, cy] = controlToPad(state.control[ax], state.control[ay]);
  ctx.beginPath();
  ctx.arc(cx, cy, 7, 0, 2 * Math.PI);
  ctx.lineWidth = 3;
  ctx.strokeStyle = '#e8331c';
  ctx.stroke();
  ctx.beginPath();
  ctx.moveTo(cx - 11, cy); ctx.lineTo(cx + 11, cy);
  ctx.moveTo(cx, cy - 11); ctx.lineTo(cx, cy + 11);
  ctx.lineWidth = 1.5;
  ctx.stroke();
}

function padInput(ev) {
  state.inputs++;
  const rect = pad.getBoundingClientRect();
  const px = (ev.clientX - rect.left) * pad.width / rect.width;
  const py = (ev.clientY - rect.top) * pad.height / rect.height;
  const [vx, vy] = padToControl(px, py);
  const [ax, ay] = state.padAxes;
  state.control[ax] = vx;
  state.control[ay] = vy;
  syncSliders();
  drawPad();
  synthesize(state.control, ev.timeStamp || performance.now());
}

let dragging = false;
pad.addEventListener('pointerdown', (ev) => {
  dragging = true;
  pad.setPointerCapture(ev.pointerId);
  padInput(ev);
});
pad.addEventListener('pointermove', (ev) => { if (dragging) padInput(ev); });
pad.addEventListener('pointerup', (ev) => {
  dragging = false;
  pad.releasePointerCapture(ev.pointerId);
});

function buildPadAxes() {
  const m = state.model;
  $('pad-wrap').hidden = m.dimension < 2;
  $('pad-axis-pick').hidden = true;
  if (m.dimension < 2) {
    $('pad-axes').textContent = '(needs two axes)';
    return;
  }
  $('pad-axes').textContent = `${m.axes[state.padAxes[0]]} × ${m.axes[state.padAxes[1]]}`;
  if (m.dimension === 2) return;
  $('pad-axis-pick').hidden = false;
  for (const [k, id] of [[0, 'pad-x'], [1, 'pad-y']]) {
    const sel = $(id);
    sel.innerHTML = m.axes.map((a, d) => `<option value="${d}">${escapeHtml(a)}</option>`).join('');
    sel.value = String(state.padAxes[k]);
    sel.onchange = () => {
      const other = state.padAxes[1 - k];
      const d = Number(sel.value);
      if (d === other) { sel.value = String(state.padAxes[k]); return; }
      state.padAxes[k] = d;
      $('pad-axes').textContent = `${m.axes[state.padAxes[0]]} × ${m.axes[state.padAxes[1]]}`;
      loadGrid();
    };
  }
}

// ---------------------------------------------------------------- weights

const wCanvas = $('weights');
const wCtx = wCanvas.getContext('2d');

function drawWeights() {
  const m = state.motion;
  if (!m) return;
  const t = m.aligned_frame[state.frame];
  const w = m.weights[t];
  const n = w.length;
  const W = wCanvas.width, H = wCanvas.height;
  wCtx.clearRect(0, 0, W, H);
  let lo = 0, hi = 0;
  for (const x of w) { lo = Math.min(lo, x); hi = Math.max(hi, x); }
  const span = Math.max(hi - lo, 1e-9);
  const base = H * (hi / span);  // y of weight 0
  const bw = W / n;
  wCtx.fillStyle = '#c5ccd6';
  wCtx.fillRect(0, base, W, 1);
  for (let i = 0; i < n; ++i) {
    const y = (w[i] / span) * H;
    wCtx.fillStyle = w[i] >= 0 ? '#2f6db5' : '#c0392b';
    wCtx.fillRect(i * bw + 0.15 * bw, base - Math.max(y, 0), Math.max(1, 0.7 * bw), Math.abs(y));
  }
  const order = [...w.keys()].sort((a, b) => w[b] - w[a]).slice(0, 3);
  $('weights-top').textContent = order.map((i) => `${state.model.sample_list[i].name} ${w[i].toFixed(3)}`).join(' · ');
  $('weights-frame').textContent = `(aligned frame ${t})`;
}

// ---------------------------------------------------------------- BVH download

function downloadBvh() {
  try {
    const blob = new Blob([runtime.bvh(state.control)], { type: 'text/plain' });
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    a.download = `${state.model.name}-${state.control.map((x) => x.toFixed(1)).join('_')}.bvh`;
    document.body.appendChild(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(a.href), 10000);
  } catch (e) {
    showError(e);
  }
}

// ---------------------------------------------------------------- start

// Opens a model from its file's bytes: the page starts over on it (sliders, pad, map, motion).
// A file the runtime refuses leaves the open model as it was, with the loader's message shown.
function openModel(bytes, source) {
  let m;
  try {
    m = runtime.open(bytes, source);
  } catch (e) {
    showError(e);
    return false;
  }
  gridWorker.postMessage({ open: bytes, source }, [bytes.buffer]);  // the runtime holds its copy
  state.model = m;
  state.source = source;
  state.motion = null;
  state.ghost = { sample: -1, motion: null };
  state.grid = null;
  mapImage = null;
  state.padAxes = [0, 1];
  pending = null;
  clearScene();
  $('model-name').textContent = m.name;
  $('model-info').textContent =
    `${m.samples} samples · ${m.dimension} axes · ${m.mode}, p = ${m.p === null ? 'sph' : m.p} · ${Math.round(1 / m.frame_time)} fps`;
  // Start at the middle of the bounds.
  state.control = m.lower.map((lo, d) => 0.5 * (lo + m.upper[d]));
  buildSliders();
  buildPadAxes();
  loadGrid();
  pose(state.control, performance.now());
  state.latencies.length = 0;  // the first pose (scene built) is not an input's latency
  undrawn.length = 0;
  state.synthMs.length = 0;
  showError(null);
  return true;
}

async function fetchModel(url) {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`${url}: ${res.status} ${res.statusText}`);
  return new Uint8Array(await res.arrayBuffer());
}

async function openFile(file) {
  if (file) openModel(new Uint8Array(await file.arrayBuffer()), file.name);
}

async function start() {
  runtime = await Runtime.create();
  startGridWorker();
  $('play').addEventListener('click', () => setPlaying(!state.playing));
  $('scrub').addEventListener('input', () => {
    setPlaying(false);
    showFrame(Number($('scrub').value));
  });
  $('speed').addEventListener('change', () => { state.speed = Number($('speed').value); });
  $('ghost').addEventListener('change', updateGhost);
  $('download').addEventListener('click', downloadBvh);
  // Another model: the file picker, or a file dropped anywhere on the page.
  $('open').addEventListener('change', () => openFile($('open').files[0]));
  document.addEventListener('dragover', (ev) => { ev.preventDefault(); document.body.classList.add('dropping'); });
  document.addEventListener('dragleave', () => document.body.classList.remove('dropping'));
  document.addEventListener('drop', (ev) => {
    ev.preventDefault();
    document.body.classList.remove('dropping');
    openFile(ev.dataTransfer && ev.dataTransfer.files[0]);
  });
  resize();
  const url = new URLSearchParams(location.search).get('model') || 'api/model.gmi';
  try {
    openModel(await fetchModel(url), url);
  } catch (e) {
    showError(e);
  }
  requestAnimationFrame(tick);
}

// The joint positions drawn now, in model coordinates (flattened like a reply's positions).
function drawnPose() {
  const out = [];
  for (const m of figure ? figure.joints : []) {
    const p = m.position;
    if (state.model.skeleton.up === 'z') out.push(p.x, -p.z, p.y);
    else out.push(p.x, p.y, p.z);
  }
  return out;
}

// The ghost's joint positions drawn now, in model coordinates (as drawnPose).
function ghostPose() {
  const out = [];
  for (const m of ghostFigure && ghostFigure.group.visible ? ghostFigure.joints : []) {
    const p = m.position;
    if (state.model.skeleton.up === 'z') out.push(p.x, -p.z, p.y);
    else out.push(p.x, p.y, p.z);
  }
  return out;
}

// Where joint `joint` of the frame shown lands in the view: normalized device coordinates, x and y
// in [-1, 1] inside the canvas.
function projectJoint(joint) {
  const v = toScene(state.motion.positions[state.frame], joint, new THREE.Vector3());
  v.project(camera);
  return [v.x, v.y];
}

// The target marker (model coordinates) when shown, else null.
function markedTarget() {
  if (!targetMarker || !targetMarker.visible) return null;
  const ring = targetMarker.getObjectByName('ring'), ball = targetMarker.getObjectByName('ball');
  const p = ball.visible ? ball.position : new THREE.Vector3(ring.position.x, 0, ring.position.z);
  return state.model.skeleton.up === 'z' ? [p.x, -p.z, p.y] : [p.x, p.y, p.z];
}

// Hooks for the browser tests.
window.gmi = {
  drawnPose,
  ghostPose,
  projectJoint,
  markedTarget,
  state,
  ready: start(),
  padToControl,
  controlToPad,
  setPlaying,
  showFrame,
  idle: () => !pending && !gridBusy && !undrawn.length,
  openModel,
  synthesize: (control) => runtime.synthesize(control),
  runtime: () => runtime,
  software,
};
