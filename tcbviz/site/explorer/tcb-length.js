/* Arc length for tcb.js's splines: the length along the curve and its inverse, the time at a
 * length (what "constant speed" playback and the beads use).
 *
 * Classic script: window.tcbviz.tcbLength (or module.exports under node, where tcb.js
 * requires it); tcb.js calls attach(Spline, ldexp) to give its splines these methods.
 */
(function (root) {
  "use strict";
  var ns = root.tcbviz || {};
  var R = ns.repr || require("./tcb-repr.js");
  var TCBError = R.TCBError, pyFloat = R.pyFloat, pyType = R.pyType, pyRepr = R.pyRepr;

  /* Give Spline's prototype the arc-length methods; ldexp is tcb.js's exact power-of-two scaling. */
  function attach(Spline, ldexp) {
  /* ---- arc length (tcbviz/arclength.py computes the same to float64 rounding) ----
   * Per segment, the length is the integral over u in [0, 1] of |P'(u)| = |B + 2Cu + 3Du²|.
   * Here by adaptive 16-point Gauss–Legendre: an interval is halved until its two halves
   * agree with the whole to 1e-14, which resolves the near-zeros of the speed (τ = 1 keys,
   * turn-backs; cut first at the speed's critical points, where a kink can fool the test).
   * tcbviz/arclength.py cuts around every root of the quartic q instead. Both are accurate to
   * rounding; tests/test_tcbjs.py holds them to 1e-12 of each other. */
  // numpy.polynomial.legendre.leggauss(16), every digit of the float64s
  var GL_X = [-0.9894009349916499, -0.9445750230732326, -0.8656312023878318, -0.755404408355003, -0.6178762444026438, -0.45801677765722737, -0.2816035507792589, -0.09501250983763744,
    0.09501250983763744, 0.2816035507792589, 0.45801677765722737, 0.6178762444026438, 0.755404408355003, 0.8656312023878318, 0.9445750230732326, 0.9894009349916499];
  var GL_W = [0.027152459411754176, 0.062253523938647456, 0.0951585116824926, 0.12462897125553407, 0.1495959888165767, 0.16915651939500265, 0.18260341504492364, 0.18945061045506864,
    0.18945061045506864, 0.18260341504492364, 0.16915651939500265, 0.1495959888165767, 0.12462897125553407, 0.0951585116824926, 0.062253523938647456, 0.027152459411754176];

  function unitSpeed(g, u) {
    var sum = 0, largest = 0, v = [];
    for (var j = 0; j < g.B.length; j++) {
      v.push(g.B[j] + u * (2 * g.C[j] + 3 * g.D[j] * u));
      largest = Math.max(largest, Math.abs(v[j]));
    }
    if (largest === 0) return 0;
    for (var k = 0; k < v.length; k++) { var y = v[k] / largest; sum += y * y; }
    return largest * Math.sqrt(sum);
  }

  function gaussLegendre(g, a, b) {
    var half = (b - a) / 2, mid = (a + b) / 2, total = 0;
    for (var k = 0; k < 16; k++) total += GL_W[k] * unitSpeed(g, mid + half * GL_X[k]);
    return half * total;
  }

  /* Halves agreeing with the whole to 1e-14 means each half is far better than that (the
   * rule converges like ρ^-32); 1e-14 stays above the rounding of a 16-term sum, so smooth
   * stretches stop at once and only an interval holding a near-zero of the speed descends. */
  function adaptive(g, a, b, whole, depth, scale) {
    var m = (a + b) / 2, left = gaussLegendre(g, a, m), right = gaussLegendre(g, m, b), both = left + right;
    if (depth >= 60 || m <= a || m >= b || Math.abs(both - whole) <= 1e-14 * Math.abs(both) + 1e-17 * scale) return both;
    return adaptive(g, a, m, left, depth + 1, scale) + adaptive(g, m, b, right, depth + 1, scale);
  }

  function dot(x, y) { var t = 0; for (var j = 0; j < x.length; j++) t += x[j] * y[j]; return t; }

  /* Real roots in (0, 1) of q'(u)/2 = P'·P'' = 18D·D u³ + 18C·D u² + (6B·D + 4C·C)u + 2B·C,
   * where the speed has its minima and maxima (arclength._critical_points): the cubic's own
   * critical points cut [0, 1] into monotone stretches, and a sign change on one is bisected
   * to the last bit. */
  function criticalPoints(g) {
    var c3 = 18 * dot(g.D, g.D), c2 = 18 * dot(g.C, g.D), c1 = 6 * dot(g.B, g.D) + 4 * dot(g.C, g.C), c0 = 2 * dot(g.B, g.C);
    var f = function (u) { return ((c3 * u + c2) * u + c1) * u + c0; };
    var edges = [0, 1];
    // the stationary points of the cubic: roots of 3c3 u² + 2c2 u + c1
    var qa = 3 * c3, qb = 2 * c2, qc = c1;
    if (qa !== 0) {
      var disc = qb * qb - 4 * qa * qc;
      if (disc >= 0) {
        var r = Math.sqrt(disc), big = -0.5 * (qb + (qb >= 0 ? r : -r));
        [big / qa, big !== 0 ? qc / big : NaN].forEach(function (x) { if (x > 0 && x < 1) edges.push(x); });
      }
    } else if (qb !== 0) {
      var x = -qc / qb;
      if (x > 0 && x < 1) edges.push(x);
    }
    edges.sort(function (a, b) { return a - b; });
    var roots = [];
    for (var k = 0; k + 1 < edges.length; k++) {
      var lo = edges[k], hi = edges[k + 1], flo = f(lo), fhi = f(hi);
      if (flo === 0 && lo > 0) { roots.push(lo); continue; }
      if (!(flo < 0 && fhi > 0) && !(flo > 0 && fhi < 0)) continue;
      for (var it = 0; it < 200 && hi - lo > 0; it++) {
        var mid = (lo + hi) / 2;
        if (mid <= lo || mid >= hi) break;
        var fm = f(mid);
        if ((fm < 0) === (flo < 0)) { lo = mid; flo = fm; } else hi = mid;
      }
      roots.push((lo + hi) / 2);
    }
    return roots;
  }

  function piecewise(g, a, b) { // adaptive Gauss–Legendre over [a, b], one monotone stretch
    if (!(b > a)) return 0;
    var whole = gaussLegendre(g, a, b);
    return adaptive(g, a, b, whole, 0, Math.abs(whole));
  }

  function segmentLength(g, u) {
    if (!(u > 0)) return 0;
    if (!g.cuts) g.cuts = criticalPoints(g);
    var total = 0, start = 0;
    for (var k = 0; k < g.cuts.length && g.cuts[k] < u; k++) {
      total += piecewise(g, start, g.cuts[k]);
      start = g.cuts[k];
    }
    return total + piecewise(g, start, u);
  }

  /* The cumulative length at every key (unit scale), built on first use. */
  Spline.prototype.lengthTable = function () {
    if (!this._lengths) {
      var table = [0], pieces = this._pieces || [];
      for (var i = 0; i < this.unit.length; i++) {
        if (pieces[i] === undefined || pieces[i] === null) pieces[i] = segmentLength(this.unit[i], 1);
        table.push(table[i] + pieces[i]);
      }
      this._pieces = pieces;
      this._lengths = table;
    }
    return this._lengths;
  };

  /* Take over the lengths of ``previous``'s segments that are the same cubic (equal A, B, C,
   * D at the same scale): only the others are integrated again when the table is built. The
   * table is the same bits as a fresh one (same per-segment values, summed in the same order);
   * a drag changes at most four segments of thousands. */
  /* Take over the lengths of ``previous``'s segments that are the same cubic (equal A, B, C,
   * D at the same scale): only the others are integrated again when the table is built, and
   * the table is the same bits as a fresh one (the same per-segment values, summed in the same
   * order). A drag changes at most four segments of thousands. */
  Spline.prototype.adoptLengths = function (previous) {
    if (!previous || previous.exponent !== this.exponent || previous.unit.length !== this.unit.length) return this;
    previous.lengthTable();
    var same = function (a, b) {
      for (var j = 0; j < a.length; j++) if (a[j] !== b[j]) return false;
      return a.length === b.length;
    };
    var pieces = [];
    for (var i = 0; i < this.unit.length; i++) {
      var g = this.unit[i], h = previous.unit[i];
      pieces.push(same(g.A, h.A) && same(g.B, h.B) && same(g.C, h.C) && same(g.D, h.D) ? previous._pieces[i] : null);
    }
    this._pieces = pieces;
    this._lengths = null;
    return this;
  };

  Spline.prototype.segmentAt = function (t) {
    var i = this.segmentOf(this.timeExponent ? ldexp(t, -this.timeExponent) : t);
    var u = (t - this.times[i]) / (this.times[i + 1] - this.times[i]);
    return { i: i, u: Math.min(1, Math.max(0, u)) };
  };

  /* The whole arc length, as TCBSpline.length. */
  Spline.prototype.length = function () {
    var table = this.lengthTable();
    return ldexp(table[table.length - 1], this.exponent);
  };

  /* Arc length from the start to time t, as TCBSpline.arc_length. */
  Spline.prototype.arcLength = function (t) {
    this.derivative(t, 0); // the same checks of t, with the same messages
    var at = this.segmentAt(t), table = this.lengthTable();
    if (at.i === this.unit.length - 1 && at.u === 1) return ldexp(table[table.length - 1], this.exponent);
    return ldexp(table[at.i] + segmentLength(this.unit[at.i], at.u), this.exponent);
  };

  /* The gap from |x| to the next float64 up, as numpy's spacing. */
  var spacingView = new DataView(new ArrayBuffer(8));
  function spacing(x) {
    x = Math.abs(x);
    spacingView.setFloat64(0, x);
    var hi = spacingView.getUint32(0), lo = (spacingView.getUint32(4) + 1) >>> 0;
    spacingView.setUint32(0, lo === 0 ? hi + 1 : hi);
    spacingView.setUint32(4, lo);
    return spacingView.getFloat64(0) - x;
  }

  /* The time at which the arc length is s, as TCBSpline.time_at_length: safeguarded Newton
   * on the monotone length of the segment, bisection where a step leaves the bracket. */
  Spline.prototype.timeAtLength = function (s) {
    var total = this.length();
    if (total === 0) throw new TCBError("ValueError", "the curve has length 0 (every key at one point): no time corresponds to a length");
    if (typeof s !== "number") throw new TCBError("TypeError", "s must be real numbers, not " + pyType(s) + " " + pyRepr(s));
    if (!Number.isFinite(s)) throw new TCBError("ValueError", "s must be finite: s=" + pyFloat(s));
    // within four roundings of an end is that end (_validate.as_lengths): total * k / (n - 1) lands there
    var slack = 4 * spacing(total);
    if (s < -slack || s > total + slack) {
      throw new TCBError("ValueError", "s=" + pyFloat(s) + " is outside the curve's length range [0.0, " + pyFloat(total) + "]");
    }
    s = Math.min(Math.max(s, 0), total);
    var table = this.lengthTable(), target = ldexp(s, -this.exponent), lo = 0, hi = table.length - 2;
    while (lo < hi) { var mid = (lo + hi + 1) >> 1; if (table[mid] <= target) lo = mid; else hi = mid - 1; }
    var i = lo, g = this.unit[i], rest = target - table[i], whole = table[i + 1] - table[i];
    var low = 0, high = 1, u = whole > 0 ? Math.min(1, Math.max(0, rest / whole)) : 0;
    var noise = Math.pow(2, -50) * Math.max(Math.abs(target), whole);
    for (var k = 0; k < 100; k++) {
      var f = segmentLength(g, u) - rest;
      if (Math.abs(f) <= noise) break;
      if (f < 0) low = u; else high = u;
      var speed = unitSpeed(g, u), step = u - f / speed;
      var next = speed > 0 && step > low && step < high ? step : (low + high) / 2;
      if (Math.abs(next - u) <= Math.pow(2, -52) * Math.max(1e-300, Math.abs(next)) || high - low <= Math.pow(2, -52)) { u = next; break; }
      u = next;
    }
    return Math.min(this.times[i] + u * (this.times[i + 1] - this.times[i]), this.times[this.times.length - 1]);
  };
  }

  var api = { attach: attach };
  if (typeof module !== "undefined" && module.exports) module.exports = api;
  else (root.tcbviz = root.tcbviz || {}).tcbLength = api;
})(globalThis);
