// Where an input waits in the page (docs/serve.md, "Measured"): the page on a plain static file
// server in headless chromium (as web/tests/e2e.mjs runs it), --moves pad clicks each waited for,
// with playback paused and playing, as e2e.mjs's latency measurement; prints the page's own
// figures (input to pose, its parts) and Chromium's (Event Timing: input delay and the event's
// duration to the next paint; long tasks; animation frame intervals). It needs the build's
// node_modules: copy it beside them (build/release/web/node/) and run it there:
//   node build/release/web/node/probe.mjs --page build/release/page --model M.gmi
//        --chromium /usr/bin/chromium [--moves 30] [--trace FILE] [--patch 'FROM=>TO' ...]
// --patch replaces the text FROM by TO in the copy of app.js served (a variant of the page, for
// the experiment's table); several are separated by ' ;; '.
import { chromium } from 'playwright-core';
import { copyFileSync, cpSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { parseArgs, percentile, startStatic } from './tests/common.mjs';

const args = parseArgs(process.argv.slice(2), ['page', 'model', 'chromium']);
const moves = Number(args.moves ?? 30);
const dir = mkdtempSync(path.join(tmpdir(), 'gmi-probe-'));
cpSync(args.page, dir, { recursive: true });
mkdirSync(path.join(dir, 'api'), { recursive: true });
copyFileSync(args.model, path.join(dir, 'api', 'model.gmi'));
if (args.patch) {
  let app = readFileSync(path.join(dir, 'app.js'), 'utf8');
  for (const p of args.patch.split(' ;; ')) {
    const [from, to] = p.split('=>');
    if (!app.includes(from)) throw new Error(`--patch: no ${from} in app.js`);
    app = app.split(from).join(to);
  }
  writeFileSync(path.join(dir, 'app.js'), app);
}
const server = await startStatic(dir);
const browser = await chromium.launch({ executablePath: args.chromium, headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader'] });
const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
page.on('pageerror', (e) => console.log('page error:', String(e)));
await page.goto(server.url);
await page.evaluate(() => window.gmi.ready);
await page.waitForFunction(() => window.gmi.idle());
if (args.trace) await browser.startTracing(page, { path: args.trace, screenshots: false });
const fmt = (a, p) => (a.length ? percentile(a, p).toFixed(1) : '-');
const sorted = (a) => a.slice().sort((x, y) => x - y);
for (const playing of [false, true]) {
  const box = await page.locator('#pad').boundingBox();
  await page.evaluate((on) => {
    const s = window.gmi.state;
    window.gmi.setPlaying(on);
    s.latencies.length = 0; s.synthMs.length = 0; s.dispatchMs.length = 0; s.superseded = 0; s.inputs = 0;
    s.poseMs = [];
    for (const o of window.__perfObservers ?? []) o.disconnect();
    const perf = window.__perf = { events: [], longTasks: [], frames: [] };
    const ev = new PerformanceObserver((l) => {
      for (const e of l.getEntries()) if (e.name === 'pointerdown') perf.events.push([e.processingStart - e.startTime, e.duration, e.processingEnd - e.processingStart]);
    });
    ev.observe({ type: 'event', durationThreshold: 16 });
    const lt = new PerformanceObserver((l) => { for (const e of l.getEntries()) perf.longTasks.push(e.duration); });
    lt.observe({ type: 'longtask' });
    window.__perfObservers = [ev, lt];
    let last = performance.now();
    const frame = (now) => { perf.frames.push(now - last); last = now; if (window.__perf === perf) requestAnimationFrame(frame); };
    requestAnimationFrame(frame);
  }, playing);
  const t0 = Date.now();
  for (let k = 0; k < moves; ++k) {
    const f = (k + 0.5) / moves;
    await page.mouse.click(box.x + (0.1 + 0.8 * f) * box.width, box.y + (0.15 + 0.7 * ((k * 7) % moves) / moves) * box.height);
    await page.waitForFunction(() => window.gmi.idle());
  }
  const wall = (Date.now() - t0) / 1000;
  const st = await page.evaluate(() => {
    const s = window.gmi.state, perf = window.__perf;
    window.__perf = null;
    return { lat: s.latencies.slice(), synth: s.synthMs.slice(), dispatch: s.dispatchMs.slice(), render: s.renderMs, perf,
      superseded: s.superseded, inputs: s.inputs };
  });
  const lat = sorted(st.lat), synth = sorted(st.synth), dispatch = sorted(st.dispatch);
  const delay = sorted(st.perf.events.map((e) => e[0])), shown = sorted(st.perf.events.map((e) => e[1])), handler = sorted(st.perf.events.map((e) => e[2]));
  const frames = sorted(st.perf.frames), lt = sorted(st.perf.longTasks);
  console.log(`playback ${playing ? 'on ' : 'off'} (${moves} clicks in ${wall.toFixed(1)} s, load ${(await import('node:os')).loadavg()[0].toFixed(2)}): ` +
    `input->pose p50 ${fmt(lat, 0.5)} p90 ${fmt(lat, 0.9)} (${lat.length} poses, ${st.superseded} superseded); event->handler p50 ${fmt(dispatch, 0.5)} p90 ${fmt(dispatch, 0.9)}; ` +
    `synthesis p50 ${fmt(synth, 0.5)}; last render call ${st.render.toFixed(1)}`);
  console.log(`  chromium: ${st.perf.events.length} pointerdowns >= 16 ms to next paint: input delay p50 ${fmt(delay, 0.5)} p90 ${fmt(delay, 0.9)}, ` +
    `handlers p50 ${fmt(handler, 0.5)}, to next paint p50 ${fmt(shown, 0.5)} p90 ${fmt(shown, 0.9)}; frames ${frames.length} interval p50 ${fmt(frames, 0.5)} p90 ${fmt(frames, 0.9)}; ` +
    `long tasks ${lt.length} p50 ${fmt(lt, 0.5)} max ${lt.length ? lt[lt.length - 1].toFixed(0) : '-'}`);
}
if (args.trace) await browser.stopTracing();
await browser.close();
await server.close();
rmSync(dir, { recursive: true, force: true });
