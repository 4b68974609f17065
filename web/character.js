// The model's character in the page (docs/serve.md, "The character"): a glTF file (gmi serve's
// api/character.glb, `gmi character`'s output, ?character=URL, or a .glb picked or dropped on the
// page) loaded with three.js' GLTFLoader from the page's own copy of three. Its nodes are matched
// to the model's joints by name (the glTF node names, as gmi's reader takes them) and driven at
// every displayed frame from the runtime's local rotations and translations, so that each matched
// bone lies where the runtime's forward kinematics puts its joint:
//   - a joint of the model with no node of its name moves nothing (its descendants are still
//     placed by the model's forward kinematics, through it);
//   - a node of the file that is no joint of the model (an armature object above the skeleton,
//     end-site nodes, extra bones) keeps its own transform relative to its parent and follows it.
// Units: glTF is metres, the model keeps its length unit (e.g. cm): the character is scaled by
// the model's units per metre, measured from the bones (the model's joint offsets over the
// file's bone lengths), so character and skeleton coincide for any file of the same skeleton.
// Up axis: a Z-up model is drawn Y up (as the page's toScene does), its joints' frames turned.

import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

// One line of a message (loader errors may span several).
const oneLine = (s) => String(s).replace(/\s+/g, ' ').trim();

// Loads a character from a glTF file's bytes (ArrayBuffer) for `model` (the runtime's info) and a
// motion of it (Runtime.synthesize: its frame 0's local translations give the model's bone
// lengths). Throws an Error whose message is one line naming `source` when the file cannot be
// read, has no skinned mesh, or no node of its skins is named like a joint of the model.
export async function loadCharacter(bytes, source, model, motion) {
  let gltf;
  try {
    gltf = await new GLTFLoader().parseAsync(bytes, '');
  } catch (e) {
    throw new Error(`${source}: not a glTF character: ${oneLine(e && e.message || e)}`);
  }
  return new Character(gltf, source, model, motion);
}

