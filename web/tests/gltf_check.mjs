// Real clients on glTF files gmi writes (docs/gltf.md, "Tests"):
//   node gltf_check.mjs validate FILE...
//     Khronos' glTF-Validator on each file; prints one JSON line per file
//     {"file", "errors", "warnings", "infos", "messages"} and exits 1 if any file has an error or
//     a warning.
//   node gltf_check.mjs positions FILE EXPECTED.json
//     three.js' GLTFLoader loads FILE, an AnimationMixer plays its first animation, and at every
//     frame time of EXPECTED ({"start_time", "frame_time", "frames", "joints": [node names], "positions":
//     [[x, y, z, x, y, z, ...] per frame], "height"}) the world position of each named node is
//     compared with gmi's forward kinematics. Prints {"max_error", "height", "relative"} and
//     exits 1 when max_error > 1e-5 * height.
//   node gltf_check.mjs batch JOBS.json
//     both on every {"file", "expected"} of JOBS.json (one process for many files).
import fs from 'node:fs';
import path from 'node:path';
import * as validator from 'gltf-validator';
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

// three.js' FileLoader (used by GLTFLoader for a .gltf's data URI buffer) reports progress with
// the browser's ProgressEvent, which node does not have.
globalThis.ProgressEvent ??= class ProgressEvent extends Event {
  constructor(type, init = {}) {
    super(type);
    Object.assign(this, init);
  }
};

async function validate(files) {
  let bad = 0;
  for (const file of files) {
    const bytes = new Uint8Array(fs.readFileSync(file));
    const dir = path.dirname(file);
    const report = await validator.validateBytes(bytes, {
      uri: file,
      maxIssues: 100,
      externalResourceFunction: (uri) =>
        new Promise((resolve, reject) => {
          const p = path.resolve(dir, decodeURIComponent(uri));
          fs.readFile(p, (err, data) => (err ? reject(err.toString()) : resolve(new Uint8Array(data))));
        }),
    });
    const i = report.issues;
    const messages = i.messages.filter((m) => m.severity <= 1).map((m) => `${m.code} ${m.pointer ?? ''}: ${m.message}`);
    console.log(JSON.stringify({ file, errors: i.numErrors, warnings: i.numWarnings, infos: i.numInfos, messages }));
    if (i.numErrors || i.numWarnings) bad++;
  }
  return bad ? 1 : 0;
}

async function positions(file, expectedFile, skinnedExpected) {
  const expected = JSON.parse(fs.readFileSync(expectedFile, 'utf8'));
  const data = fs.readFileSync(file);
  const buffer = data.buffer.slice(data.byteOffset, data.byteOffset + data.byteLength);
  const gltf = await new Promise((resolve, reject) =>
    new GLTFLoader().parse(buffer, path.dirname(file) + '/', resolve, reject));
  const nodes = gltf.parser.json.nodes;
  const objects = [];
  for (const name of expected.joints) {
    const index = nodes.findIndex((n) => n.name === name);
    if (index < 0) throw new Error(`${file}: no node named '${name}'`);
    objects.push(await gltf.parser.getDependency('node', index));
  }
  if (gltf.animations.length < 1) throw new Error(`${file}: three.js found no animation`);
  const mixer = new THREE.AnimationMixer(gltf.scene);
  // Played once and held at the end: a looping action wraps the last frame's time to the first.
  const action = mixer.clipAction(gltf.animations[0]);
  action.setLoop(THREE.LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  let maxError = 0;
  const v = new THREE.Vector3();
  for (let f = 0; f < expected.frames; f++) {
    mixer.setTime((expected.start_time ?? 0) + f * expected.frame_time);
    gltf.scene.updateMatrixWorld(true);
    const row = expected.positions[f];
    objects.forEach((o, j) => {
      o.getWorldPosition(v);
      const e = Math.hypot(v.x - row[3 * j], v.y - row[3 * j + 1], v.z - row[3 * j + 2]);
      if (!(e <= maxError)) maxError = Number.isNaN(e) ? Infinity : e;
    });
  }
  let skinned = 0;
  gltf.scene.traverse((o) => { if (o.isSkinnedMesh) skinned++; });
  const relative = maxError / expected.height;
  console.log(JSON.stringify({ file, max_error: maxError, height: expected.height, relative,
                               skinned_meshes: skinned, skinned: skinnedExpected ?? null }));
  return relative <= 1e-5 && (skinnedExpected === undefined || skinned === skinnedExpected) ? 0 : 1;
}

// Both checks on many files in one process (node and the validator start once):
// JOBS.json = [{"file", "expected"?}, ...]; prints the lines of validate and positions.
async function batch(jobsFile) {
  let rc = 0;
  for (const job of JSON.parse(fs.readFileSync(jobsFile, 'utf8'))) {
    if (job.validate ?? true) rc |= await validate([job.file]);
    if (job.expected) rc |= await positions(job.file, job.expected, job.skinned);
  }
  return rc;
}

const [mode, ...args] = process.argv.slice(2);
let rc = 2;
if (mode === 'validate' && args.length) rc = await validate(args);
else if (mode === 'positions' && args.length === 2) rc = await positions(args[0], args[1]);
else if (mode === 'batch' && args.length === 1) rc = await batch(args[0]);
else console.error('usage: gltf_check.mjs validate FILE... | positions FILE EXPECTED.json | batch JOBS.json');
process.exit(rc);
