/* The tcbviz explorer: drag keys, turn τ/γ/β per key, switch rules and ends, watch the curve
 * and its speed. Every number drawn comes from TCB.build (tcb.js), the port of TCBSpline.
 *
 * Classic script, no framework, no network: it works from file://. Each element with class
 * "tcbviz-explorer" becomes an explorer; its data-config attribute (JSON) is the starting
 * state, and the URL hash, when present, overrides it (so a link restores what you saw).
 */
(function () {
  "use strict";
  var SVG = "http://www.w3.org/2000/svg";
  var RULE_COLOURS = { "eberly": "#1f77b4", "kochanek-bartels": "#d62728", "span": "#2ca02c", "barry-goldman": "#9467bd" };
  var SAMPLES = 64; // per segment
  var NOTE_KEYS = [[14, 256], [14, 86], [142, 86], [142, 256], [270, 256], [270, 86]];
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

  function defaultState() {
    return {
      points: NOTE_KEYS.map(function (p) { return p.slice(); }),
      times: [0, 1, 2, 3, 4, 5],
      tension: [0, 0, 0, 0, 0, 0], continuity: [0, 0, 0, 0, 0, 0], bias: [0, 0, 0, 0, 0, 0],
      rule: "eberly", ends: "duplicate", matchSpeed: false,
      yDown: true, show: { handles: true, ghost: false, allRules: false },
    };
  }

  function clone(x) { return JSON.parse(JSON.stringify(x)); }

  /* The key times TCBSpline takes: with a closed curve, one more, when the loop closes. */
  function fullTimes(state) {
    var t = state.times, n = t.length;
    if (state.ends !== "closed") return t.slice();
    return t.concat([t[n - 1] + (t[n - 1] - t[0]) / Math.max(1, n - 1)]);
  }

  /* The key file `tcbviz plot` reads (JSON, with TCBSpline's names). */
  function keyFile(state) {
    var doc = { points: state.points, times: fullTimes(state), tension: state.tension, continuity: state.continuity,
      bias: state.bias, rule: state.rule, ends: state.ends, match_speed: state.matchSpeed };
    return JSON.stringify(doc, null, 1);
  }

  function pythonSnippet(state) {
    var py = function (v) { return JSON.stringify(v).replace(/true/g, "True").replace(/false/g, "False"); };
    return "import numpy as np\nfrom tcbviz import TCBSpline\n\nspline = TCBSpline(\n    " + py(state.points) +
      ",\n    times=" + py(fullTimes(state)) + ",\n    tension=" + py(state.tension) + ",\n    continuity=" +
      py(state.continuity) + ",\n    bias=" + py(state.bias) + ",\n    rule=" + py(state.rule) + ",\n    ends=" +
      py(state.ends) + ",\n    match_speed=" + py(state.matchSpeed) + ",\n)\n";
  }

  /* A key file as TCB.build options, with the CLI's messages for what it cannot read. */
  function readKeyFile(name, text) {
    var lower = name.toLowerCase();
    if (/\.json$/.test(lower)) {
      var doc;
      try { doc = JSON.parse(text); } catch (e) { throw new Error(name + ": not valid JSON: " + e.message); }
      if (doc === null || typeof doc !== "object" || Array.isArray(doc)) {
        throw new Error(name + ": expected a JSON object with a 'points' field");
      }
      var fields = ["points", "times", "tension", "continuity", "bias", "rule", "ends", "match_speed"];
      Object.keys(doc).forEach(function (k) {
        if (fields.indexOf(k) < 0) throw new Error(name + ": unknown field '" + k + "'; the fields are " + fields.join(", "));
      });
      if (!("points" in doc)) throw new Error(name + ": field 'points' is missing");
      return doc;
    }
    if (/\.csv$/.test(lower)) {
      var rows = text.replace(/^\ufeff/, "").split(/\r?\n/).map(function (line, i) { return { n: i + 1, cells: line.split(",") }; })
        .filter(function (r) { return r.cells.join("").trim() && r.cells[0].trim()[0] !== "#"; });
      if (!rows.length) throw new Error(name + ": empty: expected a header row such as 't,x,y'");
      var header = rows[0].cells.map(function (c) { return c.trim().toLowerCase(); });
      var known = ["t", "time", "x", "y", "z", "tension", "continuity", "bias"];
      header.forEach(function (h, i) {
        if (known.indexOf(h) < 0) {
          throw new Error(name + " line " + rows[0].n + ": unknown column '" + h + "' (column " + (i + 1) +
            "); the columns are t (or time), x, y, z, tension, continuity and bias");
        }
      });
      var columns = {};
      header.forEach(function (h) { columns[h] = []; });
      rows.slice(1).forEach(function (r) {
        if (r.cells.length !== header.length) {
          throw new Error(name + " line " + r.n + ": " + r.cells.length + " fields, but the header has " + header.length);
        }
        r.cells.forEach(function (c, i) {
          var v = Number(c.trim());
          if (c.trim() === "" || Number.isNaN(v)) {
            throw new Error(name + " line " + r.n + ": column '" + header[i] + "' is '" + c.trim() + "', not a number");
          }
          columns[header[i]].push(v);
        });
      });
      var coords = ["x", "y", "z"].filter(function (c) { return c in columns; });
      var keys = { points: columns[coords[0]].map(function (_, i) { return coords.map(function (c) { return columns[c][i]; }); }) };
      if ("t" in columns) keys.times = columns.t;
      if ("time" in columns) keys.times = columns.time;
      ["tension", "continuity", "bias"].forEach(function (p) { if (p in columns) keys[p] = columns[p]; });
      return keys;
    }
    throw new Error(name + ": unknown kind of key file; use .csv or .json");
  }

  function perKey(value, n) {
    if (Array.isArray(value)) return value.slice();
    var v = value === undefined ? 0 : value, out = [];
    for (var i = 0; i < n; i++) out.push(v);
    return out;
  }

  function Explorer(root) {
    this.root = root;
    var start = defaultState();
    try {
      var given = JSON.parse(root.getAttribute("data-config") || "{}");
      Object.keys(given).forEach(function (k) { start[k] = given[k]; });
    } catch (e) { /* a bad data-config keeps the default */ }
    if (window.location.hash.length > 1) {
      try { start = Object.assign(start, JSON.parse(decodeURIComponent(window.location.hash.slice(1)))); } catch (e) { /* ignore */ }
    }
    this.state = start;
    this.initial = clone(start);
    var self = this;
    // a link to this page with another state (back, forward, "Open in the explorer" from a
    // page already showing it) changes only the fragment: follow it
    window.addEventListener("hashchange", function () {
      try {
        var given = JSON.parse(decodeURIComponent(window.location.hash.slice(1)));
        self.history.push(self.state);
        self.state = Object.assign(clone(self.initial), given);
        self.selected = -1;
        self.frame = null;
        self.update(true);
      } catch (e) { /* not a state of ours */ }
    });
    this.selected = -1;
    this.history = [];
    this.future = [];
    this.spline = null;
    this.playTime = null;
    this.layout();
    this.update(false);
  }

  Explorer.prototype.layout = function () {
    var self = this, root = this.root;
    root.innerHTML = "";
    root.classList.add("tcbviz-explorer-ready");
    var bar = el("div", { "class": "tx-bar", role: "toolbar", "aria-label": "curve options" }, root);
    function select(label, values, get, set) {
      var wrap = el("label", { text: label + " " }, bar);
      var s = el("select", { "aria-label": label }, wrap);
      values.forEach(function (v) { el("option", { value: v, text: v }, s); });
      s.addEventListener("change", function () { self.change(function (st) { set(st, s.value); }); });
      self.refreshers.push(function () { s.value = get(self.state); });
      return s;
    }
    function check(label, get, set) {
      var wrap = el("label", {}, bar);
      var c = el("input", { type: "checkbox", "aria-label": label }, wrap);
      wrap.appendChild(document.createTextNode(" " + label));
      c.addEventListener("change", function () { self.change(function (st) { set(st, c.checked); }); });
      self.refreshers.push(function () { c.checked = get(self.state); });
      return c;
    }
    this.refreshers = [];
    this.ruleSelect = select("rule", TCB.RULES, function (s) { return s.rule; }, function (s, v) { s.rule = v; });
    this.endsSelect = select("ends", TCB.END_CONDITIONS.concat(["tangents"]),
      function (s) { return Array.isArray(s.ends) ? "tangents" : s.ends; },
      function (s, v) {
        // "tangents": start from the current end tangents, then drag their handles' tips
        var n = s.points.length;
        s.ends = v === "tangents" ? [self.spline.outgoing[0].slice(), self.spline.incoming[n - 1].slice()] : v;
      });
    check("match speed", function (s) { return s.matchSpeed; }, function (s, v) { s.matchSpeed = v; });
    check("handles", function (s) { return s.show.handles; }, function (s, v) { s.show.handles = v; });
    check("Catmull–Rom", function (s) { return s.show.ghost; }, function (s, v) { s.show.ghost = v; });
    check("all four rules", function (s) { return s.show.allRules; }, function (s, v) { s.show.allRules = v; });

    this.legend = el("p", { "class": "tx-legend", "aria-label": "rule colours" }, root);
    TCB.RULES.forEach(function (r) {
      var item = el("span", { "class": "tx-legend-item" }, self.legend);
      el("span", { "class": "tx-swatch", style: "background:" + RULE_COLOURS[r] }, item);
      item.appendChild(document.createTextNode(r));
    });
    var main = el("div", { "class": "tx-main" }, root);
    this.svg = el("svg:svg", { "class": "tx-canvas", tabindex: "0", role: "application", "aria-label": "curve canvas: drag a key, click to add one" }, main);
    this.svg.addEventListener("pointerdown", function (e) { if (e.target === self.svg) self.addKeyAt(e); });
    this.speed = el("svg:svg", { "class": "tx-speed", "aria-label": "speed |dX/dt| against time" }, main);
    this.timeline = el("svg:svg", { "class": "tx-timeline", "aria-label": "key times: drag a tick" }, main);

    var panel = el("div", { "class": "tx-panel" }, root);
    this.keyLabel = el("p", { "class": "tx-key", "aria-live": "polite" }, panel);
    this.sliders = {};
    ["tension", "continuity", "bias"].forEach(function (name) {
      var row = el("div", { "class": "tx-row" }, panel);
      el("label", { "for": "tx-" + name, text: name }, row);
      var range = el("input", { id: "tx-" + name, type: "range", min: "-1", max: "1", step: "0.01", "aria-label": name }, row);
      var number = el("input", { type: "number", min: "-1", max: "1", step: "0.01", "aria-label": name + " value" }, row);
      function set(v) {
        self.change(function (st) {
          var all = self.allKeys.checked || self.selected < 0;
          for (var i = 0; i < st.points.length; i++) if (all || i === self.selected) st[name][i] = v;
        });
      }
      range.addEventListener("input", function () { set(Number(range.value)); });
      number.addEventListener("change", function () { set(Number(number.value)); });
      self.sliders[name] = { range: range, number: number };
    });
    var row = el("div", { "class": "tx-row" }, panel);
    var allWrap = el("label", {}, row);
    this.allKeys = el("input", { type: "checkbox", "aria-label": "all keys" }, allWrap);
    allWrap.appendChild(document.createTextNode(" all keys"));
    this.allKeys.addEventListener("change", function () { self.refresh(); });
    var reset = el("button", { type: "button", text: "reset τ γ β" }, row);
    reset.addEventListener("click", function () {
      self.change(function (st) {
        ["tension", "continuity", "bias"].forEach(function (p) {
          for (var i = 0; i < st.points.length; i++) if (self.allKeys.checked || self.selected < 0 || i === self.selected) st[p][i] = 0;
        });
      });
    });
    var del = el("button", { type: "button", text: "delete key", "aria-label": "delete the selected key" }, row);
    del.addEventListener("click", function () { self.deleteSelected(); });
    var timeRow = el("div", { "class": "tx-row" }, panel);
    el("label", { "for": "tx-time", text: "time" }, timeRow);
    this.timeInput = el("input", { id: "tx-time", type: "number", step: "0.1", "aria-label": "time of the selected key" }, timeRow);
    this.timeInput.addEventListener("change", function () {
      var v = Number(self.timeInput.value);
      self.change(function (st) { if (self.selected >= 0) st.times[self.selected] = v; });
    });
    var uniform = el("button", { type: "button", text: "uniform times" }, timeRow);
    uniform.addEventListener("click", function () {
      self.change(function (st) { st.times = st.times.map(function (_, i) { return i; }); });
    });
    var playRow = el("div", { "class": "tx-row" }, panel);
    this.playButton = el("button", { type: "button", text: "play", "aria-label": "play the motion in real time" }, playRow);
    this.playButton.addEventListener("click", function () { self.togglePlay(); });
    this.scrub = el("input", { type: "range", min: "0", max: "1", step: "0.001", value: "0", "aria-label": "scrub the time" }, playRow);
    this.scrub.addEventListener("input", function () { self.stopPlay(); self.showTime(Number(self.scrub.value)); });
    var undo = el("button", { type: "button", text: "undo" }, playRow);
    undo.addEventListener("click", function () { self.undo(); });
    var redo = el("button", { type: "button", text: "redo" }, playRow);
    redo.addEventListener("click", function () { self.redo(); });

    this.message = el("p", { "class": "tx-error", role: "alert" }, panel);
    var files = el("details", { "class": "tx-files" }, panel);
    el("summary", { text: "key file, Python, import" }, files);
    this.keyText = el("textarea", { readonly: "", rows: "6", "aria-label": "key file for tcbviz plot" }, files);
    this.pyText = el("textarea", { readonly: "", rows: "6", "aria-label": "Python that rebuilds this curve" }, files);
    var picker = el("input", { type: "file", accept: ".json,.csv", "aria-label": "import a key file" }, files);
    picker.addEventListener("change", function () { if (picker.files[0]) self.importFile(picker.files[0]); });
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
    }
  };

  /* Apply a change to a copy of the state; keep it if TCBSpline would accept it.
   * ``merge`` folds it into the previous undo step (the moves of one drag); ``key`` says that
   * only key ``key`` moved, so that only the segments it touches are redrawn. */
  Explorer.prototype.change = function (mutate, merge, key) {
    var next = clone(this.state);
    mutate(next);
    var before = this.state;
    this.state = next;
    if (this.update(key === undefined, key)) {
      if (!merge) { this.history.push(before); this.future = []; }
    } else {
      this.state = before; // keep the last good curve; the message stays up
      this.draw();
    }
  };

  Explorer.prototype.build = function (state, rule) {
    var n = state.points.length;
    return TCB.build({
      points: state.points,
      times: fullTimes(state),
      tension: perKey(state.tension, n), continuity: perKey(state.continuity, n), bias: perKey(state.bias, n),
      rule: rule || state.rule, ends: state.ends, matchSpeed: state.matchSpeed,
    });
  };

  /* Rebuild the spline; on an error show the message (Python's) and return false. */
  Explorer.prototype.update = function (full, key) {
    try {
      this.spline = this.build(this.state);
    } catch (e) {
      this.message.textContent = (e.name || "Error") + ": " + e.message;
      return false;
    }
    this.message.textContent = "";
    if (full) {
      this.writeHash();
      this.draw();
    } else {
      this.drawMoved(key);
    }
    return true;
  };

  Explorer.prototype.writeHash = function () {
    var hash = "#" + encodeURIComponent(JSON.stringify(this.state));
    if (window.history && window.history.replaceState) window.history.replaceState(null, "", hash);
  };

  /* Samples of segment i: SAMPLES evenly spaced times from its start; the last segment also
   * gets its end. Each is {t, p: position, v: velocity}. */
  Explorer.prototype.segmentSamples = function (spline, i) {
    var times = spline.times, out = [], last = i === times.length - 2;
    for (var k = 0; k <= (last ? SAMPLES : SAMPLES - 1); k++) {
      var t = k === SAMPLES ? times[i + 1] : times[i] + k * ((times[i + 1] - times[i]) / SAMPLES);
      out.push({ t: t, p: spline.derivative(t, 0), v: spline.derivative(t, 1) });
    }
    if (!last) out.push({ t: times[i + 1], p: spline.derivative(times[i + 1], 0), v: null }); // joins the next
    return out;
  };

  /* The segments that moving key i changes: its tangents and its neighbours' (at most four). */
  Explorer.prototype.touched = function (i) {
    var m = this.spline.segments.length, closed = this.state.ends === "closed", out = [];
    for (var k = i - 2; k <= i + 1; k++) {
      var j = closed ? ((k % m) + m) % m : k;
      if (j >= 0 && j < m && out.indexOf(j) < 0) out.push(j);
    }
    if (!closed && this.state.ends === "natural") { // the natural ends follow their neighbours
      if (i <= 2 && out.indexOf(0) < 0) out.push(0);
      if (i >= m - 2 && out.indexOf(m - 1) < 0) out.push(m - 1);
    }
    return out;
  };

  function pointsAttr(samples) {
    return samples.map(function (q) { return q.p[0] + "," + (q.p[1] || 0); }).join(" ");
  }

  /* The curve layers: the chosen rule's curve, and optionally the Catmull–Rom ghost and the
   * other three rules, each one polyline per segment so that a drag rewrites only a few. */
  Explorer.prototype.layers = function () {
    var self = this, st = this.state, list = [];
    if (st.show.ghost) {
      list.push({ build: function () {
        return TCB.build({ points: st.points, times: fullTimes(st), ends: st.ends === "closed" ? "closed" : "duplicate" });
      }, attrs: { "class": "tx-ghost" }, width: 2.5 });
    }
    if (st.show.allRules) {
      TCB.RULES.forEach(function (r) {
        if (r !== st.rule) list.push({ build: function () { return self.build(self.state, r); }, attrs: { stroke: RULE_COLOURS[r], opacity: 0.8 }, width: 1.2 });
      });
    }
    list.push({ build: function () { return self.spline; }, attrs: { "class": "tx-curve", stroke: RULE_COLOURS[st.rule] }, width: 2, main: true });
    return list;
  };

  /* The canvas frame: every key with a margin (kept fixed during a drag). */
  Explorer.prototype.view = function () {
    var pts = this.state.points, xs = pts.map(function (p) { return p[0]; }), ys = pts.map(function (p) { return p[1] || 0; });
    var x0 = Math.min.apply(null, xs), x1 = Math.max.apply(null, xs), y0 = Math.min.apply(null, ys), y1 = Math.max.apply(null, ys);
    var pad = Math.max(20, 0.15 * Math.max(x1 - x0, y1 - y0));
    return { x: x0 - pad, y: y0 - pad, w: x1 - x0 + 2 * pad, h: y1 - y0 + 2 * pad };
  };

  Explorer.prototype.draw = function () {
    var self = this, st = this.state, svg = this.svg;
    if (!this.frame || this.dragging === undefined) this.frame = this.view();
    var f = this.frame;
    svg.setAttribute("viewBox", [f.x, f.y, f.w, f.h].join(" "));
    svg.innerHTML = "";
    this.unit = f.w / 300;
    this.curveLayers = [];
    this.layers().forEach(function (layer) {
      var spline;
      try { spline = layer.build(); } catch (e) { return; } // an overlay that cannot be built is left out
      var group = el("svg:g", Object.assign({ fill: "none", "stroke-width": layer.width * self.unit }, layer.attrs), svg);
      var segments = spline.segments.map(function (_, i) {
        var samples = self.segmentSamples(spline, i);
        return { samples: samples, node: el("svg:polyline", { points: pointsAttr(samples) }, group) };
      });
      self.curveLayers.push({ layer: layer, segments: segments });
      if (layer.main) self.mainSegments = segments;
    });
    this.handleNodes = [];
    if (st.show.handles) {
      for (var i = 0; i < st.points.length; i++) {
        this.handleNodes.push([
          el("svg:polyline", { "class": "tx-in", fill: "none", "stroke-width": 1.5 * this.unit }, svg),
          el("svg:polyline", { "class": "tx-out", fill: "none", "stroke-width": 1.5 * this.unit }, svg),
        ]);
        this.placeHandles(i);
      }
    }
    if (Array.isArray(st.ends)) this.drawEndTips();
    this.keyNodes = st.points.map(function (p, i) {
      var c = el("svg:circle", { cx: p[0], cy: p[1] || 0, r: (i === self.selected ? 7 : 5) * self.unit, tabindex: "0",
        "class": "tx-keydot" + (i === self.selected ? " tx-selected" : ""), role: "button",
        "aria-label": "key " + i + " at " + p.map(function (x) { return x.toFixed(1); }).join(", ") + ", time " + st.times[i] }, svg);
      c.addEventListener("pointerdown", function (e) { self.startDrag(e, i); });
      c.addEventListener("focus", function () { if (self.selected !== i) { self.selected = i; self.refresh(); } });
      return c;
    });
    if (this.playTime !== null) {
      var q = this.spline.derivative(Math.min(this.playTime, this.spline.times[this.spline.times.length - 1]), 0);
      el("svg:circle", { cx: q[0], cy: q[1] || 0, r: 6 * this.unit, "class": "tx-dot" }, svg);
    }
    this.drawSpeed();
    this.drawTimeline();
    this.refresh();
  };

  /* Given end tangents: the tips of the two end handles, draggable; the tip is P ± Δ/3 · T. */
  Explorer.prototype.drawEndTips = function () {
    var self = this, st = this.state, n = st.points.length, t = this.spline.times;
    [[0, t[1] - t[0], 1], [n - 1, t[n - 1] - t[n - 2], -1]].forEach(function (spec, which) {
      var i = spec[0], delta = spec[1], sign = spec[2], p = st.points[i], T = st.ends[which];
      var tip = [p[0] + sign * delta / 3 * T[0], (p[1] || 0) + sign * delta / 3 * (T[1] || 0)];
      var c = el("svg:circle", { cx: tip[0], cy: tip[1], r: 4 * self.unit, tabindex: "0", role: "button",
        "class": "tx-tip", "aria-label": (which ? "end" : "start") + " tangent handle" }, self.svg);
      c.addEventListener("pointerdown", function (e) {
        e.preventDefault();
        e.stopPropagation();
        self.svg.setPointerCapture(e.pointerId);
        self.dragging = -1;
        var first = true;
        var move = function (ev) {
          var at = self.toData(ev);
          self.change(function (next) {
            var q = next.points[i];
            next.ends[which] = next.ends[which].map(function (x, k) {
              return k < 2 ? sign * 3 * (at[k] - q[k]) / delta : x;
            });
          }, !first);
          first = false;
        };
        var up = function () {
          self.svg.removeEventListener("pointermove", move);
          self.svg.removeEventListener("pointerup", up);
          self.dragging = undefined;
          self.frame = null;
          self.draw();
        };
        self.svg.addEventListener("pointermove", move);
        self.svg.addEventListener("pointerup", up);
      });
    });
  };

  Explorer.prototype.placeHandles = function (i) {
    var s = this.spline, st = this.state, n = st.points.length, times = s.times;
    var before = i > 0 ? times[i] - times[i - 1] : (st.ends === "closed" ? times[n] - times[n - 1] : times[1] - times[0]);
    var after = i < times.length - 1 ? times[i + 1] - times[i] : before;
    var p = st.points[i], tin = s.incoming[i], tout = s.outgoing[i];
    var nodes = this.handleNodes[i];
    nodes[0].setAttribute("points", (p[0] - before / 3 * tin[0]) + "," + ((p[1] || 0) - before / 3 * (tin[1] || 0)) + " " + p[0] + "," + (p[1] || 0));
    nodes[1].setAttribute("points", p[0] + "," + (p[1] || 0) + " " + (p[0] + after / 3 * tout[0]) + "," + ((p[1] || 0) + after / 3 * (tout[1] || 0)));
  };

  /* A drag moved key i: rewrite its circle, three keys' handles and the touched segments of
   * every layer and of the speed plot; nothing else is recomputed. */
  Explorer.prototype.drawMoved = function (i) {
    var self = this, st = this.state, segs = this.touched(i);
    if (!this.keyNodes || this.keyNodes.length !== st.points.length) { this.draw(); return; }
    this.keyNodes[i].setAttribute("cx", st.points[i][0]);
    this.keyNodes[i].setAttribute("cy", st.points[i][1] || 0);
    if (this.handleNodes.length) {
      for (var k = i - 1; k <= i + 1; k++) {
        var j = st.ends === "closed" ? (k + st.points.length) % st.points.length : k;
        if (j >= 0 && j < st.points.length) this.placeHandles(j);
      }
      if (st.ends === "natural") { this.placeHandles(0); this.placeHandles(st.points.length - 1); }
    }
    this.curveLayers.forEach(function (entry) {
      var spline;
      try { spline = entry.layer.main ? self.spline : entry.layer.build(); } catch (e) { return; }
      segs.forEach(function (g) {
        var samples = self.segmentSamples(spline, g);
        entry.segments[g].samples = samples;
        entry.segments[g].node.setAttribute("points", pointsAttr(samples));
      });
    });
    if (!this.updateSpeed(segs)) this.rescaleSpeed();
  };

  /* A drag made a speed outgrow the plot: a new scale with headroom, the same nodes. */
  Explorer.prototype.rescaleSpeed = function () {
    var vmax = 1e-9;
    this.mainSegments.forEach(function (g) { g.samples.forEach(function (q) { if (q.v) vmax = Math.max(vmax, speedOf(q)); }); });
    this.vmax = vmax * 1.5;
    this.updateSpeed(this.mainSegments.map(function (_, i) { return i; }));
  };

  function speedOf(q) { return Math.hypot.apply(null, q.v); }

  /* The speed plot, one polyline per segment, with both one-sided speeds at each key. */
  Explorer.prototype.drawSpeed = function () {
    var s = this.spline, svg = this.speed, W = 600, H = 150, self = this;
    svg.setAttribute("viewBox", "0 0 " + W + " " + H);
    svg.innerHTML = "";
    var t0 = s.times[0], t1 = s.times[s.times.length - 1], vmax = 1e-9;
    this.mainSegments.forEach(function (g) { g.samples.forEach(function (q) { if (q.v) vmax = Math.max(vmax, speedOf(q)); }); });
    this.vmax = vmax * 1.15;
    this.speedX = function (t) { return 30 + (W - 40) * (t - t0) / (t1 - t0); };
    this.speedY = function (v) { return H - 15 - (H - 25) * v / self.vmax; };
    this.speedNodes = this.mainSegments.map(function () {
      return {
        line: el("svg:polyline", { fill: "none", "class": "tx-speedline" }, svg),
        left: el("svg:circle", { r: 3, "class": "tx-onesided" }, svg),
        right: el("svg:circle", { r: 3, "class": "tx-onesided" }, svg),
      };
    });
    this.updateSpeed(this.mainSegments.map(function (_, i) { return i; }));
    el("svg:text", { x: 32, y: 12, text: "speed |dX/dt|", "class": "tx-label" }, svg);
    if (this.playTime !== null) {
      el("svg:line", { x1: this.speedX(this.playTime), x2: this.speedX(this.playTime), y1: 5, y2: H - 15, "class": "tx-now" }, svg);
    }
  };

  /* Rewrite segments ``segs`` of the speed plot; false when the scale no longer fits. */
  Explorer.prototype.updateSpeed = function (segs) {
    var s = this.spline, self = this, X = this.speedX, Y = this.speedY, m = s.segments.length;
    for (var a = 0; a < segs.length; a++) {
      var i = segs[a], samples = this.mainSegments[i].samples, nodes = this.speedNodes[i];
      var end = s.times[i + 1], left = Math.hypot.apply(null, s.derivative(end - (end - s.times[i]) * 1e-9, 1));
      if (left > this.vmax) return false;
      var pts = [];
      for (var k = 0; k < samples.length; k++) {
        if (!samples[k].v) continue;
        var v = speedOf(samples[k]);
        if (v > self.vmax) return false;
        pts.push(X(samples[k].t) + "," + Y(v));
      }
      pts.push(X(end) + "," + Y(left));
      nodes.line.setAttribute("points", pts.join(" "));
      var interior = i < m - 1 || this.state.ends === "closed";
      var right = i + 1 < m ? Math.hypot.apply(null, s.derivative(end, 1)) : left;
      nodes.left.setAttribute("cx", X(end)); nodes.left.setAttribute("cy", Y(left));
      nodes.right.setAttribute("cx", X(end)); nodes.right.setAttribute("cy", Y(right));
      nodes.left.style.display = nodes.right.style.display = interior ? "" : "none";
    }
    return true;
  };

  Explorer.prototype.drawTimeline = function () {
    var self = this, s = this.spline, svg = this.timeline, W = 600, H = 40, st = this.state;
    svg.setAttribute("viewBox", "0 0 " + W + " " + H);
    svg.innerHTML = "";
    var t0 = s.times[0], t1 = s.times[s.times.length - 1];
    var X = function (t) { return 30 + (W - 40) * (t - t0) / (t1 - t0); };
    el("svg:line", { x1: X(t0), x2: X(t1), y1: 20, y2: 20, "class": "tx-axis" }, svg);
    st.times.forEach(function (t, i) {
      var tick = el("svg:rect", { x: X(t) - 4, y: 8, width: 8, height: 24, tabindex: "0", role: "slider",
        "aria-label": "time of key " + i, "aria-valuenow": t, "class": "tx-tick" + (i === self.selected ? " tx-selected" : "") }, svg);
      tick.addEventListener("pointerdown", function (e) {
        e.preventDefault();
        svg.setPointerCapture(e.pointerId); // the tick is redrawn on every move; the timeline stays
        self.selected = i;
        var first = true, box = svg.getBoundingClientRect();
        var move = function (ev) {
          var t = t0 + (t1 - t0) * ((ev.clientX - box.left) * (W / box.width) - 30) / (W - 40);
          self.change(function (next) { next.times[i] = Math.round(t * 100) / 100; }, !first);
          first = false;
        };
        var up = function () {
          svg.removeEventListener("pointermove", move);
          svg.removeEventListener("pointerup", up);
          svg.removeEventListener("pointercancel", up);
        };
        svg.addEventListener("pointermove", move);
        svg.addEventListener("pointerup", up);
        svg.addEventListener("pointercancel", up);
      });
    });
  };

  Explorer.prototype.refresh = function () {
    var st = this.state, i = this.selected, self = this;
    this.refreshers.forEach(function (f) { f(); });
    this.legend.style.display = st.show.allRules ? "" : "none";
    var all = this.allKeys.checked || i < 0;
    this.keyLabel.textContent = all ? "all keys (select a key to set one)" : "key " + i + " at t = " + st.times[i];
    ["tension", "continuity", "bias"].forEach(function (name) {
      var v = all ? st[name][0] : st[name][i];
      self.sliders[name].range.value = v;
      self.sliders[name].number.value = v;
    });
    this.timeInput.value = i >= 0 ? st.times[i] : "";
    this.keyText.value = keyFile(st);
    this.pyText.value = pythonSnippet(st);
    this.root.setAttribute("data-state", JSON.stringify(st));
  };

  /* Pointer position in data coordinates of the canvas: the inverse of its screen matrix. */
  Explorer.prototype.toData = function (e) {
    var m = this.svg.getScreenCTM().inverse();
    return [m.a * e.clientX + m.c * e.clientY + m.e, m.b * e.clientX + m.d * e.clientY + m.f];
  };

  /* Drag a key. Capture and listeners live on the canvas, which persists across redraws
   * (the key's own circle is redrawn on every move). */
  Explorer.prototype.startDrag = function (e, i) {
    var self = this, svg = this.svg;
    e.preventDefault();
    e.stopPropagation();
    this.selected = i;
    this.dragging = i;
    svg.setPointerCapture(e.pointerId);
    var start = this.toData(e), origin = this.state.points[i].slice(), first = true;
    var move = function (ev) {
      var now = self.toData(ev);
      self.change(function (st) {
        st.points[i] = origin.map(function (x, k) { return k < 2 ? x + (now[k] - start[k]) : x; });
      }, !first, i);
      first = false;
    };
    var up = function () {
      svg.removeEventListener("pointermove", move);
      svg.removeEventListener("pointerup", up);
      svg.removeEventListener("pointercancel", up);
      self.dragging = undefined;
      self.frame = null;
      self.writeHash();
      self.draw();
    };
    svg.addEventListener("pointermove", move);
    svg.addEventListener("pointerup", up);
    svg.addEventListener("pointercancel", up);
  };

  /* A click on empty canvas adds a key on the nearest segment, halfway in time. */
  Explorer.prototype.addKeyAt = function (e) {
    var at = this.toData(e), best = 0, dist = Infinity, self = this;
    this.mainSegments.forEach(function (segment, i) {
      segment.samples.forEach(function (q) {
        var d = Math.hypot(q.p[0] - at[0], (q.p[1] || 0) - at[1]);
        if (d < dist) { dist = d; best = i; }
      });
    });
    this.change(function (st) {
      var n = st.points.length, i = Math.min(best, n - 2);
      var dim = st.points[0].length, p = at.slice(0, 2);
      while (p.length < dim) p.push(0);
      st.points.splice(i + 1, 0, p);
      st.times.splice(i + 1, 0, (st.times[i] + st.times[i + 1]) / 2);
      ["tension", "continuity", "bias"].forEach(function (k) { st[k].splice(i + 1, 0, 0); });
      self.selected = i + 1;
    });
  };

  Explorer.prototype.deleteSelected = function () {
    var i = this.selected, self = this;
    if (i < 0 || this.state.points.length <= 2) return; // the last two keys stay
    this.change(function (st) {
      st.points.splice(i, 1);
      st.times.splice(i, 1);
      ["tension", "continuity", "bias"].forEach(function (k) { st[k].splice(i, 1); });
      self.selected = -1;
    });
  };

  Explorer.prototype.onKey = function (e) {
    var mod = e.ctrlKey || e.metaKey;
    if (mod && (e.key === "z" || e.key === "Z")) { e.preventDefault(); if (e.shiftKey) this.redo(); else this.undo(); return; }
    var tag = (e.target.tagName || "").toLowerCase();
    if (tag === "input" || tag === "textarea" || tag === "select") return;
    var i = this.selected;
    if ((e.key === "Delete" || e.key === "Backspace") && i >= 0) {
      e.preventDefault();
      this.deleteSelected();
      this.svg.focus();
      return;
    }
    var step = e.shiftKey ? 10 : 1, dx = 0, dy = 0;
    if (e.key === "ArrowLeft") dx = -step; else if (e.key === "ArrowRight") dx = step;
    else if (e.key === "ArrowUp") dy = -step; else if (e.key === "ArrowDown") dy = step;
    if ((dx || dy) && i >= 0) {
      e.preventDefault();
      this.change(function (st) { st.points[i][0] += dx; if (st.points[i].length > 1) st.points[i][1] += dy; });
      var dot = this.svg.querySelectorAll(".tx-keydot")[i];
      if (dot) dot.focus();
    }
  };

  Explorer.prototype.undo = function () {
    if (!this.history.length) return;
    this.future.push(this.state);
    this.state = this.history.pop();
    this.update(true);
  };

  Explorer.prototype.redo = function () {
    if (!this.future.length) return;
    this.history.push(this.state);
    this.state = this.future.pop();
    this.update(true);
  };

  Explorer.prototype.importFile = function (file) {
    var self = this, reader = new FileReader();
    reader.onload = function () { self.importText(file.name, String(reader.result)); };
    reader.readAsText(file);
  };

  Explorer.prototype.importText = function (name, text) {
    var keys;
    try { keys = readKeyFile(name, text); } catch (e) { this.message.textContent = "tcbviz: error: " + e.message; return false; }
    var n = Array.isArray(keys.points) ? keys.points.length : 0;
    var next = clone(this.state);
    next.points = keys.points;
    next.times = keys.times || keys.points.map(function (_, i) { return i; });
    if ((keys.ends || next.ends) === "closed" && next.times.length === n + 1) next.times = next.times.slice(0, n);
    ["tension", "continuity", "bias"].forEach(function (k) { next[k] = perKey(keys[k], n); });
    if (keys.rule !== undefined) next.rule = keys.rule;
    if (keys.ends !== undefined) next.ends = keys.ends;
    if (keys.match_speed !== undefined) next.matchSpeed = keys.match_speed;
    try { this.build(next); } catch (e) { this.message.textContent = "tcbviz: error: " + name + ": " + e.message; return false; }
    this.change(function (st) { Object.keys(next).forEach(function (k) { st[k] = next[k]; }); });
    this.frame = null;
    this.draw();
    return true;
  };

  Explorer.prototype.showTime = function (fraction) {
    var s = this.spline, t0 = s.times[0], t1 = s.times[s.times.length - 1];
    this.playTime = t0 + fraction * (t1 - t0);
    this.draw();
  };

  Explorer.prototype.togglePlay = function () {
    if (this.playing) { this.stopPlay(); return; }
    var self = this, s = this.spline, t0 = s.times[0], t1 = s.times[s.times.length - 1];
    var start = performance.now() - ((this.playTime === null ? t0 : this.playTime) - t0) * 1000;
    this.playing = true;
    this.playButton.textContent = "pause";
    var frame = function (now) {
      if (!self.playing) return;
      var t = t0 + (now - start) / 1000; // real time: one time unit per second
      if (t > t1) { start = now; t = t0; }
      self.playTime = t;
      self.scrub.value = (t - t0) / (t1 - t0);
      self.draw();
      requestAnimationFrame(frame);
    };
    requestAnimationFrame(frame);
  };

  Explorer.prototype.stopPlay = function () {
    this.playing = false;
    this.playButton.textContent = "play";
  };

  window.TCBExplorer = { Explorer: Explorer, readKeyFile: readKeyFile, keyFile: keyFile, fullTimes: fullTimes, instances: [] };
  function boot() {
    document.querySelectorAll(".tcbviz-explorer").forEach(function (node) {
      window.TCBExplorer.instances.push(new Explorer(node));
    });
  }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", boot);
  else boot();
})();
