// Run the conformance vectors against tcb.js (or your own port: replace build() below).
// Usage: node run_vectors.js VECTORS.json [path/to/tcb.js] [--rules R1,R2] [--ends E1,E2]
//          [--global-dials] [--no-match-speed] [--precision float64|float32]
// The options declare what a tool supports (VTK's spline: --rules span --ends
// natural,tangents --global-dials --no-match-speed); the other cases are not applicable.
// Every quantity of every case is checked: one FAIL line per failing case (the first
// quantity that differed, and how many more did), the failures counted by quantity, key or
// segment and end condition, then the summary. Exit status 0 when every applicable case passes.
// --precision float32 judges a port that computes in float32 (Math.fround, Float32Array) by
// each case's own float32 tolerance; cases outside float32's range are not applicable.
// When a case fails, the first line is a diagnosis: which known variant of TCB reproduces
// what the port gave. tcbviz computes it from a recording of the outputs (--record FILE
// keeps one): the harness runs `tcbviz vectors --diagnose` (or the command in the TCBVIZ
// environment variable, e.g. "python3 -m tcbviz"); --no-diagnosis leaves it out.
// (Inside the tcbviz package tcb.js is found by itself; a copy elsewhere needs its path.)
"use strict";
const fs = require("fs");
const os = require("os");
const path = require("path");
const { spawnSync } = require("child_process");
const args = process.argv.slice(2), declared = {}, files = [];
for (let i = 0; i < args.length; i++) {
  if (args[i] === "--rules" || args[i] === "--ends") declared[args[i].slice(2)] = (args[++i] || "").split(",");
  else if (args[i] === "--global-dials") declared.globalDials = true;
  else if (args[i] === "--no-match-speed") declared.noMatchSpeed = true;
  else if (args[i] === "--precision" && ["float64", "float32"].includes(args[i + 1])) declared.precision = args[++i];
  else if (args[i] === "--record" && args[i + 1]) declared.record = args[++i];
  else if (args[i] === "--no-diagnosis") declared.noDiagnosis = true;
  else if (args[i].startsWith("--")) { files.length = 0; break; }
  else files.push(args[i]);
}
const TCB_PATH = files[1] || path.join(__dirname, "..", "site", "explorer", "tcb.js");
if (!files[0] || !fs.existsSync(TCB_PATH)) {
  console.error("usage: node run_vectors.js VECTORS.json [path/to/tcb.js or your port] [--rules R1,R2] " +
    "[--ends E1,E2] [--global-dials] [--no-match-speed] [--precision float64|float32] [--record FILE] [--no-diagnosis]" + (files[0] ? "; no tcb.js at " + TCB_PATH : ""));
  process.exit(2);
}
const TCB = require(path.resolve(TCB_PATH));
const doc = JSON.parse(fs.readFileSync(files[0], "utf8"));
const num = (pair) => Number(pair[0]); // the shortest decimal reads back exactly in JavaScript
const vec = (v) => v.map(num);
const rtol = Object.fromEntries(Object.entries(doc.tolerance.rtol).map(([k, v]) => [k, num(v)]));

// A module that exports conformanceBuild(inputs) is a tool of its own: it gets the case's
// numbers and returns { incoming, outgoing, evaluate(i, t) -> [position, velocity,
// acceleration] }, any of them left out (null) where the tool gives none; it throws an error
// named "NotApplicable" for a case it cannot express.
function build(c) { // your implementation goes here: return tangents and a segment evaluator
  const inputs = {
    points: c.points.map(vec), times: vec(c.times), rule: c.rule, matchSpeed: c.match_speed,
    tension: vec(c.tension), continuity: vec(c.continuity), bias: vec(c.bias),
    ends: c.ends === "tangents" ? c.end_tangents.map(vec) : c.ends,
  };
  if (typeof TCB.conformanceBuild === "function") return TCB.conformanceBuild(inputs);
  const s = TCB.build(inputs);
  return {
    incoming: s.incoming, outgoing: s.outgoing,
    // eq (1) on one segment, from its A, B, C, D in powers of s = (t - t_i)/Δ: the limit from
    // the left at a key is then just s = 1 on the segment before it
    evaluate(i, t) {
      const g = s.segments[i], t0 = s.times[i], d = s.times[i + 1] - t0, u = (t - t0) / d;
      return [
        g.A.map((a, j) => a + u * (g.B[j] + u * (g.C[j] + u * g.D[j]))),
        g.B.map((b, j) => (b + u * (2 * g.C[j] + 3 * u * g.D[j])) / d),
        g.C.map((c, j) => (2 * c + 6 * u * g.D[j]) / (d * d)),
      ];
    },
  };
}

