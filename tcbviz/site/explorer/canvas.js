/* The explorer's canvas: the curve, its keys and handles, and everything drawn over it (grid,
 * phantom keys, beads, the curvature comb, end tangents, the moving dot), redrawn in full or
 * for the few keys a drag moves.
 *
 * Methods of the Explorer (explorer.js mixes them in); classic script, on the one
 * namespace window.tcbviz, loaded before explorer.js.
 */
(function (root) {
  "use strict";
  var ns = root.tcbviz, U = ns.view.ui;
  var S = ns.state, TCB = ns.TCB, DIALS = ns.state.DIALS;
  var RULE_COLOURS = U.RULE_COLOURS, BEADS = U.BEADS, HANDLES_UP_TO = U.HANDLES_UP_TO, NODES_UP_TO = U.NODES_UP_TO, HIT = U.HIT, el = U.el, niceStep = U.niceStep, samplesFor = U.samplesFor, track = U.track, addPaints = U.addPaints, chunkSize = U.chunkSize, chunksOf = U.chunksOf, chunkPoints = U.chunkPoints, hullBox = U.hullBox;
  var P = ns.view.canvas = {};
  var COMB_TEETH = 240; // teeth drawn along the whole curve (its envelope takes every sample)

  P.segmentSamples = function (spline, i) {
    var times = spline.times, out = [], last = i === times.length - 2, count = samplesFor(times.length - 1);
    for (var k = 0; k <= (last ? count : count - 1); k++) {
      var t = k === count ? times[i + 1] : times[i] + k * ((times[i + 1] - times[i]) / count);
      out.push({ t: t, p: spline.evaluate(t, 0), v: spline.evaluate(t, 1) });
    }
    if (!last) out.push({ t: times[i + 1], p: spline.evaluate(times[i + 1], 0), v: null }); // joins the next
    return out;
  };

  /* The segments that moving keys change: their tangents and their neighbours' (at most four each). */
  P.touched = function (keys) {
    var m = this.spline.segments.length, closed = this.state.ends === "closed", out = [], self = this;
    keys.forEach(function (i) {
      for (var k = i - 2; k <= i + 1; k++) {
        var j = closed ? ((k % m) + m) % m : k;
        if (j >= 0 && j < m && out.indexOf(j) < 0) out.push(j);
      }
      if (!closed && self.state.ends === "natural") { // the natural ends follow their neighbours
        if (i <= 2 && out.indexOf(0) < 0) out.push(0);
        if (i >= m - 2 && out.indexOf(m - 1) < 0) out.push(m - 1);
      }
    });
    return out;
  };

  P.layers = function () {
    var self = this, st = this.state, list = [];
    if (st.show.ghost) {
      list.push({ build: function () {
        return TCB.build({ points: st.points, times: S.fullTimes(st), ends: st.ends === "closed" ? "closed" : "duplicate" });
      }, attrs: { "class": "tx-ghost" }, width: 2.5 });
    }
    if (st.show.allRules) {
      TCB.RULES.forEach(function (r) {
        if (r !== st.rule) list.push({ build: function () { return self.build(self.state, r); }, attrs: { stroke: RULE_COLOURS[r], opacity: 0.8 }, width: 1.2 });
      });
    }
    if (this.compareSpline) {
      list.push({ build: function () { return self.compareSpline; }, attrs: { "class": "tx-compare" }, width: 2, fixed: true });
    }
    list.push({ build: function () { return self.spline; }, attrs: { "class": "tx-curve", stroke: RULE_COLOURS[st.rule] }, width: 2, main: true });
    return list;
  };

  /* The box of a spline with its handles: each segment lies inside the hull of its Bézier
   * control points P_i, P_i + Δ/3 T^O, P_{i+1} - Δ/3 T^I, P_{i+1}, so their box holds every
   * overshoot and every handle drawn. */
  /* "Fit to curve": the curves, their handles and overshoot, with a margin; kept fixed during a drag. */
  P.fit = function () {
    var box = hullBox(this.spline, { x0: Infinity, x1: -Infinity, y0: Infinity, y1: -Infinity });
    if (this.compareSpline) hullBox(this.compareSpline, box);
    // a tenth of the curve's size, whatever its units: a curve in [0, 1] fills the view as one
    // in pixels does (keys and strokes keep their screen size); a curve with no extent gets
    // a tenth of its distance from the origin, or 1
    var size = Math.max(box.x1 - box.x0, box.y1 - box.y0);
    var pad = size > 0 ? 0.1 * size : 0.1 * Math.max(10, Math.abs(box.x0), Math.abs(box.y0));
    if (!(pad < Infinity)) pad = 20;
    return { x: box.x0 - pad, y: box.y0 - pad, w: box.x1 - box.x0 + 2 * pad, h: box.y1 - box.y0 + 2 * pad, hull: box };
  };

  /* The view a redraw fits: the curve's (fit), unless the view shown still holds all of the
   * curve and its handles (the margin may shrink) and the curve fills at least 60% of it
   * across: then it stays, so that an edit does not move the picture under the pointer.
   * "fit to curve" and a new curve fit it afresh. */
  P.viewFrame = function () {
    var fit = this.fit(), f = this.frame, b = fit.hull;
    if (!f) return fit;
    var inside = b.x0 >= f.x && b.y0 >= f.y && b.x1 <= f.x + f.w && b.y1 <= f.y + f.h;
    return inside && Math.max(fit.w / f.w, fit.h / f.h) >= 0.6 ? f : fit;
  };

  /* The same drawing in frame ``f``: the viewBox, the y flip and every size given in screen
   * pixels (strokes, key targets, the end tips, phantoms, beads, the dot) follow; the curve's
   * samples do not depend on the frame. False where only a full draw will do (a grid, whose
   * lines are the frame's; thousands of keys, drawn as one path). */
  P.rescale = function (f) {
    var st = this.state;
    if (st.show.grid || !this.keyNodes || st.points.length > NODES_UP_TO || !this.scene) return false;
    this.svg.setAttribute("viewBox", [f.x, f.y, f.w, f.h].join(" "));
    if (!st.yDown) this.scene.setAttribute("transform", "matrix(1 0 0 -1 0 " + (2 * f.y + f.h) + ")");
    var u = this.unit = this.pixel(f);
    this.curveLayers.forEach(function (entry) {
      if (entry.nodes.length) entry.nodes[0].parentNode.setAttribute("stroke-width", entry.layer.width * u);
    });
    this.combNode.setAttribute("stroke-width", u);
    this.handleNodes.forEach(function (pair) {
      if (pair) pair.forEach(function (line) { line.setAttribute("stroke-width", 1.5 * u); });
    });
    this.keyNodes.forEach(function (c) { if (c) c.setAttribute("r", (HIT + 0.5) * u); });
    if (st.show.comb) this.drawComb();
    this.drawPhantoms();
    this.drawEndTips();
    if (st.show.beads) this.drawBeads();
    this.placeDot();
    this.drawOverlay(f);
    return true;
  };

  /* Data units per CSS pixel on the canvas (keys and strokes keep their screen size). */
  P.pixel = function (f) {
    // the viewBox is fitted into the canvas whole ("meet"): the tighter of the two scales
    return Math.max(f.w / this.widths.canvas, f.h / this.widths.canvasHeight);
  };

  P.draw = function () {
    var self = this, st = this.state, svg = this.svg;
    this.measure();
    if (!this.frame || this.dragging === undefined) this.frame = this.viewFrame();
    var f = this.camera || this.frame;
    svg.setAttribute("viewBox", [f.x, f.y, f.w, f.h].join(" "));
    var focused = this.keyNodes ? this.keyNodes.indexOf(document.activeElement) : -1;
    svg.innerHTML = "";
    addPaints(svg, this.uid("paint").replace(/-paint$/, ""));
    U.addArrowheads(svg.firstChild, this.uid("paint").replace(/-paint$/, ""));
    // y up (as the figures and the note draw it) unless the state asks for y down
    var scene = el("svg:g", st.yDown ? {} : { transform: "matrix(1 0 0 -1 0 " + (2 * f.y + f.h) + ")" }, svg);
    this.scene = scene;
    this.unit = this.pixel(f);
    if (st.show.grid) this.drawGrid(f);
    this.combNode = el("svg:path", { "class": "tx-comb", fill: "none", "stroke-width": this.unit }, scene); // under the curves
    this.curveLayers = [];
    this.layers().forEach(function (layer) {
      var spline;
      try { spline = layer.build(); } catch (e) { return; } // an overlay that cannot be built is left out
      var group = el("svg:g", Object.assign({ fill: "none", "stroke-width": layer.width * self.unit }, layer.attrs), scene);
      var segments = spline.segments.map(function (_, i) { return { samples: self.segmentSamples(spline, i) }; });
      var size = chunkSize(segments.length), nodes = [];
      for (var c = 0; c * size < segments.length; c++) nodes.push(el("svg:polyline", { points: chunkPoints(segments, c, size) }, group));
      self.curveLayers.push({ layer: layer, segments: segments, nodes: nodes, size: size });
      if (layer.main) self.mainSegments = segments;
    });
    this.drawComb();
    this.phantomGroup = el("svg:g", { "class": "tx-phantoms" }, scene);
    this.drawPhantoms();
    this.handleNodes = [];
    if (st.show.handles) {
      for (var i = 0; i < st.points.length; i++) {
        // beyond HANDLES_UP_TO keys, the chosen keys' handles only (thousands would hide the curve)
        if (st.points.length > HANDLES_UP_TO && self.selection.indexOf(i) < 0) { this.handleNodes.push(null); continue; }
        this.handleNodes.push([
          el("svg:polyline", { "class": "tx-in", fill: "none", "stroke-width": 1.5 * this.unit }, scene),
          el("svg:polyline", { "class": "tx-out", fill: "none", "stroke-width": 1.5 * this.unit }, scene),
        ]);
        this.placeHandles(i);
      }
    }
    this.tipGroup = el("svg:g", { "class": "tx-tips" }, scene);
    this.drawEndTips();
    this.beadGroup = el("svg:g", { "class": "tx-beads" }, scene);
    this.drawBeads();
    this.drawKeys(focused);
    this.dotGroup = el("svg:g", { "class": "tx-dotgroup" }, scene);
    this.placeDot();
    this.drawSide();
    this.drawSpeed();
    this.drawGraph();
    this.drawTimeline();
    this.drawOverlay();
    this.refresh();
  };

  /* The keys: one circle each, a 24 px target; one tab stop for all of them (roving tabindex:
   * the chosen key, or key 0), arrows move the chosen keys and Ctrl+arrows go to the next key. */
  P.drawKeys = function (focused) {
    // r: the target's radius (+0.5 px: the scale is read in whole pixels); the dot drawn is smaller
    var self = this, st = this.state, u = this.unit, tab = this.selected >= 0 ? this.selected : 0;
    this.keyGroup = el("svg:g", { "class": "tx-keys", role: "group", "aria-label": st.points.length + " keys" }, this.scene);
    var many = st.points.length > NODES_UP_TO;
    if (many) { // thousands of keys: one path draws them; the chosen ones and the tab stop are nodes
      var r = 5 * u, d = [];
      st.points.forEach(function (p, i) {
        if (i !== tab && self.selection.indexOf(i) < 0) {
          d.push("M" + (p[0] - r) + " " + (p[1] || 0) + "a" + r + " " + r + " 0 1 0 " + 2 * r + " 0a" + r + " " + r + " 0 1 0 " + -2 * r + " 0");
        }
      });
      el("svg:path", { d: d.join(""), "class": "tx-keypath", "aria-hidden": "true" }, this.keyGroup);
    }
    this.keyNodes = st.points.map(function (p, i) {
      if (many && i !== tab && self.selection.indexOf(i) < 0) return null;
      var chosen = self.selection.indexOf(i) >= 0, own = DIALS.some(function (d) { return st.own[d][i]; });
      var c = el("svg:circle", { cx: p[0], cy: p[1] || 0, r: (HIT + 0.5) * u, tabindex: i === tab ? "0" : "-1", fill: self.keyPaint(i),
        "class": "tx-keydot" + (chosen ? " tx-selected" : "") + (own ? " tx-own" : ""),
        role: "button", "aria-pressed": chosen ? "true" : "false", "aria-label": self.describeKey(i) }, self.keyGroup);
      return c;
    });
    this.keyGroup.addEventListener("pointerdown", function (e) {
      var i = self.keyNodes.indexOf(e.target);
      if (i >= 0) self.startDrag(e, i);
    });
    // a redraw replaces the key circles: keep the keyboard focus on the same key
    if (focused >= 0 && this.keyNodes[focused]) this.keyNodes[focused].focus({ preventScroll: true });
  };

  /* A key that gets the focus is chosen (one of several chosen stays in the choice). The root
   * listens, not the group of keys: Chromium makes an SVG element with a focus listener a tab stop. */
  P.onKeyFocus = function (e) {
    var i = this.keyNodes ? this.keyNodes.indexOf(e.target) : -1;
    if (i >= 0 && this.selected !== i && this.dragging === undefined) {
      if (this.selection.indexOf(i) < 0 || this.selection.length < 2) this.select([i]); else this.selected = i;
      this.refreshSelection();
    }
  };

  P.describeKey = function (i) {
    var st = this.state, p = st.points[i], own = DIALS.filter(function (d) { return st.own[d][i]; });
    return "key " + i + " at " + p.map(U.fmt).join(", ") + ", time " + U.fmt(st.times[i]) +
      (own.length ? ", own " + own.map(function (d) { return d + " " + st[d][i]; }).join(", ") : "");
  };

  /* A change of which keys are chosen: classes, the roving tab stop and the panel, no redraw. */
  P.refreshSelection = function () {
    var self = this;
    if (this.state.points.length > NODES_UP_TO) { this.draw(); return; } // the path of keys changes
    if (this.keyNodes) {
      this.keyNodes.forEach(function (c, i) {
        if (!c) return;
        var chosen = self.selection.indexOf(i) >= 0;
        c.classList.toggle("tx-selected", chosen);
        c.setAttribute("aria-pressed", chosen ? "true" : "false");
        c.setAttribute("fill", self.keyPaint(i));
        c.setAttribute("tabindex", i === (self.selected >= 0 ? self.selected : 0) ? "0" : "-1");
      });
    }
    if (this.state.show.handles && this.state.points.length > HANDLES_UP_TO) { this.draw(); return; } // the chosen keys' handles
    if (this.state.show.graph && this.graphLines) this.drawGraphKeys(null);
    this.drawTimeline();
    this.refresh();
  };

  /* The grid over the whole canvas, the strips beside the fitted view included. */
  P.drawGrid = function (f) {
    var g = el("svg:g", { "class": "tx-grid", "stroke-width": this.unit }, this.scene), step = this.gridStep();
    var b = this.screenMap(f).box, d = [];
    for (var x = Math.ceil(b.x0 / step) * step; x <= b.x1; x += step) d.push("M" + x + " " + b.y0 + "V" + b.y1);
    for (var y = Math.ceil(b.y0 / step) * step; y <= b.y1; y += step) d.push("M" + b.x0 + " " + y + "H" + b.x1);
    el("svg:path", { d: d.join("") }, g);
  };

  P.gridStep = function () { var f = this.camera || this.frame; return niceStep(Math.max(f.w, f.h), 12); };

  /* The phantom keys that "duplicate" and "reflect" invent beyond the ends (ends.neighbours):
   * duplicate repeats the end key, reflect mirrors the next key in through it, 2 P₀ − P₁. */
  P.drawPhantoms = function () {
    var st = this.state, n = st.points.length, u = this.unit, g = this.phantomGroup;
    g.innerHTML = "";
    if (!st.show.phantoms || (st.ends !== "duplicate" && st.ends !== "reflect")) return;
    g.setAttribute("stroke-width", u);
    [[0, 1, "P₋₁"], [n - 1, n - 2, "Pₙ"]].forEach(function (spec) {
      var end = st.points[spec[0]], inner = st.points[spec[1]];
      var ph = st.ends === "duplicate" ? end.slice() : end.map(function (x, k) { return 2 * x - inner[k]; });
      if (st.ends === "reflect") {
        el("svg:line", { x1: inner[0], y1: inner[1] || 0, x2: ph[0], y2: ph[1] || 0, "class": "tx-construction" }, g);
      }
      el("svg:circle", { cx: ph[0], cy: ph[1] || 0, r: (st.ends === "duplicate" ? 10 : 6) * u, "class": "tx-phantom" }, g);
      var label = el("svg:text", { x: ph[0] + 8 * u, y: (ph[1] || 0), "class": "tx-phantom-label", "font-size": 11 * u,
        text: spec[2] + (st.ends === "duplicate" ? " = " + (spec[0] ? "Pₙ₋₁" : "P₀") : "") }, g);
      if (!st.yDown) label.setAttribute("transform", "matrix(1 0 0 -1 0 " + 2 * (ph[1] || 0) + ")");
    });
  };

  /* Beads at equal steps of arc length (a constant-speed motion), under the keys. */
  P.drawBeads = function () {
    this.beadGroup.innerHTML = "";
    this.beadTimes = [];
    if (!this.state.show.beads) return;
    var s = this.spline, total = s.length();
    if (!(total > 0)) return;
    for (var k = 0; k < BEADS; k++) {
      var t = s.timeAtLength(total * k / (BEADS - 1)), q = s.derivative(t, 0);
      this.beadTimes.push(t);
      el("svg:circle", { cx: q[0], cy: q[1] || 0, r: 2.5 * this.unit, "stroke-width": this.unit, "class": "tx-bead" }, this.beadGroup);
    }
  };

  /* The curvature comb: at each sample a tooth along the normal, as long as the curvature
   * κ = |x′y″ − y′x″| / |X′|³ (of the x–y projection). The scale puts the 90th percentile of
   * |κ| at 15% of the view (times the reader's "comb length"), and a tooth longer than twice
   * that is cut there: one sharp key no longer shrinks every other tooth to nothing. */
  P.drawComb = function () {
    if (!this.state.show.comb) { this.combNode.setAttribute("d", ""); return; }
    var s = this.spline, teeth = [], sizes = [], m = s.segments.length, per = Math.max(2, Math.floor(4000 / m));
    for (var i = 0; i < m; i++) {
      for (var k = 0; k < per; k++) {
        var t = s.times[i] + (s.times[i + 1] - s.times[i]) * k / per;
        var p = s.derivative(t, 0), v = s.derivative(t, 1), a = s.derivative(t, 2), sp = Math.hypot(v[0], v[1] || 0);
        if (!(sp > 0)) continue;
        var kappa = (v[0] * (a[1] || 0) - (v[1] || 0) * a[0]) / (sp * sp * sp);
        teeth.push([p, [-(v[1] || 0) / sp, v[0] / sp], kappa]);
        sizes.push(Math.abs(kappa));
      }
    }
    sizes.sort(function (x, y) { return x - y; });
    var typical = sizes.length ? sizes[Math.floor(0.9 * (sizes.length - 1))] : 0;
    if (!(typical > 0)) typical = sizes.length ? sizes[sizes.length - 1] : 0;
    var f = this.camera || this.frame, reach = 0.15 * Math.max(f.w, f.h) * this.combScale;
    // the envelope through every tooth's tip; a tooth drawn for one sample in COMB_EVERY (a
    // tooth per sample would paint the area between the curve and the envelope solid)
    var scale = typical > 0 ? reach / typical : 0, d = [], tips = [], every = Math.max(1, Math.round(teeth.length / COMB_TEETH));
    teeth.forEach(function (tooth, k) {
      var p = tooth[0], nrm = tooth[1], len = Math.max(-2 * reach, Math.min(2 * reach, -tooth[2] * scale)); // outside the bend
      var tip = [p[0] + nrm[0] * len, (p[1] || 0) + nrm[1] * len];
      if (k % every === 0) d.push("M" + p[0] + " " + (p[1] || 0) + "L" + tip[0] + " " + tip[1]);
      tips.push(tip[0] + " " + tip[1]);
    });
    if (tips.length) d.push("M" + tips.join("L"));
    this.combNode.setAttribute("d", d.join(""));
  };

  /* Given end tangents: the tips of the two end handles, draggable; the tip is P ± Δ/3 · T. */
  P.drawEndTips = function () {
    var self = this, st = this.state, n = st.points.length, t = this.spline.times;
    this.tipGroup.innerHTML = "";
    if (!Array.isArray(st.ends)) return;
    [[0, t[1] - t[0], 1], [n - 1, t[n - 1] - t[n - 2], -1]].forEach(function (spec, which) {
      var i = spec[0], delta = spec[1], sign = spec[2], p = st.points[i], T = st.ends[which];
      var tip = [p[0] + sign * delta / 3 * T[0], (p[1] || 0) + sign * delta / 3 * (T[1] || 0)];
      var name = (which ? "end" : "start") + " tangent handle";
      var c = el("svg:circle", { cx: tip[0], cy: tip[1], r: HIT * self.unit, tabindex: "0", role: "button", fill: "url(#" + self.uid("tip") + ")",
        "class": "tx-tip", "aria-label": name + ": arrows move it" }, self.tipGroup);
      // from the keyboard: the arrows move the tip as a drag would (Shift: 10 units)
      c.addEventListener("keydown", function (e) {
        var step = e.shiftKey ? 10 : 1, dx = { ArrowLeft: -step, ArrowRight: step }[e.key] || 0;
        var dy = ({ ArrowUp: -step, ArrowDown: step }[e.key] || 0) * (st.yDown ? 1 : -1);
        if (!dx && !dy) return;
        e.preventDefault();
        e.stopPropagation(); // not a move of the chosen keys
        self.change(function (next) {
          next.ends[which] = next.ends[which].map(function (x, k) { return k < 2 ? x + sign * 3 * [dx, dy][k] / delta : x; });
        }, { say: name + " moved" });
        var again = self.tipGroup.children[which];
        if (again) again.focus();
      });
      c.addEventListener("pointerdown", function (e) {
        self.commitPending();
        e.preventDefault();
        e.stopPropagation();
        self.dragging = -1;
        var first = true;
        track(self.svg, e, function (ev) {
          var at = self.toData(ev);
          self.change(function (next) {
            var q = next.points[i];
            next.ends[which] = next.ends[which].map(function (x, k) { return k < 2 ? sign * 3 * (at[k] - q[k]) / delta : x; });
          }, { merge: !first });
          first = false;
        }, function () { self.endDrag(); });
      });
    });
  };

  P.placeHandles = function (i) {
    var nodes = this.handleNodes[i];
    if (!nodes) return;
    var h = this.spline.handles(i);  // tcb.js: the geometry of tcbviz.plot.handle_segments
    function xy(p) { return p[0] + "," + (p[1] || 0); }
    nodes[0].setAttribute("points", xy(h.incoming[0]) + " " + xy(h.incoming[1]));
    nodes[1].setAttribute("points", xy(h.outgoing[0]) + " " + xy(h.outgoing[1]));
  };

  /* The play dot, and at it the velocity and acceleration (drawn as a handle would be: v·Δ/3,
   * and a·(Δ/3)², Δ the mean step), and the "now" line on the speed plot. Nothing else moves. */
  P.placeDot = function () {
    if (!this.dotGroup) return;
    this.dotGroup.innerHTML = "";
    if (this.nowLine) this.nowLine.style.display = this.playTime === null ? "none" : "";
    this.placeGraphNow();
    if (this.playTime === null) return;
    var s = this.spline, t0 = s.times[0], t1 = s.times[s.times.length - 1], t = Math.min(t1, Math.max(t0, this.playTime));
    var q = s.derivative(t, 0);
    if (this.state.show.vectors) {
      var h = (t1 - t0) / (s.times.length - 1) / 3, v = s.derivative(t, 1), a = s.derivative(t, 2);
      el("svg:line", { x1: q[0], y1: q[1] || 0, x2: q[0] + h * v[0], y2: (q[1] || 0) + h * (v[1] || 0), "class": "tx-velocity", "stroke-width": 2 * this.unit,
        "marker-end": "url(#" + this.uid("velocity-head") + ")" }, this.dotGroup);
      el("svg:line", { x1: q[0], y1: q[1] || 0, x2: q[0] + h * h * a[0], y2: (q[1] || 0) + h * h * (a[1] || 0), "class": "tx-acceleration", "stroke-width": 2 * this.unit,
        "marker-end": "url(#" + this.uid("acceleration-head") + ")" }, this.dotGroup);
    }
    this.drawVectorKey();
    el("svg:circle", { cx: q[0], cy: q[1] || 0, r: 6 * this.unit, "class": "tx-dot" }, this.dotGroup);
    if (this.nowLine) { var x = this.speedX(t); this.nowLine.setAttribute("x1", x); this.nowLine.setAttribute("x2", x); }
  };

  /* A drag moved keys: rewrite their circles, their neighbours' handles and the touched
   * segments of every layer and of the speed plot; nothing else is recomputed. */
  P.drawMoved = function (keys) {
    var self = this, st = this.state, segs = this.touched(keys), n = st.points.length;
    if (!this.keyNodes || this.keyNodes.length !== n || segs.length > 64) { this.draw(); return; }
    keys.forEach(function (i) {
      self.keyNodes[i].setAttribute("cx", st.points[i][0]);
      self.keyNodes[i].setAttribute("cy", st.points[i][1] || 0);
      self.keyNodes[i].setAttribute("aria-label", self.describeKey(i)); // where a reader hears it is
    });
    if (this.handleNodes.length) {
      var done = {};
      keys.forEach(function (i) {
        for (var k = i - 1; k <= i + 1; k++) {
          var j = st.ends === "closed" ? (k + n) % n : k;
          if (j >= 0 && j < n && !done[j]) { done[j] = true; self.placeHandles(j); }
        }
      });
      if (st.ends === "natural") { this.placeHandles(0); this.placeHandles(n - 1); }
    }
    this.curveLayers.forEach(function (entry) {
      if (entry.layer.fixed) return;
      var spline;
      try { spline = entry.layer.main ? self.spline : entry.layer.build(); } catch (e) { return; }
      segs.forEach(function (g) { entry.segments[g].samples = self.segmentSamples(spline, g); });
      chunksOf(segs, entry.size).forEach(function (c) { entry.nodes[c].setAttribute("points", chunkPoints(entry.segments, c, entry.size)); });
    });
    if (!this.updateSpeed(segs)) this.rescaleSpeed();
    this.updateGraph(segs, keys);
    if (this.state.show.beads) this.drawBeads();
    if (this.state.show.comb) this.drawComb();
    if (keys.indexOf(0) >= 0 || keys.indexOf(1) >= 0 || keys.indexOf(n - 2) >= 0 || keys.indexOf(n - 1) >= 0) {
      this.drawPhantoms(); // they follow the two keys at each end
      this.drawEndTips();
    }
    this.placeDot();
    this.placeKeyNumbers(keys);
    if (this.dragging >= 0) this.readKey(this.dragging);
    if (st.points[0].length === 3) this.drawSide();
    this.refreshLength();
    this.refreshRows(keys);
  };

  /* ---- the side view of 3-D keys: x across (as on the canvas), z up; drag changes z ---- */
})(globalThis);
