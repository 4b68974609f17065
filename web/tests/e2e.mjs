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
// walks there and checks that the camera keeps the walking body root in view at every frame;
// saves screenshots. Exit 0 when every check holds.
//   node e2e.mjs --gmi GMI --model M.gmi --page DIR --chromium /usr/bin/chromium --out DIR
//                --reference gmi_page_reference [--controls 20]
//                [--screenshot FILE] [--latency-moves 30] [--latency-playing 1] [--walk-data DIR]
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
const staticServer = await startStatic(staticDir);

// Page weight: the module and the scripts the page loads.
function pageWeight(dir) {
  let total = 0;
  const parts = {};
  for (const f of ['gmi_runtime.wasm', 'gmi_runtime.mjs', 'app.js', 'runtime.js', 'grid_worker.js', 'index.html', 'style.css',
    'vendor/three.module.js', 'vendor/three.core.js', 'vendor/addons/controls/OrbitControls.js']) {
    const n = statSync(path.join(dir, f)).size;
    parts[f] = n;
    total += n;
  }
  return { total, parts };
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

  // ?model=URL, the file picker, a dropped file; a file that is no model leaves the open one.
  await page.goto(staticServer.url + '?model=other.gmi');
  await page.evaluate(() => window.gmi.ready);
  await page.evaluate(() => window.gmi.setPlaying(false));
  const other = await page.evaluate(() => ({ samples: window.gmi.state.model.samples, source: window.gmi.state.source }));
  check(other.samples === 6 && other.source === 'other.gmi', '?model=URL opens that model', JSON.stringify(other));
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
  const webgl = await page.evaluate(() => !!document.querySelector('#view canvas').getContext('webgl2'));
  check(webgl, 'WebGL canvas');
  // Paused at 80% of the motion (the reach is under way; frame 0 is the same standing pose for
  // every control). A new motion keeps the phase.
  await page.evaluate(() => { window.gmi.setPlaying(false); window.gmi.showFrame(Math.round(0.8 * (window.gmi.state.motion.frames - 1))); });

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
      check(out < 0, 'the camera keeps the walking body root in view', `${frames} frames, largest |NDC| ${worst.toFixed(3)}${out >= 0 ? `, out of view from frame ${out}` : ''}`);
      const w = await page.evaluate(() => ({ marked: window.gmi.markedTarget(), target: window.gmi.state.motion.target }));
      check(w.target && w.marked && near(w.marked[0], w.target[0], 1e-6) && near(w.marked[2], w.target[2], 1e-6),
        'the walk\'s end point is marked', JSON.stringify(w.marked));
      await page.evaluate(() => window.gmi.showFrame(Math.floor(window.gmi.state.motion.frames * 0.8)));
      const walkShot = path.join(args.out, 'gmi-serve-walk.png');
      await page.screenshot({ path: walkShot });
      console.log(`screenshot: ${walkShot}`);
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
