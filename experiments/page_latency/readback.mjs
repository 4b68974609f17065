// How long each playing frame holds the page's main thread, from a Chromium trace: the page (its
// model, CHARACTER.glb as api/character.glb, the nearest sample overlaid, as in e2e.mjs's latency
// measurement) playing in headless chromium (software WebGL), MOVES pad clicks each waited for
// (as e2e.mjs), traced; prints the page's input-to-pose latencies and, per frame, the main thread's
// BeginMainFrame and, in it, the WebGL read-back (GLES2::ReadPixels: under software compositing
// the canvas is read back on the main thread, which waits there until SwiftShader has drawn the
// frame). It needs the build's node_modules: copy it beside them (build/release/web/node/):
//   node build/release/web/node/readback.mjs PAGE_DIR MODEL.gmi CHARACTER.glb [MOVES] [TRACE.json]
import { chromium } from 'playwright-core';
import { copyFileSync, cpSync, mkdirSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import path from 'node:path';
import os from 'node:os';
import { startStatic } from './tests/common.mjs';

const [pageDir, model, characterFile, movesArg, traceArg] = process.argv.slice(2);
const moves = Number(movesArg ?? 12);
const dir = mkdtempSync(path.join(os.tmpdir(), 'gmi-readback-'));
cpSync(pageDir, dir, { recursive: true });
mkdirSync(path.join(dir, 'api'), { recursive: true });
copyFileSync(model, path.join(dir, 'api', 'model.gmi'));
copyFileSync(characterFile, path.join(dir, 'api', 'character.glb'));
const trace = traceArg ?? path.join(dir, 'trace.json');
const server = await startStatic(dir);
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader'] });
const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
await page.goto(server.url);
await page.evaluate(() => window.gmi.ready);
await page.waitForFunction(() => window.gmi.idle());
await page.locator('#ghost').check();
await page.waitForFunction(() => window.gmi.state.ghost.motion !== null);
await page.locator('#pad').scrollIntoViewIfNeeded();
const box = await page.locator('#pad').boundingBox();
await page.evaluate(() => { window.gmi.setPlaying(true); window.gmi.state.latencies.length = 0; });
await new Promise((r) => setTimeout(r, 1000));
await browser.startTracing(page, { path: trace, categories: ['devtools.timeline', 'toplevel', 'gpu', 'cc', 'blink'] });
for (let k = 0; k < moves; ++k) {
  const f = (k + 0.5) / moves;
  await page.mouse.click(box.x + (0.1 + 0.8 * f) * box.width, box.y + (0.15 + 0.7 * ((k * 7) % moves) / moves) * box.height);
  await page.waitForFunction(() => window.gmi.idle());
  await new Promise((r) => setTimeout(r, 100));
}
await browser.stopTracing();
const lat = await page.evaluate(() => window.gmi.state.latencies.slice());
await browser.close();
await server.close();

const q = (a, p) => { const s = a.slice().sort((x, y) => x - y); return s[Math.min(s.length - 1, Math.floor(p * s.length))]; };
const fmt = (a) => `p50 ${q(a, 0.5).toFixed(1)}, p90 ${q(a, 0.9).toFixed(1)} ms`;
const events = JSON.parse(readFileSync(trace, 'utf8'));
const list = Array.isArray(events) ? events : events.traceEvents;
const durations = (name) => list.filter((e) => e.ph === 'X' && e.name === name && e.dur !== undefined).map((e) => e.dur / 1000);
const rp = durations('GLES2::ReadPixels'), bmf = durations('ProxyMain::BeginMainFrame');
console.log(`input to pose while playing, ${lat.length} inputs: ${fmt(lat)}; per frame (${bmf.length} frames): ` +
  `BeginMainFrame ${fmt(bmf)}, of it the WebGL read-back ${fmt(rp)}; load ${os.loadavg()[0].toFixed(1)}`);
rmSync(dir, { recursive: true, force: true });
