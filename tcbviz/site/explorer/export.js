/* tcbviz's exporters, ported to the browser: the same bytes as `tcbviz export`.
 *
 * A port of tcbviz/export/_gltf.py (.glb), svg.py and tables.py (the Hermite key table as
 * CSV) for the explorer's "download .glb", "download .svg" and "copy key table" buttons.
 * They take a spline built by tcb.js, whose tangents equal TCBSpline's to the last bit, and
 * write every number as Python does (repr of a float64; float32 by Math.fround, which rounds
 * as numpy's astype does), so the files equal the command line's byte for byte
 * (tests/test_explorer_export.py). Classic script: it works from file:// and defines
 * window.tcbviz.exporter (or module.exports under node).
 */
(function (root) {
  "use strict";

  var ns = root.tcbviz || {};
  var TCB = ns.TCB || require("./tcb.js");
  var VERSION = "0.1.0"; // tcbviz.__version__ (a test keeps the two equal)
  var CHANNELS = ["x", "y", "z"];

  function shortest(x) { return TCB.pyFloat(x + 0); } // export/_numbers.shortest: no -0.0

  /* A float that serialises as Python's repr, beside ints that serialise as ints. */
  function F(x) { this.value = x; }
  function dumps(v) { // json.dumps(v, separators=(",", ":"), ensure_ascii=False)
    if (v instanceof F) return TCB.pyFloat(v.value);
    if (v === null) return "null";
    if (typeof v === "boolean") return v ? "true" : "false";
    if (typeof v === "number") return String(v); // ints only: floats are wrapped in F
    if (typeof v === "string") return JSON.stringify(v);
    if (Array.isArray(v)) return "[" + v.map(dumps).join(",") + "]";
    return "{" + Object.keys(v).map(function (k) { return JSON.stringify(k) + ":" + dumps(v[k]); }).join(",") + "}";
  }

  /* HermiteSpline.hermite_keys: rows of time, value, in and out velocity; a closing row. */
  function hermiteKeys(spline) {
    var copy = function (rows) { return rows.map(function (r) { return r.slice(); }); };
    var values = copy(spline.points), incoming = copy(spline.incoming), outgoing = copy(spline.outgoing);
    if (spline.ends === "closed") {
      values.push(values[0].slice());
      incoming.push(incoming[0].slice());
      outgoing.push(outgoing[0].map(function () { return 0; }));
    }
    incoming[0] = incoming[0].map(function () { return 0; });
    outgoing[outgoing.length - 1] = outgoing[outgoing.length - 1].map(function () { return 0; });
    return { times: spline.times.slice(), values: values, incoming: incoming, outgoing: outgoing };
  }

  /* HermiteSpline.bezier: control points of every segment. */
  function bezier(spline) {
    var n = spline.points.length, m = spline.times.length - 1, out = [];
    for (var i = 0; i < m; i++) {
      var j = (i + 1) % n, third = (spline.times[i + 1] - spline.times[i]) / 3;
      var start = spline.points[i], stop = spline.points[j];
      out.push([
        start.slice(),
        start.map(function (p, k) { return p + third * spline.outgoing[i][k]; }),
        stop.map(function (p, k) { return p - third * spline.incoming[j][k]; }),
        stop.slice(),
      ]);
    }
    return out;
  }

  function channels(dim) { return CHANNELS.slice(0, dim); }

  function about(spline) { // tables._about
    var rule = spline.rule ? "rule " + spline.rule + ", " : "";
    var closed = spline.ends === "closed" ? "closed (the last row is the first key again), " : "";
    return "tcbviz " + VERSION + " TCB curve: " + rule + "ends " + spline.ends + ", " + closed + spline.points.length + " keys";
  }

  var HERMITE_CONVENTION = "time, value, incoming and outgoing velocity (units per second) per key and channel: " +
    "glTF CUBICSPLINE in-tangent/out-tangent, Unity Keyframe inTangent/outTangent, Unreal " +
    "ArriveTangent/LeaveTangent; segment k is the cubic Hermite curve from (value[k], out[k]) " +
    "to (value[k+1], in[k+1]); the first in and the last out are unused (0)";

  /* tables.keys_csv */
  function keysCsv(spline) {
    var keys = hermiteKeys(spline), names = channels(spline.dim);
    var header = ["t"].concat(names, names.map(function (c) { return "in_" + c; }), names.map(function (c) { return "out_" + c; }));
    var lines = ["# " + about(spline), "# " + HERMITE_CONVENTION, header.join(",")];
    keys.times.forEach(function (t, k) {
      lines.push([t].concat(keys.values[k], keys.incoming[k], keys.outgoing[k]).map(shortest).join(","));
    });
    return lines.join("\n") + "\n";
  }

  /* ---- glTF (export/gltf.py) ---- */
  function padded(row) { return [0, 1, 2].map(function (k) { return k < row.length ? row[k] : 0; }); }

  function extreme(rows, pick) { // numpy's min/max per column (a NaN never occurs here), then + 0.0
    return rows[0].map(function (unused, k) {
      var best = rows[0][k];
      for (var i = 1; i < rows.length; i++) if (pick(rows[i][k], best)) best = rows[i][k];
      return new F(best + 0);
    });
  }
  var less = function (a, b) { return a < b; }, more = function (a, b) { return a > b; };

  function ExportError(message) { this.name = "ExportError"; this.message = message; }
  ExportError.prototype = Object.create(Error.prototype);

  var FLOAT32_TINY = 1.1754943508222875e-38, FLOAT32_EPS = 1.1920928955078125e-7;

  // as gltf.py's _refuse_underflow: a number float32 keeps with fewer than 24 bits, where it matters
  function refuseUnderflow(rows, times) {
    var scale = 0;
    rows.forEach(function (r) { r.forEach(function (v) { scale = Math.max(scale, Math.abs(v)); }); });
    var lost = rows.some(function (r) {
      return r.some(function (v) { var m = Math.abs(v); return m > 0 && m < FLOAT32_TINY && m > scale * FLOAT32_EPS; });
    });
    if (lost) {
      throw new ExportError("the curve's values or tangents fall below float32's normal range (about 1.2e-38), " +
        "where glTF would keep them with fewer than 24 bits; rescale the points");
    }
    for (var i = 0; i + 1 < times.length; i++) {
      if (times[i + 1] - times[i] < FLOAT32_TINY) {
        throw new ExportError("a key time step falls below float32's normal range (about 1.2e-38), where glTF " +
          "cannot keep it; rescale the times");
      }
    }
  }

  function glb(spline) {
    if (spline.dim > 3) throw new ExportError("glTF animates a translation of 3 coordinates; these keys have " + spline.dim);
    var keys = hermiteKeys(spline);
    // glTF times may not be negative: a curve that starts before 0 is shifted (gltf.py's time_offset)
    var offset = keys.times[0] < 0 ? keys.times[0] : 0;
    var times = keys.times.map(function (t) { return Math.fround(t - offset + 0); });
    for (var i = 0; i + 1 < times.length; i++) {
      if (!(times[i + 1] > times[i])) {
        throw new ExportError("key times " + TCB.pyFloat(keys.times[i]) + " and " + TCB.pyFloat(keys.times[i + 1]) +
          " are the same float32: glTF stores times as float32; rescale the times");
      }
    }
    var output = [], exact = [];
    keys.times.forEach(function (unused, k) {
      [keys.incoming[k], keys.values[k], keys.outgoing[k]].forEach(function (row) {
        exact.push(padded(row));
        output.push(padded(row).map(function (v) { return Math.fround(v + 0); }));
      });
    });
    var finite = output.every(function (r) { return r.every(Number.isFinite); }) && times.every(Number.isFinite);
    if (!finite) throw new ExportError("the curve's values or tangents exceed float32 (about 3.4e38); rescale the points");
    refuseUnderflow(exact, keys.times.map(function (t) { return t - offset; }));
    var timeBytes = 4 * times.length, outputBytes = 12 * output.length;
    var padding = "the curve has " + spline.dim + " coordinate" + (spline.dim !== 1 ? "s" : "") + "; " +
      (spline.dim < 3 ? "the translation's other components are 0" : "no padding");
    var document = {
      asset: { version: "2.0", generator: "tcbviz " + VERSION },
      scene: 0,
      scenes: [{ nodes: [0] }],
      nodes: [{
        name: "TCB curve",
        translation: output[1].map(function (v) { return new F(v + 0); }),
        extras: { tcbviz: { version: VERSION, rule: spline.rule, ends: spline.ends,
          match_speed: spline.matchSpeed === undefined ? null : spline.matchSpeed, dimension: spline.dim,
          padding: padding, closed: spline.ends === "closed" } },
      }],
      animations: [{
        name: "TCB curve (CUBICSPLINE, exact)",
        samplers: [{ input: 0, output: 1, interpolation: "CUBICSPLINE" }],
        channels: [{ sampler: 0, target: { node: 0, path: "translation" } }],
      }],
      accessors: [
        { bufferView: 0, componentType: 5126, count: times.length, type: "SCALAR",
          min: extreme(times.map(function (t) { return [t]; }), less), max: extreme(times.map(function (t) { return [t]; }), more) },
        { bufferView: 1, componentType: 5126, count: output.length, type: "VEC3",
          min: extreme(output, less), max: extreme(output, more) },
      ],
      bufferViews: [
        { buffer: 0, byteOffset: 0, byteLength: timeBytes },
        { buffer: 0, byteOffset: timeBytes, byteLength: outputBytes },
      ],
      buffers: [{ byteLength: timeBytes + outputBytes }],
    };
    if (offset) document.nodes[0].extras.tcbviz.time_offset = new F(offset);
    var text = new TextEncoder().encode(dumps(document));
    var jsonLength = text.length + ((4 - text.length % 4) % 4);
    var binLength = timeBytes + outputBytes; // a multiple of 4
    var total = 12 + 8 + jsonLength + 8 + binLength;
    var bytes = new Uint8Array(total), view = new DataView(bytes.buffer);
    view.setUint32(0, 0x46546C67, true); view.setUint32(4, 2, true); view.setUint32(8, total, true);
    view.setUint32(12, jsonLength, true); view.setUint32(16, 0x4E4F534A, true);
    bytes.set(text, 20);
    for (var p = 20 + text.length; p < 20 + jsonLength; p++) bytes[p] = 0x20;
    var at = 20 + jsonLength;
    view.setUint32(at, binLength, true); view.setUint32(at + 4, 0x004E4942, true);
    at += 8;
    times.forEach(function (t) { view.setFloat32(at, t, true); at += 4; });
    output.forEach(function (r) { r.forEach(function (v) { view.setFloat32(at, v, true); at += 4; }); });
    return bytes;
  }

  /* ---- SVG (export/svg.py) ---- */
  function extremes(p0, p1, p2, p3) {
    var a = -p0 + 3.0 * p1 - 3.0 * p2 + p3, b = 2.0 * (p0 - 2.0 * p1 + p2), c = p1 - p0, roots = [];
    if (a === 0) {
      if (b !== 0) roots.push(-c / b);
    } else {
      var disc = b * b - 4.0 * a * c;
      if (disc >= 0) {
        var r = Math.sqrt(disc);
        roots.push((-b + r) / (2.0 * a), (-b - r) / (2.0 * a));
      }
    }
    var values = [p0, p3];
    roots.forEach(function (u) {
      if (u > 0 && u < 1) {
        var v = 1.0 - u;
        values.push(v * v * v * p0 + 3.0 * v * v * u * p1 + 3.0 * v * u * u * p2 + u * u * u * p3);
      }
    });
    return values;
  }

  function pyMin(list) { var best = list[0]; for (var i = 1; i < list.length; i++) if (list[i] < best) best = list[i]; return best; }
  function pyMax(list) { var best = list[0]; for (var i = 1; i < list.length; i++) if (list[i] > best) best = list[i]; return best; }
  function pyRound(x) { // Python's round(): halves to even
    var floor = Math.floor(x), diff = x - floor;
    if (diff > 0.5) return floor + 1;
    if (diff < 0.5) return floor;
    return floor % 2 === 0 ? floor : floor + 1;
  }

  function svg(spline, y) {
    y = y || "up";
    if (y !== "up" && y !== "down") throw new ExportError("y must be 'up' or 'down'; got " + TCB.pyRepr(y));
    if (spline.dim !== 2) {
      throw new ExportError("SVG draws 2-D curves; these keys have " + spline.dim + " coordinate" + (spline.dim !== 1 ? "s" : "") +
        (spline.dim === 3 ? " (use glTF for 3-D curves)" : ""));
    }
    var sign = y === "up" ? -1.0 : 1.0;
    var control = bezier(spline).map(function (segment) {
      return segment.map(function (p) { return [p[0], sign * p[1] + 0]; });
    });
    var xs = [], ys = [];
    control.forEach(function (s) {
      xs = xs.concat(extremes(s[0][0], s[1][0], s[2][0], s[3][0]));
      ys = ys.concat(extremes(s[0][1], s[1][1], s[2][1], s[3][1]));
    });
    var xmin = pyMin(xs), ymin = pyMin(ys), xmax = pyMax(xs), ymax = pyMax(ys);
    var size = Math.max(xmax - xmin, ymax - ymin);
    if (!(size > 0) || !Number.isFinite(size)) throw new ExportError("the curve has no extent to draw (every key at one point)");
    var radius = size / 120.0, margin = 2.0 * radius;
    var view = [xmin - margin, ymin - margin, (xmax - xmin) + 2.0 * margin, (ymax - ymin) + 2.0 * margin];
    var path = ["M " + shortest(control[0][0][0]) + " " + shortest(control[0][0][1])];
    control.forEach(function (s) {
      path.push("C " + s.slice(1).map(function (p) { return shortest(p[0]) + " " + shortest(p[1]); }).join(" "));
    });
    var width = 600, height = Math.max(1, pyRound(width * view[3] / view[2]));
    var rule = spline.rule ? "rule " + spline.rule + ", " : "";
    var lines = [
      '<?xml version="1.0" encoding="UTF-8"?>',
      "<!-- tcbviz " + VERSION + ": a TCB curve, " + rule + "ends " + spline.ends + ", " + spline.points.length + " keys, " +
        control.length + " cubic Bezier segments (one C command each, exact). " +
        (y === "up" ? "y up: the file holds the curve's -y, so that it looks as tcbviz plots it. -->"
          : "y down: the file holds the curve's y as it is. -->"),
      '<svg xmlns="http://www.w3.org/2000/svg" width="' + width + '" height="' + height + '" viewBox="' +
        view.map(shortest).join(" ") + '" data-y="' + y + '">',
      '<path id="curve" d="' + path.join(" ") + '" fill="none" stroke="#1f5fa8" stroke-width="2" ' +
        'vector-effect="non-scaling-stroke"/>',
      '<g id="keys" fill="#202020">',
    ];
    spline.points.forEach(function (p) {
      lines.push('<circle cx="' + shortest(p[0]) + '" cy="' + shortest(sign * p[1] + 0) + '" r="' + shortest(radius) + '"/>');
    });
    lines.push("</g>", "</svg>");
    return lines.join("\n") + "\n";
  }

  var api = { VERSION: VERSION, glb: glb, svg: svg, keysCsv: keysCsv, hermiteKeys: hermiteKeys, bezier: bezier,
    ExportError: ExportError };
  if (typeof module !== "undefined" && module.exports) module.exports = api;
  else ns.exporter = api;
})(globalThis);
