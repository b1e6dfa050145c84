// Play a .glb with three.js's own GLTFLoader and AnimationMixer (GLTFCubicSplineInterpolant
// for CUBICSPLINE samplers), with no DOM:
//   node play.mjs FILE.glb TIMES.json [ANIMATION_INDEX]
//   node play.mjs --jobs JOBS.json   (a list of {"file", "times", "animation"}: one node for all)
// Prints, one JSON line per file, the animated node's position at each time and how long
// loading took.
import { readFileSync } from "node:fs";
import { AnimationMixer, LoopOnce } from "three";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";

async function play(file, times, which) {
  const bytes = readFileSync(file);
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
  return {
    animation: clip.name, interpolant: clip.tracks[0].createInterpolant.name || String(clip.tracks[0].getInterpolation()),
    load_ms: loaded - started, play_ms: played - loaded, positions,
  };
}

const args = process.argv.slice(2);
const jobs = args[0] === "--jobs"
  ? JSON.parse(readFileSync(args[1], "utf8"))
  : [{ file: args[0], times: JSON.parse(readFileSync(args[1], "utf8")), animation: args[2] ?? "0" }];
for (const job of jobs) {
  console.log(JSON.stringify(await play(job.file, job.times, job.animation ?? 0)));
}