// ---- every failure, counted by what it is ----
const counts = { quantity: {}, key: {}, segment: {}, ends: {} };
const count = (group, name) => { counts[group][name] = (counts[group][name] || 0) + 1; };

function check(got, want, scale, tol, what, quantity, place, found) {
  if (want === null || got === null || got === undefined) return; // nothing asked, or nothing given
  const w = vec(want);
  for (let j = 0; j < w.length; j++) {
    if (!(Math.abs(got[j] - w[j]) <= tol * scale)) {
      found.push(`${what}: got ${got}, expected ${w}`);
      count("quantity", quantity);
      count(place[0], place.join(" "));
      return;
    }
  }
}

// The case's tolerance per quantity under the chosen precision, or why it has none: float32
// takes the case's own float32.rtol (the file's rtol scaled by float32's epsilon, plus twice
// what rounding the inputs to float32 does to this case).
function tolerance(c) {
  if (declared.precision !== "float32") return { tol: rtol };
  if (!c.float32) throw new Error(`case ${c.id} has no float32 profile: the file is older than version 2`);
  if (!c.float32.rtol) return { why: c.float32.not_applicable };
  const own = num(c.float32.rtol);
  return { tol: Object.fromEntries(Object.keys(rtol).map((k) => [k, own])) };
}

function refused(c) { // what the tool declared it cannot express, or ""
  const same = (v) => v.every((x) => num(x) === num(v[0]));
  if (declared.rules && !declared.rules.includes(c.rule)) return "rule not declared";
  if (declared.ends && !declared.ends.includes(c.ends)) return "end condition not declared";
  if (declared.noMatchSpeed && c.match_speed) return "speed matching not declared";
  if (declared.globalDials && !(same(c.tension) && same(c.continuity) && same(c.bias))) return "per-key dials not declared";
  return "";
}

// ---- what the port gave, recorded for tcbviz's diagnosis; the report is held back for it ----
const recorded = {}, report = [];
const say = (line) => report.push(line);
const finite = (key, v) => (typeof v === "number" && !Number.isFinite(v) ? (Number.isNaN(v) ? "NaN" : v > 0 ? "Infinity" : "-Infinity") : v);

// Where the recording goes: what a link names, or the path when nothing is there yet; a
// folder, a FIFO or a device there is refused (exit 2) before any case runs.
function recordTarget(file) {
  let info;
  try { info = fs.statSync(file); } catch (e) { return file; }
  if (!info.isFile()) {
    console.error(`run_vectors: cannot write the recording ${file}: it is not a regular file (a folder, a FIFO ` +
      "or a device), and the harness replaces only regular files");
    process.exit(2);
  }
  return fs.realpathSync(file);
}
if (declared.record) declared.record = recordTarget(declared.record);

function writeRecording(file) { // whole or not at all: a partial file beside it, renamed once written
  const json = JSON.stringify({ format: "tcbviz-conformance-recording", version: 1, vectors_version: doc.version,
    precision: declared.precision || "float64", cases: recorded }, finite);
  try {
    fs.writeFileSync(file + ".partial", json);
    fs.renameSync(file + ".partial", file);
  } catch (e) {
    fs.rmSync(file + ".partial", { force: true });
    console.error(`run_vectors: cannot write the recording ${file}: ${e.code || e.message}`);
    process.exit(2);
  }
}

