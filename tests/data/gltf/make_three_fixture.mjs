// Makes tests/data/gltf/three_skinned.glb with three.js' GLTFExporter (npm three, web/package.json):
//   cd web && node ../tests/data/gltf/make_three_fixture.mjs ../tests/data/gltf/three_skinned.glb
// A 3-bone chain (hip, knee, ankle) skinning a box of 3 segments with one material, and one
// animation "swing": 31 keys at 30 fps, the hip travelling in x and both joints bending (quaternion
// tracks), the knee's keys at non-uniform times (0, 0.1, 0.4, 1.0 s) to exercise the reader.
import fs from 'node:fs';
import * as THREE from 'three';
import { GLTFExporter } from 'three/examples/jsm/exporters/GLTFExporter.js';

// GLTFExporter's binary output goes through the browser's FileReader, which node lacks.
globalThis.FileReader ??= class FileReader {
  readAsArrayBuffer(blob) {
    blob.arrayBuffer().then((b) => { this.result = b; this.onloadend?.(); });
  }
  readAsDataURL(blob) {
    blob.arrayBuffer().then((b) => {
      this.result = 'data:application/octet-stream;base64,' + Buffer.from(b).toString('base64');
      this.onloadend?.();
    });
  }
};

const hip = new THREE.Bone(); hip.name = 'hip'; hip.position.set(0, 1, 0);
const knee = new THREE.Bone(); knee.name = 'knee'; knee.position.set(0, -0.5, 0); hip.add(knee);
const ankle = new THREE.Bone(); ankle.name = 'ankle'; ankle.position.set(0, -0.45, 0.05); knee.add(ankle);
const geometry = new THREE.BoxGeometry(0.15, 1.0, 0.15, 1, 6, 1);
geometry.translate(0, 0.5, 0);
const pos = geometry.attributes.position;
const skinIndex = [], skinWeight = [];
for (let i = 0; i < pos.count; i++) {
  const y = pos.getY(i);
  const b = y > 0.75 ? 0 : y > 0.3 ? 1 : 2;
  skinIndex.push(b, 0, 0, 0);
  skinWeight.push(1, 0, 0, 0);
}
geometry.setAttribute('skinIndex', new THREE.Uint16BufferAttribute(skinIndex, 4));
geometry.setAttribute('skinWeight', new THREE.Float32BufferAttribute(skinWeight, 4));
const mesh = new THREE.SkinnedMesh(geometry, new THREE.MeshStandardMaterial({ color: 0x88aa55, name: 'leg' }));
mesh.name = 'leg';
const skeleton = new THREE.Skeleton([hip, knee, ankle]);
mesh.add(hip);
mesh.bind(skeleton);
const scene = new THREE.Scene();
scene.add(mesh);

const times = Array.from({ length: 31 }, (_, k) => k / 30);
const q = (axis, a) => new THREE.Quaternion().setFromAxisAngle(axis, a).toArray();
const tracks = [
  new THREE.VectorKeyframeTrack('hip.position', times, times.flatMap((t) => [0.4 * t, 1 + 0.05 * Math.sin(6 * t), 0])),
  new THREE.QuaternionKeyframeTrack('hip.quaternion', times, times.flatMap((t) => q(new THREE.Vector3(1, 0, 0), 0.6 * Math.sin(4 * t)))),
  new THREE.QuaternionKeyframeTrack('knee.quaternion', [0, 0.1, 0.4, 1.0], [0, 0.1, 0.4, 1.0].flatMap((t) => q(new THREE.Vector3(1, 0, 0), -1.2 * t))),
];
const clip = new THREE.AnimationClip('swing', 1.0, tracks);
const out = process.argv[2] ?? 'three_skinned.glb';
new GLTFExporter().parse(scene, (glb) => fs.writeFileSync(out, Buffer.from(glb)),
  (e) => { console.error(e); process.exit(1); }, { binary: true, animations: [clip] });
