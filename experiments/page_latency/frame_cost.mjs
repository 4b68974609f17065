// The cost of one presented frame of the page's scene in headless chromium (software WebGL,
// SwiftShader), per variant of the scene: the page on a static file server with its model, paused,
// then for each variant the scene drawn at every animation frame for 4 s (after 1.5 s to settle),
// the mean interval between frames. app.js is served with its three.js objects exposed (a copy;
// the page itself exposes none). Variants, joined with '+': base, noshadow, basicshadow, half
// (pixel ratio 0.5), basicfloor, lambertfloor, lambertall (every standard material as Lambert),
// nofloor, nogrid, nofigure. It needs the build's node_modules: copy it beside them
// (build/release/web/node/) and run it there:
//   VARIANTS=base,lambertfloor+basicshadow node build/release/web/node/frame_cost.mjs PAGE_DIR MODEL.gmi
import { chromium } from 'playwright-core';
import { copyFileSync, cpSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { tmpdir } from 'node:os';
import { startStatic } from './tests/common.mjs';
const [page_, model] = process.argv.slice(2);
const dir = mkdtempSync(path.join(tmpdir(), 'gmi-frame-'));
cpSync(page_, dir, { recursive: true });
mkdirSync(path.join(dir, 'api'));
copyFileSync(model, path.join(dir, 'api', 'model.gmi'));
let app = readFileSync(path.join(dir, 'app.js'), 'utf8');
app = app.replace('window.gmi = {', 'window.gmi = { three: { renderer, scene, camera, sun, THREE, world, get figure() { return figure; }, get floor() { return floor; }, get grid() { return grid; } },');
writeFileSync(path.join(dir, 'app.js'), app);
const server = await startStatic(dir);
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: (process.env.FLAGS ?? '--headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader').split(' ') });
const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
await page.goto(server.url);
await page.evaluate(() => window.gmi.ready);
await page.evaluate(() => window.gmi.setPlaying(false));
const variants = (process.env.VARIANTS ?? 'base,noshadow,half,basicfloor,base').split(',');
for (const v of variants) {
  const r = await page.evaluate(async (v) => {
    const t = window.gmi.three;
    const all = (f) => t.scene.traverse((o) => { if (o.material) f(o.material); });
    const saved = { pr: t.renderer.getPixelRatio(), floorMat: t.floor.material };
    const has = (k) => v.split('+').includes(k);
    if (has('basicshadow')) { t.renderer.shadowMap.type = t.THREE.BasicShadowMap; all((m) => { m.needsUpdate = true; }); }
    if (v === 'noshadow') { t.renderer.shadowMap.enabled = false; all((m) => { m.needsUpdate = true; }); }
    const swapped = [];
    if (has('lambertall')) t.scene.traverse((o) => { if (o.isMesh && o.material.isMeshStandardMaterial) { swapped.push([o, o.material]); o.material = new t.THREE.MeshLambertMaterial({ color: o.material.color, transparent: o.material.transparent, opacity: o.material.opacity }); } });
    if (has('half')) t.renderer.setPixelRatio(0.5);
    if (has('basicfloor')) t.floor.material = new t.THREE.MeshBasicMaterial({ color: 0xf4f5f7 });
    if (has('lambertfloor')) t.floor.material = new t.THREE.MeshLambertMaterial({ color: 0xf4f5f7 });
    if (has('nofloor')) t.floor.visible = false;
    if (has('nogrid')) t.grid.visible = false;
    if (has('nofigure')) t.figure.group.visible = false;
    const frames = async (ms) => {
      let n = 0; const t0 = performance.now();
      while (performance.now() - t0 < ms) { t.renderer.render(t.scene, t.camera); await new Promise((res) => requestAnimationFrame(res)); ++n; }
      return (performance.now() - t0) / n;
    };
    await frames(1500);
    const ms = await frames(4000);
    for (const [o, m] of swapped) o.material = m;
    t.renderer.shadowMap.type = t.THREE.PCFShadowMap; t.renderer.shadowMap.enabled = true; all((m) => { m.needsUpdate = true; });
    t.renderer.setPixelRatio(saved.pr); t.floor.material = saved.floorMat; t.floor.visible = true; t.grid.visible = true; t.figure.group.visible = true;
    await frames(1500);
    return `${v}: ${ms.toFixed(1)} ms per presented frame`;
  }, v);
  console.log(r, (await import('node:os')).loadavg()[0].toFixed(1));
}
await browser.close(); await server.close();
rmSync(dir, { recursive: true, force: true });
