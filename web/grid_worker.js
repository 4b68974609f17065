// The reliability map off the page's main thread: a second WebAssembly runtime in a module
// worker, with its own copy of the open model, computes rho over the pad's grid
// (gmi::interp::reliability_grid) while the page keeps synthesizing and playing.
//   in:  {open: Uint8Array, source} | {id, axisX, axisY, fixed, nx, ny}
//   out: {id, xs, ys, rho} (Float64Arrays, transferred) | {id, error}
import { Runtime } from './runtime.js';

const runtime = Runtime.create();
let opened = Promise.resolve();

self.onmessage = async (ev) => {
  const msg = ev.data;
  const rt = await runtime;
  if (msg.open) {
    opened = Promise.resolve().then(() => rt.open(msg.open, msg.source));
    opened.catch(() => {});
    return;
  }
  try {
    await opened;
    const t0 = performance.now();
    const g = rt.grid(msg.axisX, msg.axisY, msg.fixed, msg.nx, msg.ny);
    const ms = performance.now() - t0;
    self.postMessage({ id: msg.id, axisX: msg.axisX, axisY: msg.axisY, xs: g.xs, ys: g.ys, rho: g.rhoFlat, fixed: g.fixed, ms },
      [g.xs.buffer, g.ys.buffer, g.rhoFlat.buffer]);
  } catch (e) {
    self.postMessage({ id: msg.id, error: String(e.message || e) });
  }
};
