/* The tcbviz explorer, the third of its three parts: the view (state.js holds the state and
 * its undo, keyio.js the text that comes and goes). Drag keys, turn τ/γ/β for all keys or
 * for some, switch rules and ends, compare two settings, and watch the curve and its speed.
 * Every number drawn comes from TCB.build (tcb.js), the port of TCBSpline.
 *
 * Classic script, no framework, no network: it works from file://. Each element with class
 * "tcbviz-explorer" becomes an explorer; its data-config attribute (JSON) is the starting
 * state, data-presets (JSON) the curves it offers, and the URL hash, when present, overrides
 * the start for the first explorer on the page (so a link restores what you saw).
 */
(function () {
  "use strict";
  var S = window.TCBState, K = window.TCBKeyIO, DIALS = S.DIALS;
  var SVG = "http://www.w3.org/2000/svg";
  var RULE_COLOURS = { "eberly": "#1f77b4", "kochanek-bartels": "#d62728", "span": "#2ca02c", "barry-goldman": "#9467bd" };
  var SYMBOL = { tension: "τ", continuity: "γ", bias: "β" };
  var BEADS = 24; // beads at equal arc length, when shown
  var ROWS = 100; // rows of the key table shown at once
  var KEY_LIMIT = 20000; // more keys than this are refused on import, with a message
  var PROGRESS_FROM = 2000;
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

  function Explorer(root) {
    this.root = root;
    this.selected = -1; // the key the panel shows (the last one chosen)
    this.selection = []; // every chosen key
    this.history = new S.History();
    this.spline = null;
    this.compareSpline = null;
    this.comparedState = null; // the state compareSpline was built from
    this.playTime = null;
    this.playFraction = 0;
    this.playing = false;
    this.dragging = undefined;
    this.frame = null; // the fitted view
    this.camera = null; // a zoomed or panned view, null to fit the curve
    this.refreshers = [];
    this.tablePage = 0;
    this.lastHash = null;
    this.presets = {};
    // set by the drawing and the gestures; named here so that every field has one home
    this.widths = null; // the canvas's and the speed plot's CSS px (measure)
    this.keyNodes = null; // the key circles (null entries: keys drawn in the path)
    this.curveLayers = []; // per layer: its segments' samples and polylines
    this.mainSegments = []; // the chosen rule's curve: the samples the speed plot reads
    this.speedF = null; // the speed plot's frame
    this.pointers = {}; // touches down on the canvas (a pinch is two)
    this.pinching = false;
    this.sliding = null; // the dial whose slider is being dragged (one undo step)
    this.editing = null; // the table cell being committed
    this.importing = false; // a big file is being read
    this.exportsStale = true;
    this.lastCopied = "";
    this.unit = 1; // data units per CSS px of the canvas (pixel)
    var problems = [], start = S.defaultState();
    try {
      start = S.normalise(JSON.parse(root.getAttribute("data-config") || "{}"), start);
    } catch (e) {
      problems.push("the page's explorer configuration is not valid: " + e.message + "; showing the default curve");
    }
    try { this.presets = JSON.parse(root.getAttribute("data-presets") || "{}"); } catch (e) { this.presets = {}; }
    this.initial = S.clone(start);
    // one URL hash per page: the first explorer on the page owns it, reads and writes it
    this.ownsHash = !window.TCBExplorer.instances.some(function (x) { return x.ownsHash; });
    if (this.ownsHash) {
      var found = this.fromHash(start);
      start = found.state;
      if (found.problem) problems.push(found.problem);
    }
    this.state = start;
    this.layout();
    this.update(true, null, true);
    this.message.textContent = problems.join(" ");
  }

  /* The state the URL hash asks for, over ``fallback``; a bad one keeps ``fallback`` and says why. */
  Explorer.prototype.fromHash = function (fallback) {
    var found = K.hashState(window.location.hash);
    if (found === null) return { state: fallback };
    if (found.error) return { state: fallback, problem: found.error + "; kept the curve shown" };
    try {
      return { state: S.normalise(found.given, this.initial || fallback) };
    } catch (e) {
      return { state: fallback, problem: "the link's state is not valid: " + e.message + "; kept the curve shown" };
    }
  };

  /* A link to this page with another state (back, forward, "Open in the explorer" from a page
   * already showing it) changes only the fragment: the explorer that owns the hash follows it. */
  Explorer.prototype.followHash = function () {
    if (window.location.hash === this.lastHash) return; // our own replaceState
    var found = this.fromHash(this.state);
    if (found.problem) { this.message.textContent = found.problem; return; }
    this.stopPlay();
    this.history.push(this.state);
    this.state = found.state;
    this.select([]);
    this.frame = null;
    this.update(true);
  };

  /* ---------------------------------------------------------------- layout ---- */

  Explorer.prototype.layout = function () {
    var root = this.root;
    root.innerHTML = "";
    root.classList.add("tcbviz-explorer-ready");
    this.layoutBar();
    this.legend = el("p", { "class": "tx-legend", "aria-label": "rule colours" }, root);
    TCB.RULES.forEach(function (r) {
      var item = el("span", { "class": "tx-legend-item" }, this.legend);
      el("span", { "class": "tx-swatch", style: "background:" + RULE_COLOURS[r] }, item);
      item.appendChild(document.createTextNode(r));
    }, this);
    this.layoutDials();
    var main = el("div", { "class": "tx-main" }, root);
    this.layoutCanvas(main);
    this.layoutPanel();
    this.layoutTable();
    this.layoutExport();
    this.listen();
  };

  Explorer.prototype.select = function (indices, primary) {
    this.selection = indices.slice().sort(function (a, b) { return a - b; });
    this.selected = primary !== undefined ? primary : (this.selection.length ? this.selection[this.selection.length - 1] : -1);
    if (this.selected >= 0 && this.selection.indexOf(this.selected) < 0) this.selection.push(this.selected);
  };

  Explorer.prototype.layoutBar = function () {
    var self = this;
    var bar = el("div", { "class": "tx-bar", role: "toolbar", "aria-label": "curve options" }, this.root);
    function select(label, values, get, set) {
      var wrap = el("label", { text: label + " " }, bar);
      var s = el("select", { "aria-label": label }, wrap);
      values.forEach(function (v) { el("option", { value: v, text: v }, s); });
      s.addEventListener("change", function () { self.change(function (st) { set(st, s.value); }, { say: label + " " + s.value }); });
      self.refreshers.push(function () { s.value = get(self.state); });
      return s;
    }
    this.ruleSelect = select("rule", TCB.RULES, function (s) { return s.rule; }, function (s, v) { s.rule = v; });
    this.endsSelect = select("ends", TCB.END_CONDITIONS.concat(["tangents"]),
      function (s) { return Array.isArray(s.ends) ? "tangents" : s.ends; },
      function (s, v) {
        // "tangents": start from the current end tangents, then drag their handles' tips
        var n = s.points.length;
        if (v === "closed" && s.times.length === n) s.times = S.fullTimes(Object.assign({}, s, { ends: "closed" }));
        if (v !== "closed" && s.times.length === n + 1) s.times = s.times.slice(0, n);
        s.ends = v === "tangents" ? [self.spline.outgoing[0].slice(), self.spline.incoming[self.spline.points.length - 1].slice()] : v;
      });
    this.check(bar, "match speed", function (s) { return s.matchSpeed; }, function (s, v) { s.matchSpeed = v; });
    this.check(bar, "3-D keys (z)", function (s) { return s.points[0].length === 3; }, function (s, v) {
      if (v) { s.points = s.points.map(function (p) { return p.length === 3 ? p : p.concat([0]); }); return; }
      if (s.points.some(function (p) { return p.length === 3 && p[2] !== 0; })) {
        throw new Error("the keys have z values other than 0; set them to 0 first to drop z");
      }
      s.points = s.points.map(function (p) { return p.slice(0, 2); });
      if (Array.isArray(s.ends)) s.ends = s.ends.map(function (v2) { return v2.slice(0, 2); });
    });
    var presetWrap = el("label", { text: "preset " }, bar);
    var preset = el("select", { "aria-label": "preset" }, presetWrap);
    el("option", { value: "", text: "choose a curve…" }, preset);
    Object.keys(this.presets).forEach(function (name) { el("option", { value: name, text: name }, preset); });
    preset.addEventListener("change", function () {
      var given = self.presets[preset.value];
      preset.value = "";
      if (!given) return;
      var next;
      try { next = S.normalise(given, S.defaultState()); } catch (e) { self.message.textContent = "preset: " + e.message; return; }
      next.compare = self.state.compare;
      self.replace(next, "preset " + preset.value);
    });
    var show = el("details", { "class": "tx-show" }, bar);
    el("summary", { text: "show" }, show);
    var box = el("div", { "class": "tx-show-list" }, show);
    [["handles", "handles"], ["ghost", "Catmull–Rom"], ["allRules", "all four rules"], ["beads", "beads"],
      ["phantoms", "phantom keys"], ["vectors", "velocity and acceleration"], ["comb", "curvature comb"],
      ["grid", "grid"], ["snap", "snap to grid"]].forEach(function (item) {
      self.check(box, item[1], function (s) { return s.show[item[0]]; }, function (s, v) { s.show[item[0]] = v; });
    });
    show.open = false;
  };

  Explorer.prototype.check = function (parent, label, get, set) {
    var self = this, wrap = el("label", { "class": "tx-check" }, parent);
    var c = el("input", { type: "checkbox", "aria-label": label }, wrap);
    wrap.appendChild(document.createTextNode(" " + label));
    c.addEventListener("change", function () {
      self.change(function (st) { set(st, c.checked); }, { say: label + (c.checked ? " on" : " off") });
      c.checked = get(self.state);
    });
    this.refreshers.push(function () { c.checked = get(self.state); });
    return c;
  };

  /* τ, γ, β: the global dials up front (every key that has no value of its own follows them),
   * and the chosen keys' own values, which override them. */
  Explorer.prototype.layoutDials = function () {
    var self = this, box = el("div", { "class": "tx-dials", role: "group", "aria-label": "tension, continuity and bias" }, this.root);
    el("span", { "class": "tx-dials-head", text: "" }, box);
    el("span", { "class": "tx-dials-head", text: "all keys" }, box);
    this.keyHead = el("span", { "class": "tx-dials-head", text: "chosen keys" }, box);
    this.sliders = {};
    this.globals = {};
    DIALS.forEach(function (name) {
      el("label", { "for": self.uid("g-" + name), text: name + " " + SYMBOL[name] }, box);
      var g = el("span", { "class": "tx-pair" }, box);
      var grange = el("input", { id: self.uid("g-" + name), type: "range", min: "-1", max: "1", step: "0.01", "aria-label": name + " for all keys" }, g);
      var gnum = el("input", { type: "number", min: "-1", max: "1", step: "0.01", "aria-label": name + " for all keys value" }, g);
      var k = el("span", { "class": "tx-pair" }, box);
      var range = el("input", { id: self.uid(name), type: "range", min: "-1", max: "1", step: "0.01", "aria-label": name }, k);
      var number = el("input", { type: "number", min: "-1", max: "1", step: "0.01", "aria-label": name + " value" }, k);
      function setGlobal(v) {
        self.change(function (st) { S.setDial(st, name, v, null); }, { merge: self.sliding === "g" + name, say: name + " for all keys " + v });
      }
      function setKeys(v) {
        var keys = self.selection.length ? self.selection.slice() : null;
        self.change(function (st) { S.setDial(st, name, v, keys); },
          { merge: self.sliding === name, say: (keys ? (keys.length === 1 ? "key " + keys[0] : keys.length + " keys") : "all keys") + " " + name + " " + v });
      }
      grange.addEventListener("input", function () { setGlobal(Number(grange.value)); self.sliding = "g" + name; });
      gnum.addEventListener("change", function () { setGlobal(Number(gnum.value)); });
      range.addEventListener("input", function () { setKeys(Number(range.value)); self.sliding = name; });
      number.addEventListener("change", function () { setKeys(Number(number.value)); });
      [grange, range].forEach(function (r) { r.addEventListener("change", function () { self.sliding = null; }); });
      self.sliders[name] = { range: range, number: number };
      self.globals[name] = { range: grange, number: gnum };
    });
  };

  Explorer.prototype.layoutCanvas = function (main) {
    var self = this;
    var wrap = el("div", { "class": "tx-canvas-wrap" }, main);
    this.svg = el("svg:svg", { "class": "tx-canvas", role: "application", "aria-roledescription": "curve editor",
      "aria-label": "curve canvas: drag a key, click to add one, drag on empty space to choose keys, Alt+drag or wheel to pan and zoom" }, wrap);
    this.svg.addEventListener("pointerdown", function (e) { if (!e.target.classList.contains("tx-keydot") && !e.target.classList.contains("tx-tip")) self.onCanvasDown(e); });
    this.svg.addEventListener("wheel", function (e) { self.onWheel(e); }, { passive: false });
    var viewRow = el("div", { "class": "tx-row tx-viewrow" }, main);
    [["fit to curve", function () { self.camera = null; self.frame = null; self.draw(); }],
      ["zoom in", function () { self.zoomBy(1 / 1.5); }], ["zoom out", function () { self.zoomBy(1.5); }]].forEach(function (b) {
      el("button", { type: "button", text: b[0] }, viewRow).addEventListener("click", b[1]);
    });
    // for the pointer; from the keyboard, z is a column of the table of keys
    this.side = el("svg:svg", { "class": "tx-side", role: "img",
      "aria-label": "side view: x across, z up; drag a key up or down to change its z, or type z in the table of keys" }, main);
    this.speedCaption = el("p", { "class": "tx-sr", id: this.uid("speeds") }, main);
    this.speed = el("svg:svg", { "class": "tx-speed", role: "img", "aria-label": "speed |dX/dt| against time",
      "aria-describedby": this.speedCaption.id }, main);
    this.speed.addEventListener("pointermove", function (e) { self.readSpeed(e); });
    this.speed.addEventListener("pointerleave", function () { if (self.readout) self.readout.textContent = ""; });
    this.speedText = el("p", { "class": "tx-speedtext", "aria-live": "off" }, main);
    this.timeline = el("svg:svg", { "class": "tx-timeline", role: "group", "aria-label": "key times: drag a tick, or focus one and press the arrow keys" }, main);
    this.timeline.addEventListener("pointerdown", function (e) { self.onTimelineDown(e); });
  };

  /* Paints that draw a small mark inside a 24 px target: a radial gradient, solid to the
   * mark's radius and transparent beyond (keys, tangent tips), and a linear one for the time
   * ticks. One element per target, its box the target's size. */
  function addPaints(svg, id) {
    var defs = el("svg:defs", {}, svg);
    [["key", 5, "--tx-key"], ["sel", 7, "--tx-sel"], ["own", 5, "--tx-compare"], ["ownsel", 7, "--tx-sel"], ["tip", 4, "--tx-out"]].forEach(function (p) {
      var g = el("svg:radialGradient", { id: id + "-" + p[0] }, defs), edge = p[1] / HIT;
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

  Explorer.prototype.keyPaint = function (i) {
    var chosen = this.selection.indexOf(i) >= 0, st = this.state, own = DIALS.some(function (d) { return st.own[d][i]; });
    return "url(#" + this.uid(chosen ? (own ? "ownsel" : "sel") : own ? "own" : "key") + ")";
  };

  var UID = 0;
  Explorer.prototype.uid = function (name) { if (!this.id) this.id = "tx" + (++UID); return this.id + "-" + name; };

  Explorer.prototype.layoutPanel = function () {
    var self = this, panel = el("div", { "class": "tx-panel" }, this.root);
    this.keyLabel = el("p", { "class": "tx-key" }, panel);
    var row = el("div", { "class": "tx-row" }, panel);
    el("button", { type: "button", text: "follow the global dials", title: "let the chosen keys follow the global dials again" }, row)
      .addEventListener("click", function () {
        var keys = self.selection.length ? self.selection.slice() : null;
        self.change(function (st) { S.clearOverrides(st, keys); }, { say: (keys ? "chosen keys" : "every key") + " follow the global dials" });
      });
    el("button", { type: "button", text: "delete key", title: "delete the chosen keys" }, row)
      .addEventListener("click", function () { self.deleteSelected(); });
    var timeRow = el("div", { "class": "tx-row" }, panel);
    el("label", { "for": this.uid("time"), text: "time" }, timeRow);
    this.timeInput = el("input", { id: this.uid("time"), type: "number", step: "0.1", "aria-label": "time of the selected key" }, timeRow);
    this.timeInput.addEventListener("change", function () {
      var v = Number(self.timeInput.value), i = self.selected;
      self.change(function (st) { if (i >= 0) st.times[i] = v; }, { say: "key " + i + " time " + v });
    });
    el("button", { type: "button", text: "uniform times" }, timeRow).addEventListener("click", function () {
      self.change(function (st) { st.times = st.times.map(function (_, i) { return i; }); }, { say: "uniform times" });
    });
    var playRow = el("div", { "class": "tx-row" }, panel);
    this.playButton = el("button", { type: "button", text: "play", "aria-label": "play the motion in real time" }, playRow);
    this.playButton.addEventListener("click", function () { self.togglePlay(); });
    this.scrub = el("input", { type: "range", min: "0", max: "1", step: "0.001", value: "0", "aria-label": "scrub the time" }, playRow);
    this.scrub.addEventListener("input", function () { self.stopPlay(); self.showTime(Number(self.scrub.value)); });
    this.constantBox = this.check(playRow, "constant speed", function (s) { return !!s.constantSpeed; }, function (s, v) { s.constantSpeed = v; });
    this.constantBox.setAttribute("aria-label", "play at constant speed");
    el("button", { type: "button", text: "undo" }, playRow).addEventListener("click", function () { self.undo(); });
    el("button", { type: "button", text: "redo" }, playRow).addEventListener("click", function () { self.redo(); });
    var abRow = el("div", { "class": "tx-row tx-ab" }, panel);
    el("button", { type: "button", text: "keep as A", title: "keep this curve as A and compare what follows with it" }, abRow)
      .addEventListener("click", function () { self.keepA(); });
    el("button", { type: "button", text: "swap A and B" }, abRow).addEventListener("click", function () { self.swapAB(); });
    el("button", { type: "button", text: "clear A" }, abRow).addEventListener("click", function () {
      self.change(function (st) { st.compare = null; }, { say: "comparison off" });
    });
    this.abLabel = el("span", { "class": "tx-ablabel" }, abRow);
    this.lengthLabel = el("p", { "class": "tx-length" }, panel);
    this.message = el("p", { "class": "tx-error", role: "alert" }, panel);
    this.live = el("p", { "class": "tx-sr", "aria-live": "polite" }, panel);
  };

  /* The table of keys: x, y (z), t, Δt, τ, γ, β per row, each cell an input (Tab goes to
   * the next); a paste of several cells replaces the keys, "copy table" gives them back. */
  Explorer.prototype.layoutTable = function () {
    var self = this;
    var box = el("details", { "class": "tx-tablebox" }, this.root);
    this.tableBox = box;
    el("summary", { text: "table of keys" }, box);
    var bar = el("div", { "class": "tx-row" }, box);
    this.pageLabel = el("span", { "class": "tx-pagelabel" }, bar);
    el("button", { type: "button", text: "previous rows" }, bar).addEventListener("click", function () { self.tablePage--; self.drawTable(); });
    el("button", { type: "button", text: "next rows" }, bar).addEventListener("click", function () { self.tablePage++; self.drawTable(); });
    el("button", { type: "button", text: "copy table", title: "copy the table (tab-separated, with a header)" }, bar)
      .addEventListener("click", function () { self.copyText(K.tableText(self.state), "table"); });
    this.pasteBox = el("textarea", { rows: "2", "class": "tx-paste", "aria-label": "paste keys here: spreadsheet cells, CSV or a key file",
      placeholder: "paste keys here (spreadsheet cells, CSV or a key file)" }, box);
    this.pasteBox.addEventListener("paste", function (e) {
      var text = e.clipboardData && e.clipboardData.getData("text");
      if (text) { e.preventDefault(); self.pasteKeys(text); }
    });
    this.pasteBox.addEventListener("change", function () { if (self.pasteBox.value.trim()) self.pasteKeys(self.pasteBox.value); });
    this.tableError = el("p", { "class": "tx-error", id: this.uid("cell-error"), "aria-live": "polite" }, box);
    var scroller = el("div", { "class": "tx-tablescroll" }, box);
    this.table = el("table", { "class": "tx-table" }, scroller);
    this.table.addEventListener("change", function (e) { if (e.target.dataset.col) self.editCell(e.target); });
    this.table.addEventListener("paste", function (e) {
      var text = e.clipboardData && e.clipboardData.getData("text");
      if (text && /[\t\n,]/.test(text.trim())) { e.preventDefault(); self.pasteKeys(text); }
    });
    this.table.addEventListener("focusin", function (e) {
      var row = e.target.dataset && e.target.dataset.row;
      if (row !== undefined && Number(row) < self.state.points.length && Number(row) !== self.selected) {
        self.select([Number(row)]); self.refreshSelection();
      }
    });
    box.addEventListener("toggle", function () { if (box.open) self.drawTable(); });
  };

  Explorer.prototype.layoutExport = function () {
    var self = this, files = el("details", { "class": "tx-files" }, this.root);
    this.filesBox = files;
    el("summary", { text: "export, code and files" }, files);
    files.addEventListener("toggle", function () { if (files.open && self.exportsStale) self.refreshExports(); });
    var buttons = el("div", { "class": "tx-row tx-export", role: "group", "aria-label": "export" }, files);
    [["download key file", "download the key file (.json) that tcbviz plot reads", function () { self.download("json"); }],
      ["download .glb", "download the curve as glTF (.glb)", function () { self.download("glb"); }],
      ["download .svg", "download the curve as SVG", function () { self.download("svg"); }],
      ["copy key table", "copy the Hermite key table (CSV)", function () { self.copyTable(); }],
      ["copy Python", "copy the Python that rebuilds this curve", function () { self.copyText(K.pythonSnippet(self.state), "Python"); }],
      ["copy JavaScript", "copy the JavaScript (tcb.js) that rebuilds this curve", function () { self.copyText(K.javascriptSnippet(self.state), "JavaScript"); }],
    ].forEach(function (b) { el("button", { type: "button", text: b[0], title: b[1] }, buttons).addEventListener("click", b[2]); });
    this.keyText = el("textarea", { readonly: "", rows: "6", "aria-label": "key file for tcbviz plot" }, files);
    this.pyText = el("textarea", { readonly: "", rows: "6", "aria-label": "Python that rebuilds this curve" }, files);
    this.jsText = el("textarea", { readonly: "", rows: "6", "aria-label": "JavaScript that rebuilds this curve with tcb.js" }, files);
    this.tableText = el("textarea", { readonly: "", rows: "4", "aria-label": "Hermite key table (CSV)", hidden: "" }, files);
    var picker = el("input", { type: "file", accept: ".json,.csv", "aria-label": "import a key file" }, files);
    picker.addEventListener("change", function () { if (picker.files[0]) self.importFile(picker.files[0]); });
  };

  Explorer.prototype.listen = function () {
    var self = this, root = this.root;
    root.addEventListener("dragover", function (e) { e.preventDefault(); });
    root.addEventListener("drop", function (e) { e.preventDefault(); if (e.dataTransfer.files[0]) self.importFile(e.dataTransfer.files[0]); });
    // keys reach the explorer the reader last touched, even when the focused key was just
    // deleted or redrawn (focus then falls back to the page)
    root.addEventListener("pointerdown", function () { ACTIVE.current = self; });
    root.addEventListener("focusin", function () { ACTIVE.current = self; });
    if (!ACTIVE.current) ACTIVE.current = self;
    if (!ACTIVE.listening) {
      ACTIVE.listening = true;
      document.addEventListener("keydown", function (e) { if (ACTIVE.current) ACTIVE.current.onKey(e); });
      window.addEventListener("hashchange", function () {
        window.TCBExplorer.instances.forEach(function (x) { if (x.ownsHash) x.followHash(); });
      });
      window.addEventListener("resize", function () {
        window.TCBExplorer.instances.forEach(function (x) { x.draw(); });
      });
    }
  };

  /* ---------------------------------------------------------------- state ---- */

  /* Apply a change to a copy of the state; keep it if TCBSpline would accept it.
   * opts.merge folds it into the previous undo step (the moves of one drag); opts.moved lists
   * the only keys that moved, so that only the segments they touch are redrawn; opts.say is
   * what the live region announces. */
  Explorer.prototype.change = function (mutate, opts) {
    opts = opts || {};
    var next = S.copy(this.state), before = this.state;
    try { mutate(next); } catch (e) { this.message.textContent = e.message; this.refresh(); return false; }
    this.state = next;
    if (this.update(!opts.moved, opts.moved)) {
      if (!opts.merge) this.history.push(before);
      if (opts.say) this.say(opts.say);
      return true;
    }
    this.state = before; // keep the last good curve; the message stays up
    if (opts.moved) this.drawMoved(opts.moved); else this.draw();
    return false;
  };

  /* Replace the whole state (a preset, an import), as one undo step. */
  Explorer.prototype.replace = function (next, say) {
    this.stopPlay();
    this.select([]);
    this.camera = null;
    this.frame = null;
    this.playTime = null;
    this.change(function (st) { Object.keys(next).forEach(function (k) { st[k] = next[k]; }); }, { say: say });
  };

  Explorer.prototype.say = function (text) { this.live.textContent = text; };

  Explorer.prototype.build = function (state, rule) { return TCB.build(S.options(state, rule)); };

  /* Rebuild the spline; on an error show the message (Python's) and return false. */
  Explorer.prototype.update = function (full, moved, first) {
    var previous = this.spline;
    try {
      // a drag moves a few keys: their neighbourhood is computed again, the same bits as a build
      this.spline = (moved ? TCB.rebuild(previous, S.options(this.state), moved) : this.build(this.state)).adoptLengths(previous);
      if (this.state.compare !== this.comparedState) { // A changes only by keep, swap, clear: not in a drag
        this.compareSpline = this.state.compare ? this.build(this.state.compare) : null;
        this.comparedState = this.state.compare;
      }
    } catch (e) {
      this.message.textContent = (e.name || "Error") + ": " + e.message;
      this.markCell(e.message);
      if (!this.spline) { // never without a curve: fall back to the default one
        this.state = S.defaultState();
        this.spline = this.build(this.state);
        this.draw();
      }
      return false;
    }
    this.message.textContent = "";
    this.markCell(null);
    if (full || first) {
      if (!first) this.writeHash();
      this.draw();
    } else {
      this.drawMoved(moved);
    }
    return true;
  };

  Explorer.prototype.writeHash = function () {
    // a link holds up to LINK_KEYS keys (beyond that the URL would be megabytes: use a key file)
    if (!this.ownsHash || this.state.points.length > LINK_KEYS) return;
    var hash = "#" + encodeURIComponent(JSON.stringify(this.state));
    this.lastHash = hash;
    if (window.history && window.history.replaceState) window.history.replaceState(null, "", hash);
  };

  /* ---------------------------------------------------------------- drawing ---- */

  /* Samples of segment i: evenly spaced times from its start; the last segment also gets its
   * end. Each is {t, p: position, v: velocity}. */
  Explorer.prototype.segmentSamples = function (spline, i) {
    var times = spline.times, out = [], last = i === times.length - 2, count = samplesFor(times.length - 1);
    for (var k = 0; k <= (last ? count : count - 1); k++) {
      var t = k === count ? times[i + 1] : times[i] + k * ((times[i + 1] - times[i]) / count);
      out.push({ t: t, p: spline.evaluate(t, 0), v: spline.evaluate(t, 1) });
    }
    if (!last) out.push({ t: times[i + 1], p: spline.evaluate(times[i + 1], 0), v: null }); // joins the next
    return out;
  };

  /* The segments that moving keys change: their tangents and their neighbours' (at most four each). */
  Explorer.prototype.touched = function (keys) {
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
  Explorer.prototype.layers = function () {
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

  /* "Fit to curve": the curves, their handles and overshoot, with a margin; kept fixed during a drag. */
  Explorer.prototype.fit = function () {
    var box = hullBox(this.spline, { x0: Infinity, x1: -Infinity, y0: Infinity, y1: -Infinity });
    if (this.compareSpline) hullBox(this.compareSpline, box);
    var pad = Math.max(20, 0.1 * Math.max(box.x1 - box.x0, box.y1 - box.y0));
    if (!(pad < Infinity)) pad = 20;
    return { x: box.x0 - pad, y: box.y0 - pad, w: box.x1 - box.x0 + 2 * pad, h: box.y1 - box.y0 + 2 * pad };
  };

  /* Data units per CSS pixel on the canvas (keys and strokes keep their screen size). */
  Explorer.prototype.pixel = function (f) {
    // the viewBox is fitted into the canvas whole ("meet"): the tighter of the two scales
    return Math.max(f.w / this.widths.canvas, f.h / this.widths.canvasHeight);
  };

  Explorer.prototype.draw = function () {
    var self = this, st = this.state, svg = this.svg;
    this.measure();
    if (!this.frame || this.dragging === undefined) this.frame = this.fit();
    var f = this.camera || this.frame;
    svg.setAttribute("viewBox", [f.x, f.y, f.w, f.h].join(" "));
    var focused = this.keyNodes ? this.keyNodes.indexOf(document.activeElement) : -1;
    svg.innerHTML = "";
    addPaints(svg, this.uid("paint").replace(/-paint$/, ""));
    // y up (as the figures and the note draw it) unless the state asks for y down
    var scene = el("svg:g", st.yDown ? {} : { transform: "matrix(1 0 0 -1 0 " + (2 * f.y + f.h) + ")" }, svg);
    this.scene = scene;
    this.unit = this.pixel(f);
    if (st.show.grid) this.drawGrid(f);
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
    this.combNode = el("svg:path", { "class": "tx-comb", fill: "none", "stroke-width": this.unit }, scene);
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
    this.drawTimeline();
    this.refresh();
  };

  /* The keys: one circle each, a 24 px target; one tab stop for all of them (roving tabindex:
   * the chosen key, or key 0), arrows move the chosen keys and Ctrl+arrows go to the next key. */
  Explorer.prototype.drawKeys = function (focused) {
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
    this.keyGroup.addEventListener("focusin", function (e) {
      var i = self.keyNodes.indexOf(e.target);
      if (i >= 0 && self.selected !== i && self.dragging === undefined) {
        if (self.selection.indexOf(i) < 0 || self.selection.length < 2) self.select([i]); else self.selected = i;
        self.refreshSelection();
      }
    });
    // a redraw replaces the key circles: keep the keyboard focus on the same key
    if (focused >= 0 && this.keyNodes[focused]) this.keyNodes[focused].focus({ preventScroll: true });
  };

  Explorer.prototype.describeKey = function (i) {
    var st = this.state, p = st.points[i], own = DIALS.filter(function (d) { return st.own[d][i]; });
    return "key " + i + " at " + p.map(function (x) { return x.toFixed(1); }).join(", ") + ", time " + st.times[i] +
      (own.length ? ", own " + own.map(function (d) { return d + " " + st[d][i]; }).join(", ") : "");
  };

  /* A change of which keys are chosen: classes, the roving tab stop and the panel, no redraw. */
  Explorer.prototype.refreshSelection = function () {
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
    this.drawTimeline();
    this.refresh();
  };

  Explorer.prototype.drawGrid = function (f) {
    var g = el("svg:g", { "class": "tx-grid", "stroke-width": this.unit }, this.scene), step = this.gridStep();
    var d = [];
    for (var x = Math.ceil(f.x / step) * step; x <= f.x + f.w; x += step) d.push("M" + x + " " + f.y + "V" + (f.y + f.h));
    for (var y = Math.ceil(f.y / step) * step; y <= f.y + f.h; y += step) d.push("M" + f.x + " " + y + "H" + (f.x + f.w));
    el("svg:path", { d: d.join("") }, g);
  };

  Explorer.prototype.gridStep = function () { var f = this.camera || this.frame; return niceStep(Math.max(f.w, f.h), 12); };

  /* The phantom keys that "duplicate" and "reflect" invent beyond the ends (ends.neighbours):
   * duplicate repeats the end key, reflect mirrors the next key in through it, 2 P₀ − P₁. */
  Explorer.prototype.drawPhantoms = function () {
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
  Explorer.prototype.drawBeads = function () {
    this.beadGroup.innerHTML = "";
    this.beadTimes = [];
    if (!this.state.show.beads) return;
    var s = this.spline, total = s.length();
    if (!(total > 0)) return;
    for (var k = 0; k < BEADS; k++) {
      var t = s.timeAtLength(total * k / (BEADS - 1)), q = s.derivative(t, 0);
      this.beadTimes.push(t);
      el("svg:circle", { cx: q[0], cy: q[1] || 0, r: 2.5 * this.unit, "class": "tx-bead" }, this.beadGroup);
    }
  };

  /* The curvature comb: at each sample a tooth along the normal, as long as the curvature
   * κ = |x′y″ − y′x″| / |X′|³ (of the x–y projection), scaled so the longest is 15% of the view. */
  Explorer.prototype.drawComb = function () {
    if (!this.state.show.comb) { this.combNode.setAttribute("d", ""); return; }
    var s = this.spline, teeth = [], most = 0, m = s.segments.length, per = Math.max(2, Math.floor(4000 / m));
    for (var i = 0; i < m; i++) {
      for (var k = 0; k < per; k++) {
        var t = s.times[i] + (s.times[i + 1] - s.times[i]) * k / per;
        var p = s.derivative(t, 0), v = s.derivative(t, 1), a = s.derivative(t, 2), sp = Math.hypot(v[0], v[1] || 0);
        if (!(sp > 0)) continue;
        var kappa = (v[0] * (a[1] || 0) - (v[1] || 0) * a[0]) / (sp * sp * sp);
        teeth.push([p, [-(v[1] || 0) / sp, v[0] / sp], kappa]);
        most = Math.max(most, Math.abs(kappa));
      }
    }
    var f = this.camera || this.frame, scale = most > 0 ? 0.15 * Math.max(f.w, f.h) / most : 0, d = [], tips = [];
    teeth.forEach(function (tooth) {
      var p = tooth[0], nrm = tooth[1], len = -tooth[2] * scale; // outside the bend
      var tip = [p[0] + nrm[0] * len, (p[1] || 0) + nrm[1] * len];
      d.push("M" + p[0] + " " + (p[1] || 0) + "L" + tip[0] + " " + tip[1]);
      tips.push(tip[0] + " " + tip[1]);
    });
    if (tips.length) d.push("M" + tips.join("L"));
    this.combNode.setAttribute("d", d.join(""));
  };

  /* Given end tangents: the tips of the two end handles, draggable; the tip is P ± Δ/3 · T. */
  Explorer.prototype.drawEndTips = function () {
    var self = this, st = this.state, n = st.points.length, t = this.spline.times;
    this.tipGroup.innerHTML = "";
    if (!Array.isArray(st.ends)) return;
    [[0, t[1] - t[0], 1], [n - 1, t[n - 1] - t[n - 2], -1]].forEach(function (spec, which) {
      var i = spec[0], delta = spec[1], sign = spec[2], p = st.points[i], T = st.ends[which];
      var tip = [p[0] + sign * delta / 3 * T[0], (p[1] || 0) + sign * delta / 3 * (T[1] || 0)];
      var c = el("svg:circle", { cx: tip[0], cy: tip[1], r: HIT * self.unit, tabindex: "-1", role: "button", fill: "url(#" + self.uid("tip") + ")",
        "class": "tx-tip", "aria-label": (which ? "end" : "start") + " tangent handle" }, self.tipGroup);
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

  Explorer.prototype.placeHandles = function (i) {
    var nodes = this.handleNodes[i];
    if (!nodes) return;
    var h = this.spline.handles(i);  // tcb.js: the geometry of tcbviz.plot.handle_segments
    function xy(p) { return p[0] + "," + (p[1] || 0); }
    nodes[0].setAttribute("points", xy(h.incoming[0]) + " " + xy(h.incoming[1]));
    nodes[1].setAttribute("points", xy(h.outgoing[0]) + " " + xy(h.outgoing[1]));
  };

  /* The play dot, and at it the velocity and acceleration (drawn as a handle would be: v·Δ/3,
   * and a·(Δ/3)², Δ the mean step), and the "now" line on the speed plot. Nothing else moves. */
  Explorer.prototype.placeDot = function () {
    if (!this.dotGroup) return;
    this.dotGroup.innerHTML = "";
    if (this.nowLine) this.nowLine.style.display = this.playTime === null ? "none" : "";
    if (this.playTime === null) return;
    var s = this.spline, t0 = s.times[0], t1 = s.times[s.times.length - 1], t = Math.min(t1, Math.max(t0, this.playTime));
    var q = s.derivative(t, 0);
    if (this.state.show.vectors) {
      var h = (t1 - t0) / (s.times.length - 1) / 3, v = s.derivative(t, 1), a = s.derivative(t, 2);
      el("svg:line", { x1: q[0], y1: q[1] || 0, x2: q[0] + h * v[0], y2: (q[1] || 0) + h * (v[1] || 0), "class": "tx-velocity", "stroke-width": 2 * this.unit }, this.dotGroup);
      el("svg:line", { x1: q[0], y1: q[1] || 0, x2: q[0] + h * h * a[0], y2: (q[1] || 0) + h * h * (a[1] || 0), "class": "tx-acceleration", "stroke-width": 2 * this.unit }, this.dotGroup);
    }
    el("svg:circle", { cx: q[0], cy: q[1] || 0, r: 6 * this.unit, "class": "tx-dot" }, this.dotGroup);
    if (this.nowLine) { var x = this.speedX(t); this.nowLine.setAttribute("x1", x); this.nowLine.setAttribute("x2", x); }
  };

  /* A drag moved keys: rewrite their circles, their neighbours' handles and the touched
   * segments of every layer and of the speed plot; nothing else is recomputed. */
  Explorer.prototype.drawMoved = function (keys) {
    var self = this, st = this.state, segs = this.touched(keys), n = st.points.length;
    if (!this.keyNodes || this.keyNodes.length !== n || segs.length > 64) { this.draw(); return; }
    keys.forEach(function (i) {
      self.keyNodes[i].setAttribute("cx", st.points[i][0]);
      self.keyNodes[i].setAttribute("cy", st.points[i][1] || 0);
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
    if (this.state.show.beads) this.drawBeads();
    if (this.state.show.comb) this.drawComb();
    if (keys.indexOf(0) >= 0 || keys.indexOf(1) >= 0 || keys.indexOf(n - 2) >= 0 || keys.indexOf(n - 1) >= 0) {
      this.drawPhantoms(); // they follow the two keys at each end
      this.drawEndTips();
    }
    this.placeDot();
    if (st.points[0].length === 3) this.drawSide();
    this.refreshLength();
    this.refreshRows(keys);
  };

  /* ---- the side view of 3-D keys: x across (as on the canvas), z up; drag changes z ---- */

  Explorer.prototype.drawSide = function () {
    var self = this, st = this.state, svg = this.side;
    var is3d = st.points[0].length === 3;
    svg.style.display = is3d ? "" : "none";
    svg.innerHTML = "";
    if (!is3d) return;
    var f = this.camera || this.frame, z0 = Infinity, z1 = -Infinity;
    this.mainSegments.forEach(function (g) { g.samples.forEach(function (q) { z0 = Math.min(z0, q.p[2]); z1 = Math.max(z1, q.p[2]); }); });
    var padz = Math.max(10, 0.15 * (z1 - z0));
    z0 -= padz; z1 += padz;
    var H = Math.max(60, f.w / 3), su = f.w / (svg.clientWidth || this.widths.canvas); // its own scale: data per px
    svg.setAttribute("viewBox", [f.x, 0, f.w, H].join(" "));
    var Z = function (z) { return H - (z - z0) / (z1 - z0) * H; };
    this.sideZ = { z0: z0, z1: z1, H: H };
    var g = el("svg:g", { fill: "none", "stroke-width": 2 * su, stroke: RULE_COLOURS[st.rule] }, svg);
    this.mainSegments.forEach(function (seg) {
      el("svg:polyline", { points: seg.samples.map(function (q) { return q.p[0] + "," + Z(q.p[2]); }).join(" ") }, g);
    });
    // the size inline: .tx-label's 12px would be 12 of this view's data units
    el("svg:text", { x: f.x + 6 * su, y: 16 * su, style: "font-size:" + 12 * su + "px", "class": "tx-label", text: "side view: z against x" }, svg);
    st.points.forEach(function (p, i) {
      var c = el("svg:circle", { cx: p[0], cy: Z(p[2]), r: 5 * su, "stroke-width": 2 * (HIT - 5) * su,
        "class": "tx-keydot-side" + (self.selection.indexOf(i) >= 0 ? " tx-selected" : "") }, svg);
      c.addEventListener("pointerdown", function (e) {
        e.preventDefault();
        self.select([i]);
        var box = svg.getBoundingClientRect(), startY = e.clientY, origin = p[2], first = true;
        self.dragging = i;
        track(svg, e, function (ev) {
          var dz = -(ev.clientY - startY) / box.height * (z1 - z0);
          self.change(function (next) { next.points[i][2] = origin + dz; }, { merge: !first, moved: [i] });
          first = false;
        }, function () { self.endDrag(); });
      });
    });
  };

  /* ---- the speed plot: one polyline per segment, both one-sided speeds at each key, axes
   * with ticks, the value under the pointer, and the comparison's speed and the difference ---- */

  /* The canvas's and the speed plot's widths in CSS px, read once per drawing (a read after
   * the drawing's DOM writes would force the browser to lay out the page again). */
  Explorer.prototype.measure = function () {
    this.widths = { canvas: this.svg.clientWidth || 600, canvasHeight: this.svg.clientHeight || this.svg.clientWidth || 600,
      speed: this.speed.clientWidth || 600 };
  };

  Explorer.prototype.speedFrame = function () {
    if (!this.widths) this.measure();
    var W = Math.max(280, Math.round(this.widths.speed)), H = 170;
    var s = this.spline, t0 = s.times[0], t1 = s.times[s.times.length - 1];
    if (this.compareSpline) { t0 = Math.min(t0, this.compareSpline.times[0]); t1 = Math.max(t1, this.compareSpline.times[this.compareSpline.times.length - 1]); }
    return { W: W, H: H, t0: t0, t1: t1, left: 52, right: 12, top: 22, bottom: 24 };
  };

  Explorer.prototype.drawSpeed = function () {
    var s = this.spline, svg = this.speed, self = this, F = this.speedFrame();
    svg.setAttribute("viewBox", "0 0 " + F.W + " " + F.H);
    svg.innerHTML = "";
    var vmax = this.largestSpeed();
    var compare = this.compareSamples();
    compare.forEach(function (q) { vmax = Math.max(vmax, q[1]); });
    this.vmax = vmax * (this.dragging !== undefined ? 1.5 : 1.15); // a drag gets headroom: fewer rescales
    this.speedF = F;
    this.speedX = function (t) { return F.left + (F.W - F.left - F.right) * (t - F.t0) / (F.t1 - F.t0); };
    this.speedY = function (v) { return F.H - F.bottom - (F.H - F.top - F.bottom) * v / self.vmax; };
    this.speedT = function (x) { return F.t0 + (F.t1 - F.t0) * (x - F.left) / (F.W - F.left - F.right); }; // speedX's inverse
    this.axisGroup = el("svg:g", { "class": "tx-axes" }, svg);
    this.drawSpeedAxes();
    if (compare.length) {
      this.diffNode = el("svg:polygon", { "class": "tx-diff" }, svg);
      el("svg:polyline", { fill: "none", "class": "tx-speedcompare", points: compare.map(function (q) { return self.speedX(q[0]) + "," + self.speedY(q[1]); }).join(" ") }, svg);
    } else this.diffNode = null;
    var m = this.mainSegments.length, size = chunkSize(m);
    this.speedSize = size;
    this.speedStride = Math.max(1, Math.floor(samplesFor(m) * m / (4 * F.W)));
    this.speedLines = [];
    this.speedPoints = [];
    for (var c = 0; c * size < m; c++) this.speedLines.push(el("svg:polyline", { fill: "none", "class": "tx-speedline" }, svg));
    // both one-sided speeds at each key, where there is room to tell them apart
    this.speedDots = m <= 200 ? this.mainSegments.map(function () {
      return { left: el("svg:circle", { r: 3, "class": "tx-onesided" }, svg), right: el("svg:circle", { r: 3, "class": "tx-onesided" }, svg) };
    }) : null;
    this.updateSpeed(this.mainSegments.map(function (_, i) { return i; }));
    el("svg:text", { x: F.left + 4, y: 14, text: "speed |dX/dt|", "class": "tx-label" }, svg);
    this.readout = el("svg:text", { x: F.W - F.right, y: 14, "text-anchor": "end", "class": "tx-label tx-readout" }, svg);
    this.pointerLine = el("svg:line", { y1: F.top, y2: F.H - F.bottom, "class": "tx-pointer", style: "display:none" }, svg);
    this.nowLine = el("svg:line", { y1: 5, y2: F.H - F.bottom, "class": "tx-now" }, svg);
    this.placeDot();
    this.describeSpeed();
  };

  Explorer.prototype.drawSpeedAxes = function () {
    var F = this.speedF, g = this.axisGroup, self = this;
    g.innerHTML = "";
    el("svg:line", { x1: F.left, x2: F.W - F.right, y1: F.H - F.bottom, y2: F.H - F.bottom, "class": "tx-axis" }, g);
    el("svg:line", { x1: F.left, x2: F.left, y1: F.top, y2: F.H - F.bottom, "class": "tx-axis" }, g);
    ticks(0, this.vmax, 4).forEach(function (v) {
      var y = self.speedY(v);
      el("svg:line", { x1: F.left - 4, x2: F.left, y1: y, y2: y, "class": "tx-axis" }, g);
      el("svg:text", { x: F.left - 6, y: y + 4, "text-anchor": "end", "class": "tx-label", text: tickText(v) }, g);
    });
    ticks(F.t0, F.t1, Math.max(2, Math.floor((F.W - F.left) / 70))).forEach(function (t) {
      var x = self.speedX(t);
      el("svg:line", { x1: x, x2: x, y1: F.H - F.bottom, y2: F.H - F.bottom + 4, "class": "tx-axis" }, g);
      el("svg:text", { x: x, y: F.H - 6, "text-anchor": "middle", "class": "tx-label", text: tickText(t) }, g);
    });
  };

  /* The comparison curve's speed as [t, |v|] pairs (empty without one). */
  Explorer.prototype.compareSamples = function () {
    var c = this.compareSpline, out = [];
    if (!c) return out;
    var m = c.segments.length, per = samplesFor(m);
    for (var i = 0; i < m; i++) {
      for (var k = 0; k <= per; k++) {
        var t = k === per ? c.times[i + 1] : c.times[i] + k * (c.times[i + 1] - c.times[i]) / per;
        out.push([t, speedOf(c.derivative(t, 1))]);
      }
    }
    return out;
  };

  /* Rewrite segments ``segs`` of the speed plot; false when the scale no longer fits. */
  Explorer.prototype.updateSpeed = function (segs) {
    var s = this.spline, X = this.speedX, Y = this.speedY, m = s.segments.length;
    for (var a = 0; a < segs.length; a++) {
      var i = segs[a], samples = this.mainSegments[i].samples, stride = this.speedStride;
      var end = s.times[i + 1], left = speedOf(s.evaluate(end - (end - s.times[i]) * 1e-9, 1));
      if (left > this.vmax) return false;
      var pts = [];
      for (var k = 0; k < samples.length; k += stride) { // the plot is a few hundred px wide
        if (!samples[k].v) continue;
        var v = speedOf(samples[k].v);
        if (v > this.vmax) return false;
        pts.push(X(samples[k].t) + "," + Y(v));
      }
      pts.push(X(end) + "," + Y(left));
      this.speedPoints[i] = pts.join(" ");
      if (!this.speedDots) continue;
      var nodes = this.speedDots[i], interior = i < m - 1 || this.state.ends === "closed";
      var right = i + 1 < m ? speedOf(s.derivative(end, 1)) : left;
      nodes.left.setAttribute("cx", X(end)); nodes.left.setAttribute("cy", Y(left));
      nodes.right.setAttribute("cx", X(end)); nodes.right.setAttribute("cy", Y(right));
      nodes.left.setAttribute("visibility", interior ? "visible" : "hidden");
      nodes.right.setAttribute("visibility", interior ? "visible" : "hidden");
    }
    var size = this.speedSize, self = this;
    chunksOf(segs, size).forEach(function (c) {
      self.speedLines[c].setAttribute("points", self.speedPoints.slice(c * size, Math.min(m, (c + 1) * size)).join(" "));
    });
    if (this.diffNode) this.drawDifference();
    return true;
  };

  /* The difference between B's speed and A's, shaded between the two speed curves over the
   * times both cover, and its largest value in words. */
  Explorer.prototype.drawDifference = function () {
    var a = this.compareSpline, b = this.spline, X = this.speedX, Y = this.speedY;
    var lo = Math.max(a.times[0], b.times[0]), hi = Math.min(a.times[a.times.length - 1], b.times[b.times.length - 1]);
    if (!(hi > lo)) { this.diffNode.setAttribute("points", ""); this.diffText = ""; return; }
    var count = 400, top = [], bottom = [], most = 0, at = lo;
    for (var k = 0; k <= count; k++) {
      var t = k === count ? hi : lo + (hi - lo) * k / count, va = speedOf(a.derivative(t, 1)), vb = speedOf(b.derivative(t, 1));
      top.push(X(t) + "," + Y(vb));
      bottom.unshift(X(t) + "," + Y(va));
      if (Math.abs(vb - va) > most) { most = Math.abs(vb - va); at = t; }
    }
    this.diffNode.setAttribute("points", top.concat(bottom).join(" "));
    this.diffText = "largest speed difference B − A: " + fmt(most) + " at t = " + fmt(at);
  };

  /* The largest sampled speed (at least 1e-9), without a call per sample. */
  Explorer.prototype.largestSpeed = function () {
    var vmax = 1e-9, segs = this.mainSegments;
    for (var i = 0; i < segs.length; i++) {
      var samples = segs[i].samples;
      for (var k = 0; k < samples.length; k++) {
        var v = samples[k].v;
        if (!v) continue;
        var q = 0;
        for (var j = 0; j < v.length; j++) q += v[j] * v[j];
        var sp = q < Infinity ? Math.sqrt(q) : speedOf(v); // hypot where the squares overflow
        if (sp > vmax) vmax = sp;
      }
    }
    return vmax;
  };

  /* A drag made a speed outgrow the plot: a new scale with headroom. */
  Explorer.prototype.rescaleSpeed = function () { this.drawSpeed(); };

  /* The value under the pointer: the time there and both curves' speed at it. */
  Explorer.prototype.readSpeed = function (e) {
    if (!this.readout) return;
    var F = this.speedF, box = this.speed.getBoundingClientRect(), x = (e.clientX - box.left) * (F.W / box.width);
    var t = this.speedT(x), s = this.spline;
    if (!(t >= s.times[0] && t <= s.times[s.times.length - 1])) { this.readout.textContent = ""; this.pointerLine.style.display = "none"; return; }
    var text = "t = " + fmt(t) + ", speed " + fmt(speedOf(s.derivative(t, 1)));
    var c = this.compareSpline;
    if (c && t >= c.times[0] && t <= c.times[c.times.length - 1]) text += " (A " + fmt(speedOf(c.derivative(t, 1))) + ")";
    this.readout.textContent = text;
    this.pointerLine.setAttribute("x1", this.speedX(t)); this.pointerLine.setAttribute("x2", this.speedX(t));
    this.pointerLine.style.display = "";
  };

  /* Both one-sided speeds at key i (the limits from before and after its time). */
  Explorer.prototype.oneSided = function (i) {
    var s = this.spline, t = s.times, m = s.segments.length, closed = this.state.ends === "closed";
    var after = i < m ? speedOf(s.derivative(t[i], 1)) : null;
    var before = i > 0 ? speedOf(s.derivative(t[i] - (t[i] - t[i - 1]) * 1e-9, 1)) : null;
    if (closed && i === 0) before = speedOf(s.derivative(t[m] - (t[m] - t[m - 1]) * 1e-9, 1));
    return { before: before, after: after };
  };

  /* The text alternative of the plot (aria-describedby): the speeds at the keys, and the
   * readout line under the plot for the chosen key. */
  Explorer.prototype.describeSpeed = function () {
    var self = this, n = this.state.points.length, shown = Math.min(n, 50), parts = [];
    for (var i = 0; i < shown; i++) {
      var o = this.oneSided(i);
      parts.push("key " + i + " at t = " + fmt(this.spline.times[i]) + ": " + (o.before === null ? "" : "arriving " + fmt(o.before)) +
        (o.before !== null && o.after !== null ? ", " : "") + (o.after === null ? "" : "leaving " + fmt(o.after)));
    }
    this.speedCaption.textContent = "Speed at the keys: " + parts.join("; ") + (n > shown ? "; and " + (n - shown) + " more keys (see the table)" : "") + ".";
    var lines = [];
    if (this.selected >= 0 && this.selected < n) {
      var sel = this.oneSided(this.selected);
      lines.push("at key " + this.selected + ": speed arriving " + (sel.before === null ? "–" : fmt(sel.before)) +
        ", leaving " + (sel.after === null ? "–" : fmt(sel.after)));
    }
    if (this.diffNode && this.diffText) lines.push(this.diffText);
    self.speedText.textContent = lines.join(" · ");
  };

  /* ---- the timeline: every key time a slider (role, min, max, text), one tab stop ---- */

  Explorer.prototype.drawTimeline = function () {
    // the speed plot's own time axis, so that a tick stands under its time in the plot
    var self = this, svg = this.timeline, st = this.state, F = this.speedF, X = this.speedX;
    var W = F.W, H = 44;
    svg.setAttribute("viewBox", "0 0 " + W + " " + H);
    svg.innerHTML = "";
    addPaints(svg, this.uid("paint").replace(/-paint$/, ""));
    var times = S.fullTimes(st), t0 = times[0], t1 = times[times.length - 1];
    el("svg:line", { x1: X(t0), x2: X(t1), y1: 22, y2: 22, "class": "tx-axis" }, svg);
    if (times.length <= 60) { // the durations between the ticks, where they fit
      for (var k = 0; k + 1 < times.length; k++) {
        if (X(times[k + 1]) - X(times[k]) > 34) {
          el("svg:text", { x: (X(times[k]) + X(times[k + 1])) / 2, y: 40, "text-anchor": "middle", "class": "tx-label tx-duration",
            text: "Δ" + fmt(times[k + 1] - times[k]) }, svg);
        }
      }
    }
    var tab = this.selected >= 0 ? this.selected : 0, many = times.length > TICKS_UP_TO;
    if (many) { // thousands of ticks: one path to see them, one slider (the chosen key's) to focus
      el("svg:path", { d: times.map(function (t) { return "M" + X(t) + " 12V28"; }).join(""), "class": "tx-ticks" }, svg);
    }
    this.tickNodes = times.map(function (t, i) { return many && i !== tab ? null : self.tickSlider(svg, times, i, i === tab); });
  };

  /* Drag tick i (the timeline stays; the tick is redrawn on every move). */
  Explorer.prototype.dragTick = function (e, i) {
    var self = this, svg = this.timeline, F = this.speedF;
    this.commitPending();
    e.preventDefault();
    if (i < this.state.points.length) { this.select([i]); this.refresh(); }
    var box = svg.getBoundingClientRect(), first = true, W = F.W;
    this.dragging = -2;
    track(svg, e, function (ev) {
      var at = self.speedT((ev.clientX - box.left) * (W / box.width));
      self.change(function (next) { next.times[i] = Math.round(at * 100) / 100; }, { merge: !first });
      first = false;
    }, function () { self.endDrag(); });
  };

  /* A press on the timeline off the sliders: the nearest tick within 12 px, as if pressed. */
  Explorer.prototype.onTimelineDown = function (e) {
    if (e.target.getAttribute("role") === "slider") return;
    var box = this.timeline.getBoundingClientRect(), F = this.speedF, x = (e.clientX - box.left) * (F.W / box.width);
    var times = S.fullTimes(this.state), best = -1, dist = Infinity, self = this;
    times.forEach(function (t, i) { var d = Math.abs(self.speedX(t) - x); if (d < dist) { dist = d; best = i; } });
    if (best >= 0 && dist <= HIT * F.W / box.width) this.dragTick(e, best);
  };

  Explorer.prototype.tickSlider = function (svg, times, i, tabbable) {
    var self = this, X = this.speedX, n = this.state.points.length, t = times[i], closing = i >= n;
    var lo = i > 0 ? times[i - 1] : times[0] - 1e6, hi = i + 1 < times.length ? times[i + 1] : times[times.length - 1] + 1e6;
    var chosen = this.selection.indexOf(i) >= 0;
    var tick = el("svg:rect", { x: X(t) - 12, y: 8, width: 24, height: 24, tabindex: tabbable ? "0" : "-1", role: "slider",
      fill: "url(#" + this.uid(chosen ? "ticksel" : "tick") + ")",
      "aria-label": closing ? "closing time: the loop returns to key 0" : "time of key " + i,
      "aria-valuenow": t, "aria-valuetext": "t = " + fmt(t), "aria-orientation": "horizontal", "aria-valuemin": lo, "aria-valuemax": hi,
      "class": "tx-tick" + (this.selection.indexOf(i) >= 0 ? " tx-selected" : "") }, svg);
    tick.addEventListener("pointerdown", function (e) { self.dragTick(e, i); });
    tick.addEventListener("keydown", function (e) { self.onTickKey(e, i); });
    return tick;
  };

  /* Arrow keys on a focused tick: ±0.01 (Shift ±0.1); Ctrl+arrows go to the next tick. */
  Explorer.prototype.onTickKey = function (e, i) {
    var count = this.tickNodes.length;
    var step = { ArrowLeft: -1, ArrowDown: -1, ArrowRight: 1, ArrowUp: 1, PageDown: -10, PageUp: 10 }[e.key];
    if (!step) return;
    e.preventDefault();
    e.stopPropagation();
    if (e.ctrlKey || e.metaKey) {
      var to = Math.max(0, Math.min(count - 1, i + (step > 0 ? 1 : -1)));
      if (to < this.state.points.length) { this.select([to]); this.refreshSelection(); }
      this.focusTick(to);
      return;
    }
    var by = step * (e.shiftKey ? 0.1 : 0.01);
    this.change(function (st) { st.times[i] = Math.round((st.times[i] + by) * 1e6) / 1e6; },
      { say: (i < this.state.points.length ? "key " + i : "closing") + " time " + fmt(this.state.times[i] + by) });
    this.focusTick(i);
  };

  Explorer.prototype.focusTick = function (i) {
    if (!this.tickNodes[i]) this.tickNodes[i] = this.tickSlider(this.timeline, S.fullTimes(this.state), i, true);
    this.tickNodes.forEach(function (t, k) { if (t) t.setAttribute("tabindex", k === i ? "0" : "-1"); });
    this.tickNodes[i].focus();
  };

  /* ---- the table ---- */

  Explorer.prototype.columns = function () {
    return ["x", "y", "z"].slice(0, this.state.points[0].length).concat(["t", "Δt"], DIALS);
  };

  Explorer.prototype.cellValue = function (row, col) {
    var st = this.state, n = st.points.length, times = S.fullTimes(st);
    if (row >= n) return col === "t" ? times[n] : ""; // a loop's closing row: its time only
    var c = ["x", "y", "z"].indexOf(col);
    if (c >= 0) return st.points[row][c];
    if (col === "t") return times[row];
    if (col === "Δt") return row + 1 < times.length ? times[row + 1] - times[row] : "";
    return st[col][row];
  };

  Explorer.prototype.drawTable = function () {
    if (!this.tableBox.open) return;
    var self = this, st = this.state, cols = this.columns(), n = st.points.length, rowsTotal = S.fullTimes(st).length;
    var pages = Math.ceil(rowsTotal / ROWS);
    this.tablePage = Math.max(0, Math.min(pages - 1, this.tablePage));
    var from = this.tablePage * ROWS, to = Math.min(rowsTotal, from + ROWS);
    this.pageLabel.textContent = "rows " + (from + 1) + "–" + to + " of " + rowsTotal;
    var table = this.table, shape = [from, to, n, cols.join()].join(":");
    if (shape === this.tableShape && this.rowNodes) { // the same cells: new values in place (focus stays)
      for (var q = from; q < to; q++) {
        var row = this.rowNodes[q];
        row.tr.className = self.selection.indexOf(q) >= 0 ? "tx-selected" : "";
        Object.keys(row.cells).forEach(function (c) {
          var input = row.cells[c];
          if (input.getAttribute("aria-invalid") === "true") return; // what was typed stays until it is fixed
          input.value = self.cellText(q, c);
          input.classList.toggle("tx-own", DIALS.indexOf(c) >= 0 && st.own[c][q]);
        });
      }
      return;
    }
    this.tableShape = shape;
    var active = document.activeElement, keep = active && table.contains(active) ? [active.dataset.row, active.dataset.col] : null;
    table.innerHTML = "";
    var head = el("tr", {}, el("thead", {}, table));
    el("th", { scope: "col", text: "key" }, head);
    cols.forEach(function (c) { el("th", { scope: "col", text: SYMBOL[c] ? c + " " + SYMBOL[c] : c }, head); });
    var body = el("tbody", {}, table);
    this.rowNodes = {};
    for (var r = from; r < to; r++) {
      var tr = el("tr", { "class": self.selection.indexOf(r) >= 0 ? "tx-selected" : "" }, body);
      el("th", { scope: "row", text: r < n ? String(r) : "loop" }, tr);
      var cells = {};
      cols.forEach(function (c) {
        var td = el("td", {}, tr), editable = r < n || c === "t";
        if (!editable) return;
        var input = el("input", { type: "text", inputmode: "decimal", "data-row": r, "data-col": c, size: "7",
          "aria-label": c + " of " + (r < n ? "key " + r : "the loop's closing time"), "aria-describedby": self.tableError.id }, td);
        input.value = self.cellText(r, c);
        if (DIALS.indexOf(c) >= 0 && st.own[c][r]) input.classList.add("tx-own");
        cells[c] = input;
      });
      this.rowNodes[r] = { tr: tr, cells: cells };
    }
    if (keep) { var again = table.querySelector("input[data-row='" + keep[0] + "'][data-col='" + keep[1] + "']"); if (again) again.focus(); }
  };

  Explorer.prototype.cellText = function (r, c) {
    var v = this.cellValue(r, c);
    return v === "" ? "" : TCB.pyFloat(v);
  };

  /* Rows of moved keys, rewritten in place (the rest of the table stays as it is). */
  Explorer.prototype.refreshRows = function (keys) {
    if (!this.tableBox.open || !this.rowNodes) return;
    var self = this;
    keys.forEach(function (r) {
      var cells = self.rowNodes[r] && self.rowNodes[r].cells;
      if (!cells) return;
      Object.keys(cells).forEach(function (c) { if (document.activeElement !== cells[c]) cells[c].value = self.cellText(r, c); });
    });
  };

  /* A typed cell: a number goes in; anything else goes to TCBSpline as typed, so that the
   * message under the table is the one Python would give for that value. */
  Explorer.prototype.editCell = function (input) {
    var r = Number(input.dataset.row), c = input.dataset.col, raw = input.value.trim();
    var value = K.NUMBER.test(raw) ? Number(raw) : raw;
    this.editing = input;
    var ok = this.change(function (st) {
      var k = ["x", "y", "z"].indexOf(c);
      if (k >= 0) st.points[r][k] = value;
      else if (c === "t") { st.times = S.fullTimes(st); st.times[r] = value; }
      else if (c === "Δt") {
        if (typeof value !== "number" || !(value > 0)) throw new Error("Δt of key " + r + " must be a positive number; got " + TCB.pyRepr(value));
        S.setDuration(st, r, value);
      } else S.setDial(st, c, value, [r]);
    }, { say: (c === "t" && r >= this.state.points.length ? "closing time " : "key " + r + " " + c + " ") + raw });
    this.editing = null;
    this.drawTable();
    if (!ok) { input.value = raw; input.setAttribute("aria-invalid", "true"); this.tableError.textContent = this.message.textContent; }
  };

  /* Mark the table cell a message names ("tension[3]=2.0 ...", "times[2]=...", "points[1, 0]"). */
  Explorer.prototype.markCell = function (message) {
    if (!this.table) return;
    this.table.querySelectorAll("[aria-invalid]").forEach(function (x) { x.removeAttribute("aria-invalid"); });
    this.tableError.textContent = message ? "Error: " + message : "";
    if (!message || !this.rowNodes) return;
    var m = /\b(points|times|tension|continuity|bias)\[(\d+)(?:, (\d+))?\]/.exec(message);
    if (!m) return;
    var row = Number(m[2]), col = m[1] === "times" ? "t" : m[1] === "points" ? ["x", "y", "z"][Number(m[3] || 0)] : m[1];
    var cell = this.rowNodes[row] && this.rowNodes[row].cells[col];
    if (cell) cell.setAttribute("aria-invalid", "true");
  };

  Explorer.prototype.pasteKeys = function (text) {
    var keys;
    try { keys = K.readPaste(text, this.state); } catch (e) { this.message.textContent = "tcbviz: error: " + e.message; this.tableError.textContent = e.message; return false; }
    this.pasteBox.value = "";
    return this.importKeys(keys, "pasted text");
  };

  /* ---------------------------------------------------------------- panel ---- */

  Explorer.prototype.lengthText = function () {
    var s = this.spline, total = s.length(), span = s.times[s.times.length - 1] - s.times[0];
    return "length " + fmt(total) + (this.state.constantSpeed ? ", played at constant speed " + fmt(total / span) : "");
  };

  /* The length label. A new curve of thousands of keys integrates every segment (0.1 s at
   * 10^4): that waits until the curve is on screen. */
  Explorer.prototype.refreshLength = function () {
    var self = this, spline = this.spline;
    if (spline._lengths || spline.points.length <= PROGRESS_FROM) { this.lengthLabel.textContent = this.lengthText(); return; }
    this.lengthLabel.textContent = "length: measuring…";
    setTimeout(function () { if (self.spline === spline) self.lengthLabel.textContent = self.lengthText(); }, 0);
  };

  Explorer.prototype.refresh = function () {
    var st = this.state, i = this.selected, self = this, chosen = this.selection;
    this.refreshers.forEach(function (f) { f(); });
    if (this.legend) this.legend.style.display = st.show.allRules ? "" : "none";
    this.keyLabel.textContent = chosen.length === 0 ? "no key chosen: the dials on the right set every key (click a key, shift-click for more)"
      : chosen.length === 1 ? "key " + i + " at t = " + st.times[i] + (DIALS.some(function (d) { return st.own[d][i]; }) ? " (own values override the global dials)" : "")
        : chosen.length + " keys chosen (" + chosen.slice(0, 8).join(", ") + (chosen.length > 8 ? ", …" : "") + ")";
    this.keyHead.textContent = chosen.length ? (chosen.length === 1 ? "key " + i : chosen.length + " keys") : "chosen keys (none)";
    DIALS.forEach(function (name) {
      var g = self.globals[name], k = self.sliders[name], v = i >= 0 ? st[name][i] : st.dials[name];
      g.range.value = st.dials[name]; g.number.value = st.dials[name];
      k.range.value = v; k.number.value = v;
      k.range.disabled = k.number.disabled = false;
      k.number.classList.toggle("tx-own", i >= 0 && st.own[name][i]);
    });
    this.timeInput.value = i >= 0 ? st.times[i] : "";
    this.refreshLength();
    this.abLabel.textContent = st.compare ? "comparing with A (dashed)" : "";
    if (this.filesBox.open || st.points.length <= PROGRESS_FROM) this.refreshExports(); // thousands of keys: when opened
    else this.exportsStale = true;
    if (this.tableBox.open && !this.editing) this.drawTable();
    this.describeSpeed();
    // the state for tests and tools to read (as the URL holds it: up to LINK_KEYS keys)
    if (st.points.length <= LINK_KEYS) this.root.setAttribute("data-state", JSON.stringify(st));
    else this.root.setAttribute("data-state", JSON.stringify({ keys: st.points.length, note: "too many keys to show; read TCBExplorer.instances[i].state" }));
  };

  Explorer.prototype.refreshExports = function () {
    this.keyText.value = K.keyFile(this.state);
    this.pyText.value = K.pythonSnippet(this.state);
    this.jsText.value = K.javascriptSnippet(this.state);
    this.exportsStale = false;
  };

  /* ---------------------------------------------------------------- pointer ---- */

  /* Pointer position in data coordinates of the canvas: the inverse of its screen matrix. */
  Explorer.prototype.toData = function (e) {
    var m = (this.scene || this.svg).getScreenCTM().inverse();
    return [m.a * e.clientX + m.c * e.clientY + m.e, m.b * e.clientX + m.d * e.clientY + m.f];
  };

  /* A value typed into a field but not yet committed (no Enter, no blur: a press on a key
   * prevents the blur) is committed first, to the key it was typed for. */
  Explorer.prototype.commitPending = function () {
    var active = document.activeElement;
    if (active && this.root.contains(active) && active.tagName === "INPUT" && (active.type === "number" || active.type === "text")) active.blur();
  };

  Explorer.prototype.snap = function (p) {
    if (!this.state.show.snap) return p;
    var step = this.gridStep();
    return p.map(function (x, k) { return k < 2 ? Math.round(x / step) * step : x; });
  };

  /* Drag a key (and every other chosen key with it); shift-click adds or removes it from the choice. */
  Explorer.prototype.startDrag = function (e, i) {
    var self = this;
    this.commitPending();
    e.preventDefault();
    e.stopPropagation();
    if (e.shiftKey) {
      var at = this.selection.indexOf(i), next = this.selection.slice();
      if (at >= 0) next.splice(at, 1); else next.push(i);
      this.select(next, at >= 0 ? undefined : i);
      this.refreshSelection();
      return;
    }
    if (this.selection.indexOf(i) < 0) this.select([i]); else this.selected = i;
    var moving = this.selection.slice();
    this.dragging = i;
    this.refreshSelection();
    if (this.keyNodes[i]) this.keyNodes[i].focus({ preventScroll: true });
    var start = this.toData(e), origins = moving.map(function (k) { return self.state.points[k].slice(); }), first = true;
    var anchor = origins[moving.indexOf(i)];
    track(this.svg, e, function (ev) {
      var now = self.toData(ev), target = self.snap([anchor[0] + now[0] - start[0], anchor[1] + now[1] - start[1]]);
      var d = [target[0] - anchor[0], target[1] - anchor[1]];
      self.change(function (st) {
        moving.forEach(function (k, j) { st.points[k] = origins[j].map(function (x, c) { return c < 2 ? x + d[c] : x; }); });
      }, { merge: !first, moved: moving });
      first = false;
    }, function () {
      if (!first) self.say((moving.length === 1 ? "key " + i : moving.length + " keys") + " moved to " + self.state.points[i].map(fmt).join(", "));
      self.endDrag();
    });
  };

  Explorer.prototype.endDrag = function () {
    this.dragging = undefined;
    this.frame = null;
    this.writeHash();
    this.draw();
  };

  /* On empty canvas: a click adds a key on the nearest segment, halfway in time (a near miss
   * on a key chooses that key instead); a drag draws a box that chooses the keys in it;
   * Alt/Ctrl/middle-button drag pans; two fingers pinch to zoom. */
  Explorer.prototype.onCanvasDown = function (e) {
    var self = this;
    this.commitPending();
    if (this.state.points.length > NODES_UP_TO && !e.shiftKey && !(e.altKey || e.ctrlKey || e.metaKey)) {
      var near = this.nearestKey(this.toData(e), HIT * this.unit);
      if (near >= 0) { this.startDrag(e, near); return; }
    }
    this.pointers[e.pointerId] = [e.clientX, e.clientY];
    var ids = Object.keys(this.pointers);
    if (ids.length === 2) { this.startPinch(); return; }
    e.preventDefault();
    var pan = e.altKey || e.ctrlKey || e.metaKey || e.button === 1, startX = e.clientX, startY = e.clientY, moved = false;
    var f0 = Object.assign({}, this.camera || this.frame), start = this.toData(e), band = null;
    var ctm = this.svg.getScreenCTM(), perPx = ctm && ctm.a ? 1 / ctm.a : this.pixel(f0); // the drawn scale, exactly
    track(this.svg, e, function (ev) {
      if (self.pinching) return;
      if (Math.abs(ev.clientX - startX) + Math.abs(ev.clientY - startY) > 4) moved = true;
      if (!moved) return;
      if (pan) {
        var dx = (ev.clientX - startX) * perPx, dy = (ev.clientY - startY) * perPx;
        self.camera = { x: f0.x - dx, y: f0.y + (self.state.yDown ? -dy : dy), w: f0.w, h: f0.h };
        self.draw();
        return;
      }
      var now = self.toData(ev);
      if (!band) band = el("svg:rect", { "class": "tx-band", "stroke-width": self.unit }, self.scene);
      band.setAttribute("x", Math.min(start[0], now[0])); band.setAttribute("y", Math.min(start[1], now[1]));
      band.setAttribute("width", Math.abs(now[0] - start[0])); band.setAttribute("height", Math.abs(now[1] - start[1]));
      self.bandBox = [Math.min(start[0], now[0]), Math.min(start[1], now[1]), Math.max(start[0], now[0]), Math.max(start[1], now[1])];
    }, function (ev, cancelled) {
      delete self.pointers[e.pointerId];
      if (self.pinching || cancelled) { if (!Object.keys(self.pointers).length) self.pinching = false; if (band) band.remove(); return; }
      if (pan) return;
      if (moved && band) {
        var b = self.bandBox, inside = [];
        self.state.points.forEach(function (p, k) { if (p[0] >= b[0] && p[0] <= b[2] && (p[1] || 0) >= b[1] && (p[1] || 0) <= b[3]) inside.push(k); });
        band.remove();
        var union = ev.shiftKey ? self.selection.concat(inside.filter(function (k) { return self.selection.indexOf(k) < 0; })) : inside;
        self.select(union);
        self.refreshSelection();
        self.say(union.length + " keys chosen");
        return;
      }
      if (!moved) self.clickAt(ev);
    });
  };

  /* The key nearest to data point ``at`` within ``reach``, or -1. */
  Explorer.prototype.nearestKey = function (at, reach) {
    var best = -1, nearest = Infinity, pts = this.state.points;
    for (var k = 0; k < pts.length; k++) {
      var d = Math.hypot(pts[k][0] - at[0], (pts[k][1] || 0) - at[1]);
      if (d < nearest) { nearest = d; best = k; }
    }
    return nearest <= reach ? best : -1;
  };

  Explorer.prototype.clickAt = function (e) {
    var at = this.toData(e), near = -1, nearest = Infinity, reach = HIT * 2 * this.unit;
    this.state.points.forEach(function (p, k) {
      var d = Math.hypot(p[0] - at[0], (p[1] || 0) - at[1]);
      if (d < nearest) { nearest = d; near = k; }
    });
    if (nearest <= reach) { this.select([near]); this.refreshSelection(); return; } // a near miss chooses, never adds
    this.addKeyAt(at); // the new key becomes the choice
  };

  /* A key on the nearest segment, halfway in time, where the click was. */
  Explorer.prototype.addKeyAt = function (at) {
    var best = 0, dist = Infinity, self = this;
    at = this.snap(at);
    this.mainSegments.forEach(function (segment, i) {
      segment.samples.forEach(function (q) {
        var d = Math.hypot(q.p[0] - at[0], (q.p[1] || 0) - at[1]);
        if (d < dist) { dist = d; best = i; }
      });
    });
    var added = -1;
    this.change(function (st) {
      var n = st.points.length, i = st.ends === "closed" ? best : Math.min(best, n - 2), times = S.fullTimes(st);
      var dim = st.points[0].length, p = at.slice(0, 2);
      while (p.length < dim) p.push(dim === 3 ? self.spline.derivative((times[i] + times[i + 1]) / 2, 0)[2] : 0);
      S.insertKey(st, i + 1, p, (times[i] + times[i + 1]) / 2);
      added = i + 1;
    }, { say: "added a key" });
    if (added >= 0) { this.select([added]); this.refreshSelection(); }
  };

  Explorer.prototype.onWheel = function (e) {
    e.preventDefault();
    var at = this.toData(e);
    this.zoomBy(Math.exp(Math.max(-1, Math.min(1, e.deltaY / 300))), at);
  };

  /* Zoom by ``factor`` (below 1: closer) about a data point (default: the view's centre). */
  Explorer.prototype.zoomBy = function (factor, at) {
    var f = this.camera || this.frame;
    at = at || [f.x + f.w / 2, f.y + f.h / 2];
    this.camera = { x: at[0] - (at[0] - f.x) * factor, y: at[1] - (at[1] - f.y) * factor, w: f.w * factor, h: f.h * factor };
    this.draw();
  };

  Explorer.prototype.startPinch = function () {
    var self = this, ids = Object.keys(this.pointers), p = this.pointers;
    var spread = function () { return Math.hypot(p[ids[0]][0] - p[ids[1]][0], p[ids[0]][1] - p[ids[1]][1]); };
    var d0 = spread(), f0 = Object.assign({}, this.camera || this.frame);
    this.pinching = true;
    var move = function (ev) {
      if (!(ev.pointerId in p)) return;
      p[ev.pointerId] = [ev.clientX, ev.clientY];
      var d = spread();
      if (!(d > 0)) return;
      var factor = d0 / d, c = [f0.x + f0.w / 2, f0.y + f0.h / 2];
      self.camera = { x: c[0] - f0.w * factor / 2, y: c[1] - f0.h * factor / 2, w: f0.w * factor, h: f0.h * factor };
      self.draw();
    };
    var up = function (ev) {
      delete p[ev.pointerId];
      if (Object.keys(p).length < 2) {
        self.svg.removeEventListener("pointermove", move);
        self.svg.removeEventListener("pointerup", up);
        self.svg.removeEventListener("pointercancel", up);
        if (!Object.keys(p).length) self.pinching = false;
      }
    };
    this.svg.addEventListener("pointermove", move);
    this.svg.addEventListener("pointerup", up);
    this.svg.addEventListener("pointercancel", up);
  };

  /* ---------------------------------------------------------------- keys ---- */

  Explorer.prototype.deleteSelected = function () {
    var keys = this.selection.slice(), self = this;
    if (!keys.length || this.state.points.length <= 2) return; // the last two keys stay
    this.change(function (st) { S.removeKeys(st, keys); }, { say: keys.length === 1 ? "deleted key " + keys[0] : "deleted " + keys.length + " keys" });
    self.select([]);
    this.refreshSelection();
  };

  Explorer.prototype.onKey = function (e) {
    var tag = (e.target.tagName || "").toLowerCase();
    // in a text field, Ctrl+Z and the arrows belong to the field (its own undo), not the curve
    if (tag === "input" || tag === "textarea" || tag === "select") return;
    var mod = e.ctrlKey || e.metaKey;
    if (mod && (e.key === "z" || e.key === "Z")) { e.preventDefault(); if (e.shiftKey) this.redo(); else this.undo(); return; }
    if (mod && (e.key === "y" || e.key === "Y")) { e.preventDefault(); this.redo(); return; }
    var i = this.selected, n = this.state.points.length, onKey = this.keyNodes && this.keyNodes.indexOf(e.target) >= 0;
    if ((e.key === "Delete" || e.key === "Backspace") && i >= 0) {
      e.preventDefault();
      this.deleteSelected();
      var next = Math.min(i, this.state.points.length - 1); // the key that took its place is chosen
      this.select([next]);
      this.refreshSelection();
      this.focusKey(next);
      return;
    }
    // Ctrl+arrows, Home and End go from key to key (one tab stop for all keys)
    if (onKey && (mod && /^Arrow/.test(e.key) || e.key === "Home" || e.key === "End")) {
      e.preventDefault();
      var from = this.keyNodes.indexOf(e.target);
      var to = e.key === "Home" ? 0 : e.key === "End" ? n - 1 : from + (e.key === "ArrowLeft" || e.key === "ArrowDown" ? -1 : 1);
      to = Math.max(0, Math.min(n - 1, to));
      this.select([to]);
      this.refreshSelection();
      this.focusKey(to);
      this.say(this.describeKey(to));
      return;
    }
    var step = e.shiftKey ? 10 : 1, dx = 0, dy = 0;
    if (e.key === "ArrowLeft") dx = -step; else if (e.key === "ArrowRight") dx = step;
    else if (e.key === "ArrowUp") dy = -step; else if (e.key === "ArrowDown") dy = step;
    if (!this.state.yDown) dy = -dy; // on screen, up is up
    if ((dx || dy) && this.selection.length) {
      e.preventDefault();
      var keys = this.selection.slice();
      this.change(function (st) { keys.forEach(function (k) { st.points[k][0] += dx; if (st.points[k].length > 1) st.points[k][1] += dy; }); },
        { say: (keys.length === 1 ? "key " + keys[0] : keys.length + " keys") + " moved" });
      this.focusKey(i);
    }
  };

  Explorer.prototype.focusKey = function (i) {
    if (this.keyNodes && !this.keyNodes[i] && i >= 0 && i < this.state.points.length) { this.select([i]); this.draw(); }
    var dot = this.keyNodes && this.keyNodes[i];
    if (dot) { this.keyNodes.forEach(function (c, k) { if (c) c.setAttribute("tabindex", k === i ? "0" : "-1"); }); dot.focus(); }
  };

  Explorer.prototype.undo = function () { this.travel(this.history.undo(this.state), "undone"); };
  Explorer.prototype.redo = function () { this.travel(this.history.redo(this.state), "redone"); };

  /* Go to a state from the history (null: there was none), keeping the choice that still exists. */
  Explorer.prototype.travel = function (state, say) {
    if (!state) return;
    this.state = state;
    this.select(this.selection.filter(function (k) { return k < state.points.length; }));
    this.update(true);
    this.say(say);
  };

  /* ---------------------------------------------------------------- compare ---- */

  Explorer.prototype.keepA = function () {
    var a = S.copy(this.state);
    a.compare = null;
    this.change(function (st) { st.compare = a; }, { say: "kept this curve as A; changes now show against it" });
    this.frame = null;
    this.draw();
  };

  Explorer.prototype.swapAB = function () {
    var a = this.state.compare;
    if (!a) return;
    var b = S.copy(this.state);
    b.compare = null;
    var next = S.copy(a);
    next.compare = b;
    this.change(function (st) { Object.keys(next).forEach(function (k) { st[k] = next[k]; }); }, { say: "swapped A and B" });
  };

  /* ---------------------------------------------------------------- files ---- */

  /* The bytes `tcbviz export` writes for this curve (export.js ports the writers). */
  Explorer.prototype.exportBytes = function (kind) {
    var EX = window.TCBExport;
    if (kind === "glb") return EX.glb(this.spline);
    if (kind === "svg") return new TextEncoder().encode(EX.svg(this.spline, this.state.yDown ? "down" : "up"));
    if (kind === "json") return new TextEncoder().encode(K.keyFile(this.state) + "\n");
    return new TextEncoder().encode(EX.keysCsv(this.spline));
  };

  Explorer.prototype.download = function (kind) {
    var bytes;
    try { bytes = this.exportBytes(kind); } catch (e) { this.message.textContent = (e.name || "Error") + ": " + e.message; return; }
    var type = { glb: "model/gltf-binary", svg: "image/svg+xml", json: "application/json" }[kind];
    var url = URL.createObjectURL(new Blob([bytes], { type: type }));
    var link = el("a", { href: url, download: kind === "json" ? "tcb-keys.json" : "tcb-curve." + kind }, this.root);
    link.click();
    this.root.removeChild(link);
    setTimeout(function () { URL.revokeObjectURL(url); }, 0);
    this.say("downloaded " + (kind === "json" ? "the key file" : "." + kind));
  };

  /* Copy text; it also shows, selected, for a browser that refuses the copy. */
  Explorer.prototype.copyText = function (text, what, box) {
    var self = this;
    if (box) { box.hidden = false; box.value = text; box.select(); }
    this.lastCopied = text;
    var done = function () { self.lengthLabel.setAttribute("data-copied", what); self.say("copied the " + what); };
    if (navigator.clipboard && navigator.clipboard.writeText) navigator.clipboard.writeText(text).then(done, function () { done(); });
    else done();
  };

  Explorer.prototype.copyTable = function () {
    this.copyText(new TextDecoder().decode(this.exportBytes("keys-csv")), "key table", this.tableText);
  };

  Explorer.prototype.importFile = function (file) {
    var self = this, reader = new FileReader();
    if (file.size > 50e6) { this.message.textContent = "tcbviz: error: " + file.name + ": " + Math.round(file.size / 1e6) + " MB is more than the explorer reads (50 MB); use tcbviz plot"; return; }
    reader.onload = function () { self.importText(file.name, String(reader.result)); };
    reader.readAsText(file);
  };

  Explorer.prototype.importText = function (name, text) {
    var keys;
    try { keys = K.readKeyFile(name, text); } catch (e) {
      var message = e.message.indexOf(name) === 0 ? e.message : name + ": " + e.message;
      this.message.textContent = "tcbviz: error: " + message;
      return false;
    }
    return this.importKeys(keys, name);
  };

  /* Keys read from a file or a paste become the curve; the rule, ends and speed matching stay
   * unless the file gives them. Beyond KEY_LIMIT keys: refused; from PROGRESS_FROM: a note
   * first, then the work (so the note shows). */
  Explorer.prototype.importKeys = function (keys, name) {
    var self = this, count = Array.isArray(keys.points) ? keys.points.length : 0;
    if (count > KEY_LIMIT) {
      this.message.textContent = "tcbviz: error: " + name + ": " + count + " keys is more than the explorer draws (" + KEY_LIMIT +
        "); tcbviz plot and tcbviz export take any number";
      return false;
    }
    var run = function () {
      var next;
      try {
        if ((keys.ends || self.state.ends) === "closed") keys = K.closeLoop(keys, name);
        var given = {};
        Object.keys(keys).forEach(function (k) { given[k] = keys[k]; });
        if (!("rule" in given)) given.rule = self.state.rule;
        if (!("ends" in given)) given.ends = self.state.ends;
        if (!("match_speed" in given)) given.matchSpeed = self.state.matchSpeed;
        next = S.normalise(given, self.state);
      } catch (e) {
        var message = e.message.indexOf(name) === 0 ? e.message : name + ": " + e.message;
        self.message.textContent = "tcbviz: error: " + message;
        self.importing = false;
        return false;
      }
      next.compare = self.state.compare;
      self.replace(next, "read " + next.points.length + " keys from " + name);
      self.importing = false;
      return true;
    };
    if (count < PROGRESS_FROM) return run();
    this.importing = true;
    this.message.textContent = "reading " + count + " keys from " + name + "…";
    this.say(this.message.textContent);
    setTimeout(run, 30);
    return true;
  };

  /* ---------------------------------------------------------------- play ---- */

  /* The curve time at a fraction of the motion: the key times' own clock, or, at constant
   * speed, the time at that fraction of the length (TCBSpline.time_at_length). */
  Explorer.prototype.timeAt = function (fraction) {
    var s = this.spline, t0 = s.times[0], t1 = s.times[s.times.length - 1];
    fraction = Math.min(1, Math.max(0, fraction));
    if (this.state.constantSpeed && s.length() > 0) return s.timeAtLength(fraction * s.length());
    return t0 + fraction * (t1 - t0);
  };

  Explorer.prototype.showTime = function (fraction) {
    this.playFraction = fraction;
    this.playTime = this.timeAt(fraction);
    this.placeDot();
  };

  Explorer.prototype.togglePlay = function () {
    if (this.playing) { this.stopPlay(); return; }
    var self = this, s = this.spline, t0 = s.times[0], t1 = s.times[s.times.length - 1];
    var start = performance.now() - Number(this.scrub.value) * (t1 - t0) * 1000;
    this.playing = true;
    this.playButton.textContent = "pause";
    var frame = function (now) {
      if (!self.playing) return;
      s = self.spline; t0 = s.times[0]; t1 = s.times[s.times.length - 1];
      var t = t0 + (now - start) / 1000; // real time: one time unit per second
      if (t > t1) { start = now; t = t0; }
      t = Math.min(t1, Math.max(t0, t)); // the first frame's time can precede the click's
      self.playFrame((t - t0) / (t1 - t0));
      requestAnimationFrame(frame);
    };
    requestAnimationFrame(frame);
  };

  /* One frame of play: only the dot, its vectors and the now line move. */
  Explorer.prototype.playFrame = function (fraction) {
    this.playFraction = fraction; // the slider rounds to its step; this is exact
    this.playTime = this.timeAt(fraction);
    this.scrub.value = fraction;
    this.placeDot();
  };

  Explorer.prototype.stopPlay = function () {
    this.playing = false;
    if (this.playButton) this.playButton.textContent = "play";
  };

  window.TCBExplorer = { Explorer: Explorer, readKeyFile: K.readKeyFile, keyFile: K.keyFile, fullTimes: S.fullTimes, instances: [],
    KEY_LIMIT: KEY_LIMIT };
  function boot() {
    document.querySelectorAll(".tcbviz-explorer").forEach(function (node) {
      window.TCBExplorer.instances.push(new Explorer(node));
    });
  }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", boot);
  else boot();
})();
