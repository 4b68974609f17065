// gmi's runtime in the page: the WebAssembly module (web/wasm/binding.cpp, built by `make wasm`)
// behind a small class. A motion comes back as typed arrays copied out of the module's memory
// (joint positions, local rotations, the root's translation, weights, rho per frame), never as
// JSON; `positions[f]` and `weights[t]` are views of one frame's row.

import createGmiRuntime from './gmi_runtime.mjs';

let modulePromise = null;
function wasmModule() {
  if (!modulePromise) modulePromise = createGmiRuntime();
  return modulePromise;
}

// Rows of `stride` entries of a flat array, as views (no copy).
function rows(flat, stride, count) {
  const out = new Array(count);
  for (let k = 0; k < count; ++k) out[k] = flat.subarray(k * stride, (k + 1) * stride);
  return out;
}

export class Runtime {
  static async create() {
    return new Runtime(await wasmModule());
  }

  constructor(module) {
    this.module = module;  // its classes: the walk mode's controller (walk.js) is one
    this.rt = new module.Runtime();
    this.model = null;
  }

  // Opens a model from its file's bytes (Uint8Array); throws the loader's one-line message.
  open(bytes, source) {
    const error = this.rt.open(bytes, source);
    if (error) throw new Error(`${source}: ${error}`);
    this.model = this.rt.info();
    return this.model;
  }

  // The motion for `control` (axes' units), with its weights and rho.
  synthesize(control) {
    const rt = this.rt, m = this.model;
    const error = rt.synthesize(control);
    if (error) throw new Error(error);
    const expected = rt.expectedError();  // at this control: before anything synthesizes again
    const F = rt.frames(), J = rt.joints(), T = m.frames, N = m.samples;
    const positions = rt.positions().slice();  // copies: the views die with the next call
    const weights = rt.weights().slice();
    const contacts = {};
    ['left', 'right'].forEach((side, k) => {
      const joint = rt.contactJoint(k);
      if (joint < 0) return;
      const flat = rt.contacts(k);
      const runs = [];
      for (let i = 0; i + 1 < flat.length; i += 2) runs.push([flat[i], flat[i + 1]]);
      contacts[side] = { joint, runs };
    });
    const target = rt.target();
    return {
      control: control.slice(),
      frames: F,
      frame_time: rt.frameTime(),
      joints: J,
      positionsFlat: positions,            // frames x joints x 3, global, file units
      positions: rows(positions, 3 * J, F),
      rotations: rt.rotations().slice(),  // frames x joints x 4, local quaternions (x, y, z, w)
      root: rt.root().slice(),            // frames x 3, the root's local translation
      translations: rt.translations().slice(),  // frames x joints x 3, local translations
      aligned_frame: rt.alignedFrame().slice(),
      contacts,
      target: target.length === 3 ? Array.from(target) : null,
      rho: rt.rho(),
      weightsFlat: weights,               // aligned frames x samples
      weights: rows(weights, N, T),
      length_clamped: rt.lengthClamped(),
      excess: rt.excess(),
      expected,  // {pose: [e, lo, hi], control, measure, coverage} or null (binding.cpp)
    };
  }

  // rho per aligned frame of the last motion synthesized.
  rhoPerFrame() {
    return this.rt.rhoPerFrame().slice();
  }

  // BVH text of the motion for `control` (the samples' skeleton and channel layout).
  bvh(control) {
    const error = this.rt.synthesize(control);
    if (error) throw new Error(error);
    return this.rt.bvh();
  }

  // rho on an nx x ny grid over two axes, the others at `fixed` (gmi::interp::reliability_grid).
  grid(axisX, axisY, fixed, nx, ny) {
    const rt = this.rt;
    const error = rt.grid(axisX, axisY, fixed, nx, ny);
    if (error) throw new Error(error);
    const rho = rt.gridRho().slice();
    return { axis_x: axisX, axis_y: axisY, fixed: Array.from(fixed), xs: rt.gridXs().slice(), ys: rt.gridYs().slice(),
      rhoFlat: rho, rho: rows(rho, nx, ny) };
  }
}
