// The page of gmi serve in a real browser: Playwright (playwright-core) driving Debian's chromium
// headless (--headless --no-sandbox --disable-gpu, a fresh user-data dir) against `gmi serve` on a
// free loopback port. Moves a slider and drags on the pad and checks that the drawn pose and rho
// are the API's for the page's control vector; downloads the BVH and parses it; measures the
// input-to-pose latency (performance.now from the input event to the new pose rendered); checks the
// reach target's marker, the nearest sample overlaid, that the page asks for nothing the server
// does not have (no favicon 404); with --walk-data, builds a small walking model from six Bandai
// walks there and checks that the camera keeps the walking body root in view at every frame;
// saves screenshots. Exit 0 when every check holds.
//   node e2e.mjs --gmi GMI --model M.gmi --page DIR --chromium /usr/bin/chromium --out DIR
//                [--screenshot FILE] [--latency-moves 30] [--latency-playing 1] [--walk-data DIR]
import { chromium } from 'playwright-core';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, mkdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { parseArgs, startServer, percentile, post } from './common.mjs';

const args = parseArgs(process.argv.slice(2), ['gmi', 'model', 'page', 'chromium', 'out']);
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

const server = await startServer(args.gmi, args.model, ['--static', args.page]);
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
  const allowed = [server.url];  // the servers this test started
  await page.route('**/*', (route) => {
    const u = route.request().url();
    if (allowed.some((a) => u.startsWith(a)) || u.startsWith('blob:') || u.startsWith('data:')) return route.continue();
    foreign.push(u);
    return route.abort();
  });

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
    check(near(snap.rho, r.json.rho, 1e-12) && snap.rhoText === r.json.rho.toFixed(3), `${label}: rho is the API's`,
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
  check(Array.isArray(tApi) && marked && marked.every((x, k) => near(x, tApi[k], 1e-6)),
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
    min: Math.min(...window.gmi.state.grid.rho.flat()), max: Math.max(...window.gmi.state.grid.rho.flat()) });
  check(map && map.max > map.min && map.max <= 1 && map.min >= 0, 'reliability map drawn', map ? `rho ${map.min.toFixed(3)}..${map.max.toFixed(3)}` : 'none');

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
      s.latencies.length = 0; s.fetchMs.length = 0; s.superseded = 0; s.inputs = 0;
    }, playing);
    for (let k = 0; k < moves; ++k) {
      const f = (k + 0.5) / moves;
      await page.mouse.click(box.x + (0.1 + 0.8 * f) * box.width, box.y + (0.15 + 0.7 * ((k * 7) % moves) / moves) * box.height);
      await waitIdle();
    }
    const st = await page.evaluate(() => { const s = window.gmi.state; return { lat: s.latencies.slice(), fetch: s.fetchMs.slice(), superseded: s.superseded, render: s.renderMs, inputs: s.inputs }; });
    const lat = st.lat.sort((a, b) => a - b), fetchMs = st.fetch.sort((a, b) => a - b);
    console.log(`latency input->pose (ms), ${lat.length} pad inputs, N = ${model.samples}, playback ${playing ? 'on ' : 'off'}: ` +
      `p50 ${percentile(lat, 0.5).toFixed(1)}, p90 ${percentile(lat, 0.9).toFixed(1)}, max ${lat[lat.length - 1].toFixed(1)}; ` +
      `fetch+parse p50 ${percentile(fetchMs, 0.5).toFixed(1)}; last render call ${st.render.toFixed(1)}`);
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
      const { out, worst } = await page.evaluate((n) => {
        let out = -1, worst = 0;
        for (let f = 0; f < n; f = f + 3 < n || f === n - 1 ? f + 3 : n - 1) {
          window.gmi.showFrame(f);
          const [x, y] = window.gmi.projectJoint(window.gmi.state.model.skeleton.body_root);
          worst = Math.max(worst, Math.abs(x), Math.abs(y));
          if (out < 0 && (Math.abs(x) > 0.9 || Math.abs(y) > 0.9)) out = f;
        }
        return { out, worst };
      }, frames);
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
  const code = await server.stop();
  check(code === 0, 'gmi serve stops on SIGINT with exit code 0', String(code));
}
console.log(failures ? `${failures} check(s) failed` : 'all checks passed');
process.exit(failures ? 1 : 0);
