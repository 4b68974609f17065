// The page of `gmi serve` (docs/serve.md): a synthesized motion drawn as bones and joints on a floor
// with shadows, played back; one slider per control axis and a 2D pad over the reliability map
// that re-synthesize live; the kernel weights per sample, rho with a warning colour, the nearest
// sample's motion overlaid translucent on it, a marker where the control asks the motion to go
// (the reach target, the walk's end point), a camera that follows the body root, and a BVH
// download; a slider per declared axis (a style); for a gait model, a walk mode (walk.js: the
// live steering controller walking toward the pointer on the floor); the model's character
// (web/character.js: its skinned mesh, api/character.glb or ?character=URL or a .glb picked or
// dropped) drawn on the same pose, the skeleton otherwise. Everything is computed in the page, by gmi's runtime compiled to WebAssembly
// (runtime.js): the model is the file at ?model=URL, one opened or dropped on the page, or else
// api/model.gmi (gmi serve's model; `make page` puts the demo model there), so the page needs no
// server beyond one that hands out its files. window.gmi exposes the state for the browser tests
// (web/tests/e2e.mjs).

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { Runtime } from './runtime.js';
import { WalkController, WALK_MAX_DT, floorPoint, buildWalkMarker, Trail } from './walk.js';
import { loadCharacter } from './character.js';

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
// that also parses the replies: there the page draws at pixel ratio 1 with planar shadows (below).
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
// Software WebGL draws no shadow map: the floor's shadows are planar projections, hard-edged like
// the one-tap shadow map it drew before, on a floor of one colour (below, experiments/page_latency).
renderer.shadowMap.enabled = !software;
renderer.shadowMap.type = software ? THREE.BasicShadowMap : THREE.PCFSoftShadowMap;
view.appendChild(renderer.domElement);

const scene = new THREE.Scene();
scene.background = new THREE.Color(0xe9edf2);
const camera = new THREE.PerspectiveCamera(40, 1, 1, 10000);
const controls = new OrbitControls(camera, renderer.domElement);
controls.enableDamping = false;
controls.addEventListener('change', () => render());

const hemi = new THREE.HemisphereLight(0xffffff, 0x8d8d8d, 1.6);
scene.add(hemi);
const sun = new THREE.DirectionalLight(0xffffff, 2.2);
sun.castShadow = true;
sun.shadow.mapSize.set(software ? 1024 : 2048, software ? 1024 : 2048);
scene.add(sun, sun.target);

// Planar shadows (software WebGL, issue 27): the floor is flat and the sun directional, so a
// caster's shadow is its own mesh projected along the sun onto the floor (y = 0), drawn in the
// floor's shadowed colour. It is the same hard-edged shadow as the one-tap shadow map's, without
// the shadow map's pass and without a shadow map lookup at every floor pixel, which were most of a
// frame's SwiftShader time while playing (experiments/page_latency). The floor is then one colour
// where lit (a Lambert plane under these lights is uniform), drawn unlit in that colour.
const FLOOR_ALBEDO = 0xf4f5f7;
const planarShadows = software;
const sunDir = new THREE.Vector3(0, 1, 0);  // toward the sun, scene axes
const shadowMaterial = new THREE.MeshBasicMaterial({
  polygonOffset: true, polygonOffsetFactor: -1, polygonOffsetUnits: -1,  // over the coplanar floor
});
shadowMaterial.onBeforeCompile = (shader) => {
  shader.uniforms.sunDir = { value: sunDir };
  shader.vertexShader = 'uniform vec3 sunDir;\n' + shader.vertexShader.replace('#include <project_vertex>', `
    vec4 wp = modelMatrix * vec4(transformed, 1.0);
    wp.xz -= sunDir.xz * (max(wp.y, 0.0) / sunDir.y);
    wp.y = 0.0;
    vec4 mvPosition = viewMatrix * wp;
    gl_Position = projectionMatrix * mvPosition;`);
};