export class Character {
  constructor(gltf, source, model, motion) {
    this.source = source;
    this.model = model;
    const names = model.skeleton.joints.map((j) => j.name);
    this.parents = model.skeleton.joints.map((j) => j.parent);
    this.zUp = model.skeleton.up === 'z';
    const scene = gltf.scene;
    scene.updateMatrixWorld(true);
    const json = gltf.parser.json;
    // Every node object of the file, parents first, with its glTF node name.
    this.nodes = [];
    const byName = new Map();
    const skinned = [];
    scene.traverse((o) => {
      if (o.isSkinnedMesh) skinned.push(o);
      if (o === scene) return;
      const a = gltf.parser.associations.get(o);
      if (!a || a.nodes === undefined) return;
      const name = json.nodes[a.nodes].name;
      const entry = { object: o, joint: -1, world: new THREE.Matrix4() };
      this.nodes.push(entry);
      if (name !== undefined && !byName.has(name)) byName.set(name, entry);
    });
    if (!skinned.length) throw new Error(`${source}: has no skinned mesh (a character is a skin and its mesh)`);
    const bones = new Set();
    for (const m of skinned) for (const b of m.skeleton.bones) bones.add(b);
    // Model joint j -> its node (or null); node -> joint.
    this.jointNode = names.map((n, j) => {
      const e = byName.get(n);
      if (!e) return null;
      e.joint = j;
      return e;
    });
    this.matched = this.jointNode.filter((e) => e).length;
    this.unmatched = names.filter((n, j) => !this.jointNode[j]);
    if (!this.jointNode.some((e) => e && bones.has(e.object)))
      throw new Error(`${source}: none of its skin's bones is named like a joint of the model ` +
        `(the model's joints: ${names.slice(0, 6).join(', ')}${names.length > 6 ? ', ...' : ''})`);
    this.skinnedMeshes = skinned;
    // Units per metre: the model's bone lengths (the local translations of the joints below a
    // matched parent that stay the same over the motion: bones, not a moving body root) over the
    // file's (its nodes' rest world positions).
    const T = motion.translations, J = names.length;
    const fixed = (j) => {
      for (let f = 1; f < motion.frames; ++f)
        for (let c = 0; c < 3; ++c)
          if (Math.abs(T[3 * (f * J + j) + c] - T[3 * j + c]) > 1e-9 * (1 + Math.abs(T[3 * j + c]))) return false;
      return true;
    };
    const a = new THREE.Vector3(), b = new THREE.Vector3();
    let modelLength = 0, fileLength = 0;
    for (let j = 0; j < names.length; ++j) {
      const p = this.parents[j];
      if (p < 0 || !this.jointNode[j] || !this.jointNode[p] || !fixed(j)) continue;
      modelLength += Math.hypot(T[3 * j], T[3 * j + 1], T[3 * j + 2]);
      this.jointNode[j].object.getWorldPosition(a);
      this.jointNode[p].object.getWorldPosition(b);
      fileLength += a.distanceTo(b);
    }
    this.unitsPerMetre = modelLength > 0 && fileLength > 0 ? modelLength / fileLength : 1;
    for (const m of skinned) {
      m.frustumCulled = false;  // its bounds are the rest pose's; the motion walks away from them
      m.castShadow = true;
    }
    this.group = new THREE.Group();
    this.group.name = 'character';
    this.group.scale.setScalar(this.unitsPerMetre);
    this.group.add(scene);
    this.scene = scene;
    this.materials = new Set();
    scene.traverse((o) => {
      if (o.material) for (const m of [].concat(o.material)) this.materials.add(m.name);
    });
    // Work space: a matrix per model joint (its global transform, scene axes, metres).
    this.global = names.map(() => new THREE.Matrix4());
    this.local = new THREE.Matrix4();
    this.inverse = new THREE.Matrix4();
    this.t = new THREE.Vector3();
    this.q = new THREE.Quaternion();
    this.s = new THREE.Vector3(1, 1, 1);
    this.turn = new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(1, 0, 0), -Math.PI / 2);
    this.turnBack = this.turn.clone().invert();
  }

  // Poses the character at output frame `f` of `motion` (Runtime.synthesize).
  pose(motion, f) {
    const J = this.parents.length, R = motion.rotations, T = motion.translations;
    const k = 1 / this.unitsPerMetre;
    // The model's forward kinematics in scene axes and metres: local (t, q) of joint j turned
    // like the page's toScene for a Z-up model ((x, y, z) -> (x, z, -y), q -> c q c^-1).
    for (let j = 0; j < J; ++j) {
      const i = f * J + j;
      const x = T[3 * i] * k, y = T[3 * i + 1] * k, z = T[3 * i + 2] * k;
      this.q.set(R[4 * i], R[4 * i + 1], R[4 * i + 2], R[4 * i + 3]);
      if (this.zUp) {
        this.t.set(x, z, -y);
        this.q.premultiply(this.turn).multiply(this.turnBack);
      } else {
        this.t.set(x, y, z);
      }
      this.local.compose(this.t, this.q, this.s);
      const p = this.parents[j];
      if (p < 0) this.global[j].copy(this.local);
      else this.global[j].multiplyMatrices(this.global[p], this.local);
    }
    // The file's nodes, parents first: a joint's node gets the local transform that puts it at
    // the joint's global transform under its parent as posed; any other node keeps its own.
    for (const e of this.nodes) {
      const o = e.object, parent = o.parent;
      const pe = parent && parent !== this.scene ? parent.userData.gmiWorld : null;
      if (e.joint >= 0) {
        e.world.copy(this.global[e.joint]);
        if (pe) {
          this.local.multiplyMatrices(this.inverse.copy(pe).invert(), e.world);
          this.local.decompose(o.position, o.quaternion, o.scale);
        } else {
          e.world.decompose(o.position, o.quaternion, o.scale);
        }
      } else {
        o.updateMatrix();
        if (pe) e.world.multiplyMatrices(pe, o.matrix);
        else e.world.copy(o.matrix);
      }
      o.userData.gmiWorld = e.world;
    }
    this.group.updateMatrixWorld(true);
  }

  // The world positions of the nodes matched to the model's joints, in model coordinates and
  // units (flattened like a motion's positions; NaN for a joint with no node).
  jointPositions() {
    const out = [];
    const v = new THREE.Vector3();
    for (const e of this.jointNode) {
      if (!e) { out.push(NaN, NaN, NaN); continue; }
      e.object.getWorldPosition(v);
      if (this.zUp) out.push(v.x, -v.z, v.y);
      else out.push(v.x, v.y, v.z);
    }
    return out;
  }
}
