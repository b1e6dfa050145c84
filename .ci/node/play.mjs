// Play a .glb with three.js's own GLTFLoader and AnimationMixer (GLTFCubicSplineInterpolant
// for CUBICSPLINE samplers), with no DOM: node play.mjs FILE.glb TIMES.json [ANIMATION_INDEX]
// Prints the animated node's position at each time as JSON, and how long loading took.
import { readFileSync } from "node:fs";
import { AnimationMixer, LoopOnce } from "three";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";

const [file, timesFile, which = "0"] = process.argv.slice(2);
const bytes = readFileSync(file);
const times = JSON.parse(readFileSync(timesFile, "utf8"));
const started = performance.now();
const gltf = await new Promise((resolve, reject) =>
  new GLTFLoader().parse(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength), "", resolve, reject));
const loaded = performance.now();
const node = gltf.scene.getObjectByName("TCB curve") || gltf.scene.children[0];
const mixer = new AnimationMixer(gltf.scene);
const clip = gltf.animations[Number(which)];
const action = mixer.clipAction(clip);
action.setLoop(LoopOnce, 1);
action.clampWhenFinished = true; // t = duration is the last key, not the first again
action.play();
const positions = times.map((t) => { mixer.setTime(t); return [node.position.x, node.position.y, node.position.z]; });
const played = performance.now();
console.log(JSON.stringify({
  animation: clip.name, interpolant: clip.tracks[0].createInterpolant.name || String(clip.tracks[0].getInterpolation()),
  load_ms: loaded - started, play_ms: played - loaded, positions,
}));