// The floor's Lambert colours under the hemisphere light and the sun (three's Lambert: albedo / pi
// times the irradiance; the sun's part is what a shadow takes away), linear; sets sunDir.
function floorColours() {
  sunDir.copy(sun.position).sub(sun.target.position).normalize();
  const albedo = new THREE.Color(FLOOR_ALBEDO);
  const w = 0.5 * hemi.position.clone().normalize().y + 0.5;
  const sky = hemi.groundColor.clone().lerp(hemi.color, w).multiplyScalar(hemi.intensity);
  const shadowed = albedo.clone().multiply(sky).multiplyScalar(1 / Math.PI);
  const direct = albedo.clone().multiply(sun.color).multiplyScalar(sun.intensity * Math.max(0, sunDir.y) / Math.PI);
  return { lit: shadowed.clone().add(direct), shadowed };
}

// For the browser test: with `on`, the scene drawn the way planar shadows replace (a Lambert floor
// receiving the one-tap shadow map of the casters, no planar shadow); without, the page's own.
// Returns the floor's lit and shadowed colours (sRGB hex), or null when the page draws no planar
// shadows (a GPU).
let flatFloorMaterial = null, lambertFloorMaterial = null;
function shadowMapReference(on) {
  if (!planarShadows || !floor) return null;
  if (!flatFloorMaterial) flatFloorMaterial = floor.material;
  if (!lambertFloorMaterial) lambertFloorMaterial = new THREE.MeshLambertMaterial({ color: FLOOR_ALBEDO });
  floor.material = on ? lambertFloorMaterial : flatFloorMaterial;
  renderer.shadowMap.enabled = on;
  scene.traverse((o) => {
    if (o.name === 'planar-shadow') o.visible = !on;
    if (o.material) for (const m of [].concat(o.material)) m.needsUpdate = true;
  });
  render();
  return { lit: flatFloorMaterial.color.getHex(), shadowed: shadowMaterial.color.getHex() };
}

// A child of `mesh` that draws its planar shadow (it moves, poses and hides with the mesh).
function addPlanarShadow(mesh) {
  if (!planarShadows || !mesh.castShadow) return;
  const s = mesh.isSkinnedMesh ? new THREE.SkinnedMesh(mesh.geometry, shadowMaterial)
    : new THREE.Mesh(mesh.geometry, shadowMaterial);
  if (mesh.isSkinnedMesh) s.bind(mesh.skeleton, mesh.bindMatrix);
  s.name = 'planar-shadow';
  s.frustumCulled = false;  // its bounds are the caster's, not the shadow's on the floor
  mesh.add(s);
}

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
      addPlanarShadow(m);
      this.group.add(m);
      return m;
    });
    this.bones = parents.map((p) => {
      if (p < 0 || this.above[p]) return null;
      const m = new THREE.Mesh(cyl, boneMat);
      m.castShadow = !transparent;
      addPlanarShadow(m);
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
  followScene(toScene(m.positions[frame], state.model.skeleton.body_root, new THREE.Vector3()));
}

// The camera, its orbit target and the sun moved with the floor point of `r` (scene coordinates).
function followScene(r) {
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
    software ? new THREE.MeshBasicMaterial()  // its Lambert colour, set below (planar shadows)
      : new THREE.MeshStandardMaterial({ color: FLOOR_ALBEDO, roughness: 0.95 }));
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
  if (planarShadows) {
    const c = floorColours();
    floor.material.color.copy(c.lit);
    shadowMaterial.color.copy(c.shadowed);
  }
}

