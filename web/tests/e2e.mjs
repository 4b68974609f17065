// The page in a real browser: Playwright (playwright-core) driving Debian's chromium headless
// (--headless --no-sandbox --disable-gpu, a fresh user-data dir). First with no gmi serve at all,
// the page on a plain static file server (as `make page` writes it, the model at api/model.gmi):
// its WebAssembly runtime's motions for --controls random controls equal the native runtime's
// (--reference, web/tests/page_reference.cpp: joint positions within 1e-4, rho within 1e-9), and
// ?model=URL, the file picker and a dropped file open other models; it prints the page weight and
// the WebAssembly synthesis time per frame. Then against `gmi serve` on a free loopback port.
// Moves a slider and drags on the pad and checks that the drawn pose and rho
// are the API's for the page's control vector; downloads the BVH and parses it; measures the
// input-to-pose latency (performance.now from the input event to the new pose rendered); checks the
// reach target's marker, the nearest sample overlaid, that the page asks for nothing the server
// does not have (no favicon 404); with --walk-data, builds a small walking model from six Bandai
// walks there and checks that the camera keeps the walking body root in view at every frame,
// then its walk mode (the pointer's floor point reached; the page's controller equal to the
// native one, --steer-reference, web/tests/steer_reference.cpp) and, on a 3-axis model with a
// declared energy axis built there, the style slider; saves screenshots. Exit 0 when every
// check holds.
//   node e2e.mjs --gmi GMI --model M.gmi --page DIR --chromium /usr/bin/chromium --out DIR
//                --reference gmi_page_reference [--steer-reference gmi_steer_reference] [--controls 20]
//                [--screenshot FILE] [--latency-moves 30] [--latency-playing 1] [--walk-data DIR]
//                [--gltf-fixtures DIR] [--character-screenshot FILE]
// The character (web/character.js): the page draws api/character.glb (`gmi character`'s file in
// the static folder, gmi serve's own), its bones where the runtime's forward kinematics puts the
// joints (1e-5 of the body height), visible in the screenshot; ?character= a missing file keeps
// the skeleton, a bad .glb is refused with one line; with --gltf-fixtures, a model built from
// Blender's skinned fixture (tests/data/gltf/skinned_model.toml, cm) draws Blender's mesh.
import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import { copyFileSync, cpSync, mkdtempSync, mkdirSync, readdirSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { parseArgs, startServer, startStatic, percentile, post } from './common.mjs';

const args = parseArgs(process.argv.slice(2), ['gmi', 'model', 'page', 'chromium', 'out', 'reference']);
mkdirSync(args.out, { recursive: true });
const moves = Number(args['latency-moves'] ?? 30);

let failures = 0;
const began = performance.now();
function check(ok, what, detail = '') {
  const t = ((performance.now() - began) / 1000).toFixed(1).padStart(5);
  console.log(`${t} s ${ok ? 'ok  ' : 'FAIL'} ${what}${detail ? ': ' + detail : ''}`);
  if (!ok) failures++;
}
const near = (a, b, tol) => Math.abs(a - b) <= tol;

// The character's bones against the runtime's joints at `frames` (fractions of the motion): the
// largest distance over the matched joints, relative to the body height (the up extent of the
// joints at frame 0), and how many joints have a node.
async function characterAgrees(page, fractions) {
  return page.evaluate((fr) => {
    const s = window.gmi.state, m = s.motion, J = m.joints, up = s.model.skeleton.up === 'z' ? 2 : 1;
    let lo = Infinity, hi = -Infinity;
    for (let j = 0; j < J; ++j) { lo = Math.min(lo, m.positions[0][3 * j + up]); hi = Math.max(hi, m.positions[0][3 * j + up]); }
    let worst = 0, matched = 0;
    for (const x of fr) {
      const f = Math.round(x * (m.frames - 1));
      window.gmi.showFrame(f);
      const c = window.gmi.characterPose();
      matched = c.matched;
      for (let k = 0; k < 3 * J; ++k)
        if (!Number.isNaN(c.positions[k])) worst = Math.max(worst, Math.abs(c.positions[k] - m.positions[f][k]));
    }
    return { worst, height: hi - lo, relative: worst / (hi - lo), matched, joints: J };
  }, fractions);
}

// The character's pixels: two screenshots of the joints' box on the canvas, the skeleton hidden,
// with the mesh and without; the share of pixels that differ (more than 24 in a channel).
async function meshPixels(page, file) {
  const box = await page.evaluate(() => {
    const s = window.gmi.state, J = s.motion.joints, r = document.querySelector('#view canvas').getBoundingClientRect();
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (let j = 0; j < J; ++j) {
      const [x, y] = window.gmi.projectJoint(j);
      const px = r.left + (x + 1) / 2 * r.width, py = r.top + (1 - y) / 2 * r.height;
      x0 = Math.min(x0, px); x1 = Math.max(x1, px); y0 = Math.min(y0, py); y1 = Math.max(y1, py);
    }
    const m = 0.1 * Math.max(x1 - x0, y1 - y0);
    x0 = Math.max(r.left, x0 - m); y0 = Math.max(r.top, y0 - m);
    x1 = Math.min(r.right, x1 + m); y1 = Math.min(r.bottom, y1 + m);
    return { x: Math.floor(x0), y: Math.floor(y0), width: Math.ceil(x1 - x0), height: Math.ceil(y1 - y0) };
  });
  await page.locator('#show-skeleton').uncheck();
  await page.locator('#show-mesh').check();
  if (file) await page.screenshot({ path: file });
  const on = await page.screenshot({ clip: box });
  await page.locator('#show-mesh').uncheck();
  const off = await page.screenshot({ clip: box });
  await page.locator('#show-mesh').check();
  const share = await page.evaluate(async ([a, b]) => {
    const pixels = async (b64) => {
      const img = await createImageBitmap(await (await fetch('data:image/png;base64,' + b64)).blob());
      const c = new OffscreenCanvas(img.width, img.height);
      const ctx = c.getContext('2d');
      ctx.drawImage(img, 0, 0);
      return ctx.getImageData(0, 0, img.width, img.height).data;
    };
    const pa = await pixels(a), pb = await pixels(b);
    let differ = 0;
    for (let i = 0; i < pa.length; i += 4)
      if (Math.abs(pa[i] - pb[i]) > 24 || Math.abs(pa[i + 1] - pb[i + 1]) > 24 || Math.abs(pa[i + 2] - pb[i + 2]) > 24) differ++;
    return differ / (pa.length / 4);
  }, [on.toString('base64'), off.toString('base64')]);
  return { share, box };
}

// A minimal BVH reader: the channel count from the hierarchy, then the frame table.
function parseBvh(text) {
  const lines = text.split(/\r?\n/);
  let channels = 0, joints = 0, i = 0;
  for (; i < lines.length && lines[i].trim() !== 'MOTION'; ++i) {
    const t = lines[i].trim().split(/\s+/);
    if (t[0] === 'CHANNELS') channels += Number(t[1]);
    if (t[0] === 'ROOT' || t[0] === 'JOINT') joints++;
  }
  if (i === lines.length) throw new Error('no MOTION section');
  const frames = Number(lines[i + 1].match(/^Frames:\s*(\d+)/)[1]);
  const frameTime = Number(lines[i + 2].match(/^Frame Time:\s*([0-9.eE+-]+)/)[1]);
  const rows = lines.slice(i + 3).filter((l) => l.trim() !== '').map((l) => l.trim().split(/\s+/).map(Number));
  return { joints, channels, frames, frameTime, rows };
}

// The page as `make page` writes it, on a plain static server: the page's folder with the model
// at api/model.gmi, and a second, smaller model beside it for ?model= and the dropped file.
const staticDir = mkdtempSync(path.join(tmpdir(), 'gmi-e2e-static-'));
cpSync(args.page, staticDir, { recursive: true });
mkdirSync(path.join(staticDir, 'api'), { recursive: true });
copyFileSync(args.model, path.join(staticDir, 'api', 'model.gmi'));
const small = path.join(args.out, 'small');
execFileSync(args.gmi, ['generate', 'reach', '--samples', '6', '--seed', '2', '-q', '-o', path.join(small, 'fam')]);
execFileSync(args.gmi, ['build', path.join(small, 'fam', 'reach.toml'), '-q', '-o', path.join(staticDir, 'other.gmi')]);
// The model's character where `make page` writes it, a file that is no glTF, and with
// --gltf-fixtures a model on Blender's skinned fixture with its character and three.js' leg
// (whose bones are no joint of the reaching model).
execFileSync(args.gmi, ['character', args.model, '-o', path.join(staticDir, 'api', 'character.glb')]);
writeFileSync(path.join(staticDir, 'bad.glb'), Buffer.concat([Buffer.from('glTF'), Buffer.alloc(60, 7)]));
if (args['gltf-fixtures']) {
  execFileSync(args.gmi, ['build', path.join(args['gltf-fixtures'], 'skinned_model.toml'), '-q', '-o', path.join(staticDir, 'skinned.gmi')]);
  execFileSync(args.gmi, ['character', path.join(staticDir, 'skinned.gmi'), '-o', path.join(staticDir, 'skinned.glb')]);
  copyFileSync(path.join(args['gltf-fixtures'], 'three_skinned.glb'), path.join(staticDir, 'leg.glb'));
}
const staticServer = await startStatic(staticDir);

// Page weight: the module and the scripts the page loads.
function pageWeight(dir) {
  let total = 0;
  const parts = {};
  for (const f of ['gmi_runtime.wasm', 'gmi_runtime.mjs', 'app.js', 'runtime.js', 'walk.js', 'character.js', 'grid_worker.js', 'index.html', 'style.css',
    'vendor/three.module.js', 'vendor/three.core.js', 'vendor/addons/controls/OrbitControls.js',
    'vendor/addons/loaders/GLTFLoader.js', 'vendor/addons/utils/BufferGeometryUtils.js', 'vendor/addons/utils/SkeletonUtils.js']) {
    const n = statSync(path.join(dir, f)).size;
    parts[f] = n;
    total += n;
  }
  return { total, parts };
}

// Walk mode (issue 26) on the six-walk model: the pointer over a floor point ahead sets the
// target; the page's controller (gmi::Steer in WebAssembly, one advance per displayed frame)
// walks the body root to within a stride of it within a few seconds of page time; every frame's
// pose is finite and its rho in [0, 1]; the figure drawn is the controller's pose; and the same
// inputs (the page's log of dt and target per frame) through the native controller
// (--steer-reference, web/tests/steer_reference.cpp) give the same joint positions (1e-4).
// Leaving walk mode shows the synthesized motion again.
async function walkMode(page, modelPath) {
  const m = await page.evaluate(() => window.gmi.state.model);
  const offered = await page.isVisible('#walk');
  check(offered && m.gait_strides >= 2, 'a gait model offers walk mode', `gait windows of ${m.gait_strides} strides`);
  if (!offered) return;
  // One stride: the samples' mean two-stride displacement over the strides.
  const stride = m.sample_list.reduce((s, x) => s + Math.hypot(x.control[0], x.control[1]), 0) / m.samples / m.gait_strides;
  const b = m.skeleton.body_root, zUp = m.skeleton.up === 'z';
  const floorOf = (p) => zUp ? [p[3 * b], p[3 * b + 1]] : [p[3 * b], p[3 * b + 2]];
  const wall0 = performance.now();
  const walkDraws0 = await page.evaluate(() => window.gmi.state.draws);
  await page.evaluate(() => { window.gmi.walk.state.record = true; });
  await page.locator('#walk').check({ force: true });  // force: no wait for two steady frames
  // 3.9 m ahead of the body root, 12 degrees to the left (the walk starts facing the model's
  // forward, +z, and left is +x for a Y-up skeleton): the six walks veer left only, by at most
  // 28 cm over two strides. The camera follows the walk: the point is aimed at from the frame now.
  const [aim, [cx, cy, nx, ny]] = await page.evaluate(([dx, dy]) => {
    const s = window.gmi.state, b = s.model.skeleton.body_root, p = window.gmi.walk.state.frame.positions;
    const at = s.model.skeleton.up === 'z' ? [p[3 * b], p[3 * b + 1]] : [p[3 * b], p[3 * b + 2]];
    const aim = [at[0] + dx, at[1] + dy];
    return [aim, window.gmi.walk.floorToClient(...aim)];
  }, [80, 380]);
  check(Math.abs(nx) < 0.9 && Math.abs(ny) < 0.9, 'walk mode: the floor ahead is in view', `the aimed point at NDC ${nx.toFixed(2)}, ${ny.toFixed(2)}`);
  await page.mouse.move(cx, cy);
  const set = await page.evaluate(() => {
    const w = window.gmi.walk.state;
    return { target: w.target, marker: w.marker.visible ? [w.marker.position.x, w.marker.position.z] : null, steps: w.ctl.log.length - 1,
      time: w.frame.time };
  });
  const target = set.target;
  // The camera moves with the walk while the pointer does (up to a frame: half a second of walking).
  check(target && Math.hypot(target[0] - aim[0], target[1] - aim[1]) < 0.6 * stride && set.marker &&
    near(set.marker[0], target[0], 1e-6) && near(set.marker[1], zUp ? -target[1] : target[1], 1e-6),
  'the pointer on the floor sets the walk target, marked', JSON.stringify(set));
  if (!target) return;
  await page.waitForFunction((t) => window.gmi.walk.state.frame.time >= t, set.time + 3, { timeout: 90000 });
  const run = await page.evaluate(() => {
    const w = window.gmi.walk.state;
    const b = w.frame.positions;
    return {
      log: w.ctl.logText(), steps: w.ctl.log.length - 1,
      trace: w.trace.map((t) => ({ p: Array.from(t.positions), rho: t.rho, clamped: t.clamped, time: t.time, at: t.at })),
      drawn: window.gmi.drawnPose(), last: Array.from(b), rhoText: document.getElementById('rho').textContent, rho: w.frame.rho,
      draws: window.gmi.state.draws,
      root: window.gmi.walk.floorToClient(...(window.gmi.state.model.skeleton.up === 'z' ? [b[3 * window.gmi.state.model.skeleton.body_root], b[3 * window.gmi.state.model.skeleton.body_root + 1]]
        : [b[3 * window.gmi.state.model.skeleton.body_root], b[3 * window.gmi.state.model.skeleton.body_root + 2]])),
    };
  });
  const wallMs = performance.now() - wall0;
  const T = run.trace;
  const finite = T.every((t) => t.p.every(Number.isFinite) && Number.isFinite(t.rho));
  const rhoOk = T.every((t) => t.rho >= 0 && t.rho <= 1);
  const rhos = T.map((t) => t.rho);
  check(T.length === run.steps && finite && rhoOk, 'walk mode: every frame\'s pose is finite and its rho within [0, 1]',
    `${T.length} frames, ${T[T.length - 1].time.toFixed(2)} s of page time in ${(wallMs / 1000).toFixed(1)} s, rho ${Math.min(...rhos).toFixed(3)}..${Math.max(...rhos).toFixed(3)}, ` +
    `clamped on ${T.filter((t) => t.clamped).length} frames`);
  // From the frame the target was set: the distance falls to within one stride.
  const k0 = run.log.trim().split('\n').slice(1).findIndex((l) => l.startsWith('t '));  // frames walked straight on before
  const t0 = k0 > 0 ? T[k0 - 1].time : 0;
  const d = T.slice(k0).map((t) => { const f = floorOf(t.p); return { d: Math.hypot(f[0] - target[0], f[1] - target[1]), time: t.time - t0 }; });
  const start = k0 > 0 ? Math.hypot(...floorOf(T[k0 - 1].p).map((x, i) => x - target[i])) : Math.hypot(target[0], target[1]);
  const reached = k0 >= 0 ? d.find((x) => x.d <= stride) : null;
  const closest = d.reduce((a, x) => (x.d < a.d ? x : a), { d: Infinity, time: 0 });
  check(start > 2 * stride && reached && reached.time <= 3, 'walk mode: the body root approaches the pointer\'s target (within a stride in 3 s of page time)',
    `from ${start.toFixed(0)} cm, within a stride (${stride.toFixed(0)} cm) after ${reached ? reached.time.toFixed(2) : '-'} s, closest ${closest.d.toFixed(1)} cm at ${closest.time.toFixed(2)} s`);
  check(Math.abs(run.root[2]) < 0.9 && Math.abs(run.root[3]) < 0.9, 'walk mode: the camera follows the body root', `its floor point at NDC ${run.root[2].toFixed(2)}, ${run.root[3].toFixed(2)}`);
  let drawnWorst = 0;
  for (let k = 0; k < run.last.length; ++k) drawnWorst = Math.max(drawnWorst, Math.abs(run.last[k] - run.drawn[k]));
  check(run.drawn.length === run.last.length && drawnWorst < 1e-9 && run.rhoText === run.rho.toFixed(3),
    'walk mode: the figure drawn is the controller\'s pose, its rho shown', `largest joint difference ${drawnWorst.toExponential(2)}, rho ${run.rhoText}`);
  // Every walk frame is drawn (once per animation frame, as the synthesis view's).
  check(run.draws - walkDraws0 >= T.length - 1, 'walk mode: every advance is drawn', `${run.draws - walkDraws0} draws for ${T.length} advances`);
  const gaps = T.slice(1).map((t, k) => t.at - T[k].at).sort((x, y) => x - y);
  console.log(`walk mode: ${T.length} advances, frame interval p50 ${percentile(gaps, 0.5).toFixed(0)} ms, p90 ${percentile(gaps, 0.9).toFixed(0)} ms`);
  // The native controller over the same inputs.
  if (args['steer-reference']) {
    const native = execFileSync(args['steer-reference'], [modelPath], { input: run.log, maxBuffer: 1 << 26 })
      .toString().trim().split('\n').map((l) => l.split(' ').map(Number));
    let worst = 0, worstRho = 0, flags = 0, same = native.length === T.length;
    for (let k = 0; k < T.length && same; ++k) {
      const [rho, clamped, ...p] = native[k];
      if (p.length !== T[k].p.length) { same = false; break; }
      worstRho = Math.max(worstRho, Math.abs(rho - T[k].rho));
      if ((clamped === 1) !== T[k].clamped) flags++;
      for (let i = 0; i < p.length; ++i) worst = Math.max(worst, Math.abs(p[i] - T[k].p[i]));
    }
    check(same && worst <= 1e-4 && worstRho <= 1e-9 && flags === 0, 'walk mode: the page\'s controller is the native one for the same dt and targets',
      `${native.length} frames, largest joint difference ${worst.toExponential(2)} cm, rho ${worstRho.toExponential(2)}, clamped flags differing ${flags}`);
  }
  // Leaving walk mode: the synthesized motion again, with its playbar.
  // (The checkbox clicked in the page: Playwright's uncheck waits for frames, a second each here.)
  await page.evaluate(() => document.getElementById('walk').click());
  const back = await page.evaluate(() => {
    const s = window.gmi.state;
    return { walking: window.gmi.walk.state.active || document.body.classList.contains('walking'), bar: !!document.getElementById('playbar').offsetParent,
      drawn: window.gmi.drawnPose(), shown: Array.from(s.motion.positions[s.frame]), rhoText: document.getElementById('rho').textContent, rho: s.motion.rho };
  });
  let backWorst = 0;
  for (let k = 0; k < back.shown.length; ++k) backWorst = Math.max(backWorst, Math.abs(back.shown[k] - back.drawn[k]));
  check(!back.walking && back.bar && backWorst < 1e-9 && back.rhoText === back.rho.toFixed(3), 'leaving walk mode shows the synthesized motion again',
    `largest joint difference from the motion's frame ${backWorst.toExponential(2)}`);
  // The binding's heading-and-speed control; a control that is not finite is refused with the
  // controller's message and the state kept.
  const hs = await page.evaluate(() => {
    const w = window.gmi.walk.state.ctl.w, t0 = w.frame()[1];
    const nan = w.advanceHeadingSpeed(0.1, NaN, 100), refused = w.message(), t1 = w.frame()[1];
    const ok = w.advanceHeadingSpeed(0.1, 0.5, 120), t2 = w.frame()[1];
    return { nan, refused, ok, after: w.message(), t0, t1, t2, finite: Array.from(w.positions()).every(Number.isFinite) };
  });
  // Starting over (the binding's reset, as entering walk mode again does) is a fresh controller:
  // the same poses, bit for bit, over 30 steps toward a point.
  const again = await page.evaluate(() => {
    const rt = window.gmi.runtime(), c = window.gmi.state.control, ctl = window.gmi.walk.state.ctl;
    const fresh = new rt.module.Walk();
    const made = fresh.create(rt.rt, 0, 0, 0, c[0], c[1]), reset = ctl.start(0, 0, 0, [c[0], c[1]]);
    let differ = 0;
    for (let k = 0; k <= 30; ++k) {
      const a = ctl.w.positions(), b = fresh.positions();
      for (let i = 0; i < a.length; ++i) if (a[i] !== b[i]) differ++;
      ctl.w.advanceTarget(1 / 30, 100, 300);
      fresh.advanceTarget(1 / 30, 100, 300);
    }
    fresh.delete();
    return { made, reset, differ, log: ctl.log.length };
  });
  check(again.made === '' && again.reset === '' && again.differ === 0 && again.log === 1,
    'walk mode started over is a fresh controller (the same poses bit for bit)', JSON.stringify(again));
  // The advance's cost in the page (printed, not asserted): 240 steps of 1/60 s toward a point.
  const cost = await page.evaluate(() => {
    const w = window.gmi.walk.state.ctl.w, t = performance.now();
    for (let k = 0; k < 240; ++k) w.advanceTarget(1 / 60, 300 * Math.cos(k / 40), 300 * Math.sin(k / 40));
    return (performance.now() - t) / 240;
  });
  console.log(`walk advance in WebAssembly: ${(1000 * cost).toFixed(1)} us per advance (240 advances at 60 fps, a target circling)`);
  check(hs.nan === false && hs.refused.includes('not finite') && hs.t1 === hs.t0 && hs.ok === true && hs.after === '' &&
    near(hs.t2 - hs.t0, 0.1, 1e-9) && hs.finite,
    'the walk controller takes a heading and speed, and refuses a NaN control with its message, the state kept', hs.refused);
}

// The style slider (issue 30) on a 3-axis model built here: three normal and three active walks,
// forward and left measured, energy declared per group (0.5, 1), as examples/walk-energy.toml.
// It shows one style slider with the axis's bounds (the control sliders and the pad keep forward
// and left); moving it changes the motion, which is the native synthesis at the page's control.
async function styleSlider(page, dir) {
  const takes = ['walk_normal_007', 'walk-turn-left_normal_006', 'walk-turn-left_normal_024', 'walk_active_003',
    'walk-turn-left_active_006', 'walk-turn-left_active_002'];
  let toml = 'name = "walk-energy"\n[control]\naxes = ["forward", "left", "energy"]\nunits = ["cm", "cm", ""]\n' +
    'extractor = "root-displacement"\ndeclared = ["energy"]\n[alignment]\ngait = true\n[variogram]\np = "1.5"\n';
  for (const t of takes) toml += `[[clip]]\nname = "${t}"\nfile = ${JSON.stringify(path.resolve(args['walk-data'], `dataset-2_${t}.bvh`))}\n`;
  toml += '[[group]]\nclips = ["*_normal_*"]\ndeclared = { energy = 0.5 }\n[[group]]\nclips = ["*_active_*"]\ndeclared = { energy = 1 }\n';
  writeFileSync(path.join(dir, 'walk-energy.toml'), toml);
  const modelPath = path.join(dir, 'walk-energy.gmi');
  execFileSync(args.gmi, ['build', path.join(dir, 'walk-energy.toml'), '-q', '-o', modelPath]);
  await page.setInputFiles('#open', modelPath);
  await page.waitForFunction(() => window.gmi.state.source === 'walk-energy.gmi');
  await page.evaluate(() => window.gmi.showFrame(Math.floor(window.gmi.state.motion.frames / 2)));
  const st = await page.evaluate(() => ({
    style: [...document.querySelectorAll('#style-sliders input')].map((i) => ({ axis: Number(i.dataset.axis), min: Number(i.min), max: Number(i.max),
      label: i.parentElement.querySelector('span').textContent })),
    bounds: [...document.querySelectorAll('#style-sliders .bounds span')].map((e) => e.textContent),
    measured: [...document.querySelectorAll('#sliders input')].map((i) => Number(i.dataset.axis)),
    shown: !document.getElementById('style-box').hidden, pad: document.getElementById('pad-axes').textContent,
    picker: !document.getElementById('pad-axis-pick').hidden, model: window.gmi.state.model, drawn: window.gmi.drawnPose(),
  }));
  const m = st.model, s0 = st.style[0];
  check(m.dimension === 3 && m.measured_axes === 2 && st.shown && st.style.length === 1 && s0.axis === 2 && s0.label === 'energy' &&
    s0.min === m.lower[2] && s0.max === m.upper[2] && st.bounds.length === 2,
  'a model with a declared axis shows one style slider with its bounds', JSON.stringify({ style: st.style, bounds: st.bounds }));
  check(st.measured.join() === '0,1' && st.pad === 'forward × left' && !st.picker, 'the control sliders and the pad keep the measured axes',
    `sliders ${st.measured.join()}, pad ${st.pad}`);
  if (st.style.length !== 1) return;
  const value = m.lower[2] + 0.8 * (m.upper[2] - m.lower[2]);
  await page.locator('#style-sliders input').fill(String(value));
  await page.waitForFunction(() => window.gmi.idle());
  const after = await page.evaluate(() => {
    const s = window.gmi.state;
    return { control: s.control.slice(), drawn: window.gmi.drawnPose(), frames: s.motion.frames, rho: s.motion.rho, positions: Array.from(s.motion.positionsFlat) };
  });
  let moved = 0;
  for (let k = 0; k < st.drawn.length; ++k) moved = Math.max(moved, Math.abs(st.drawn[k] - after.drawn[k]));
  check(near(after.control[2], value, (m.upper[2] - m.lower[2]) / 500) && moved > 1, 'the style slider sets energy and changes the motion',
    `energy ${after.control[2].toFixed(3)}, largest joint move ${moved.toFixed(2)} cm`);
  const [frames, rho, ...native] = execFileSync(args.reference, [modelPath], { input: after.control.map((x) => x.toPrecision(17)).join(',') + '\n', maxBuffer: 1 << 26 })
    .toString().trim().split(' ').map(Number);
  let worst = 0;
  for (let k = 0; k < native.length; ++k) worst = Math.max(worst, Math.abs(native[k] - after.positions[k]));
  check(frames === after.frames && native.length === after.positions.length && worst <= 1e-4 && Math.abs(rho - after.rho) <= 1e-9,
    'the styled motion is the native synthesis at the page\'s control', `largest joint difference ${worst.toExponential(2)}, rho ${after.rho.toFixed(4)}`);
  // Walking with a style: the toggle is offered for the 3-axis model; the binding's controller
  // takes the declared energy (Steer::set_declared); two walks at the two styles' energies part;
  // each is the native controller's for the same log (--steer-reference).
  const offered = await page.isVisible('#walk');
  const walks = await page.evaluate(([lo, hi]) => {
    const rt = window.gmi.runtime(), c = window.gmi.state.control;
    const out = [];
    for (const e of [lo, hi]) {
      const w = new rt.module.Walk();
      const made = w.create(rt.rt, 0, 0, 0, c[0], c[1]);
      const declared = made === '' ? w.setDeclared([e]) : made;
      const log = [`start 0 0 0 ${c[0].toPrecision(17)} ${c[1].toPrecision(17)}`, `d ${e.toPrecision(17)}`];
      const p = [];
      let ok = made === '' && declared === '';
      for (let k = 0; ok && k < 90; ++k) {
        ok = w.advanceTarget(1 / 30, 60, 600);
        log.push(`t ${(1 / 30).toPrecision(17)} 60 600`);
        p.push(Array.from(w.positions()));
      }
      w.delete();
      out.push({ made, declared, ok, log: log.join('\n') + '\n', p });
    }
    return out;
  }, [m.lower[2], m.upper[2]]);
  let part = 0;
  if (walks[0].ok && walks[1].ok) {
    for (let k = 0; k < walks[0].p.length; ++k)
      for (let i = 0; i < walks[0].p[k].length; ++i) part = Math.max(part, Math.abs(walks[0].p[k][i] - walks[1].p[k][i]));
  }
  check(offered && walks.every((w) => w.ok) && part > 1, 'a model with a declared style walks, the energy changing the walk',
    `${walks.map((w) => w.made || w.declared || 'ok').join(', ')}; the two styles' walks part by up to ${part.toFixed(1)} cm over 3 s`);
  if (args['steer-reference'] && walks.every((w) => w.ok)) {
    let worst2 = 0, same = true;
    for (const w of walks) {
      const native = execFileSync(args['steer-reference'], [modelPath], { input: w.log, maxBuffer: 1 << 26 })
        .toString().trim().split('\n').map((l) => l.split(' ').map(Number));
      same = same && native.length === w.p.length;
      for (let k = 0; same && k < native.length; ++k) {
        const [, , ...q] = native[k];
        for (let i = 0; i < q.length; ++i) worst2 = Math.max(worst2, Math.abs(q[i] - w.p[k][i]));
      }
    }
    check(same && worst2 <= 1e-4, 'the styled walk is the native controller\'s with the same declared energy',
      `largest joint difference ${worst2.toExponential(2)} cm`);
  }
}

let server = null;
const userData = mkdtempSync(path.join(tmpdir(), 'gmi-e2e-chromium-'));
let context;
try {
  context = await chromium.launchPersistentContext(userData, {
    executablePath: args.chromium, headless: true, acceptDownloads: true,
    viewport: { width: 1280, height: 800 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader'],
  });
  const page = context.pages()[0] ?? await context.newPage();
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(String(e)));
  page.on('console', (m) => { if (m.type() === 'error') pageErrors.push(m.text()); });
  // Every answer the page got: none may be an error (a missing favicon was a 404 on every load).
  const failed = [];
  page.on('response', (r) => { if (r.status() >= 400) failed.push(`${r.status()} ${r.url()}`); });
  // Nothing but the server: any other request (a CDN) is refused and counted.
  const foreign = [];
  const allowed = [staticServer.url];  // the servers this test started
  await page.route('**/*', (route) => {
    const u = route.request().url();
    if (allowed.some((a) => u.startsWith(a)) || u.startsWith('blob:') || u.startsWith('data:')) return route.continue();
    foreign.push(u);
    return route.abort();
  });

  // ---- No gmi serve: the page on a static file server.
  await page.goto(staticServer.url);
  await page.evaluate(() => window.gmi.ready);
  // Paused: software WebGL playing back holds the page's thread (and so every check) up.
  await page.evaluate(() => window.gmi.setPlaying(false));
  const sm = await page.evaluate(() => ({ model: window.gmi.state.model, source: window.gmi.state.source, motion: !!window.gmi.state.motion }));
  check(sm.model && sm.source === 'api/model.gmi' && sm.motion, 'without a server: the page opens api/model.gmi and synthesizes',
    sm.model ? `${sm.model.samples} samples from ${sm.source}` : 'no model');
  // A model without gait windows (the reach): no walk mode offered, and the controller refuses it by name.
  const noWalk = await page.evaluate(() => ({ hidden: document.getElementById('walk-box').hidden, message: window.gmi.walk.refusal() }));
  check(noWalk.hidden && noWalk.message.startsWith(`steer: model '${sm.model.name}' has no gait windows`),
    'a model without gait windows offers no walk mode; the controller refuses it by name', noWalk.message);
  const weight = pageWeight(args.page);
  console.log(`page weight: ${(weight.total / 1024).toFixed(0)} KiB (` +
    Object.entries(weight.parts).map(([f, n]) => `${f} ${(n / 1024).toFixed(1)}`).join(', ') + ')');

  // Random controls within the bounds (a fixed seed): the page's motion is the native runtime's.
  const nControls = Number(args.controls ?? 20);
  let seed = 27;
  const random = () => { seed = (seed * 1103515245 + 12345) % 2147483648; return seed / 2147483648; };
  const controls = [];
  for (let k = 0; k < nControls; ++k) controls.push(sm.model.lower.map((lo, d) => lo + random() * (sm.model.upper[d] - lo)));
  const paged = await page.evaluate((cs) => cs.map((c) => {
    const m = window.gmi.synthesize(c);
    return { frames: m.frames, rho: m.rho, positions: Array.from(m.positionsFlat) };
  }), controls);
  const native = execFileSync(args.reference, [args.model], { maxBuffer: 1 << 28, input: controls.map((c) => c.map((x) => x.toPrecision(17)).join(',')).join('\n') + '\n' })
    .toString().trim().split('\n').map((l) => l.split(' ').map(Number));
  let worstP = 0, worstRho = 0, sameFrames = native.length === controls.length;
  for (let k = 0; k < controls.length && sameFrames; ++k) {
    const [frames, rho, ...pos] = native[k];
    if (frames !== paged[k].frames || pos.length !== paged[k].positions.length) { sameFrames = false; break; }
    worstRho = Math.max(worstRho, Math.abs(rho - paged[k].rho));
    for (let i = 0; i < pos.length; ++i) worstP = Math.max(worstP, Math.abs(pos[i] - paged[k].positions[i]));
  }
  check(sameFrames && worstP <= 1e-4 && worstRho <= 1e-9, `the page's motion is the native runtime's for ${controls.length} random controls`,
    `largest joint difference ${worstP.toExponential(2)}, rho ${worstRho.toExponential(2)}`);

  // The expected error beside rho: the page's (WebAssembly, the model's ErrorModel) is the native
  // runtime's for the same controls, and the panel shows the last one.
  const pagedExpected = await page.evaluate((cs) => cs.map((c) => {
    const x = window.gmi.synthesize(c).expected;
    return x ? [...x.pose, ...(x.control ?? [NaN, NaN, NaN])] : null;
  }), controls);
  const nativeExpected = execFileSync(args.reference, ['--expected', args.model], { input: controls.map((c) => c.map((x) => x.toPrecision(17)).join(',')).join('\n') + '\n' })
    .toString().trim().split('\n').map((l) => l.split(' ').map(Number));
  let worstExpected = 0, worstControl = 0, expectedOk = nativeExpected.length === controls.length && pagedExpected.every((x) => x && x.length === 6);
  for (let k = 0; k < controls.length && expectedOk; ++k)
    for (let i = 0; i < 6; ++i) {
      const a = nativeExpected[k][i], b = pagedExpected[k][i];
      if (Number.isNaN(a) !== Number.isNaN(b) || (i === 0 && !(a > 0))) expectedOk = false;
      else if (!Number.isNaN(a) && i < 3) worstExpected = Math.max(worstExpected, Math.abs(a - b) / Math.max(1e-300, Math.abs(a)));
      else if (!Number.isNaN(a)) worstControl = Math.max(worstControl, Math.abs(a - b));
    }
  // The pose's from the weights alone: to 1e-9 of itself. The control's has its seen part
  // measured on the motion, which the page has to the joints' 1e-4 above: within twice that
  // (the effector's distance from a target that moves with it).
  check(expectedOk && worstExpected <= 1e-9 && worstControl <= 2e-4, `the page's expected error is the native runtime's for ${controls.length} random controls`,
    `largest relative difference of the pose's ${worstExpected.toExponential(2)}, of the control's (measured on the motion) ${worstControl.toExponential(2)} file units`);

  // The WebAssembly synthesis time per frame (the whole motion, weights and rho, copied out).
  const timing = await page.evaluate((cs) => {
    let frames = 0;
    const t0 = performance.now();
    for (let r = 0; r < 10; ++r) for (const c of cs) frames += window.gmi.synthesize(c).frames;
    const ms = performance.now() - t0;
    return { ms, frames, motions: 10 * cs.length };
  }, controls);
  console.log(`WebAssembly synthesis: ${(timing.ms / timing.motions).toFixed(3)} ms per motion, ` +
    `${(1000 * timing.ms / timing.frames).toFixed(2)} us per frame (${timing.motions} motions, N = ${sm.model.samples})`);
  process.stdout.write(execFileSync(args.reference, ['--time', args.model],
    { input: controls.map((c) => c.map((x) => x.toPrecision(17)).join(',')).join('\n') + '\n' }));

  // The character: api/character.glb (gmi character's file, the generated body), drawn on the
  // runtime's pose, visible; the skeleton still there behind a toggle.
  const ch = await page.evaluate(() => window.gmi.characterPose());
  check(ch && ch.source === 'api/character.glb' && ch.matched === sm.model.skeleton.joints.length && ch.visible && !ch.skeletonVisible,
    'without a server: the page draws api/character.glb, every joint matched, the skeleton hidden',
    ch ? `${ch.matched} of ${sm.model.skeleton.joints.length} joints, ${ch.unitsPerMetre} units per metre, materials ${ch.materials}` : 'no character');
  const chAgree = await characterAgrees(page, [0, 0.5, 0.8, 1]);
  check(chAgree.relative <= 1e-5, 'the character\'s bones are the runtime\'s joints (4 frames)',
    `largest distance ${chAgree.worst.toExponential(2)} = ${chAgree.relative.toExponential(2)} of the body height`);
  // (Its pixels and the skeleton toggle are checked on Blender's mesh below: each screenshot or
  // click costs the software renderer a second or two.)

  // A .glb that is no glTF, and one whose bones are no joint of the model: refused with one line,
  // the character drawn stays and the page keeps synthesizing.
  for (const [file, expect] of [['bad.glb', 'bad.glb: not a glTF character: '], ...(args['gltf-fixtures'] ? [['leg.glb', 'leg.glb: none of its skin\'s bones is named like a joint of the model']] : [])]) {
    await page.evaluate(async (f) => {
      const bytes = await (await fetch(f)).arrayBuffer();
      const dt = new DataTransfer();
      dt.items.add(new File([bytes], f));
      document.body.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
    }, file);
    await page.waitForFunction(() => !document.getElementById('error').hidden);
    const bad = await page.evaluate(() => ({ error: document.getElementById('error').textContent, ch: window.gmi.characterPose() }));
    check(bad.error.startsWith(expect) && !bad.error.includes('\n') && bad.ch && bad.ch.source === 'api/character.glb',
      `a dropped ${file} is refused with one line, the character kept`, bad.error);
  }
  const before = await page.evaluate(() => window.gmi.state.requests);
  await page.locator('#sliders input[data-axis="0"]').fill(String(sm.model.lower[0] + 0.3 * (sm.model.upper[0] - sm.model.lower[0])));
  await page.waitForFunction(() => window.gmi.idle());
  const after = await page.evaluate(() => ({ requests: window.gmi.state.requests, error: !document.getElementById('error').hidden }));
  const afterAgree = await characterAgrees(page, [0.8]);
  check(after.requests > before && !after.error && afterAgree.relative <= 1e-5, 'after a refused .glb the page synthesizes and the character follows',
    `${after.requests - before} syntheses, bones ${afterAgree.relative.toExponential(2)} of the height`);

  // ?model=URL, the file picker, a dropped file; a file that is no model leaves the open one.
  // With ?character= a file that is not there: one line, the skeleton drawn.
  await page.goto(staticServer.url + '?model=other.gmi&character=missing.glb');
  await page.evaluate(() => window.gmi.ready);
  await page.evaluate(() => window.gmi.setPlaying(false));
  const other = await page.evaluate(() => ({ samples: window.gmi.state.model.samples, source: window.gmi.state.source }));
  check(other.samples === 6 && other.source === 'other.gmi', '?model=URL opens that model', JSON.stringify(other));
  const missing = await page.evaluate(() => ({ error: document.getElementById('error').textContent, ch: window.gmi.characterPose(),
    skeleton: window.gmi.skeletonVisible(), motion: !!window.gmi.state.motion }));
  check(missing.error.startsWith('missing.glb: 404') && !missing.ch && missing.skeleton && missing.motion,
    '?character= a missing file: one line, the skeleton drawn', missing.error);
  // The one failed request and the browser's line about it are this check's own.
  const f404 = failed.indexOf(`404 ${staticServer.url}missing.glb`);
  const e404 = pageErrors.findIndex((e) => e.includes('status of 404'));
  check(f404 >= 0 && e404 >= 0, 'the missing character was asked for (404)', failed.concat(pageErrors).join(' | '));
  if (f404 >= 0) failed.splice(f404, 1);
  if (e404 >= 0) pageErrors.splice(e404, 1);
  await page.setInputFiles('#open', args.model);
  await page.waitForFunction(() => window.gmi.state.source === 'reach.gmi');
  const picked = await page.evaluate(() => ({ samples: window.gmi.state.model.samples, frames: window.gmi.state.motion.frames }));
  check(picked.samples === sm.model.samples && picked.frames > 0, 'the file picker opens a model', JSON.stringify(picked));
  await page.evaluate(async () => {
    const bytes = await (await fetch('other.gmi')).arrayBuffer();
    const dt = new DataTransfer();
    dt.items.add(new File([bytes], 'dropped.gmi'));
    document.body.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  });
  await page.waitForFunction(() => window.gmi.state.source === 'dropped.gmi');
  const dropped = await page.evaluate(() => window.gmi.state.model.samples);
  check(dropped === 6, 'a model dropped on the page opens', `${dropped} samples`);
  await page.setInputFiles('#open', { name: 'not-a-model.gmi', mimeType: 'application/octet-stream', buffer: Buffer.from('GMIMODEL but not one') });
  await page.waitForFunction(() => !document.getElementById('error').hidden);
  const refused = await page.evaluate(() => ({ error: document.getElementById('error').textContent, samples: window.gmi.state.model.samples, source: window.gmi.state.source }));
  check(refused.samples === 6 && refused.source === 'dropped.gmi' && refused.error.startsWith('not-a-model.gmi: '),
    'a file that is no model is refused with its message, the open model kept', refused.error);
  // A model on Blender's skinned fixture (cm; its glTF in metres), dropped, then its character
  // (gmi character's file) dropped: Blender's mesh, 100 model units per metre, on the runtime's
  // joints.
  if (args['gltf-fixtures']) {
    for (const f of ['skinned.gmi', 'skinned.glb']) {
      await page.evaluate(async (name) => {
        const bytes = await (await fetch(name)).arrayBuffer();
        const dt = new DataTransfer();
        dt.items.add(new File([bytes], name));
        document.body.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
      }, f);
      await page.waitForFunction((name) => window.gmi.state.source === name || window.gmi.characterPose()?.source === name, f);
    }
    const sk = await page.evaluate(() => window.gmi.characterPose());
    check(sk && sk.matched === 4 && sk.materials.includes('Skin') && near(sk.unitsPerMetre, 100, 1e-4),
      'the skinned fixture\'s model draws Blender\'s mesh (material Skin), at 100 cm per metre',
      sk ? `${sk.matched} joints, materials ${sk.materials}, ${sk.unitsPerMetre} units per metre` : 'no character');
    const skAgree = await characterAgrees(page, [0, 0.25, 0.5, 0.75, 1]);
    check(skAgree.relative <= 1e-5, 'Blender\'s bones are the runtime\'s joints (5 frames)',
      `largest distance ${skAgree.worst.toExponential(2)} cm = ${skAgree.relative.toExponential(2)} of the body height`);
    await page.evaluate(() => window.gmi.showFrame(Math.round(0.5 * (window.gmi.state.motion.frames - 1))));
    const skPx = await meshPixels(page, args['character-screenshot']);
    check(skPx.share >= 0.05, 'Blender\'s mesh is drawn where its joints are',
      `${(100 * skPx.share).toFixed(1)}% of the ${skPx.box.width} x ${skPx.box.height} px around the joints change with the mesh`);
    await page.locator('#show-skeleton').check();
    const both = await page.evaluate(() => window.gmi.characterPose());
    check(both.visible && both.skeletonVisible, 'the skeleton toggle draws the skeleton with the mesh');
  }
  check(pageErrors.length === 0 && failed.length === 0, 'without a server: no error in the page, no failed request',
    pageErrors.concat(failed).join(' | '));
  pageErrors.length = 0;
  await staticServer.close();

  // ---- gmi serve: the same page, the served model from api/model.gmi.
  server = await startServer(args.gmi, args.model, ['--static', args.page]);
  allowed.push(server.url);
  await page.goto(server.url);
  await page.evaluate(() => window.gmi.ready);
  const model = await page.evaluate(() => window.gmi.state.model);
  check(model && model.samples > 0, 'page loaded the model', `${model.samples} samples, axes ${model.axes.join(', ')}`);
  check(typeof model.p === 'number' && model.p > 0 && model.p <= 2, 'the API gives p as a number', JSON.stringify(model.p));
  // gmi serve's character: the bytes `gmi character` writes, drawn on the runtime's joints.
  const served = Buffer.from(await (await fetch(server.url + 'api/character.glb')).arrayBuffer());
  check(served.equals(readFileSync(path.join(staticDir, 'api', 'character.glb'))), 'gmi serve\'s api/character.glb is gmi character\'s file', `${served.length} bytes`);
  const sch = await page.evaluate(() => window.gmi.characterPose());
  const schAgree = await characterAgrees(page, [0.8]);
  check(sch && sch.source === 'api/character.glb' && sch.matched === model.skeleton.joints.length && schAgree.relative <= 1e-5,
    'under gmi serve the page draws its character on the runtime\'s joints', `${schAgree.relative.toExponential(2)} of the height`);
  const webgl = await page.evaluate(() => !!document.querySelector('#view canvas').getContext('webgl2'));
  check(webgl, 'WebGL canvas');
  // Paused at 80% of the motion (the reach is under way; frame 0 is the same standing pose for
  // every control). A new motion keeps the phase.
  await page.evaluate(() => { window.gmi.setPlaying(false); window.gmi.showFrame(Math.round(0.8 * (window.gmi.state.motion.frames - 1))); });

  // Software WebGL's planar shadows (docs/serve.md): the canvas as the page draws it equals the
  // scene drawn the way they replace (a Lambert floor receiving the one-tap shadow map) but for the
  // shadows' edges, and the shadows are there (the floor's shadowed colour on the canvas).
  const planarHook = await page.evaluate(() => window.gmi.software && typeof window.gmi.shadowMapReference === 'function');
  if (!planarHook && await page.evaluate(() => window.gmi.software))
    check(false, 'software WebGL: the page draws planar shadows', 'it has no shadowMapReference hook (a page from before them)');
  if (planarHook) {
    const clip = await page.evaluate(() => { const r = document.querySelector('#view canvas').getBoundingClientRect(); return { x: r.left, y: r.top, width: r.width, height: Math.min(r.height, 720) }; });
    const shot = async () => { await page.waitForFunction(() => window.gmi.idle() && window.gmi.state.draws > 0); await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)))); return (await page.screenshot({ clip })).toString('base64'); };
    const colours = await page.evaluate(() => window.gmi.shadowMapReference(true));
    const reference = await shot();
    await page.evaluate(() => window.gmi.shadowMapReference(false));
    const planar = await shot();
    const px = await page.evaluate(async ([a, b, c]) => {
      const pixels = async (b64) => {
        const img = await createImageBitmap(await (await fetch('data:image/png;base64,' + b64)).blob());
        const ctx = new OffscreenCanvas(img.width, img.height).getContext('2d');
        ctx.drawImage(img, 0, 0);
        return ctx.getImageData(0, 0, img.width, img.height).data;
      };
      const pa = await pixels(a), pb = await pixels(b);
      const is = (p, i, hex) => Math.abs(p[i] - (hex >> 16)) <= 2 && Math.abs(p[i + 1] - ((hex >> 8) & 255)) <= 2 && Math.abs(p[i + 2] - (hex & 255)) <= 2;
      let differ = 0, shadowRef = 0, shadowPlanar = 0, litRef = 0, litPlanar = 0;
      for (let i = 0; i < pa.length; i += 4) {
        if (Math.abs(pa[i] - pb[i]) > 24 || Math.abs(pa[i + 1] - pb[i + 1]) > 24 || Math.abs(pa[i + 2] - pb[i + 2]) > 24) differ++;
        shadowRef += is(pa, i, c.shadowed); shadowPlanar += is(pb, i, c.shadowed);
        litRef += is(pa, i, c.lit); litPlanar += is(pb, i, c.lit);
      }
      return { pixels: pa.length / 4, differ, shadowRef, shadowPlanar, litRef, litPlanar };
    }, [reference, planar, colours]);
    check(px.shadowRef > 200 && px.litRef > px.pixels / 4 && px.differ <= 0.15 * px.shadowRef &&
      Math.abs(px.shadowPlanar - px.shadowRef) <= 0.15 * px.shadowRef && Math.abs(px.litPlanar - px.litRef) <= 0.15 * px.shadowRef,
    'software WebGL: the planar shadows draw what the shadow map drew but for its edges',
      `${px.differ} of ${px.pixels} canvas pixels differ; shadowed floor ${px.shadowPlanar} px (shadow map ${px.shadowRef}), ` +
      `lit floor ${px.litPlanar} (${px.litRef}); colours #${colours.lit.toString(16)}, #${colours.shadowed.toString(16)}`);
  }

  // The pose drawn (joint spheres, scene coordinates) and the page's state.
  const snapshot = () => page.evaluate(() => {
    const s = window.gmi.state;
    return { control: s.control.slice(), frame: s.frame, rho: s.motion.rho, rhoText: document.getElementById('rho').textContent,
      level: document.getElementById('rho').dataset.level, drawn: window.gmi.drawnPose(), frames: s.motion.frames };
  });
  const waitIdle = () => page.waitForFunction(() => window.gmi.idle());

  // The page shows what the API says for its control vector.
  async function agreesWithApi(label, snap) {
    const r = await post(server.url + 'api/synthesize', { control: snap.control });
    check(r.status === 200, `${label}: API answers for the page's control`, JSON.stringify(snap.control));
    // The page computes rho itself (WebAssembly): the native runtime's within 1e-9.
    check(near(snap.rho, r.json.rho, 1e-9) && snap.rhoText === r.json.rho.toFixed(3), `${label}: rho is the API's`,
      `${snap.rhoText} vs ${r.json.rho}`);
    const api = r.json.positions[snap.frame];
    let worst = 0;
    for (let k = 0; k < api.length; ++k) worst = Math.max(worst, Math.abs(api[k] - snap.drawn[k]));
    check(snap.frames === r.json.frames && worst < 1e-3, `${label}: the drawn pose is the API's`,
      `frame ${snap.frame}, largest joint difference ${worst.toExponential(2)}`);
    return r.json;
  }

  const start = await snapshot();
  const startApi = await agreesWithApi('start', start);

  // The reach target's marker: where the API says the control asks the hand to go; measured like
  // the end-effector extractor (turn from +Z toward +X about the body root's frame-0 position,
  // height up) it is the control.
  const marked = await page.evaluate(() => window.gmi.markedTarget());
  const tApi = startApi.target;
  // The page computes the target itself; the API's is rounded to 1e-3.
  check(Array.isArray(tApi) && marked && marked.every((x, k) => near(x, tApi[k], 5e-4 + 1e-9)),
    'the reach target is marked where the API says', JSON.stringify(marked));
  if (Array.isArray(tApi)) {
    const root0 = startApi.positions[0].slice(3 * model.skeleton.body_root, 3 * model.skeleton.body_root + 3);
    const turn = Math.atan2(tApi[0] - root0[0], tApi[2] - root0[2]) * 180 / Math.PI;
    check(near(turn, start.control[0], 0.05) && near(tApi[1], start.control[1], 2e-3),
      'the target is at the control\'s turn and height', `turn ${turn.toFixed(3)} vs ${start.control[0]}, height ${tApi[1]} vs ${start.control[1]}`);
  }

  // A slider: the first axis to 15% of its range.
  const target = model.lower[0] + 0.15 * (model.upper[0] - model.lower[0]);
  await page.locator('#sliders input[data-axis="0"]').fill(String(target));
  await waitIdle();
  const slid = await snapshot();
  check(near(slid.control[0], target, (model.upper[0] - model.lower[0]) / 500), 'slider sets the control', `${slid.control[0]}`);
  check(slid.rho !== start.rho, 'rho changes with the slider', `${start.rho.toFixed(4)} -> ${slid.rho.toFixed(4)}`);
  // The expected error beside rho: the panel shows the motion's pose figure, and it moves too.
  const shown = await page.evaluate(() => ({ text: document.getElementById('expected-error').textContent,
    note: document.getElementById('expected-note').textContent,
    pose: window.gmi.state.motion.expected?.pose, measured: window.gmi.state.motion.expected?.measured,
    whole: window.gmi.state.motion.expected?.measured_whole }));
  check(shown.pose && shown.text.startsWith(Number(shown.pose[0].toPrecision(3)).toString() + ' (80%: '),
    'the panel shows the expected error', JSON.stringify(shown));
  // With an extractor, the note carries the control's miss measured on the motion.
  if (model.measured_axes > 0)
    check(typeof shown.measured === 'number' && shown.measured >= 0 &&
      shown.note.includes((shown.whole ? '' : 'miss ') + Number(shown.measured.toPrecision(3)).toString()),
    'the panel shows the control miss measured on the motion', JSON.stringify(shown));
  let moved = 0;
  for (let k = 0; k < start.drawn.length; ++k) moved = Math.max(moved, Math.abs(start.drawn[k] - slid.drawn[k]));
  check(moved > 1, 'the pose changes with the slider', `largest joint move ${moved.toFixed(2)}`);
  await agreesWithApi('slider', slid);

  // Drag on the pad from near one corner to the middle of the opposite side.
  await page.locator('#pad').scrollIntoViewIfNeeded();
  let box = await page.locator('#pad').boundingBox();
  const from = [box.x + 0.2 * box.width, box.y + 0.8 * box.height];
  const to = [box.x + 0.75 * box.width, box.y + 0.3 * box.height];
  await page.mouse.move(...from);
  await page.mouse.down();
  await page.mouse.move(...to, { steps: 6 });
  await page.mouse.up();
  await waitIdle();
  const dragged = await snapshot();
  const expected = await page.evaluate(([x, y]) => window.gmi.padToControl(x, y),
    [(to[0] - box.x) * 300 / box.width, (to[1] - box.y) * 300 / box.height]);
  const tolX = (model.upper[0] - model.lower[0]) / 150, tolY = (model.upper[1] - model.lower[1]) / 150;
  check(near(dragged.control[0], expected[0], tolX) && near(dragged.control[1], expected[1], tolY),
    'the pad drag sets both axes', `${dragged.control.map((x) => x.toFixed(2))} vs ${expected.map((x) => x.toFixed(2))}`);
  check(dragged.rho !== slid.rho, 'rho changes with the drag', `${slid.rho.toFixed(4)} -> ${dragged.rho.toFixed(4)}`);
  await agreesWithApi('pad', dragged);
  const dragLatencies = await page.evaluate(() => window.gmi.state.latencies.slice());
  check(dragLatencies.length >= 2, 'the drag re-synthesized live', `${dragLatencies.length} poses during the drag`);

  // The reliability map under the pad: rho at the samples is 1 (bright), the map is not flat.
  const map = await page.evaluate(() => window.gmi.state.grid && {
    min: Math.min(...window.gmi.state.grid.rhoFlat), max: Math.max(...window.gmi.state.grid.rhoFlat),
    rho: Array.from(window.gmi.state.grid.rhoFlat), fixed: Array.from(window.gmi.state.grid.fixed ?? []), ms: window.gmi.state.gridMs });
  check(map && map.max > map.min && map.max <= 1 && map.min >= 0, 'reliability map drawn', map ? `rho ${map.min.toFixed(3)}..${map.max.toFixed(3)}, ${map.ms.toFixed(1)} ms` : 'none');
  if (map) {  // the page's map (WebAssembly, one thread) is the API's (rounded to 1e-4 there)
    const g = await post(server.url + 'api/grid', { axis_x: 0, axis_y: 1, fixed: map.fixed, nx: 64, ny: 64 });
    let worst = 0;
    g.json.rho.flat().forEach((x, k) => { worst = Math.max(worst, Math.abs(x - map.rho[k])); });
    check(g.status === 200 && map.rho.length === 64 * 64 && worst <= 5e-5 + 1e-9, 'the reliability map is the API\'s', `largest rho difference ${worst.toExponential(2)}`);
  }

  // Low rho is flagged: far outside the samples (extrapolation allowed through the API only) is
  // not reachable from the page; the warning level follows rho's thresholds.
  check(['good', 'fair', 'low'].includes(dragged.level), 'rho has a level colour', dragged.level);

  // BVH download: parsed, and the same text as the API's for the page's control.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download')]);
  const file = path.join(args.out, 'download.bvh');
  await download.saveAs(file);
  const text = readFileSync(file, 'utf8');
  const bvh = parseBvh(text);
  const api = await post(server.url + 'api/synthesize', { control: dragged.control, bvh: true });
  check(bvh.frames === api.json.frames && bvh.rows.length === bvh.frames && bvh.rows.every((r) => r.length === bvh.channels && r.every(Number.isFinite)),
    'downloaded BVH parses', `${bvh.joints} joints, ${bvh.channels} channels, ${bvh.frames} frames at ${(1 / bvh.frameTime).toFixed(0)} fps`);
  check(bvh.joints === model.skeleton.joints.length, 'BVH has the model skeleton');
  check(text === api.json.bvh, 'downloaded BVH is the API\'s for that control');

  // Playback: play advances frames, the scrub pauses and shows its frame.
  await page.evaluate(() => window.gmi.setPlaying(true));
  await page.waitForTimeout(300);
  const playing = await page.evaluate(() => window.gmi.state.frame);
  check(playing > 0, 'playback advances', `frame ${playing} after 0.3 s`);
  await page.locator('#scrub').fill('5');
  const scrubbed = await page.evaluate(() => ({ frame: window.gmi.state.frame, playing: window.gmi.state.playing }));
  check(scrubbed.frame === 5 && !scrubbed.playing, 'scrub pauses and shows its frame', JSON.stringify(scrubbed));

  // The nearest sample's motion, faded beside the synthesized one.
  await page.locator('#ghost').check();
  await page.waitForFunction(() => window.gmi.state.ghost.motion !== null);
  const ghost = await page.evaluate(() => window.gmi.state.ghost.sample);
  check(ghost >= 0, 'nearest sample drawn faded', model.sample_list[ghost]?.name);
  // Overlaid, not beside: the ghost's joints are the sample's own motion as the API gives it, on
  // the same floor origin as the synthesized one.
  const ghostNow = await page.evaluate(() => {
    const s = window.gmi.state, g = s.ghost.motion;
    return { pose: window.gmi.ghostPose(), frame: Math.round(s.frame * (g.frames - 1) / Math.max(1, s.motion.frames - 1)) };
  });
  const ghostApi = await post(server.url + 'api/synthesize', { control: model.sample_list[ghost].control });
  let ghostWorst = 0;
  for (let k = 0; k < ghostNow.pose.length; ++k)
    ghostWorst = Math.max(ghostWorst, Math.abs(ghostNow.pose[k] - ghostApi.json.positions[ghostNow.frame][k]));
  check(ghostNow.pose.length > 0 && ghostWorst < 1e-3, 'the nearest sample is overlaid on the synthesized motion',
    `largest joint difference from the sample's own motion ${ghostWorst.toExponential(2)}`);

  // Input-to-pose latency: discrete pad clicks along a diagonal, each waited for; with playback
  // paused (the pose is drawn once per input) and playing (rendering at the motion's frame rate
  // competes with the request; headless chromium renders WebGL in software on the CPU).
  async function measure(playing) {
    await page.locator('#pad').scrollIntoViewIfNeeded();
    box = await page.locator('#pad').boundingBox();
    await page.evaluate((on) => {
      const s = window.gmi.state;
      window.gmi.setPlaying(on);
      s.latencies.length = 0; s.synthMs.length = 0; s.dispatchMs.length = 0; s.superseded = 0; s.inputs = 0;
      // Chromium's own timing: each pointerdown's Event Timing entry (input delay to its handler,
      // and its duration to the next paint after it, 8 ms resolution, reported from 16 ms), the
      // main thread's long tasks (over 50 ms) and the animation frames' spacing.
      for (const o of window.__perfObservers ?? []) o.disconnect();
      const perf = window.__perf = { events: [], longTasks: [], frames: [], draws: s.draws };
      const ev = new PerformanceObserver((l) => {
        for (const e of l.getEntries()) if (e.name === 'pointerdown') perf.events.push([e.processingStart - e.startTime, e.duration]);
      });
      ev.observe({ type: 'event', durationThreshold: 16 });
      const lt = new PerformanceObserver((l) => { for (const e of l.getEntries()) perf.longTasks.push(e.duration); });
      lt.observe({ type: 'longtask' });
      window.__perfObservers = [ev, lt];
      let last = performance.now();
      const frame = (now) => { perf.frames.push(now - last); last = now; if (window.__perf === perf) requestAnimationFrame(frame); };
      requestAnimationFrame(frame);
    }, playing);
    for (let k = 0; k < moves; ++k) {
      const f = (k + 0.5) / moves;
      await page.mouse.click(box.x + (0.1 + 0.8 * f) * box.width, box.y + (0.15 + 0.7 * ((k * 7) % moves) / moves) * box.height);
      await waitIdle();
    }
    const st = await page.evaluate(() => {
      const s = window.gmi.state, perf = window.__perf;
      window.__perf = null;
      perf.draws = s.draws - perf.draws;
      return { lat: s.latencies.slice(), synth: s.synthMs.slice(), dispatch: s.dispatchMs.slice(), superseded: s.superseded, render: s.renderMs, inputs: s.inputs, perf };
    });
    const sorted = (a) => a.slice().sort((x, y) => x - y);
    const delay = sorted(st.perf.events.map((e) => e[0])), shown = sorted(st.perf.events.map((e) => e[1]));
    const frameGaps = sorted(st.perf.frames), longTasks = sorted(st.perf.longTasks);
    const fmt1 = (a, p) => (a.length ? percentile(a, p).toFixed(1) : '-');
    console.log(`chromium timing, playback ${playing ? 'on ' : 'off'}: ${st.perf.events.length} of ${moves} pointerdowns took 16 ms or more to the next paint ` +
      `(input delay p50 ${fmt1(delay, 0.5)}, event to next paint p50 ${fmt1(shown, 0.5)}, p90 ${fmt1(shown, 0.9)}); ` +
      `animation frames ${frameGaps.length}, interval p50 ${fmt1(frameGaps, 0.5)}, p90 ${fmt1(frameGaps, 0.9)}; ` +
      `long tasks ${longTasks.length}, p50 ${fmt1(longTasks, 0.5)}, max ${longTasks.length ? longTasks[longTasks.length - 1].toFixed(0) : '-'}`);
    const lat = st.lat.sort((a, b) => a - b), synthMs = st.synth.sort((a, b) => a - b), dispatch = st.dispatch.sort((a, b) => a - b);
    console.log(`latency input->pose (ms), ${lat.length} pad inputs, N = ${model.samples}, playback ${playing ? 'on ' : 'off'}: ` +
      `p50 ${percentile(lat, 0.5).toFixed(1)}, p90 ${percentile(lat, 0.9).toFixed(1)}, max ${lat[lat.length - 1].toFixed(1)}; ` +
      `synthesis p50 ${percentile(synthMs, 0.5).toFixed(2)}; event to handler p50 ${percentile(dispatch, 0.5).toFixed(1)}; last render call ${st.render.toFixed(1)}`);
    // Playing, an input's pose and the playback frame of the same animation frame are one draw, not two.
    if (playing) check(st.perf.draws <= st.perf.frames.length + 1, 'the scene is drawn at most once per animation frame while playing',
      `${st.perf.draws} draws in ${st.perf.frames.length} animation frames, ${lat.length} poses`);
    check(st.inputs === moves && lat.length + st.superseded === moves, `every pad input produced a pose or was superseded (playback ${playing ? 'on' : 'off'})`,
      `${lat.length} poses, ${st.superseded} superseded, ${st.inputs} inputs seen of ${moves} clicks`);
  }
  await measure(false);
  if (args['latency-playing'] === '1') await measure(true);

  await page.evaluate(() => { window.gmi.setPlaying(false); window.gmi.showFrame(Math.floor(window.gmi.state.motion.frames * 0.8)); });
  const shot = args.screenshot ?? path.join(args.out, 'gmi-serve.png');
  await page.screenshot({ path: shot });
  console.log(`screenshot: ${shot}`);
  check(pageErrors.length === 0, 'no errors in the page', pageErrors.join(' | '));
  check(failed.length === 0, 'no request of the page failed', failed.join(' '));
  // Headless chromium fetches no favicon, but a browser does, from /favicon.ico unless the page
  // names one: the page names an icon that needs no request.
  const icon = await page.evaluate(() => { const l = document.querySelector('link[rel~="icon"]'); return l ? l.href : null; });
  check(typeof icon === 'string' && icon.startsWith('data:'), 'the page names an icon that needs no request (no /favicon.ico 404)', String(icon));

  // A walking model: the camera follows the body root, which stays in view at every frame.
  if (args['walk-data']) {
    const dir = path.join(args.out, 'walk');
    mkdirSync(dir, { recursive: true });
    const takes = ['walk_normal_007', 'walk_normal_013', 'walk_normal_017', 'walk-turn-left_normal_006',
      'walk-turn-right_normal_013', 'walk-turn-left_normal_024'];
    let toml = 'name = "walk"\n[control]\naxes = ["forward", "left"]\nunits = ["cm", "cm"]\n' +
      'extractor = "root-displacement"\n[alignment]\ngait = true\n[variogram]\np = "1.5"\n';
    for (const t of takes) toml += `[[clip]]\nname = "${t}"\nfile = ${JSON.stringify(path.resolve(args['walk-data'], `dataset-2_${t}.bvh`))}\n`;
    writeFileSync(path.join(dir, 'walk.toml'), toml);
    execFileSync(args.gmi, ['build', path.join(dir, 'walk.toml'), '-q', '-o', path.join(dir, 'walk.gmi')]);
    const walkServer = await startServer(args.gmi, path.join(dir, 'walk.gmi'), ['--static', args.page]);
    allowed.push(walkServer.url);
    try {
      await page.goto(walkServer.url);
      await page.evaluate(() => window.gmi.ready);
      const frames = await page.evaluate(() => { window.gmi.setPlaying(false); return window.gmi.state.motion.frames; });
      // Every third frame in order and the last (one evaluate: no round trip per frame; each
      // frame drawn costs the software renderer, which the checks after it would wait for).
      const { out, worst, draws, shown } = await page.evaluate((n) => {
        let out = -1, worst = 0, shown = 0;
        const draws0 = window.gmi.state.draws;
        for (let f = 0; f < n; f = f + 3 < n || f === n - 1 ? f + 3 : n - 1) {
          window.gmi.showFrame(f);
          const [x, y] = window.gmi.projectJoint(window.gmi.state.model.skeleton.body_root);
          worst = Math.max(worst, Math.abs(x), Math.abs(y));
          if (out < 0 && (Math.abs(x) > 0.9 || Math.abs(y) > 0.9)) out = f;
          shown++;
        }
        return { out, worst, draws: window.gmi.state.draws - draws0, shown };
      }, frames);
      // The frames shown in one task are drawn by the next animation frame, once: none here.
      check(draws === 0, 'showing frames draws nothing until the next animation frame', `${draws} draws for ${shown} frames shown in one task`);
      const wch = await page.evaluate(() => window.gmi.characterPose());
      const wAgree = await characterAgrees(page, [0, 0.3, 0.6, 1]);
      check(wch && wch.matched === wAgree.joints && wAgree.relative <= 1e-5, 'the Bandai walk\'s generated body: every joint, on the runtime\'s joints (4 frames)',
        `${wch ? wch.matched : 0} of ${wAgree.joints} joints, largest distance ${wAgree.worst.toExponential(2)} = ${wAgree.relative.toExponential(2)} of the body height`);
      check(out < 0, 'the camera keeps the walking body root in view', `${frames} frames, largest |NDC| ${worst.toFixed(3)}${out >= 0 ? `, out of view from frame ${out}` : ''}`);
      const w = await page.evaluate(() => ({ marked: window.gmi.markedTarget(), target: window.gmi.state.motion.target }));
      check(w.target && w.marked && near(w.marked[0], w.target[0], 1e-6) && near(w.marked[2], w.target[2], 1e-6),
        'the walk\'s end point is marked', JSON.stringify(w.marked));
      await page.evaluate(() => window.gmi.showFrame(Math.floor(window.gmi.state.motion.frames * 0.8)));
      const walkShot = path.join(args.out, 'gmi-serve-walk.png');
      await page.screenshot({ path: walkShot });
      console.log(`screenshot: ${walkShot}`);
      await walkMode(page, path.join(dir, 'walk.gmi'));
      await styleSlider(page, dir);
    } finally {
      await walkServer.stop();
    }
    check(failed.length === 0 && pageErrors.length === 0, 'the walking page: no failed request, no error', failed.concat(pageErrors).join(' '));
  }
  check(foreign.length === 0, 'nothing requested outside the server', foreign.join(' '));
} catch (e) {
  check(false, 'browser test ran to the end', e.stack || String(e));
} finally {
  if (context) await context.close();
  rmSync(userData, { recursive: true, force: true });
  rmSync(staticDir, { recursive: true, force: true });
  await staticServer.close().catch(() => {});
  if (server) {
    const code = await server.stop();
    check(code === 0, 'gmi serve stops on SIGINT with exit code 0', String(code));
  } else {
    check(false, 'gmi serve started');
  }
}
console.log(failures ? `${failures} check(s) failed` : 'all checks passed');
process.exit(failures ? 1 : 0);
