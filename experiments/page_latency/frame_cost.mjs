// The cost of one presented frame of the page's scene in headless chromium (software WebGL,
// SwiftShader), per variant of the scene: the page on a static file server with its model (and
// CHARACTER.glb as api/character.glb when given, as e2e.mjs serves it; GHOST=1 overlays the nearest
// sample, as e2e.mjs's latency measurement has it), paused, then for each variant the scene drawn
// at every animation frame for SECS s (default 3; `play` in a variant: the page's own playback
// instead), and printed: the mean interval between frames (wall time: it moves with the machine's
// load) and the CPU time per frame of chromium's processes (/proc; the GPU process is SwiftShader's
// work, which moves less with the load). app.js is served with its three.js objects exposed (a
// copy; the page itself exposes none). Variants, joined with '+': base, noshadow (no shadow map),
// basicshadow (the one-tap shadow map), pr0.5 (or half), pr0.6, pr0.75 (pixel ratio), basicfloor,
// lambertfloor, lambertall (every standard material as Lambert), nofloor, nogrid, nocharacter, noghost,
// nofigure, nothing (an empty scene: the clear, the read-back and the compositing), play. It needs
// the build's node_modules: copy it beside them (build/release/web/node/) and run it there:
//   VARIANTS=base,noghost,nofloor GHOST=1 node build/release/web/node/frame_cost.mjs PAGE_DIR MODEL.gmi [CHARACTER.glb]
import { chromium } from 'playwright-core';
import { copyFileSync, cpSync, mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import os from 'node:os';
import { startStatic } from './tests/common.mjs';

const [pageDir, model, characterFile] = process.argv.slice(2);
const dir = mkdtempSync(path.join(os.tmpdir(), 'gmi-frame-'));
cpSync(pageDir, dir, { recursive: true });
mkdirSync(path.join(dir, 'api'), { recursive: true });
copyFileSync(model, path.join(dir, 'api', 'model.gmi'));
if (characterFile) copyFileSync(characterFile, path.join(dir, 'api', 'character.glb'));
let app = readFileSync(path.join(dir, 'app.js'), 'utf8');
app = app.replace('window.gmi = {', 'window.gmi = { three: { renderer, scene, camera, sun, THREE, world, ' +
  'get figure() { return figure; }, get ghost() { return ghostFigure; }, get character() { return character; }, ' +
  'get floor() { return floor; }, get grid() { return grid; } },');
writeFileSync(path.join(dir, 'app.js'), app);

// CPU milliseconds so far of this process's descendants, by chromium process type.
function cpu() {
  const stat = new Map(), kids = new Map();
  for (const p of readdirSync('/proc')) {
    if (!/^\d+$/.test(p)) continue;
    try {
      const s = readFileSync(`/proc/${p}/stat`, 'utf8');
      const f = s.slice(s.lastIndexOf(')') + 2).split(' ');
      stat.set(+p, f);
      if (!kids.has(+f[1])) kids.set(+f[1], []);
      kids.get(+f[1]).push(+p);
    } catch { /* gone */ }
  }
  const tick = 1000 / 100;  // USER_HZ
  const out = {};
  const walk = (p, top) => {
    const f = stat.get(p);
    if (f && !top) {
      let type = 'browser';
      try { type = (readFileSync(`/proc/${p}/cmdline`, 'utf8').match(/--type=([a-z-]+)/) || [, 'browser'])[1]; } catch { /* gone */ }
      out[type] = (out[type] || 0) + (+f[11] + +f[12]) * tick;
    }
    for (const k of kids.get(p) || []) walk(k, false);
  };
  walk(process.pid, true);
  return out;
}

const server = await startStatic(dir);
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader'] });
const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
await page.goto(server.url);
await page.evaluate(() => window.gmi.ready);
await page.waitForFunction(() => window.gmi.idle());
if (process.env.GHOST) {
  await page.locator('#ghost').check();
  await page.waitForFunction(() => window.gmi.state.ghost.motion !== null);
}
await page.evaluate(() => window.gmi.setPlaying(false));
const secs = Number(process.env.SECS ?? 3);
for (const v of (process.env.VARIANTS ?? 'base,noghost,nofloor,pr0.75,nothing,base').split(',')) {
  const c0 = cpu();
  const r = await page.evaluate(async ([v, secs]) => {
    const t = window.gmi.three, has = (k) => v.split('+').includes(k), undo = [];
    const all = (f) => t.scene.traverse((o) => { if (o.material) for (const m of [].concat(o.material)) f(m); });
    const hide = (o) => { if (!o) return; const s = o.visible; o.visible = false; undo.push(() => { o.visible = s; }); };
    if (has('noshadow')) {
      const s = t.renderer.shadowMap.enabled;
      t.renderer.shadowMap.enabled = false; all((m) => { m.needsUpdate = true; });
      undo.push(() => { t.renderer.shadowMap.enabled = s; all((m) => { m.needsUpdate = true; }); });
    }
    if (has('basicshadow')) {
      const s = t.renderer.shadowMap.type;
      t.renderer.shadowMap.type = t.THREE.BasicShadowMap; all((m) => { m.needsUpdate = true; });
      undo.push(() => { t.renderer.shadowMap.type = s; all((m) => { m.needsUpdate = true; }); });
    }
    if (has('lambertall')) {
      const swapped = [];
      t.scene.traverse((o) => {
        if (!o.isMesh || !o.material.isMeshStandardMaterial) return;
        swapped.push([o, o.material]);
        o.material = new t.THREE.MeshLambertMaterial({ color: o.material.color, transparent: o.material.transparent, opacity: o.material.opacity });
      });
      undo.push(() => { for (const [o, m] of swapped) o.material = m; });
    }
    if (has('half')) { const s = t.renderer.getPixelRatio(); t.renderer.setPixelRatio(0.5); undo.push(() => t.renderer.setPixelRatio(s)); }
    for (const pr of [0.5, 0.6, 0.75]) if (has('pr' + pr)) { const s = t.renderer.getPixelRatio(); t.renderer.setPixelRatio(pr); undo.push(() => t.renderer.setPixelRatio(s)); }
    if (has('basicfloor')) { const m = t.floor.material; t.floor.material = new t.THREE.MeshBasicMaterial({ color: 0xf4f5f7 }); undo.push(() => { t.floor.material = m; }); }
    if (has('lambertfloor')) { const m = t.floor.material; t.floor.material = new t.THREE.MeshLambertMaterial({ color: 0xf4f5f7 }); undo.push(() => { t.floor.material = m; }); }
    if (has('nofloor')) hide(t.floor);
    if (has('nogrid')) hide(t.grid);
    if (has('nocharacter')) hide(t.character && t.character.group);
    if (has('noghost')) hide(t.ghost.group);
    if (has('nofigure')) hide(t.figure.group);
    if (has('nothing')) hide(t.world);
    const s = window.gmi.state;
    const frames = async (ms) => {
      const d0 = s.draws, t0 = performance.now();
      let n = 0;
      if (has('play')) {
        window.gmi.setPlaying(true);
        await new Promise((res) => setTimeout(res, ms));
        window.gmi.setPlaying(false);
        n = s.draws - d0;
      } else {
        while (performance.now() - t0 < ms) {
          t.renderer.render(t.scene, t.camera);
          await new Promise((res) => requestAnimationFrame(res));
          ++n;
        }
      }
      return { n, ms: (performance.now() - t0) / Math.max(1, n) };
    };
    await frames(300);
    const f = await frames(secs * 1000);
    const calls = t.renderer.info.render.calls;
    for (const u of undo.reverse()) u();
    return { ...f, calls };
  }, [v, secs]);
  const c1 = cpu();
  // The CPU includes the 0.3 s before (at about the same rate): per frame over both.
  const frames = r.n * (secs + 0.3) / secs;
  const per = Object.entries(c1).filter(([k]) => ['gpu-process', 'renderer'].includes(k))
    .map(([k, x]) => `${k} ${((x - (c0[k] || 0)) / frames).toFixed(1)}`).join(', ');
  console.log(`${v}: ${r.ms.toFixed(1)} ms per presented frame (${r.n} frames, ${r.calls} draw calls); CPU ms per frame: ${per}; load ${os.loadavg()[0].toFixed(1)}`);
}
await browser.close();
await server.close();
rmSync(dir, { recursive: true, force: true });
