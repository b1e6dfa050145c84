/* tcbviz's Kochanek–Bartels evaluator, ported to the browser.
 *
 * A line-by-line port of tcbviz.TCBSpline (tcbviz/core/_validate.py, _tangents.py, _ends.py,
 * _hermite.py, _spline.py): the four rules for uneven key times, the end conditions,
 * eqs (12)-(13), the Hermite segments of eq (1), derivatives of orders 0-3, the power-of-two
 * rescaling that keeps points beyond 2**±256 and steps beyond 2**±64 exact, and the same
 * validation with the same messages. Its results equal Python's to the last bit on the
 * tested configurations (tests/site/test_explorer.py checks 1e-12 on 500 random ones, and the
 * float range's ends). Classic script, no dependencies beyond its parts: it works from file:// and defines
 * window.tcbviz.TCB, on the page's one tcbviz namespace (or module.exports under node). Its
 * parts: tcb-repr.js (Python's spelling of values and errors) and tcb-length.js (arc length),
 * loaded before it in a page and required by it under node.
 */
(function (root) {
  "use strict";
  var ns = root.tcbviz || {};
  var R = ns.repr || require("./tcb-repr.js"), L = ns.tcbLength || require("./tcb-length.js");
  var TCBError = R.TCBError, pyFloat = R.pyFloat, pyG3 = R.pyG3, pyType = R.pyType, pyStr = R.pyStr, pyRepr = R.pyRepr;

  var RULES = ["eberly", "kochanek-bartels", "span", "barry-goldman"];
  var END_CONDITIONS = ["natural", "duplicate", "reflect", "closed"];

  function where(name, index) {
    return index.length ? name + "[" + index.join(", ") + "]" : name;
  }

  function isReal(v) {
    return typeof v === "number";
  }

  /* The first leaf of nested arrays that is not a number, in row-major order, as
   * _validate._first_non_real finds it (booleans are not numbers). */
  function firstNonReal(value, prefix) {
    for (var i = 0; i < value.length; i++) {
      var item = value[i];
      if (Array.isArray(item)) {
        var hit = firstNonReal(item, prefix.concat([i]));
        if (hit) return hit;
      } else if (!isReal(item)) {
        return { index: prefix.concat([i]), item: item };
      }
    }
    return null;
  }

  /* numpy's shape of nested arrays, or null when they are ragged. */
  function shapeOf(value) {
    if (!Array.isArray(value)) return [];
    if (!value.length) return [0];
    var first = shapeOf(value[0]);
    if (first === null) return null;
    for (var i = 1; i < value.length; i++) {
      var other = shapeOf(value[i]);
      if (other === null || other.length !== first.length) return null;
      for (var k = 0; k < first.length; k++) if (other[k] !== first[k]) return null;
    }
    return [value.length].concat(first);
  }

  function raggedRow(value) { // _validate._first_ragged_row
    if (!value.length || !Array.isArray(value[0])) return "";
    var first = value[0].length;
    for (var i = 0; i < value.length; i++) {
      if (!Array.isArray(value[i])) return "; row " + i + " is a scalar while row 0 has " + first + " entries";
      if (value[i].length !== first) return "; row " + i + " has " + value[i].length + " entries while row 0 has " + first;
    }
    return "";
  }

  function flatten(value, out) {
    for (var i = 0; i < value.length; i++) {
      if (Array.isArray(value[i])) flatten(value[i], out); else out.push(value[i]);
    }
    return out;
  }

  /* Nested arrays of numbers -> {data: flat numbers, shape}; TypeError/ValueError as Python. */
  function realArray(value, name) {
    if (typeof value === "string") throw new TCBError("TypeError", name + " must be real numbers, not str " + pyStr(value));
    if (typeof value === "boolean") throw new TCBError("TypeError", name + " must be real numbers, not booleans");
    if (isReal(value)) return { data: [value], shape: [] };
    if (!Array.isArray(value)) { // None, a dict: numpy's 0-d object array
      throw new TCBError("TypeError", name + " must be real numbers; " + name + "=" + pyRepr(value) + " is " + pyType(value));
    }
    var hit = firstNonReal(value, []);
    if (hit) {
      throw new TCBError("TypeError", name + " must be real numbers; " + where(name, hit.index) + "=" +
        pyRepr(hit.item) + " is " + pyType(hit.item));
    }
    var shape = shapeOf(value);
    if (shape === null) throw new TCBError("ValueError", name + " must be a rectangular array" + raggedRow(value));
    return { data: flatten(value, []), shape: shape };
  }

  function shapeText(shape) {
    return "(" + shape.join(", ") + (shape.length === 1 ? ",)" : ")");
  }

  function unravel(i, shape) {
    var index = [];
    for (var k = shape.length - 1; k >= 0; k--) { index.unshift(i % shape[k]); i = Math.floor(i / shape[k]); }
    return index;
  }

  function checkFinite(array, name) {
    for (var i = 0; i < array.data.length; i++) {
      if (!Number.isFinite(array.data[i])) {
        throw new TCBError("ValueError", name + " must be finite: " + where(name, unravel(i, array.shape)) + "=" + pyFloat(array.data[i]));
      }
    }
  }

  function asPoints(points) {
    var a = realArray(points, "points");
    if (a.shape.length !== 2) {
      throw new TCBError("ValueError", "points must have shape (n, d): n >= 2 keys of d >= 1 coordinates; got a " +
        a.shape.length + "-d array of shape " + shapeText(a.shape) +
        (a.shape.length === 1 ? " (for scalar keys pass points[:, None])" : ""));
    }
    if (a.shape[0] < 2) throw new TCBError("ValueError", "points must hold at least 2 keys; got " + a.shape[0]);
    if (a.shape[1] < 1) throw new TCBError("ValueError", "points must have at least 1 coordinate per key; got shape (n, 0)");
    checkFinite(a, "points");
    var rows = [];
    for (var i = 0; i < a.shape[0]; i++) rows.push(a.data.slice(i * a.shape[1], (i + 1) * a.shape[1]));
    return rows;
  }

  function asTimes(times, length, hint) {
    if (times === null || times === undefined) {
      var uniform = [];
      for (var i = 0; i < length; i++) uniform.push(i);
      return uniform;
    }
    var a = realArray(times, "times");
    if (a.shape.length !== 1 || a.shape[0] !== length) {
      throw new TCBError("ValueError", "times must have shape (" + length + ",)" + hint + "; got shape " + shapeText(a.shape));
    }
    checkFinite(a, "times");
    var t = a.data;
    for (var k = 1; k < t.length; k++) {
      if (!Number.isFinite(t[k] - t[k - 1])) {
        throw new TCBError("ValueError", "times[" + k + "] - times[" + (k - 1) + "] = " + pyFloat(t[k]) + " - " +
          pyFloat(t[k - 1]) + " overflows float64; shift or rescale the times");
      }
      if (!(t[k] - t[k - 1] > 0)) {
        throw new TCBError("ValueError", "times must increase strictly: times[" + k + "]=" + pyFloat(t[k]) +
          " is not greater than times[" + (k - 1) + "]=" + pyFloat(t[k - 1]));
      }
    }
    return t;
  }

  function asParameter(value, name, length) {
    var a = realArray(value, name);
    if (a.shape.length === 0) {
      var scalar = a.data[0];
      if (!Number.isFinite(scalar)) throw new TCBError("ValueError", name + " must be finite; got " + pyFloat(scalar));
      if (!(scalar >= -1 && scalar <= 1)) {
        throw new TCBError("ValueError", name + "=" + pyFloat(scalar) + " is outside the valid range [-1, 1]");
      }
      var full = [];
      for (var i = 0; i < length; i++) full.push(scalar);
      return full;
    }
    if (a.shape.length !== 1 || a.shape[0] !== length) {
      throw new TCBError("ValueError", name + " must be a scalar or have one value per key, shape (" + length +
        ",); got shape " + shapeText(a.shape));
    }
    checkFinite(a, name);
    for (var k = 0; k < length; k++) {
      if (a.data[k] < -1 || a.data[k] > 1) {
        throw new TCBError("ValueError", name + "[" + k + "]=" + pyFloat(a.data[k]) + " is outside the valid range [-1, 1]");
      }
    }
    return a.data;
  }

  function asChoice(value, name, choices) {
    var listed = choices.map(function (c) { return "'" + c + "'"; }).join(", ");
    if (typeof value !== "string") {
      throw new TCBError("TypeError", name + " must be one of " + listed + "; got " + pyType(value) + " " + pyRepr(value));
    }
    if (choices.indexOf(value) < 0) throw new TCBError("ValueError", name + " must be one of " + listed + "; got " + pyStr(value));
    return value;
  }

  function asVector(value, name, dim) {
    var a = realArray(value, name);
    if (a.shape.length !== 1 || a.shape[0] !== dim) {
      throw new TCBError("ValueError", name + " must have shape (" + dim + ",) like a point; got shape " + shapeText(a.shape));
    }
    checkFinite(a, name);
    return a.data;
  }

  /* ---- the mathematics: the note's eqs (6)-(13) and (1) ---- */

  function weights(tau, gamma, beta) { // eqs (6)-(7): a, b, c, d per key
    return tau.map(function (t, i) {
      var slack = 1 - t, cp = 1 + gamma[i], cm = 1 - gamma[i], bp = 1 + beta[i], bm = 1 - beta[i];
      return { a: slack * cp * bp, b: slack * cm * bm, c: slack * cm * bp, d: slack * cp * bm };
    });
  }

  function scale(v, s) { return v.map(function (x) { return x * s; }); }
  function sub(u, v) { return u.map(function (x, k) { return x - v[k]; }); }

  function neighbours(points, times, ends) { // tcbviz/ends.py
    var n = points.length, prev = [], next = [], dPrev = [], dNext = [], i;
    if (ends === "closed") {
      for (i = 0; i < n; i++) {
        next.push(sub(points[(i + 1) % n], points[i]));
        dNext.push(times[i + 1] - times[i]);
      }
      for (i = 0; i < n; i++) {
        prev.push(next[(i + n - 1) % n]);
        dPrev.push(dNext[(i + n - 1) % n]);
      }
      return { prev: prev, next: next, dPrev: dPrev, dNext: dNext };
    }
    var chords = [], steps = [];
    for (i = 0; i < n - 1; i++) {
      chords.push(sub(points[i + 1], points[i]));
      steps.push(times[i + 1] - times[i]);
    }
    var zero = points[0].map(function () { return 0; });
    var first = ends === "duplicate" ? zero : chords[0];
    var last = ends === "duplicate" ? zero : chords[chords.length - 1];
    prev = [first].concat(chords);
    next = chords.concat([last]);
    dPrev = [steps[0]].concat(steps);
    dNext = steps.concat([steps[steps.length - 1]]);
    return { prev: prev, next: next, dPrev: dPrev, dNext: dNext };
  }

  /* The rules (tcbviz/tangents.py), in the same overflow-free forms and order of operations. */
  function rule(name, nb, w) {
    var incoming = [], outgoing = [];
    for (var i = 0; i < w.length; i++) {
      var vPrev = nb.prev[i].map(function (x) { return x / nb.dPrev[i]; });
      var vNext = nb.next[i].map(function (x) { return x / nb.dNext[i]; });
      var sharePrev = 1 / (1 + nb.dNext[i] / nb.dPrev[i]);
      var shareNext = 1 / (1 + nb.dPrev[i] / nb.dNext[i]);
      var k = w[i], tin, tout;
      if (name === "eberly") {
        tin = vPrev.map(function (x, j) { return 0.5 * (k.c * x + k.d * vNext[j]); });
        tout = vPrev.map(function (x, j) { return 0.5 * (k.a * x + k.b * vNext[j]); });
      } else if (name === "kochanek-bartels") {
        var ratio = nb.dNext[i] / nb.dPrev[i];
        tin = vPrev.map(function (x, j) { return shareNext * (k.c * x + k.d * ratio * vNext[j]); });
        tout = vPrev.map(function (x, j) { return sharePrev * (k.a * x / ratio + k.b * vNext[j]); });
      } else if (name === "span") {
        tin = vPrev.map(function (x, j) { return k.c * sharePrev * x + k.d * shareNext * vNext[j]; });
        tout = vPrev.map(function (x, j) { return k.a * sharePrev * x + k.b * shareNext * vNext[j]; });
      } else { // barry-goldman
        tin = vPrev.map(function (x, j) { return k.c * shareNext * x + k.d * sharePrev * vNext[j]; });
        tout = vPrev.map(function (x, j) { return k.a * shareNext * x + k.b * sharePrev * vNext[j]; });
      }
      incoming.push(tin);
      outgoing.push(tout);
    }
    return { incoming: incoming, outgoing: outgoing };
  }

  function length(v) { // tangents.lengths: scaled by the largest component
    var largest = 0;
    v.forEach(function (x) { largest = Math.max(largest, Math.abs(x)); });
    if (largest === 0) return 0;
    var sum = 0;
    v.forEach(function (x) { var y = x / largest; sum += y * y; });
    return largest * Math.sqrt(sum);
  }

  function matchSpeed(incoming, outgoing) { // eqs (12)-(13)
    for (var i = 0; i < incoming.length; i++) {
      var li = length(incoming[i]), lo = length(outgoing[i]);
      var longest = Math.max(li, lo);
      var s = longest > 0 ? longest : 1;
      var ri = li / s, ro = lo / s;
      var total = longest > 0 ? ri + ro : 2;
      incoming[i] = scale(incoming[i], 2 * ro / total);
      outgoing[i] = scale(outgoing[i], 2 * ri / total);
    }
  }

  function naturalStart(p0, p1, delta, incoming1) { // ends.natural_start
    return p0.map(function (x, j) { return 0.5 * (3 * (p1[j] - x) / delta - incoming1[j]); });
  }

  function naturalEnd(pPrev, pLast, delta, outgoingPrev) { // ends.natural_end
    return pLast.map(function (x, j) { return 0.5 * (3 * (x - pPrev[j]) / delta - outgoingPrev[j]); });
  }

  /* frexp's exponent: x = m * 2**e with 0.5 <= |m| < 1 (x finite, nonzero). */
  function frexpExponent(x) {
    var e = Math.floor(Math.log2(Math.abs(x))) + 1;
    if (ldexp(Math.abs(x), -e) >= 1) e += 1;
    else if (ldexp(Math.abs(x), -e) < 0.5) e -= 1;
    return e;
  }

  /* x * 2**k, exact (as numpy.ldexp) while the result stays normal: powers in steps. */
  function ldexp(x, k) {
    while (k > 1000) { x *= Math.pow(2, 1000); k -= 1000; }
    while (k < -1000) { x *= Math.pow(2, -1000); k += 1000; }
    return x * Math.pow(2, k);
  }

  var POINT_LIMIT = 256, STEP_LIMIT = 64; // spline._POINT_LIMIT, _STEP_LIMIT

  /* spline._binary_exponent: the power of two that brings the largest magnitude near 1, or 0. */
  function binaryExponent(values, limit) {
    var largest = 0;
    values.forEach(function (x) { largest = Math.max(largest, Math.abs(x)); });
    var exponent = largest > 0 ? frexpExponent(largest) : 0;
    return Math.abs(exponent) > limit ? exponent : 0;
  }

  function scaled(rows, k) { return k ? rows.map(function (r) { return r.map(function (x) { return ldexp(x, k); }); }) : rows; }

  /* Build a spline: the same keyword arguments as TCBSpline, with matchSpeed for match_speed.
   * Like TCBSpline, it works on points scaled by 2**-e and time steps by 2**-te (exact powers
   * of two) when they lie beyond 2**±256 and 2**±64, so that nothing overflows or underflows
   * where the curve itself is representable; what it reports is scaled back. */
  function build(options) {
    var o = options || {};
    var ruleName = asChoice(o.rule === undefined ? "eberly" : o.rule, "rule", RULES);
    var match = o.matchSpeed === undefined ? false : o.matchSpeed;
    if (typeof match !== "boolean") {
      throw new TCBError("TypeError", "match_speed must be True or False; got " + pyType(match) + " " + pyRepr(match));
    }
    var given = asPoints(o.points);
    var n = given.length, dim = given[0].length;
    var ends = o.ends === undefined ? "natural" : o.ends, endTangents = null;
    if (typeof ends === "string" || !Array.isArray(ends)) {
      ends = asChoice(ends, "ends", END_CONDITIONS);
    } else {
      if (ends.length !== 2) {
        throw new TCBError("ValueError", "ends given as tangents must be a pair (start_tangent, end_tangent); got " + ends.length + " items");
      }
      endTangents = [asVector(ends[0], "ends[0] (start tangent)", dim), asVector(ends[1], "ends[1] (end tangent)", dim)];
      ends = "tangents";
    }
    var closed = ends === "closed";
    var times = asTimes(o.times, closed ? n + 1 : n, closed ? " (n + 1 entries for a closed curve)" : "");
    var tension = asParameter(o.tension === undefined ? 0 : o.tension, "tension", n);
    var continuity = asParameter(o.continuity === undefined ? 0 : o.continuity, "continuity", n);
    var bias = asParameter(o.bias === undefined ? 0 : o.bias, "bias", n);

    var delta = [];
    for (var i = 0; i < times.length - 1; i++) delta.push(times[i + 1] - times[i]);
    var e = binaryExponent([].concat.apply([], given), POINT_LIMIT);
    if (endTangents) { // HermiteSpline._prepare: the given tangents' reach, scaled, within 2**POINT_LIMIT
      var reach = 0, step = 0;
      endTangents[0].concat(endTangents[1]).forEach(function (x) { reach = Math.max(reach, Math.abs(x)); });
      for (var q = 0; q < times.length - 1; q++) step = Math.max(step, times[q + 1] - times[q]);
      reach *= step;
      if (Number.isFinite(reach) && reach > 0) e = Math.max(e, frexpExponent(reach) - POINT_LIMIT);
    }
    var te = binaryExponent(delta, STEP_LIMIT);
    var points = scaled(given, -e);

    var w = weights(tension, continuity, bias), incoming, outgoing;
    var nb = neighbours(points, times, ends);
    var t = rule(ruleName, nb, w);
    incoming = t.incoming; outgoing = t.outgoing;
    if (match) matchSpeed(incoming, outgoing);
    var start = endTangents ? scaled([endTangents[0]], -e)[0] : null, stop = endTangents ? scaled([endTangents[1]], -e)[0] : null;
    applyEnds(ends, points, delta, incoming, outgoing, start, stop);
    // eq (1): A, B, C, D of every segment (hermite.hermite_coefficients), then PPoly's power
    // form over the scaled steps (hermite.power_coefficients)
    var segments = [], power = [], unit = [];
    for (var q2 = 0; q2 < delta.length; q2++) {
      var piece = segment(points, incoming, outgoing, delta, q2, e, te);
      segments.push(piece.segment); power.push(piece.power); unit.push(piece.unit);
    }
    var scaledIn = incoming, scaledOut = outgoing;
    incoming = scaled(incoming, e);
    outgoing = scaled(outgoing, e);
    var overflow = overflowError(given, delta);
    if (!allFinite(incoming) || !allFinite(outgoing)) throw overflow("tangents");
    var coefficientsFinite = segments.every(function (g) { return allFinite([g.A, g.B, g.C, g.D]); }) &&
      power.every(function (c) { return allFinite(c); });
    if (!coefficientsFinite) throw overflow("segment coefficients");
    var spline = new Spline(given, times, tension, continuity, bias, ruleName, ends, match, incoming, outgoing, segments);
    spline.power = power;
    spline.exponent = e;
    spline.timeExponent = te;
    spline.breaks = times.map(function (x) { return ldexp(x, -te); });
    spline.unit = unit; // A, B, C, D of every segment, points scaled by 2**-e (arc length)
    // what rebuild needs to redo a few keys: the weights, the unscaled tangents, the steps
    spline.build = { w: w, delta: delta, scaledIn: scaledIn, scaledOut: scaledOut, start: start, stop: stop };
    return spline;
  }

  function allFinite(rows) { return rows.every(function (r) { return r.every(Number.isFinite); }); }

  function overflowError(given, delta) {
    return function (what) {
      var largest = 0, shortest = Infinity, longest = 0;
      given.forEach(function (r) { r.forEach(function (x) { largest = Math.max(largest, Math.abs(x)); }); });
      delta.forEach(function (d) { shortest = Math.min(shortest, d); longest = Math.max(longest, d); });
      return new TCBError("ValueError", "the " + what + " overflow float64: points up to " + pyG3(largest) +
        " over time steps from " + pyG3(shortest) + " to " + pyG3(longest) + "; rescale the points or the times");
    };
  }

  /* The end conditions that replace tangents after the rule: natural ends (ends.natural_start,
   * natural_end; two keys: the straight line) and given end tangents. In place. */
  function applyEnds(ends, points, delta, incoming, outgoing, start, stop) {
    var n = points.length;
    if (ends === "natural") {
      if (n === 2) {
        var line = sub(points[1], points[0]).map(function (x) { return x / delta[0]; });
        incoming[0] = line.slice(); incoming[1] = line.slice();
        outgoing[0] = line.slice(); outgoing[1] = line.slice();
      } else {
        outgoing[0] = naturalStart(points[0], points[1], delta[0], incoming[1]);
        incoming[n - 1] = naturalEnd(points[n - 2], points[n - 1], delta[n - 2], outgoing[n - 2]);
      }
      incoming[0] = outgoing[0].slice();
      outgoing[n - 1] = incoming[n - 1].slice();
    } else if (start) {
      incoming[0] = start.slice(); outgoing[0] = start.slice();
      incoming[n - 1] = stop.slice(); outgoing[n - 1] = stop.slice();
    }
  }

  /* Segment s: eq (1)'s A, B, C, D (hermite.hermite_coefficients) at the points' scale, the
   * power form over the scaled step (hermite.power_coefficients), and both scaled back. */
  function segment(points, incoming, outgoing, delta, s, e, te) {
    var n = points.length, p0 = points[s], p1 = points[(s + 1) % n], arriving = incoming[(s + 1) % n];
    var chord = sub(p1, p0);
    var stepOut = outgoing[s].map(function (x) { return delta[s] * x; });
    var stepIn = arriving.map(function (x) { return delta[s] * x; });
    var g = {
      A: p0.slice(),
      B: stepOut,
      C: chord.map(function (x, j) { return 3 * x - 2 * stepOut[j] - stepIn[j]; }),
      D: chord.map(function (x, j) { return -2 * x + stepOut[j] + stepIn[j]; }),
    };
    var inv = 1 / ldexp(delta[s], -te);
    var power = [
      g.D.map(function (d) { return d * inv * inv * inv; }),
      g.C.map(function (c) { return c * inv * inv; }),
      g.B.map(function (b) { return b * inv; }),
      g.A.slice(),
    ];
    return { segment: { A: scaled([g.A], e)[0], B: scaled([g.B], e)[0], C: scaled([g.C], e)[0], D: scaled([g.D], e)[0] },
      power: power, unit: g };
  }

  /* The spline of ``previous`` with the keys ``moved`` at new positions ``points`` (everything
   * else as before): only the tangents of the moved keys and their neighbours, and the
   * segments they bound, are computed again, by the same functions as build, so the result is
   * the same bits as build(options) (tests/test_tcbjs.py checks it). Anything that a
   * local change cannot settle (a new scale, a bad value) goes to build, for its messages. */
  function rebuild(previous, options, moved) {
    var info = previous && previous.build, points0 = options.points, n = points0.length;
    if (!info || previous.exponent !== 0 || n !== previous.points.length || !moved.length || !sameSettings(previous, options)) {
      return build(options);
    }
    var dim = previous.dim, largest = 0;
    for (var i = 0; i < n; i++) {
      var row = points0[i];
      for (var j = 0; j < row.length; j++) { var v = Math.abs(row[j]); if (v > largest) largest = v; }
    }
    if (largest > 0 && Math.abs(frexpExponent(largest)) > POINT_LIMIT) return build(options);
    var given = previous.points.slice();
    for (var m = 0; m < moved.length; m++) {
      var k = moved[m], r = points0[k];
      if (!Array.isArray(r) || r.length !== dim || !r.every(function (x) { return typeof x === "number" && Number.isFinite(x); })) return build(options);
      given[k] = r.slice();
    }
    var ends = previous.ends, closed = ends === "closed", w = info.w, delta = info.delta, te = previous.timeExponent;
    var incoming = info.scaledIn.slice(), outgoing = info.scaledOut.slice(), keys = {};
    moved.forEach(function (c) {
      for (var d = -1; d <= 1; d++) { var q = closed ? (c + d + n) % n : c + d; if (q >= 0 && q < n) keys[q] = true; }
    });
    var list = Object.keys(keys).map(Number);
    list.forEach(function (q) {
      var one = keyNeighbours(given, previous.times, ends, q);
      var t = rule(previous.rule, { prev: [one.prev], next: [one.next], dPrev: [one.dPrev], dNext: [one.dNext] }, [w[q]]);
      if (previous.matchSpeed) matchSpeed(t.incoming, t.outgoing);
      incoming[q] = t.incoming[0]; outgoing[q] = t.outgoing[0];
    });
    applyEnds(ends, given, delta, incoming, outgoing, info.start, info.stop);
    if (ends === "natural" || info.start) { keys[0] = true; keys[n - 1] = true; }
    var segs = {};
    Object.keys(keys).map(Number).forEach(function (q) {
      if (q < delta.length) segs[q] = true;
      var before = closed ? (q - 1 + n) % n : q - 1;
      if (before >= 0 && before < delta.length) segs[before] = true;
    });
    var segments = previous.segments.slice(), power = previous.power.slice(), unit = previous.unit.slice(), redone = [];
    Object.keys(segs).map(Number).forEach(function (q) {
      var piece = segment(given, incoming, outgoing, delta, q, 0, te);
      segments[q] = piece.segment; power[q] = piece.power; unit[q] = piece.unit;
      redone.push(q);
    });
    var overflow = overflowError(given, delta);
    var changedKeys = Object.keys(keys).map(Number);
    if (!changedKeys.every(function (q) { return incoming[q].every(Number.isFinite) && outgoing[q].every(Number.isFinite); })) throw overflow("tangents");
    if (!redone.every(function (q) { var g = segments[q]; return allFinite([g.A, g.B, g.C, g.D]) && allFinite(power[q]); })) throw overflow("segment coefficients");
    var spline = new Spline(given, previous.times, previous.tension, previous.continuity, previous.bias, previous.rule, ends,
      previous.matchSpeed, incoming.slice(), outgoing.slice(), segments);
    spline.power = power;
    spline.exponent = 0;
    spline.timeExponent = te;
    spline.breaks = previous.breaks;
    spline.unit = unit;
    spline.build = { w: w, delta: delta, scaledIn: incoming, scaledOut: outgoing, start: info.start, stop: info.stop };
    return spline;
  }

  /* Whether options asks for previous's times, dials, rule, ends and speed matching (so that
   * only points can differ). */
  function sameSettings(previous, o) {
    var same = function (a, b) {
      if (!Array.isArray(a) || a.length !== b.length) return false;
      for (var i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
      return true;
    };
    var ends = Array.isArray(o.ends) ? "tangents" : o.ends === undefined ? "natural" : o.ends;
    if (ends !== previous.ends || (o.rule || "eberly") !== previous.rule || (o.matchSpeed || false) !== previous.matchSpeed) return false;
    if (ends === "tangents" && !(same(o.ends[0], previous.build.start) && same(o.ends[1], previous.build.stop))) return false;
    return same(o.times, previous.times) && same(o.tension, previous.tension) && same(o.continuity, previous.continuity) &&
      same(o.bias, previous.bias);
  }

  /* Key i's chords and steps to its neighbours: row i of neighbours(points, times, ends). */
  function keyNeighbours(points, times, ends, i) {
    var n = points.length;
    if (ends === "closed") {
      var j = (i + n - 1) % n;
      return { prev: sub(points[(j + 1) % n], points[j]), next: sub(points[(i + 1) % n], points[i]),
        dPrev: times[j + 1] - times[j], dNext: times[i + 1] - times[i] };
    }
    var zero = points[0].map(function () { return 0; }), chord = function (k) { return sub(points[k + 1], points[k]); };
    return {
      prev: i === 0 ? (ends === "duplicate" ? zero : chord(0)) : chord(i - 1),
      next: i === n - 1 ? (ends === "duplicate" ? zero : chord(n - 2)) : chord(i),
      dPrev: i === 0 ? times[1] - times[0] : times[i] - times[i - 1],
      dNext: i === n - 1 ? times[n - 1] - times[n - 2] : times[i + 1] - times[i],
    };
  }

  function Spline(points, times, tension, continuity, bias, ruleName, ends, match, incoming, outgoing, segments) {
    this.points = points; this.times = times; this.tension = tension; this.continuity = continuity;
    this.bias = bias; this.rule = ruleName; this.ends = ends; this.matchSpeed = match;
    this.incoming = incoming; this.outgoing = outgoing; this.segments = segments;
    this.dim = points[0].length;
  }

  /* The segment of (scaled) time x: half-open [t_i, t_{i+1}), the last one closed (as PPoly). */
  Spline.prototype.segmentOf = function (x) {
    var times = this.breaks, lo = 0, hi = times.length - 2;
    if (x >= times[times.length - 2]) return times.length - 2;
    while (lo < hi) {
      var mid = (lo + hi + 1) >> 1;
      if (times[mid] <= x) lo = mid; else hi = mid - 1;
    }
    return lo;
  };

  /* The Bézier handles of key i, as tcbviz.plot.handle_segments: P - Δin/3 · T^I to P and
   * P to P + Δout/3 · T^O, Δin and Δout the steps of the segments arriving and leaving. On a
   * closed curve key 0's arriving segment is the closing one; an end key of an open curve
   * has its only segment's step on both sides. The same operations in the same order. */
  Spline.prototype.handles = function (i) {
    var t = this.times, n = this.points.length;
    var before = i > 0 ? t[i] - t[i - 1] : (this.ends === "closed" ? t[n] - t[n - 1] : t[1] - t[0]);
    var after = i < t.length - 1 ? t[i + 1] - t[i] : before;
    var p = this.points[i], tin = this.incoming[i], tout = this.outgoing[i];
    return {
      incoming: [p.map(function (x, k) { return x - before / 3 * tin[k]; }), p.slice()],
      outgoing: [p.slice(), p.map(function (x, k) { return x + after / 3 * tout[k]; })],
    };
  };

  var ORDER_NAMES = ["position", "velocity", "acceleration", "jerk"];

  /* Derivative of the given order (0-3) at time t, as TCBSpline.derivative.
   * Evaluated as scipy's PPoly does (tcbviz evaluates through it): the power form in
   * x = t - t_i with coefficients D/Δ³, C/Δ², B/Δ, A (hermite.power_coefficients), summed
   * term by term as scipy's evaluate_poly1, so the results agree to the last bits. */
  Spline.prototype.derivative = function (t, order) {
    order = order === undefined ? 1 : order;
    if (typeof order !== "number" || !Number.isInteger(order)) {
      throw new TCBError("TypeError", "order must be an integer 0, 1, 2 or 3; got " + pyRepr(order));
    }
    if (order < 0 || order > 3) throw new TCBError("ValueError", "order must be 0, 1, 2 or 3; got " + order);
    var start = this.times[0], stop = this.times[this.times.length - 1];
    if (typeof t === "boolean") throw new TCBError("TypeError", "t must be real numbers, not booleans");
    if (typeof t !== "number") throw new TCBError("TypeError", "t must be real numbers, not " + pyType(t) + " " + pyRepr(t));
    if (!Number.isFinite(t)) throw new TCBError("ValueError", "t must be finite: t=" + pyFloat(t));
    if (t < start || t > stop) {
      throw new TCBError("ValueError", "t=" + pyFloat(t) + " is outside the curve's time range [" +
        pyFloat(start) + ", " + pyFloat(stop) + "]");
    }
    var values = this.evaluate(t, order);
    if (!values.every(Number.isFinite)) {
      throw new TCBError("ValueError", "the " + ORDER_NAMES[order] + " (order " + order + ") overflows float64 at t=" +
        pyFloat(t) + "; rescale the points or the times");
    }
    return values;
  };

  /* The derivative without the checks of t and order (the explorer samples its own, valid,
   * times): the same arithmetic as derivative, so the same bits. */
  Spline.prototype.evaluate = function (t, order) {
    var tt = this.timeExponent ? ldexp(t, -this.timeExponent) : t;
    var i = this.segmentOf(tt), c = this.power[i], x = tt - this.breaks[i];
    var shift = this.exponent - this.timeExponent * order, dim = c[0].length, values = new Array(dim);
    for (var j = 0; j < dim; j++) {
      var res = 0, z = 1;
      for (var kp = 0; kp < 4; kp++) {
        var prefactor = 1;
        if (order > 0) {
          if (kp < order) continue;
          for (var k = kp; k > kp - order; k--) prefactor *= k;
        }
        res = res + c[3 - kp][j] * z * prefactor;
        if (kp < 3 && kp >= order) z *= x;
      }
      values[j] = shift ? ldexp(res, shift) : res;
    }
    return values;
  };

  L.attach(Spline, ldexp);

  var api = { build: build, rebuild: rebuild, RULES: RULES, END_CONDITIONS: END_CONDITIONS, TCBError: TCBError, pyFloat: pyFloat,
    pyRepr: pyRepr, pyType: pyType, pyStr: pyStr };
  if (typeof module !== "undefined" && module.exports) module.exports = api;
  else (root.tcbviz = root.tcbviz || {}).TCB = api;
})(globalThis);
