/* The graph view: each channel of the curve (x, y and z) against time, with its keys and
 * their handles, on the speed plot's time axis. It is the view animation tools teach TCB in
 * (Blender's Graph Editor, Unity's curve editor): a key dragged sideways changes its time,
 * dragged up or down the value of that channel.
 *
 * A channel's handles here are its Bézier control points in (time, value): the key's value
 * ± Δ/3 times that channel of the tangent (eq 6's tangents are velocities, dX/dt), a third of
 * the segment's step away in time, so a handle points along the channel's slope at the key.
 *
 * Methods of the Explorer (explorer.js mixes them in); classic script, on the one
 * namespace window.tcbviz, loaded before explorer.js.
 */
(function (root) {
  "use strict";
  var ns = root.tcbviz, U = ns.view.ui;
  var S = ns.state;
  var HIT = U.HIT, el = U.el, fmt = U.fmt, track = U.track, chunkSize = U.chunkSize, chunksOf = U.chunksOf;
  var P = ns.view.graph = {};

  var NAMES = ["x", "y", "z"];
  var DOTS_UP_TO = 200; // keys drawn as a node each per channel; beyond, one path (and the chosen keys)
  var HANDLES_UP_TO = 50; // keys whose handles are all drawn; beyond, the chosen keys' only

  P.layoutGraph = function (main) {
    this.graph = el("svg:svg", { "class": "tx-graph", role: "img",
      "aria-label": "graph view: each coordinate of the curve against time, with the keys and their handles; drag a key " +
        "sideways to change its time, up or down to change that coordinate (from the keyboard: the key times' ticks and the table of keys)" }, main);
    this.graph.addEventListener("pointerdown", function (e) { this.onGraphDown(e); }.bind(this));
  };

  /* The value range the graph shows: every channel's samples, padded by a tenth (the
   * handles may reach beyond: they are drawn to the plot's edge). lo and hi: the samples'. */
  P.graphRange = function () {
    var lo = Infinity, hi = -Infinity, dim = this.state.points[0].length;
    this.mainSegments.forEach(function (g) {
      g.samples.forEach(function (q) { for (var c = 0; c < dim; c++) { if (q.p[c] < lo) lo = q.p[c]; if (q.p[c] > hi) hi = q.p[c]; } });
    });
    var span = hi - lo, pad = span > 0 ? 0.1 * span : Math.max(1, 0.1 * Math.abs(lo));
    if (!(pad < Infinity)) pad = 1;
    return { v0: lo - pad, v1: hi + pad, lo: lo, hi: hi };
  };

  /* Whether a full drawing would show another value range than the graph does. */
  P.graphScaleStale = function () {
    if (!this.state.show.graph || !this.graphR) return false;
    var r = this.graphRange();
    return r.v0 !== this.graphR.v0 || r.v1 !== this.graphR.v1;
  };

  /* The keys whose handles the graph draws. */
  P.graphHandleKeys = function () {
    var n = this.state.points.length;
    if (!this.state.show.handles) return [];
    if (n <= HANDLES_UP_TO) return this.state.points.map(function (_, i) { return i; });
    return this.selection.filter(function (i) { return i < n; });
  };

  /* Key i's handles per channel, in (time, value): [[in end, key], [key, out end]] for each. */
  P.graphHandles = function (i) {
    var s = this.spline, t = s.times, n = s.points.length, h = s.handles(i);
    var before = i > 0 ? t[i] - t[i - 1] : (s.ends === "closed" ? t[n] - t[n - 1] : t[1] - t[0]);
    var after = i < t.length - 1 ? t[i + 1] - t[i] : before;
    return s.points[i].map(function (_, c) {
      return [[t[i] - before / 3, h.incoming[0][c]], [t[i] + after / 3, h.outgoing[1][c]]];
    });
  };

  P.drawGraph = function () {
    var svg = this.graph, st = this.state;
    svg.style.display = st.show.graph ? "" : "none";
    svg.innerHTML = "";
    this.graphNodes = null;
    if (!st.show.graph) return;
    var F = this.speedF, dim = st.points[0].length, H = 200;
    var range = this.graphRange(), kept = this.graphR;
    if (this.dragging !== undefined && kept) { // a drag keeps the range while it holds the curve, and then widens it
      var span = range.v1 - range.v0;
      range = range.lo >= kept.v0 && range.hi <= kept.v1 ? kept : { v0: Math.min(kept.v0, range.v0 - 0.25 * span), v1: Math.max(kept.v1, range.v1 + 0.25 * span) };
    }
    this.graphR = range;
    var G = this.graphF = { W: F.W, H: H, top: 22, bottom: 24, v0: range.v0, v1: range.v1 };
    this.graphY = function (v) { return G.H - G.bottom - (G.H - G.top - G.bottom) * (v - G.v0) / (G.v1 - G.v0); };
    svg.setAttribute("viewBox", "0 0 " + G.W + " " + G.H);
    this.drawGraphAxes();
    var m = this.mainSegments.length, size = chunkSize(m);
    this.graphSize = size;
    // the plot's area: handles of the end keys reach a third of a step beyond the curve's times
    var clip = el("svg:clipPath", { id: this.uid("graphclip") }, el("svg:defs", {}, svg));
    el("svg:rect", { x: F.left, y: 0, width: G.W - F.left - F.right, height: G.H - G.bottom }, clip);
    var plot = el("svg:g", { "class": "tx-plot", "clip-path": "url(#" + this.uid("graphclip") + ")" }, svg);
    this.graphLines = NAMES.slice(0, dim).map(function (name) {
      var g = el("svg:g", { "class": "tx-channel tx-channel-" + name }, plot), lines = [];
      for (var c = 0; c * size < m; c++) lines.push(el("svg:polyline", { fill: "none" }, g));
      return lines;
    });
    this.graphPoints = NAMES.slice(0, dim).map(function () { return []; });
    this.graphHandleGroup = el("svg:g", { "class": "tx-graphhandles" }, plot);
    this.graphDotGroup = el("svg:g", { "class": "tx-graphkeys" }, svg);
    this.graphNow = el("svg:line", { y1: G.top, y2: G.H - G.bottom, "class": "tx-now", style: "display:none" }, svg);
    el("svg:text", { x: F.left + 4, y: 14, text: "value against time", "class": "tx-label" }, svg);
    NAMES.slice(0, dim).forEach(function (name, c) { // the key to the channels: x solid, y dashed, z dotted
      var x = G.W - F.right - 52 * (dim - c);
      el("svg:polyline", { points: x + ",10 " + (x + 22) + ",10", fill: "none" }, el("svg:g", { "class": "tx-channel tx-channel-" + name }, svg));
      el("svg:text", { x: x + 27, y: 14, text: name, "class": "tx-label" }, svg);
    });
    this.updateGraph(this.mainSegments.map(function (_, i) { return i; }), null, true);
    this.placeGraphNow();
  };

  P.drawGraphAxes = function () {
    var G = this.graphF, g = el("svg:g", { "class": "tx-axes" }, this.graph);
    U.plotAxes(g, this.speedF, G, G.v0, G.v1, this.speedX, this.graphY);
  };

  /* Rewrite the graph's segments ``segs`` and keys ``keys`` (null: all); false (and a full
   * drawing) when a value leaves the range shown, unless ``whole`` (the full drawing's own
   * call, whose range holds every value). */
  P.updateGraph = function (segs, keys, whole) {
    if (!this.state.show.graph || !this.graphLines) return true;
    var self = this, X = this.speedX, Y = this.graphY, G = this.graphF, dim = this.graphLines.length, stride = this.speedStride || 1;
    for (var a = 0; a < segs.length; a++) {
      var samples = this.mainSegments[segs[a]].samples;
      for (var c = 0; c < dim; c++) {
        var pts = [];
        for (var k = 0; k < samples.length; k += (k + stride < samples.length ? stride : Math.max(1, samples.length - 1 - k))) {
          var v = samples[k].p[c];
          if (!whole && !(v >= G.v0 && v <= G.v1)) { this.drawGraph(); return false; }
          pts.push(X(samples[k].t) + "," + Y(v));
        }
        this.graphPoints[c][segs[a]] = pts.join(" ");
      }
    }
    var size = this.graphSize, m = this.mainSegments.length;
    chunksOf(segs, size).forEach(function (ch) {
      for (var c = 0; c < dim; c++) self.graphLines[c][ch].setAttribute("points", self.graphPoints[c].slice(ch * size, Math.min(m, (ch + 1) * size)).join(" "));
    });
    this.drawGraphKeys(keys);
    return true;
  };

  /* The keys on each channel (a node each up to DOTS_UP_TO keys, else one path and the chosen
   * keys' nodes), and the handles. */
  P.drawGraphKeys = function (keys) {
    var self = this, st = this.state, X = this.speedX, Y = this.graphY, n = st.points.length, dim = this.graphLines.length;
    var times = this.spline.times, many = n > DOTS_UP_TO;
    var drawn = keys && this.graphNodes && this.graphNodes.length === dim && this.graphNodes[0].length === n &&
      keys.every(function (i) { return self.graphNodes[0][i]; }); // a key moved that the path draws: draw it again
    if (!drawn) {
      this.graphDotGroup.innerHTML = "";
      this.graphNodes = [];
      for (var c = 0; c < dim; c++) {
        if (many) {
          var d = [];
          st.points.forEach(function (p, i) { if (self.selection.indexOf(i) < 0) d.push("M" + (X(times[i]) - 3) + " " + Y(p[c]) + "h6"); });
          el("svg:path", { "class": "tx-graphkeypath", d: d.join("") }, this.graphDotGroup);
        }
        this.graphNodes.push(st.points.map(function (p, i) {
          if (many && self.selection.indexOf(i) < 0) return null;
          return el("svg:circle", { r: 4, "data-key": i, "data-channel": c,
            "class": "tx-graphkey" + (self.selection.indexOf(i) >= 0 ? " tx-selected" : "") }, self.graphDotGroup);
        }));
      }
      keys = st.points.map(function (_, i) { return i; });
    }
    keys.forEach(function (i) {
      for (var c = 0; c < dim; c++) {
        var node = self.graphNodes[c][i];
        if (node) { node.setAttribute("cx", X(times[i])); node.setAttribute("cy", Y(st.points[i][c])); }
      }
    });
    this.drawGraphHandles();
  };

  P.drawGraphHandles = function () {
    var self = this, X = this.speedX, Y = this.graphY, g = this.graphHandleGroup, arriving = [], leaving = [];
    var times = this.spline.times;
    g.innerHTML = "";
    this.graphHandleKeys().forEach(function (i) {
      self.graphHandles(i).forEach(function (h, c) {
        var key = X(times[i]) + " " + Y(self.state.points[i][c]);
        arriving.push("M" + X(h[0][0]) + " " + Y(h[0][1]) + "L" + key);
        leaving.push("M" + key + "L" + X(h[1][0]) + " " + Y(h[1][1]));
      });
    });
    el("svg:path", { d: arriving.join(""), "class": "tx-in", fill: "none" }, g);
    el("svg:path", { d: leaving.join(""), "class": "tx-out", fill: "none" }, g);
  };

  /* The play time on the graph, as on the speed plot. */
  P.placeGraphNow = function () {
    if (!this.graphNow) return;
    if (this.playTime === null) { this.graphNow.style.display = "none"; return; }
    var x = this.speedX(this.playTime);
    this.graphNow.setAttribute("x1", x); this.graphNow.setAttribute("x2", x);
    this.graphNow.style.display = "";
  };

  /* A pointer's place in the graph's own units (its viewBox), through its screen matrix. */
  P.graphPoint = function (e) {
    var m = this.graph.getScreenCTM().inverse();
    return [m.a * e.clientX + m.c * e.clientY + m.e, m.b * e.clientX + m.d * e.clientY + m.f];
  };

  /* The value at height y of the graph (graphY's inverse). */
  P.graphValue = function (y) {
    var G = this.graphF;
    return G.v0 + (G.H - G.bottom - y) * (G.v1 - G.v0) / (G.H - G.top - G.bottom);
  };

  /* A press on the graph: the key nearest the pointer within reach (HIT px), on any channel. */
  P.onGraphDown = function (e) {
    if (!this.graphF) return;
    var at = this.graphPoint(e), m = this.graph.getScreenCTM(), reach = HIT / (m && m.a ? m.a : 1);
    var st = this.state, times = this.spline.times, best = null;
    for (var i = 0; i < st.points.length; i++) {
      for (var c = 0; c < st.points[i].length; c++) {
        var d = Math.hypot(this.speedX(times[i]) - at[0], this.graphY(st.points[i][c]) - at[1]);
        if (d <= reach) { reach = d; best = [i, c]; }
      }
    }
    if (best) this.dragGraphKey(e, best[0], best[1]);
  };

  /* Drag key i on channel c: sideways its time (to 0.01, or to a frame when snapping to
   * frames; kept between its neighbours' times), up and down that coordinate. */
  P.dragGraphKey = function (e, i, c) {
    var self = this;
    this.commitPending();
    e.preventDefault();
    this.select([i]);
    this.refreshSelection();
    var t0 = this.state.times[i], v0 = this.state.points[i][c], start = this.graphPoint(e), first = true;
    var T0 = this.speedT(start[0]), V0 = this.graphValue(start[1]);
    this.dragging = i;
    track(this.graph, e, function (ev) {
      var at = self.graphPoint(ev), times = S.fullTimes(self.state), raw = t0 + self.speedT(at[0]) - T0;
      var t = self.fps > 0 ? self.snapTime(raw) : Math.round(raw * 100) / 100;
      if (!(i === 0 || t > times[i - 1]) || !(i + 1 >= times.length || t < times[i + 1])) t = self.state.times[i];
      var v = v0 + self.graphValue(at[1]) - V0, timed = t !== self.state.times[i];
      self.change(function (next) { next.times[i] = t; next.points[i][c] = v; }, timed ? { merge: !first } : { merge: !first, moved: [i] });
      first = false;
    }, function () {
      if (!first) self.say("key " + i + " at t = " + fmt(self.state.times[i]) + ", " + NAMES[c] + " = " + fmt(self.state.points[i][c]));
      self.endDrag();
    });
  };
})(globalThis);
