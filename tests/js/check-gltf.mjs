// What real clients make of a glTF file mocaptopo wrote: the Khronos glTF validator's report and,
// for .glb, three.js's GLTFLoader's scene. Prints one JSON object:
//   {"validator": {"errors", "warnings", "messages": [...]},
//    "three": {"bones", "bone_names", "skinned_meshes", "animations", "duration", "tracks"}}
//   node check-gltf.mjs FILE.gltf|FILE.glb
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import validator from 'gltf-validator';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

const file = process.argv[2];
if (!file) {
  console.error('usage: node check-gltf.mjs FILE.gltf|FILE.glb');
  process.exit(2);
}
const bytes = new Uint8Array(await readFile(file));
const report = await validator.validateBytes(bytes, {
  uri: path.basename(file),
  maxIssues: 100,
  externalResourceFunction: (uri) => readFile(path.join(path.dirname(file), decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
});
const result = {
  validator: {
    errors: report.issues.numErrors,
    warnings: report.issues.numWarnings,
    messages: report.issues.messages.filter((m) => m.severity <= 1).map((m) => `${m.code} ${m.pointer ?? ''}: ${m.message}`),
  },
};
if (file.endsWith('.glb')) {
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  const gltf = await new Promise((resolve, reject) => new GLTFLoader().parse(buffer, '', resolve, reject));
  const bones = [];
  let skinned = 0;
  gltf.scene.traverse((o) => {
    if (o.isBone) bones.push(o.name);
    if (o.isSkinnedMesh) skinned += 1;
  });
  result.three = {
    bones: bones.length,
    bone_names: bones,
    skinned_meshes: skinned,
    animations: gltf.animations.length,
    duration: gltf.animations.length ? gltf.animations[0].duration : 0,
    tracks: gltf.animations.length ? gltf.animations[0].tracks.length : 0,
  };
}
console.log(JSON.stringify(result));