function diagnosis() { // tcbviz's one sentence, or why there is none
  const command = (process.env.TCBVIZ || "tcbviz").trim().split(/\s+/);
  const folder = fs.mkdtempSync(path.join(os.tmpdir(), "run_vectors-"));
  const file = declared.record || path.join(folder, "recording.json");
  try {
    if (!declared.record) writeRecording(file);
    const done = spawnSync(command[0], [...command.slice(1), "vectors", "--diagnose", file], { encoding: "utf8" });
    const line = ((done.stdout || "") + (done.stderr || "")).split("\n")[0];
    if (done.status === 0 && line.startsWith("diagnosis: ")) return line;
    return `diagnosis: unavailable: \`${command.join(" ")} vectors --diagnose\` did not run (${done.error ? done.error.message : line || "no output"}); ` +
      'set TCBVIZ to tcbviz\'s command, e.g. TCBVIZ="python3 -m tcbviz", or keep --record FILE for later';
  } finally {
    fs.rmSync(folder, { recursive: true, force: true });
  }
}

let failed = 0, notApplicable = 0;
for (const c of doc.cases) {
  const { tol, why } = tolerance(c);
  if (why || refused(c)) { notApplicable++; continue; }
  const found = [];
  try {
    const b = build(c);
    const side = (values, i) => (values ? values[i] || null : null);
    const outputs = recorded[c.id] = { incoming: b.incoming ? [] : null, outgoing: b.outgoing ? [] : null, samples: [] };
    for (const k of c.keys) {
      if (b.incoming) outputs.incoming.push(side(b.incoming, k.index));
      if (b.outgoing) outputs.outgoing.push(side(b.outgoing, k.index));
    }
    for (const k of c.keys) {
      const i = k.index;
      check(side(b.incoming, i), k.incoming, num(k.scale), tol.tangent, `incoming tangent of key ${i}`, "incoming tangent", ["key", i], found);
      check(side(b.outgoing, i), k.outgoing, num(k.scale), tol.tangent, `outgoing tangent of key ${i}`, "outgoing tangent", ["key", i], found);
    }
    for (const smp of c.samples) {
      const t = num(smp.t), i = smp.segment, d = num(c.times[i + 1]) - num(c.times[i]);
      const scale = num(c.segments[i].scale), got = b.evaluate(i, t);
      outputs.samples.push([0, 1, 2].map((order) => got[order] || null));
      ["position", "velocity", "acceleration"].forEach((q, order) => {
        check(got[order], smp[q], scale / d ** order, tol[q], `${q} of segment ${i} at t=${t} (${smp.where})`, q, ["segment", i], found);
      });
    }
  } catch (e) {
    if (e && e.name === "NotApplicable") { delete recorded[c.id]; notApplicable++; continue; }
    recorded[c.id] = { raised: `${e.name}: ${e.message}` };
    found.push(`raised ${e.name}: ${e.message}`);
    count("quantity", "the build");
  }
  if (found.length) {
    failed++;
    count("ends", c.ends);
    say(`FAIL ${c.id}: ${found[0]}` + (found.length > 1 ? ` (and ${found.length - 1} more)` : ""));
  }
}
if (failed) {
  say("failures by what they are (count of failing quantities, or of cases):");
  for (const [group, names] of Object.entries(counts)) {
    const shown = Object.entries(names).map(([name, n]) => `${name} ${n}`).join(", ");
    if (shown) say(`  by ${group}: ${shown}`);
  }
}
const applicable = doc.cases.length - notApplicable;
if (applicable === 0) { // nothing was run: no pass to report
  console.error("run_vectors: no case is applicable to what was declared (" + args.join(" ") +
    "); rules are eberly, kochanek-bartels, span, barry-goldman; ends natural, duplicate, reflect, closed, tangents");
  process.exit(2);
}
say(`${applicable - failed} passed, ${failed} failed, ${notApplicable} not applicable, of ${doc.cases.length} cases` +
  (declared.precision === "float32" ? " (the float32 profile)" : ""));
if (declared.record) writeRecording(declared.record);
if (failed && !declared.noDiagnosis) console.log(diagnosis());
console.log(report.join("\n"));
process.exit(failed ? 1 : 0);
