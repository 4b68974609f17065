// The page's walk mode (docs/serve.md, "Walk mode"): gmi::Steer, the live steering controller
// (docs/steer.md), in the page's WebAssembly runtime (web/wasm/binding.cpp's Walk). The page
// (app.js) advances it once per displayed frame toward the pointer's point on the floor; this
// module holds the controller, the log of what it was given (the browser test replays it through
// the native controller, web/tests/steer_reference.cpp), and the floor's geometry: the pointer's
// ray onto the floor, the target's marker and the body root's trail.

import * as THREE from 'three';

// A displayed frame's dt is clamped to this: a frame time up to half a second is walked as it is
// (software WebGL on a loaded machine draws 1 to 10 frames per second, and the walk keeps real
// time there); a longer gap (a tab in the background, a stalled page) is walked as half a second,
// so the character never jumps far.
export const WALK_MAX_DT = 0.5;
// Steps kept in the log of one walk (about 55 minutes at 60 fps); later steps are not logged.
const LOG_CAP = 200000;

// The controller over the runtime's open model, and the log of its inputs since its last start.
export class WalkController {
  constructor(runtime) {
    this.runtime = runtime;
    this.w = null;        // the module's Walk, created at the first start
    this.log = [];        // ['start', x, y, heading, forward, left], then [kind, dt, a, b] per step ('t', 'a'), ['d', values...] for the declared axes
    this.logFull = false;
    this.declared = [];   // the declared axes' values (the style sliders), see setDeclared
  }

  // Starts (or starts over) at the floor point (x, y) facing `heading` (radians), the first
  // window for the model's axes `axes` ([forward, left]; [0, 0]: the samples' mean). Returns ''
  // or the one-line message of why the model cannot be steered (no gait windows, ...).
  start(x, y, heading, axes = [0, 0]) {
    const [forward, left] = axes;
    if (!this.w) {
      const w = new this.runtime.module.Walk();
      const error = w.create(this.runtime.rt, x, y, heading, forward, left);
      if (error) {
        w.delete();
        return error;
      }
      this.w = w;
    } else {
      const error = this.w.reset(x, y, heading, forward, left);
      if (error) return error;
    }
    this.log = [['start', x, y, heading, forward, left]];
    this.logFull = false;
    return '';
  }

  // One step of dt seconds toward `target` ([x, y] on the floor, model coordinates), or straight
  // on at the samples' mean displacement when there is none. Returns the frame (frame()) or
  // throws the controller's message (the state is kept).
  advance(dt, target) {
    const ok = target ? this.w.advanceTarget(dt, target[0], target[1]) : this.w.advanceAxes(dt, 0, 0);
    if (!ok) throw new Error(`walk: ${this.w.message()}`);
    if (this.log.length < LOG_CAP) this.log.push(target ? ['t', dt, target[0], target[1]] : ['a', dt, 0, 0]);
    else this.logFull = true;
    return this.frame();
  }

  // The pose now, copied out of the module's memory: global joint positions (joints x 3, file
  // units), local rotations (joints x 4, x y z w), the body root's global transform (position,
  // rotation), rho and the flags.
  frame() {
    const w = this.w, s = w.frame();
    const root = w.root();
    return {
      positions: w.positions().slice(),
      rotations: w.rotations().slice(),
      translations: w.translations().slice(),
      rootPosition: [root[0], root[1], root[2]],
      rootRotation: [root[3], root[4], root[5], root[6]],
      rho: s[0], time: s[1], phase: s[2],
      clamped: s[3] !== 0, extrapolated: s[4] !== 0, switched: s[5] !== 0, blending: s[6] !== 0,
      contact: [s[7] !== 0, s[8] !== 0],
      windows: s[9],
      windowControl: [s[10], s[11]],
    };
  }

  // The declared axes' values (a style such as energy, set by the page's style sliders) for the
  // walking controller: the one place the page passes them on (gmi::Steer::set_declared: the
  // windows synthesized from now on take them). Throws the controller's message.
  setDeclared(values) {
    this.declared = Array.from(values);
    if (!this.w || this.declared.length === 0) return;
    const error = this.w.setDeclared(this.declared);
    if (error) throw new Error(`walk: ${error}`);
    if (this.log.length < LOG_CAP) this.log.push(['d', ...this.declared]);
    else this.logFull = true;
  }

  // The log as the native reference reads it, one step a line.
  logText() {
    return this.log.map((r) => [r[0], ...r.slice(1).map((x) => x.toPrecision(17))].join(' ')).join('\n') + '\n';
  }

  dispose() {
    if (this.w) this.w.delete();
    this.w = null;
  }
}

// Where the pointer's ray (normalized device coordinates) meets the floor (the scene's y = 0
// plane), or null when it misses (pointing at the sky).
const floorPlane = new THREE.Plane(new THREE.Vector3(0, 1, 0), 0);
const raycaster = new THREE.Raycaster();
export function floorPoint(camera, ndcX, ndcY) {
  // The camera as it is now: it may have moved (chasing the walk) since the frame was drawn
  // (the scene is drawn once per animation frame), and three updates its matrices at a draw.
  camera.updateMatrixWorld();
  raycaster.setFromCamera(new THREE.Vector2(ndcX, ndcY), camera);
  const hit = new THREE.Vector3();
  return raycaster.ray.intersectPlane(floorPlane, hit) ? hit : null;
}

// The walk target's marker: a ring on the floor with a dot at its centre (green: not the
// synthesis view's red target), `unit` the character's height.
export function buildWalkMarker(unit) {
  const g = new THREE.Group();
  const mat = new THREE.MeshBasicMaterial({ color: 0x179c52, side: THREE.DoubleSide });
  const ring = new THREE.Mesh(new THREE.RingGeometry(unit * 0.08, unit * 0.11, 40), mat);
  const dot = new THREE.Mesh(new THREE.CircleGeometry(unit * 0.025, 20), mat);
  for (const m of [ring, dot]) {
    m.rotation.x = -Math.PI / 2;
    m.position.y = unit * 0.005;
    g.add(m);
  }
  g.visible = false;
  return g;
}

// The body root's floor trail over the last `points` frames, as a line drawn in place.
export class Trail {
  constructor(points, lift) {
    this.n = points;
    this.lift = lift;
    this.xyz = new Float32Array(3 * points);
    this.count = 0;
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.BufferAttribute(this.xyz, 3));
    geometry.setDrawRange(0, 0);
    this.line = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: 0x1f6fd1 }));
    this.line.frustumCulled = false;
  }
  clear() {
    this.count = 0;
    this.line.geometry.setDrawRange(0, 0);
  }
  push(x, z) {
    if (this.count === this.n) {  // full: drop the oldest point
      this.xyz.copyWithin(0, 3);
      this.count--;
    }
    const k = 3 * this.count++;
    this.xyz[k] = x;
    this.xyz[k + 1] = this.lift;
    this.xyz[k + 2] = z;
    const attr = this.line.geometry.getAttribute('position');
    attr.needsUpdate = true;
    this.line.geometry.setDrawRange(0, this.count);
  }
}
