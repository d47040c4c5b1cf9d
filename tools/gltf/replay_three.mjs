// Replay the animation of a glTF file at chosen times as a player does: three.js's GLTFLoader reads it and an
// AnimationMixer plays the clip; the vertices are the base positions plus the mixer's morph target influences
// times the targets (three.js's morphTargetsRelative rule, what its renderer draws).
// Textures are not decoded (no DOM under node): a plugin hands the loader an empty texture.
// The clip plays once and holds its last frame (LoopOnce, clampWhenFinished), as a cut-scene does.
// A skinned mesh (the --bones export) is skinned by three.js itself, its joints posed by the mixer.
// Usage: node replay_three.mjs FILE TIMES.json   (TIMES.json: [t, ...])
// Prints {"times": [...], "positions": [[[x, y, z], ...] per time]} on stdout, like replay.mjs.
import { readFile } from "node:fs/promises";
import * as THREE from "three";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";

// three.js's FileLoader (the .gltf's data URI) reports progress with the browser's ProgressEvent.
globalThis.ProgressEvent ??= class ProgressEvent extends Event {
  constructor(type, init = {}) {
    super(type);
    Object.assign(this, init);
  }
};

const [file, timesFile] = process.argv.slice(2);
const times = JSON.parse(await readFile(timesFile, "utf8"));
const data = await readFile(file);
const loader = new GLTFLoader();
loader.register(() => ({ name: "replay_without_pictures", loadTexture: () => Promise.resolve(new THREE.Texture()) }));
const gltf = await loader.parseAsync(data.buffer.slice(data.byteOffset, data.byteOffset + data.byteLength), "");
let mesh = null;
gltf.scene.traverse((object) => { if (object.isMesh && mesh === null) mesh = object; });
const clip = gltf.animations[0];
const mixer = new THREE.AnimationMixer(gltf.scene);
const action = mixer.clipAction(clip);
action.setLoop(THREE.LoopOnce, 1);
action.clampWhenFinished = true;
action.play();

const base = mesh.geometry.getAttribute("position");
const targets = mesh.geometry.morphAttributes.position;
if (!mesh.isSkinnedMesh && !mesh.geometry.morphTargetsRelative) {
  throw new Error("expected relative morph targets (glTF's rule)");
}
const input = clip.tracks[0].times;

// A skinned mesh (--bones): the mixer moves the joints; three.js's own skinning of each vertex
// (SkinnedMesh.applyBoneTransform, the CPU twin of its skinning shader) gives where it is drawn.
function skinned() {
  gltf.scene.updateMatrixWorld(true);
  mesh.skeleton.update();
  const rows = [];
  const p = new THREE.Vector3();
  for (let v = 0; v < base.count; v++) {
    p.fromBufferAttribute(base, v);
    mesh.applyBoneTransform(v, p);
    p.applyMatrix4(mesh.matrixWorld);
    rows.push([p.x, p.y, p.z]);
  }
  return rows;
}

const positions = times.map((t) => {
  action.reset().play(); // a finished LoopOnce action stays paused at its end: start it again for each time
  mixer.setTime(t);
  if (mesh.isSkinnedMesh) return skinned();
  const influences = mesh.morphTargetInfluences;
  const rows = [];
  for (let v = 0; v < base.count; v++) {
    const p = [base.getX(v), base.getY(v), base.getZ(v)];
    influences.forEach((w, j) => {
      if (w === 0) return;
      p[0] += w * targets[j].getX(v);
      p[1] += w * targets[j].getY(v);
      p[2] += w * targets[j].getZ(v);
    });
    rows.push(p);
  }
  return rows;
});
console.log(JSON.stringify({ times: Array.from(input), positions }));
