/* The explorer's shared helpers and limits: element creation, number formatting, axis ticks,
 * pointer tracking, SVG paints and polyline chunks. Used by every part of the view;
 * classic script, on the one namespace window.tcbviz, loaded before the view's parts.
 */
(function (root) {
  "use strict";
  var ns = root.tcbviz, TCB = ns.TCB;

  var SVG = "http://www.w3.org/2000/svg";
  var RULE_COLOURS = { "eberly": "#1f77b4", "kochanek-bartels": "#d62728", "span": "#2ca02c", "barry-goldman": "#9467bd" };
  var SYMBOL = { tension: "τ", continuity: "γ", bias: "β" };
  var BEADS = 24; // beads at equal arc length, when shown
  var ROWS = 100; // rows of the key table shown at once
  var KEY_LIMIT = 20000; // more keys than this are refused on import, with a message
  var PROGRESS_FROM = 2000;
  var EXPORTS_LIVE_UP_TO = 500; // keys whose export texts follow every edit while their panel is closed
  var LINK_KEYS = 2000; // curves up to this size live in the URL // imports from this size say so before they start
  var HANDLES_UP_TO = 500; // keys whose handles are all drawn; beyond, the chosen keys' only
  var TICKS_UP_TO = 200; // keys whose time ticks are each a slider node; beyond, one path and one slider
  var NODES_UP_TO = 2000; // keys drawn as a node each; beyond, one path (and nodes for the chosen keys)
  var HIT = 12; // CSS px: the radius a key answers to (a 24 px target), and the near-miss radius
  var ACTIVE = { current: null, listening: false }; // the explorer that keyboard input goes to

  function el(tag, attrs, parent) {
    var node = tag.indexOf("svg:") === 0 ? document.createElementNS(SVG, tag.slice(4)) : document.createElement(tag);
    Object.keys(attrs || {}).forEach(function (k) {
      if (k === "text") node.textContent = attrs[k];
      else node.setAttribute(k, attrs[k]);
    });
    if (parent) parent.appendChild(node);
    return node;
  }

  function fmt(x) { return TCB.pyFloat(Number(x.toPrecision(6))); }
  function tickText(x) { return fmt(x).replace(/\.0$/, ""); } // an axis label: 2, not 2.0
  function speedOf(v) { return Math.hypot.apply(null, v); }

  /* A "nice" step (1, 2 or 5 times a power of ten) near span / count. */
  function niceStep(span, count) {
    var raw = span / Math.max(1, count), p = Math.pow(10, Math.floor(Math.log10(raw))), r = raw / p;
    return (r < 1.5 ? 1 : r < 3.5 ? 2 : r < 7.5 ? 5 : 10) * p;
  }
  function ticks(lo, hi, count) {
    var step = niceStep(hi - lo, count), out = [];
    for (var v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
    return out;
  }

  /* Samples per segment: 64 for a few keys, fewer for thousands, so that a full drawing stays
   * near 16k evaluations (the curve drawn is still smooth: each segment is one cubic). */
  function samplesFor(segments) { return Math.max(2, Math.min(64, Math.floor(16384 / Math.max(1, segments)))); }

  /* One pointer gesture: ``move`` on every move, ``end`` once on up or cancel. Capture on the
   * element that stays across redraws. */
  function track(target, e, move, end) {
    target.setPointerCapture(e.pointerId);
    var id = e.pointerId;
    var onMove = function (ev) { if (ev.pointerId === id) move(ev); };
    var onEnd = function (ev) {
      if (ev.pointerId !== id) return;
      target.removeEventListener("pointermove", onMove);
      target.removeEventListener("pointerup", onEnd);
      target.removeEventListener("pointercancel", onEnd);
      if (end) end(ev, ev.type === "pointercancel");
    };
    target.addEventListener("pointermove", onMove);
    target.addEventListener("pointerup", onEnd);
    target.addEventListener("pointercancel", onEnd);
  }

  /* The marks inside the 24 px targets: a dot of radius p[1] in colour p[2], or a ring from
   * radius p[3] out (a key with values of its own: a ring, so that no colour means two things). */
  function addPaints(svg, id) {
    var defs = el("svg:defs", {}, svg);
    [["key", 5, "--tx-key", 0], ["sel", 7, "--tx-sel", 0], ["own", 5.5, "--tx-key", 2.5], ["ownsel", 7, "--tx-sel", 3],
      ["tip", 4, "--tx-out", 0]].forEach(function (p) {
      var g = el("svg:radialGradient", { id: id + "-" + p[0] }, defs), edge = p[1] / HIT, hole = p[3] / HIT;
      if (hole > 0) {
        el("svg:stop", { offset: hole, style: "stop-color: var(" + p[2] + "); stop-opacity: 0" }, g);
        el("svg:stop", { offset: hole + 0.001, style: "stop-color: var(" + p[2] + ")" }, g);
      }
      el("svg:stop", { offset: edge, style: "stop-color: var(" + p[2] + ")" }, g);
      el("svg:stop", { offset: edge + 0.001, style: "stop-color: var(" + p[2] + "); stop-opacity: 0" }, g);
    });
    [["tick", "--tx-fg"], ["ticksel", "--tx-sel"]].forEach(function (p) {
      var g = el("svg:linearGradient", { id: id + "-" + p[0] }, defs);
      [[0, 0], [0.333, 0], [0.334, 1], [0.666, 1], [0.667, 0], [1, 0]].forEach(function (q) {
        el("svg:stop", { offset: q[0], style: "stop-color: var(" + p[1] + "); stop-opacity: " + q[1] }, g);
      });
    });
  }

  /* Arrowheads for the velocity and the acceleration, sized by the stroke that ends in them. */
  function addArrowheads(defs, id) {
    ["velocity", "acceleration"].forEach(function (name) {
      var m = el("svg:marker", { id: id + "-" + name + "-head", viewBox: "0 0 10 10", refX: "7", refY: "5", markerWidth: "4", markerHeight: "4",
        orient: "auto", markerUnits: "strokeWidth" }, defs);
      el("svg:path", { d: "M0 0L10 5L0 10z", "class": "tx-" + name + "-head" }, m);
    });
  }

  /* A plot's two axes on the time axis of the speed plot: the box (left, right, top, H, bottom
   * of frame ``F``, in the plot's own units), values ``lo``..``hi`` up the left at ``Y(v)``, and
   * times along the bottom at ``X(t)``; the speed plot and the graph view share it. */
  function plotAxes(g, F, box, lo, hi, X, Y) {
    var base = box.H - box.bottom;
    el("svg:line", { x1: F.left, x2: F.W - F.right, y1: base, y2: base, "class": "tx-axis" }, g);
    el("svg:line", { x1: F.left, x2: F.left, y1: box.top, y2: base, "class": "tx-axis" }, g);
    ticks(lo, hi, 4).forEach(function (v) {
      var y = Y(v);
      el("svg:line", { x1: F.left - 4, x2: F.left, y1: y, y2: y, "class": "tx-axis" }, g);
      el("svg:text", { x: F.left - 6, y: y + 4, "text-anchor": "end", "class": "tx-label", text: tickText(v) }, g);
    });
    ticks(F.t0, F.t1, Math.max(2, Math.floor((F.W - F.left) / 70))).forEach(function (t) {
      var x = X(t);
      el("svg:line", { x1: x, x2: x, y1: base, y2: base + 4, "class": "tx-axis" }, g);
      el("svg:text", { x: x, y: box.H - 6, "text-anchor": "middle", "class": "tx-label", text: tickText(t) }, g);
    });
  }

  function pointsAttr(samples) {
    var out = new Array(samples.length);
    for (var k = 0; k < samples.length; k++) out[k] = samples[k].p[0] + "," + (samples[k].p[1] || 0);
    return out.join(" ");
  }

  /* Segments per drawn polyline: one each up to 256 segments, then runs of them, so that a
   * curve of thousands of keys is a few hundred DOM nodes and a drag rewrites one or two. */
  function chunkSize(segments) { return Math.max(1, Math.ceil(segments / 256)); }

  /* The chunks (indices) that segments ``segs`` fall in. */
  function chunksOf(segs, size) {
    var out = [];
    segs.forEach(function (g) { var c = Math.floor(g / size); if (out.indexOf(c) < 0) out.push(c); });
    return out;
  }

  function chunkPoints(segments, c, size) {
    var parts = [];
    for (var g = c * size; g < Math.min(segments.length, (c + 1) * size); g++) parts.push(pointsAttr(segments[g].samples));
    return parts.join(" ");
  }

  /* The curve layers: the chosen rule's curve, and optionally the comparison A, the
   * Catmull–Rom ghost and the other three rules, one polyline per segment so that a drag
   * rewrites only a few. */
  function hullBox(s, box) {
    var n = s.points.length;
    var add = function (x, y) { box.x0 = Math.min(box.x0, x); box.x1 = Math.max(box.x1, x); box.y0 = Math.min(box.y0, y); box.y1 = Math.max(box.y1, y); };
    for (var i = 0; i < s.times.length - 1; i++) {
      var a = s.points[i], b = s.points[(i + 1) % n], d = (s.times[i + 1] - s.times[i]) / 3;
      var to = s.outgoing[i], ti = s.incoming[(i + 1) % n];
      add(a[0], a[1] || 0); add(b[0], b[1] || 0);
      add(a[0] + d * to[0], (a[1] || 0) + d * (to[1] || 0));
      add(b[0] - d * ti[0], (b[1] || 0) - d * (ti[1] || 0));
    }
    return box;
  }

  ns.view = ns.view || {};
  ns.view.ui = { SVG: SVG, RULE_COLOURS: RULE_COLOURS, SYMBOL: SYMBOL, BEADS: BEADS, ROWS: ROWS, KEY_LIMIT: KEY_LIMIT, PROGRESS_FROM: PROGRESS_FROM, EXPORTS_LIVE_UP_TO: EXPORTS_LIVE_UP_TO, LINK_KEYS: LINK_KEYS, HANDLES_UP_TO: HANDLES_UP_TO, TICKS_UP_TO: TICKS_UP_TO, NODES_UP_TO: NODES_UP_TO, HIT: HIT, ACTIVE: ACTIVE, el: el, fmt: fmt, tickText: tickText, speedOf: speedOf, niceStep: niceStep, ticks: ticks, samplesFor: samplesFor, track: track, addPaints: addPaints, addArrowheads: addArrowheads, plotAxes: plotAxes, pointsAttr: pointsAttr, chunkSize: chunkSize, chunksOf: chunksOf, chunkPoints: chunkPoints, hullBox: hullBox };
})(globalThis);