// Everything buildScene added, removed (another model was opened).
function clearScene() {
  for (const o of [figure && figure.group, ghostFigure && ghostFigure.group, targetMarker, floor, grid, pathLine]) {
    if (o) world.remove(o);
  }
  clearWalkScene();
  figure = ghostFigure = targetMarker = floor = grid = pathLine = null;
  flatFloorMaterial = null;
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
  if (character) character.pose(m, state.frame);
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
  if (walk.active) {
    walkFrame(now);
    if (needsRender) draw();
    requestAnimationFrame(tick);
    return;
  }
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
  showExpectedError(reply.expected);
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

// The expected error beside rho (docs/method.md "Expected error"): the pose's, in the clips'
// units, with its interval; the control's on the note line when the model has an extractor (its
// part the extractor sees measured on the motion: all of it but an end effector's reach).
function showExpectedError(x) {
  const el = $('expected-error'), note = $('expected-note');
  if (!x) {
    el.textContent = 'none';
    note.textContent = 'no kriging to calibrate on (this mode)';
    return;
  }
  const g = (v) => Number(v.toPrecision(3)).toString();
  const pct = Math.round(100 * x.coverage);
  el.textContent = `${g(x.pose[0])} (${pct}%: ${g(x.pose[1])}–${g(x.pose[2])})`;
  const units = x.measure === 'control' ? "axes' units" : 'file units';
  let control = '';
  if (x.control && x.measured_whole && x.measured !== null)
    control = `; ${x.measure} ${g(x.measured)} (measured, ${units})`;
  else if (x.control)
    control = `; ${x.measure} ${g(x.control[0])} (${g(x.control[1])}–${g(x.control[2])}, ${units}` +
      (x.measured !== null ? `; miss ${g(x.measured)} measured)` : ')');
  note.textContent = 'pose, file units' + control;
  note.title = note.textContent;  // in full, should the note's two lines cut it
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
  // A sample's own motion is the same for its model every time: kept (ghostMotions, up to
  // GHOST_CACHE of them), so an input whose nearest sample was seen before synthesizes once.
  const cached = ghostMotions.get(best);
  if (cached && cached.model === state.model) {
    ghostMotions.delete(best);
    ghostMotions.set(best, cached);  // the newest last
    state.ghost = { sample: best, motion: cached.motion };
    return;
  }
  try {
    state.ghost = { sample: best, motion: runtime.synthesize(state.model.sample_list[best].control) };
    ghostMotions.delete(best);
    ghostMotions.set(best, { model: state.model, motion: state.ghost.motion });
    if (ghostMotions.size > GHOST_CACHE) ghostMotions.delete(ghostMotions.keys().next().value);
  } catch (e) {
    showError(e);
  }
}
const GHOST_CACHE = 64;
const ghostMotions = new Map();  // sample index -> {model, motion}, the least recently used first

// ---------------------------------------------------------------- sliders


// One slider of axis d (a label with its range input and value), over the axis's bounds at the
// control's value.
function axisSlider(m, d, labelHtml) {
  const row = document.createElement('label');
  row.className = 'slider';
  row.innerHTML = `<span>${labelHtml}</span><input type="range" data-axis="${d}"><output></output>`;
  const input = row.querySelector('input');
  const lo = m.lower[d], hi = m.upper[d];
  input.min = String(lo);
  input.max = String(hi);
  input.step = String((hi - lo) / 500 || 1);
  input.value = String(state.control[d]);
  row.querySelector('output').textContent = fmt(state.control[d]);
  return { row, input };
}
function buildSliders() {
  const m = state.model;
  const box = $('sliders');
  box.innerHTML = '';
  m.axes.forEach((name, d) => {
    if (declaredAxis(d)) return;  // a style: its own slider (buildStyleSliders)
    const unitText = m.units[d] ? ` [${m.units[d]}]` : '';
    const { row, input } = axisSlider(m, d, escapeHtml(name) + escapeHtml(unitText));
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
  const choices = padChoices();
  if (choices.length === 2) return;
  $('pad-axis-pick').hidden = false;
  for (const [k, id] of [[0, 'pad-x'], [1, 'pad-y']]) {
    const sel = $(id);
    sel.innerHTML = choices.map((d) => `<option value="${d}">${escapeHtml(m.axes[d])}</option>`).join('');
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

// ---------------------------------------------------------------- style sliders

// The axes after the measured ones are declared per clip (a style such as energy,
// examples/walk-energy.toml): each gets its own slider with its bounds and unit; the Control
// sliders and the pad keep the measured axes.
function declaredAxis(d) {
  const m = state.model;
  return !!m && d >= m.measured_axes;
}

function declaredValues() {
  return state.control.filter((_, d) => declaredAxis(d));
}

// The axes the pad may show: the measured ones when the model has declared axes (and two measured).
function padChoices() {
  const m = state.model;
  const n = m.measured_axes >= 2 && m.measured_axes < m.dimension ? m.measured_axes : m.dimension;
  return [...Array(n).keys()];
}

function buildStyleSliders() {
  const m = state.model;
  const box = $('style-sliders');
  box.innerHTML = '';
  let shown = 0;
  m.axes.forEach((name, d) => {
    if (!declaredAxis(d)) return;
    shown++;
    const unitText = m.units[d] ? ` ${m.units[d]}` : '';
    const { row, input } = axisSlider(m, d, escapeHtml(name));
    const lo = m.lower[d], hi = m.upper[d];
    const bounds = document.createElement('div');
    bounds.className = 'bounds dim';
    bounds.innerHTML = `<span>${escapeHtml(fmt(lo) + unitText)}</span><span>${escapeHtml(fmt(hi) + unitText)}</span>`;
    input.addEventListener('input', (ev) => {
      state.inputs++;
      const t0 = ev.timeStamp || performance.now();
      state.control[d] = Number(input.value);
      row.querySelector('output').textContent = fmt(state.control[d]);
      if (walk.active) {  // the synthesis view catches up when the walk ends
        walk.dirty = true;
        try {
          walk.ctl.setDeclared(declaredValues());
        } catch (e) {
          showError(e);
        }
        return;
      }
      synthesize(state.control, t0);
      drawPad();
    });
    input.addEventListener('change', () => loadGrid());  // the map's slice moved
    box.append(row, bounds);
  });
  $('style-box').hidden = shown === 0;
}

// ---------------------------------------------------------------- walk mode

// A gait model (gait windows of K >= 2 strides) can be walked live: gmi::Steer in the page's
// runtime (walk.js) advanced once per displayed frame (dt = the frame's time, at most
// WALK_MAX_DT) toward the floor point under the pointer (hovered, or clicked), drawn as it goes,
// with rho and the clamped flag per frame and the camera following the body root. Leaving walk
// mode shows the synthesized motion again.
const walk = {
  active: false,
  ctl: null,         // WalkController (walk.js), made when walk mode is first entered
  view: null,        // the synthesis view's camera when the walk began (restored when it ends)
  target: null,      // [x, y]: floor point in model coordinates, or null (straight on)
  frame: null,       // the last frame (WalkController.frame)
  frames: 0,         // advances since the walk started
  at: 0,             // time stamp of the last advance (ms, performance.now's clock)
  dirty: false,      // a style slider moved while walking: re-synthesize when the walk ends
  marker: null,      // the target's marker, the body root's trail (scene objects)
  trail: null,
  record: false,     // tests: keep every frame's positions, rho and flag in `trace`
  trace: [],
};

function buildWalkBox() {
  const m = state.model;
  $('walk-box').hidden = !(m.gait_strides >= 2);
  $('walk').checked = false;
  $('walk-status').textContent = '';
}

// Model floor point (x, y) <-> scene (x, 0, z).
function floorToScene(x, y, out = new THREE.Vector3()) {
  return state.model.skeleton.up === 'z' ? out.set(x, 0, -y) : out.set(x, 0, y);
}
function sceneToFloor(v) {
  return state.model.skeleton.up === 'z' ? [v.x, -v.z] : [v.x, v.z];
}

// Where a model floor point lands in the page (client pixels), for the browser tests.
function floorToClient(x, y) {
  camera.updateMatrixWorld();  // the camera as moved since the last draw (drawn once a frame)
  const v = floorToScene(x, y).project(camera);
  const r = renderer.domElement.getBoundingClientRect();
  return [r.left + (v.x + 1) / 2 * r.width, r.top + (1 - v.y) / 2 * r.height, v.x, v.y];
}

function ensureWalkScene() {
  if (walk.marker) return;
  walk.marker = buildWalkMarker(unit);
  walk.trail = new Trail(1800, unit * 0.002);
  world.add(walk.marker, walk.trail.line);
}

function clearWalkScene() {
  if (walk.marker) world.remove(walk.marker, walk.trail.line);
  walk.marker = walk.trail = null;
}

// Another model is opening: the walk ends and its controller (over the old model) goes.
function closeWalk() {
  walk.active = false;
  walk.dirty = false;
  document.body.classList.remove('walking');
  $('walk-hud').hidden = true;
  if (walk.ctl) walk.ctl.dispose();
  walk.ctl = null;
}

// Why the open model cannot be walked ('' when it can): the controller's own message.
function walkRefusal() {
  const c = new WalkController(runtime);
  const error = c.start(0, 0, 0);
  c.dispose();
  return error;
}

// Enters or leaves walk mode; false (and the controller's message shown) when the model cannot
// be steered.
function setWalking(on) {
  on = !!on;
  if (on === walk.active || !state.motion) return walk.active === on;
  if (on) {
    if (!walk.ctl) walk.ctl = new WalkController(runtime);
    // The walk starts as the motion shown: at its floor origin and heading 0 (the model's
    // canonical frame), its first window for the control's measured axes.
    const error = walk.ctl.start(0, 0, 0, [state.control[0], state.control[1]]);
    if (error) {
      showError(new Error(error));
      $('walk').checked = false;
      $('walk-status').textContent = error;  // by the toggle, and in the error box
      return false;
    }
    showError(null);
    try {
      walk.ctl.setDeclared(declaredValues());
    } catch (e) {
      showError(e);
    }
    walk.active = true;
    walk.target = null;
    walk.frames = 0;
    walk.trace = [];
    ensureWalkScene();
    walk.trail.clear();
    walk.trail.line.visible = true;
    walk.marker.visible = false;
    for (const o of [pathLine, targetMarker, ghostFigure && ghostFigure.group, contactGroup]) if (o) o.visible = false;
    for (const input of document.querySelectorAll('#sliders input')) input.disabled = true;
    walk.view = { camera: camera.position.clone(), target: controls.target.clone(), follow: followPrev.clone(),
      sun: sun.position.clone(), sunTarget: sun.target.position.clone() };
    chaseCamera();
    document.body.classList.add('walking');
    $('walk-hud').hidden = false;
    walk.frame = walk.ctl.frame();
    walk.at = performance.now();
    drawWalkPose(walk.frame);
    showWalkStatus();
    render();
  } else {
    walk.active = false;
    document.body.classList.remove('walking');
    $('walk-hud').hidden = true;
    walk.marker.visible = false;
    walk.trail.line.visible = false;
    for (const input of document.querySelectorAll('#sliders input')) input.disabled = false;
    camera.position.copy(walk.view.camera);  // the view of the synthesized motion, as it was
    controls.target.copy(walk.view.target);
    followPrev.copy(walk.view.follow);
    sun.position.copy(walk.view.sun);
    sun.target.position.copy(walk.view.sunTarget);
    controls.update();
    floorUnder(0, 0);
    if (pathLine) pathLine.visible = true;
    contactGroup.visible = true;
    if (walk.dirty) {  // a style moved while walking: the motion for the control now
      walk.dirty = false;
      try {
        applyMotion(runtime.synthesize(state.control));
      } catch (e) {
        showError(e);
      }
    }
    placeTarget(state.motion);
    showRho(state.motion.rho);
    $('walk-status').textContent = '';
    showFrame(state.frame);
  }
  $('walk').checked = walk.active;
  return true;
}

// The walk's camera: behind the start and above it, looking the way the character faces, so that
// the floor it walks toward is in view (the orbit can be changed; the camera then follows it).
function chaseCamera() {
  const b = state.model.skeleton.body_root;
  const r = toScene(walk.ctl.frame().positions, b, new THREE.Vector3());
  const ahead = floorToScene(0, 1);  // heading 0: the model's forward on the floor
  const lo = 0;
  controls.target.set(r.x + ahead.x * 1.2 * unit, lo + 0.35 * unit, r.z + ahead.z * 1.2 * unit);
  camera.position.set(r.x - ahead.x * 2.4 * unit + 0.5 * unit, lo + 1.7 * unit, r.z - ahead.z * 2.4 * unit);
  controls.update();
  followPrev.set(r.x, 0, r.z);
  sun.position.set(r.x + unit, lo + 3 * unit, r.z + 1.5 * unit);
  sun.target.position.set(r.x, lo, r.z);
}

// One displayed frame of the walk (`now`: the animation frame's time stamp): one advance of the
// time since the last one.
function walkFrame(now) {
  const dt = Math.min(WALK_MAX_DT, Math.max(0, (now - walk.at) / 1000));
  walk.at = now;
  let f;
  try {
    f = walk.ctl.advance(dt, walk.target);
  } catch (e) {
    showError(e);
    setWalking(false);
    return;
  }
  walk.frame = f;
  walk.frames++;
  if (walk.record) walk.trace.push({ positions: f.positions, rho: f.rho, clamped: f.clamped, time: f.time, at: performance.now() });
  drawWalkPose(f);
  showWalkStatus();
  render();
}

// The walking pose drawn, the camera on its body root, the root's trail extended, the floor
// under it (a walk goes anywhere; the floor and its grid move in whole grid steps, so the lines
// stay where they are on the ground).
function drawWalkPose(f) {
  figure.pose(f.positions, ZERO);
  if (character) character.pose(f, 0);
  const r = toScene(f.positions, state.model.skeleton.body_root, new THREE.Vector3());
  followScene(r);
  walk.trail.push(r.x, r.z);
  floorUnder(r.x, r.z);
}

function floorUnder(x, z) {
  const step = niceStep(unit / 4);
  const sx = step * Math.round(x / step), sz = step * Math.round(z / step);
  floor.position.x = grid.position.x = sx;
  floor.position.z = grid.position.z = sz;
}

function showWalkStatus() {
  const f = walk.frame;
  showRho(f.rho);
  const b = state.model.skeleton.body_root;
  const at = sceneToFloor(toScene(f.positions, b, new THREE.Vector3()));
  const unitText = state.model.units[0] || '';
  const to = walk.target ? ` · ${fmt(Math.hypot(walk.target[0] - at[0], walk.target[1] - at[1]))} ${unitText} to go` : ' · straight on';
  $('walk-status').innerHTML = `rho ${f.rho.toFixed(3)} · ${f.time.toFixed(1)} s · window ${f.windows}${escapeHtml(to)}` +
    (f.clamped ? ' · <span class="clamped">clamped to the samples\' bounds</span>' : '');
}

function setWalkTarget(p) {
  walk.target = p;
  floorToScene(p[0], p[1], walk.marker.position);
  walk.marker.visible = true;
}

// The pointer on the floor sets the target: hovering (no button down), or a click that is not
// the end of an orbit drag.
function startWalkInput() {
  const el = renderer.domElement;
  const aim = (ev) => {
    if (!walk.active) return;
    const r = el.getBoundingClientRect();
    const p = floorPoint(camera, (ev.clientX - r.left) / r.width * 2 - 1, 1 - (ev.clientY - r.top) / r.height * 2);
    if (p) setWalkTarget(sceneToFloor(p));
  };
  let down = null;
  el.addEventListener('pointerdown', (ev) => { down = [ev.clientX, ev.clientY]; });
  el.addEventListener('pointermove', (ev) => { if (ev.buttons === 0) aim(ev); });
  el.addEventListener('click', (ev) => {
    if (!down || Math.hypot(ev.clientX - down[0], ev.clientY - down[1]) < 5) aim(ev);
  });
  $('walk').addEventListener('change', () => setWalking($('walk').checked));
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
  ghostMotions.clear();
  state.grid = null;
  mapImage = null;
  state.padAxes = [0, 1];
  pending = null;
  closeWalk();
  clearScene();
  dropCharacter();
  $('model-name').textContent = m.name;
  $('model-info').textContent =
    `${m.samples} samples · ${m.dimension} axes · ${m.mode}, p = ${m.p === null ? 'sph' : m.p} · ${Math.round(1 / m.frame_time)} fps`;
  // Start at the middle of the bounds.
  state.control = m.lower.map((lo, d) => 0.5 * (lo + m.upper[d]));
  buildSliders();
  buildStyleSliders();
  buildWalkBox();
  buildPadAxes();
  loadGrid();
  pose(state.control, performance.now());
  state.latencies.length = 0;  // the first pose (scene built) is not an input's latency
  undrawn.length = 0;
  state.synthMs.length = 0;
  showError(null);
  // The character of the model before, matched again to this one (kept when its joints fit).
  if (characterFile) useCharacter(characterFile.bytes, characterFile.source, false);
  return true;
}

async function fetchModel(url) {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`${url}: ${res.status} ${res.statusText}`);
  return new Uint8Array(await res.arrayBuffer());
}

async function openFile(file) {
  if (file && /\.(glb|gltf)$/i.test(file.name)) await useCharacter(await file.arrayBuffer(), file.name, true);
  else if (file) openModel(new Uint8Array(await file.arrayBuffer()), file.name);
}

// ---------------------------------------------------------------- character (web/character.js)

let character = null;      // the character drawn (Character), or null: the skeleton alone
let characterFile = null;  // {bytes, source} of the character accepted last, matched again to a new model
state.characterNote = '';   // what the page says of the character (or why there is none)

// The skeleton when there is no character or it is asked for; the character's mesh when asked for.
function applyDrawToggles() {
  $('draw-toggles').hidden = !character;
  if (figure) figure.group.visible = !character || $('show-skeleton').checked;
  if (character) character.group.visible = $('show-mesh').checked;
  $('character-note').textContent = state.characterNote;
}

function dropCharacter() {
  if (character) world.remove(character.group);
  character = null;
  applyDrawToggles();
}

// Loads a character from a glTF file's bytes for the open model. `explicit` (asked for: a URL
// given, a file picked or dropped): a file that cannot be used is refused with its one-line
// message and whatever was drawn stays; otherwise (api/character.glb, or the character of the
// model before) the skeleton is drawn.
async function useCharacter(bytes, source, explicit) {
  const model = state.model;
  if (!model || !state.motion) return false;
  let ch;
  try {
    ch = await loadCharacter(bytes, source, model, state.motion);
  } catch (e) {
    if (explicit) showError(e);
    else state.characterNote = `no character (${e.message})`;
    applyDrawToggles();
    return false;
  }
  if (state.model !== model) return false;  // another model was opened meanwhile
  dropCharacter();
  character = ch;
  characterFile = { bytes, source };
  world.add(ch.group);
  const casters = [];
  ch.group.traverse((o) => { if (o.isMesh) casters.push(o); });
  for (const o of casters) addPlanarShadow(o);
  state.characterNote = `character ${source}: ${ch.matched} of ${model.skeleton.joints.length} joints` +
    (ch.unmatched.length ? ` (not in it: ${ch.unmatched.slice(0, 4).join(', ')}${ch.unmatched.length > 4 ? ', ...' : ''})` : '') +
    `, ${+ch.unitsPerMetre.toPrecision(6)} model units per metre`;
  applyDrawToggles();
  showFrame(state.frame);
  if (explicit) showError(null);
  return true;
}

// The character at ?character=URL (refused with a message when it cannot be fetched or used),
// else api/character.glb (gmi serve's; make page writes one): none there, the skeleton is drawn.
async function fetchCharacter() {
  const asked = new URLSearchParams(location.search).get('character');
  const url = asked || 'api/character.glb';
  try {
    const res = await fetch(url);
    if (!res.ok) throw new Error(`${url}: ${res.status} ${res.statusText}`.trim());
    return await useCharacter(await res.arrayBuffer(), url, !!asked);
  } catch (e) {
    if (asked) showError(e);
    else state.characterNote = `no character (${e.message})`;
    applyDrawToggles();
    return false;
  }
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
  startWalkInput();
  // Another model: the file picker, or a file dropped anywhere on the page.
  $('open').addEventListener('change', () => openFile($('open').files[0]));
  $('open-character').addEventListener('change', () => openFile($('open-character').files[0]));
  $('show-mesh').addEventListener('change', () => { applyDrawToggles(); render(); });
  $('show-skeleton').addEventListener('change', () => { applyDrawToggles(); render(); });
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
  if (state.model) await fetchCharacter();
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
  camera.updateMatrixWorld();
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

// The character's matched nodes' world positions (model coordinates, NaN for a joint without
// one) and what it is, or null without a character.
function characterPose() {
  if (!character) return null;
  return { source: character.source, matched: character.matched, unmatched: character.unmatched,
    unitsPerMetre: character.unitsPerMetre, materials: [...character.materials],
    visible: character.group.visible, skeletonVisible: !!figure && figure.group.visible,
    positions: character.jointPositions() };
}

// Hooks for the browser tests.
window.gmi = {
  characterPose,
  useCharacter,
  skeletonVisible: () => !!figure && figure.group.visible,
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
  shadowMapReference,
  walk: {
    state: walk,
    setWalking,
    floorToClient,
    refusal: walkRefusal,
  },
};
