// three.js's own CatmullRomCurve3, as a tool for run_vectors.js (its conformanceBuild hook).
// The real library, not a model: THREE_PATH names its build/three.cjs (.ci/node's pinned copy).
// 'catmullrom' with tension (1 - τ) / 2 is TCB with that τ and γ = β = 0 at uniform steps;
// three.js has no key times, so each segment i is sampled at curve parameter (i + s) / m,
// s = (t - t_i) / Δ_i, over the m segments. It gives positions only.
"use strict";
const THREE = require(process.env.THREE_PATH);

class NotApplicable extends Error {
  constructor(message) {
    super(message);
    this.name = "NotApplicable";
  }
}

exports.conformanceBuild = function conformanceBuild(c) {
  const all = (values, x) => values.every((y) => y === x);
  if (c.matchSpeed) throw new NotApplicable("CatmullRomCurve3 has no speed matching");
  if (Array.isArray(c.ends)) throw new NotApplicable("CatmullRomCurve3 takes no end tangents");
  if (!all(c.continuity, 0) || !all(c.bias, 0) || !all(c.tension, c.tension[0])) {
    throw new NotApplicable("CatmullRomCurve3 has one tension and no continuity or bias");
  }
  const dim = c.points[0].length;
  const points = c.points.map((p) => new THREE.Vector3(p[0], p[1] || 0, p[2] || 0));
  const curve = new THREE.CatmullRomCurve3(points, c.ends === "closed", "catmullrom", (1 - c.tension[0]) / 2);
  const segments = c.times.length - 1;
  return {
    incoming: null,
    outgoing: null,
    evaluate(i, t) {
      const s = (t - c.times[i]) / (c.times[i + 1] - c.times[i]);
      const p = curve.getPoint((i + s) / segments);
      return [[p.x, p.y, p.z].slice(0, dim), null, null];
    },
  };
};
