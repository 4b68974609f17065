// The page's WebAssembly synthesis against the native runtime's, in node, for the same model and
// controls (docs/serve.md, "The runtime in the page"): what the page's Runtime.synthesize does per
// control (the motion, its joint positions, weights at every aligned frame, rho, the typed arrays
// copied out), 10 rounds over --controls random controls drawn as web/tests/e2e.mjs draws them
// (seed 27), then gmi_page_reference --time on the same controls. Prints the per-motion and
// per-frame times of both and their ratio, and the largest difference between the two runtimes'
// joint positions and rho (which must stay within e2e's 1e-4 / 1e-9).
//   node bench/wasm/synth_bench.mjs --module DIR (gmi_runtime.mjs and .wasm) --model M.gmi
//        --reference gmi_page_reference [--controls 20] [--rounds 10]
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const args = {};
for (let i = 2; i + 1 < process.argv.length; i += 2) args[process.argv[i].slice(2)] = process.argv[i + 1];
for (const r of ['module', 'model', 'reference'])
  if (!(r in args)) { console.error(`synth_bench: missing --${r}`); process.exit(2); }
const nControls = Number(args.controls ?? 20), rounds = Number(args.rounds ?? 10);

// The module is built for the web and workers (-sENVIRONMENT=web,worker): in node it is loaded
// as in a worker, with the .wasm's bytes handed to it.
const moduleUrl = pathToFileURL(path.resolve(args.module, 'gmi_runtime.mjs')).href;
globalThis.importScripts = () => {};
globalThis.self = { location: { href: moduleUrl } };
const { default: createGmiRuntime } = await import(moduleUrl);
const mod = await createGmiRuntime({ wasmBinary: readFileSync(path.resolve(args.module, 'gmi_runtime.wasm')) });
const rt = new mod.Runtime();
const error = rt.open(new Uint8Array(readFileSync(args.model)), path.basename(args.model));
if (error) { console.error(`synth_bench: ${error}`); process.exit(1); }
const info = rt.info();

let seed = 27;
const random = () => { seed = (seed * 1103515245 + 12345) % 2147483648; return seed / 2147483648; };
const controls = [];
for (let k = 0; k < nControls; ++k) controls.push(info.lower.map((lo, d) => lo + random() * (info.upper[d] - lo)));

// What web/runtime.js's synthesize does: the call, then its typed arrays copied out.
function synthesize(c) {
  const e = rt.synthesize(c);
  if (e) throw new Error(e);
  const out = { frames: rt.frames(), rho: rt.rho(), positions: rt.positions().slice(), weights: rt.weights().slice(),
    rotations: rt.rotations().slice(), root: rt.root().slice(), aligned: rt.alignedFrame().slice() };
  return out;
}
const first = controls.map(synthesize);  // also warms the JIT up
let frames = 0;
const t0 = performance.now();
for (let r = 0; r < rounds; ++r) for (const c of controls) frames += synthesize(c).frames;
const ms = performance.now() - t0;
const motions = rounds * controls.length;
console.log(`wasm synthesis: ${(ms / motions).toFixed(3)} ms per motion, ${(1000 * ms / frames).toFixed(2)} us per frame ` +
  `(${motions} motions, N = ${info.samples})`);

const input = controls.map((c) => c.map((x) => x.toPrecision(17)).join(',')).join('\n') + '\n';
const nativeLine = execFileSync(args.reference, ['--time', args.model], { input }).toString().trim();
console.log(nativeLine);
const nativeMs = Number(nativeLine.match(/: ([0-9.]+) ms per motion/)[1]);
console.log(`ratio wasm / native: ${(ms / motions / nativeMs).toFixed(2)}`);

const native = execFileSync(args.reference, [args.model], { maxBuffer: 1 << 28, input }).toString().trim().split('\n')
  .map((l) => l.split(' ').map(Number));
let worstP = 0, worstRho = 0;
for (let k = 0; k < controls.length; ++k) {
  const [f, rho, ...pos] = native[k];
  if (f !== first[k].frames || pos.length !== first[k].positions.length) { console.log('frame counts differ'); process.exit(1); }
  worstRho = Math.max(worstRho, Math.abs(rho - first[k].rho));
  for (let i = 0; i < pos.length; ++i) worstP = Math.max(worstP, Math.abs(pos[i] - first[k].positions[i]));
}
console.log(`agreement with native: joints ${worstP.toExponential(2)}, rho ${worstRho.toExponential(2)}`);
process.exit(worstP <= 1e-4 && worstRho <= 1e-9 ? 0 : 1);
