// Run the conformance vectors against tcb.js (or your own port: replace build() below).
// Usage: node run_vectors.js VECTORS.json [path/to/tcb.js]   Exit status 0 when every case passes.
// (Inside the tcbviz package tcb.js is found by itself; a copy elsewhere needs its path.)
"use strict";
const fs = require("fs");
const path = require("path");
const TCB_PATH = process.argv[3] || path.join(__dirname, "..", "site", "explorer", "tcb.js");
if (!process.argv[2] || !fs.existsSync(TCB_PATH)) {
  console.error("usage: node run_vectors.js VECTORS.json [path/to/tcb.js or your port]" +
    (process.argv[2] ? "; no tcb.js at " + TCB_PATH : ""));
  process.exit(2);
}
const TCB = require(path.resolve(TCB_PATH));
const doc = JSON.parse(fs.readFileSync(process.argv[2], "utf8"));
const num = (pair) => Number(pair[0]); // the shortest decimal reads back exactly in JavaScript
const vec = (v) => v.map(num);
const rtol = Object.fromEntries(Object.entries(doc.tolerance.rtol).map(([k, v]) => [k, num(v)]));

function build(c) { // your implementation goes here: return tangents and a segment evaluator
  const s = TCB.build({
    points: c.points.map(vec), times: vec(c.times), rule: c.rule, matchSpeed: c.match_speed,
    tension: vec(c.tension), continuity: vec(c.continuity), bias: vec(c.bias),
    ends: c.ends === "tangents" ? c.end_tangents.map(vec) : c.ends,
  });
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

function check(got, want, scale, tol, what, c) {
  if (want === null) return null;
  const w = vec(want);
  for (let j = 0; j < w.length; j++) {
    if (!(Math.abs(got[j] - w[j]) <= tol * scale)) return `${c.id}: ${what}: got ${got}, expected ${w}`;
  }
  return null;
}

let failed = 0;
for (const c of doc.cases) {
  let problem = null;
  try {
    const b = build(c);
    for (const k of c.keys) {
      problem = problem || check(b.incoming[k.index], k.incoming, num(k.scale), rtol.tangent, `incoming tangent ${k.index}`, c)
        || check(b.outgoing[k.index], k.outgoing, num(k.scale), rtol.tangent, `outgoing tangent ${k.index}`, c);
    }
    for (const smp of c.samples) {
      const t = num(smp.t), i = smp.segment, d = num(c.times[i + 1]) - num(c.times[i]);
      const scale = num(c.segments[i].scale), got = b.evaluate(i, t);
      ["position", "velocity", "acceleration"].forEach((q, order) => {
        problem = problem || check(got[order], smp[q], scale / d ** order, rtol[q], `${q} of segment ${i} at t=${t} (${smp.where})`, c);
      });
    }
  } catch (e) {
    problem = `${c.id}: raised ${e.name}: ${e.message}`;
  }
  if (problem) { failed++; console.log("FAIL " + problem); }
}
console.log(`${doc.cases.length - failed} passed, ${failed} failed, of ${doc.cases.length} cases`);
process.exit(failed ? 1 : 0);
