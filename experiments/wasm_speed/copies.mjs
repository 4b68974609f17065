// The binding's copies (experiments/wasm_speed/README.md): synthesis of e2e.mjs's 20 random
// controls with the four arrays the page keeps (positions, weights, rotations, the root's
// translation) taken out of the module's memory four ways: not copied, slice() of the binding's
// views, HEAPF64.subarray().slice(), new Float64Array(view); three alternating rounds of 10.
//   node experiments/wasm_speed/copies.mjs MODULE_DIR MODEL.gmi
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
const dir = process.argv[2], model = process.argv[3];
const moduleUrl = pathToFileURL(path.resolve(dir, 'gmi_runtime.mjs')).href;
globalThis.importScripts = () => {}; globalThis.self = { location: { href: moduleUrl } };
const { default: create } = await import(moduleUrl);
const mod = await create({ wasmBinary: readFileSync(path.resolve(dir, 'gmi_runtime.wasm')) });
const rt = new mod.Runtime();
rt.open(new Uint8Array(readFileSync(model)), 'm');
const info = rt.info();
let seed = 27;
const random = () => { seed = (seed * 1103515245 + 12345) % 2147483648; return seed / 2147483648; };
const controls = [];
for (let k = 0; k < 20; ++k) controls.push(info.lower.map((lo, d) => lo + random() * (info.upper[d] - lo)));
const viaSlice = (v) => v.slice();
const viaHeap = (v) => { const a = v.byteOffset / 8; return mod.HEAPF64.subarray(a, a + v.length).slice(); };
const viaNew = (v) => new Float64Array(v);
const run = (copy) => { for (const c of controls) { rt.synthesize(c); copy(rt.positions()); copy(rt.weights()); copy(rt.rotations()); copy(rt.root()); } };
const modes = { none: (v) => v, slice: viaSlice, heap: viaHeap, ctor: viaNew };
for (let r = 0; r < 3; ++r) for (const [k, f] of Object.entries(modes)) {
  run(f);
  const t0 = performance.now(); for (let i = 0; i < 10; ++i) run(f);
  console.log(k, ((performance.now() - t0) / 200).toFixed(3), 'ms per motion');
}
