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
      yDown: false, constantSpeed: false, show: { handles: true, ghost: false, allRules: false, beads: false },
    };
  }

  function clone(x) { return JSON.parse(JSON.stringify(x)); }

  /* The key times TCBSpline takes: with a closed curve, one more, when the loop closes. The
   * state keeps that closing time (times has n + 1 entries); an older link with n times gets
   * a closing step equal to the mean step. */
  function fullTimes(state) {
    var t = state.times, n = state.points.length;
    if (state.ends !== "closed" || t.length !== n) return t.slice();
    return t.concat([t[n - 1] + (t[n - 1] - t[0]) / Math.max(1, n - 1)]);
  }

  var FIELDS = ["points", "times", "tension", "continuity", "bias", "rule", "ends", "matchSpeed", "match_speed", "yDown",
    "constantSpeed", "show"];
  var SHOW = ["handles", "ghost", "allRules", "beads"];
  var BEADS = 24; // beads at equal arc length, when shown

  /* A state from a link, a page's configuration or a key file, checked field by field: the
   * dials default per key (0) and times to 0, 1, ... (n + 1 of them when closed), as in key
   * files. Returns the state, or throws an Error whose message says what is wrong. */
  function normalise(given, base) {
    if (given === null || typeof given !== "object" || Array.isArray(given)) {
      throw new Error("must be a JSON object, not " + (Array.isArray(given) ? "an array" : TCB.pyType(given) + " " + TCB.pyRepr(given)));
    }
    Object.keys(given).forEach(function (k) {
      if (FIELDS.indexOf(k) < 0) throw new Error("unknown field '" + k + "'; the fields are " + FIELDS.join(", "));
    });
    var st = clone(base);
    if ("points" in given) {
      st.points = given.points;
      if (!("times" in given)) st.times = null;
      ["tension", "continuity", "bias"].forEach(function (k) { if (!(k in given)) st[k] = 0; });
    }
    ["times", "tension", "continuity", "bias", "rule", "ends"].forEach(function (k) { if (k in given) st[k] = given[k]; });
    if ("match_speed" in given) st.matchSpeed = given.match_speed;
    if ("matchSpeed" in given) st.matchSpeed = given.matchSpeed;
    ["yDown", "constantSpeed"].forEach(function (k) {
      if (!(k in given)) return;
      if (typeof given[k] !== "boolean") throw new Error(k + " must be true or false");
      st[k] = given[k];
    });
    if ("show" in given) {
      var show = given.show;
      if (show === null || typeof show !== "object" || Array.isArray(show)) throw new Error("show must be an object of " + SHOW.join(", "));
      Object.keys(show).forEach(function (k) {
        if (SHOW.indexOf(k) < 0) throw new Error("show." + k + " is not one of " + SHOW.join(", "));
        if (typeof show[k] !== "boolean") throw new Error("show." + k + " must be true or false");
        st.show[k] = show[k];
      });
    }
    // TCBSpline's own checks, with its messages; then the dials as lists, one per key
    var spline = TCB.build({ points: st.points, times: st.times === null ? undefined : st.times, tension: st.tension,
      continuity: st.continuity, bias: st.bias, rule: st.rule, ends: st.ends, matchSpeed: st.matchSpeed });
    st.points = spline.points.map(function (p) { return p.slice(); });
    st.times = spline.times.slice();
    st.tension = spline.tension.slice(); st.continuity = spline.continuity.slice(); st.bias = spline.bias.slice();
    return st;
  }

  /* The key file `tcbviz plot` reads (JSON, with TCBSpline's names). */
  function keyFile(state) {
    var doc = { points: state.points, times: fullTimes(state), tension: state.tension, continuity: state.continuity,
      bias: state.bias, rule: state.rule, ends: state.ends, match_speed: state.matchSpeed };
    return JSON.stringify(doc, null, 1);
  }

  function pythonSnippet(state) {
    var py = function (v) { return JSON.stringify(v).replace(/true/g, "True").replace(/false/g, "False"); };
    return "from tcbviz import TCBSpline\n\nspline = TCBSpline(\n    " + py(state.points) +
      ",\n    times=" + py(fullTimes(state)) + ",\n    tension=" + py(state.tension) + ",\n    continuity=" +
      py(state.continuity) + ",\n    bias=" + py(state.bias) + ",\n    rule=" + py(state.rule) + ",\n    ends=" +
      py(state.ends) + ",\n    match_speed=" + py(state.matchSpeed) + ",\n)\n";
  }

  /* The grammar of a key-file number (tcbviz/keyfile.py NUMBER): ASCII decimals only. */
  var NUMBER = /^[ \t]*[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?[ \t]*$/;
  var COLUMNS = ["t", "time", "x", "y", "z", "tension", "continuity", "bias"];

  function pyStr(s) { return TCB.pyStr(s); }

  /* CSV records as Python's csv module reads them: quoted fields ("a,b", "say ""hi"""),
   * each with the line it starts on. */
  function csvRecords(text) {
    var records = [], fields = [], field = "", quoted = false, line = 1, start = 1, i = 0, began = false;
    for (; i < text.length; i++) {
      var ch = text[i];
      if (quoted) {
        if (ch === '"') {
          if (text[i + 1] === '"') { field += '"'; i++; } else quoted = false;
        } else {
          if (ch === "\n") line++;
          field += ch;
        }
      } else if (ch === '"' && field === "") { quoted = true; began = true; }
      else if (ch === ",") { fields.push(field); field = ""; began = true; }
      else if (ch === "\r" || ch === "\n") {
        if (ch === "\r" && text[i + 1] === "\n") i++;
        fields.push(field);
        records.push({ n: start, cells: began || field !== "" || fields.length > 1 ? fields : [] });
        fields = []; field = ""; began = false; line++; start = line;
      } else { field += ch; began = true; }
    }
    if (field !== "" || fields.length || began) { fields.push(field); records.push({ n: start, cells: fields }); }
    return records;
  }

  function readCsv(name, text) {
    var rows = csvRecords(text.replace(/^\ufeff/, "")).filter(function (r) {
      var first = r.cells.length ? r.cells[0].replace(/^\s+/, "") : "";
      return first[0] !== "#" && (first || r.cells.join("").trim());
    });
    if (!rows.length) throw new Error(name + ": empty: expected a header row such as 't,x,y'");
    var line = rows[0].n, header = rows[0].cells.map(function (c) { return c.trim().toLowerCase(); });
    header.forEach(function (h, i) {
      if (!h) throw new Error(name + " line " + line + ": column " + (i + 1) + " of the header has no name");
      if (header.indexOf(h) !== i) throw new Error(name + " line " + line + ": column " + pyStr(h) + " appears twice");
      if (COLUMNS.indexOf(h) < 0) {
        var sep = [";", "\t", "|"].filter(function (c) { return h.indexOf(c) >= 0; })[0];
        throw new Error(name + " line " + line + ": unknown column " + pyStr(h) + " (column " + (i + 1) +
          "); the columns are t (or time), x, y, z, tension, continuity and bias" + (sep ? "; the columns seem to be separated by " +
          pyStr(sep) + ": tcbviz reads comma-separated values (a spreadsheet's 'CSV, comma delimited')" : ""));
      }
    });
    if (header.indexOf("t") >= 0 && header.indexOf("time") >= 0) {
      throw new Error(name + " line " + line + ": both 't' and 'time' are given; which is the key time is ambiguous, keep one");
    }
    var coords = ["x", "y", "z"].filter(function (c) { return header.indexOf(c) >= 0; });
    if (!coords.length) throw new Error(name + " line " + line + ": no coordinate columns in the header; expected e.g. 't,x,y'");
    var wanted = ["x", "y", "z"].slice(0, coords.length);
    if (coords.join() !== wanted.join()) {
      throw new Error(name + " line " + line + ": coordinates " + coords.join(", ") + " without " +
        wanted.filter(function (c) { return coords.indexOf(c) < 0; }).join(", ") + "; use x, x,y or x,y,z");
    }
    var body = rows.slice(1), columns = {};
    body.forEach(function (r) {
      if (r.cells.length !== header.length) {
        throw new Error(name + " line " + r.n + ": " + r.cells.length + " fields, but the header has " + header.length);
      }
    });
    header.forEach(function (h, i) {
      columns[h] = body.map(function (r) {
        var cell = r.cells[i], shown = pyStr(cell.trim().slice(0, 40));
        if (!NUMBER.test(cell)) throw new Error(name + " line " + r.n + ": column " + pyStr(h) + " is " + shown + ", not a number");
        var v = Number(cell.trim());
        if (!Number.isFinite(v)) throw new Error(name + " line " + r.n + ": column " + pyStr(h) + " is " + shown + ", beyond float64");
        return v;
      });
    });
    if (body.length < 2) throw new Error(name + ": " + body.length + " key rows; a spline needs at least 2");
    var keys = { points: body.map(function (_, i) { return coords.map(function (c) { return columns[c][i]; }); }) };
    if ("t" in columns) keys.times = columns.t;
    if ("time" in columns) keys.times = columns.time;
    ["tension", "continuity", "bias"].forEach(function (p) { if (p in columns) keys[p] = columns[p]; });
    return keys;
  }

  var JSON_FIELDS = ["points", "times", "tension", "continuity", "bias", "rule", "ends", "match_speed"];

  function readJson(name, text) {
    var doc;
    try { doc = JSON.parse(text); } catch (e) { throw new Error(name + ": not valid JSON: " + e.message); }
    if (doc === null || typeof doc !== "object" || Array.isArray(doc)) {
      var kind = Array.isArray(doc) ? "array" : doc === null ? "null" : typeof doc;
      throw new Error(name + " must be a JSON object with a 'points' field; got a JSON " + kind);
    }
    var unknown = Object.keys(doc).filter(function (k) { return JSON_FIELDS.indexOf(k) < 0; }).sort();
    if (unknown.length) throw new Error(name + ": unknown field " + pyStr(unknown[0]) + "; the fields are " + JSON_FIELDS.join(", "));
    if (!("points" in doc)) throw new Error(name + ": field 'points' is missing");
    if (!Array.isArray(doc.points)) throw new Error(name + ": field 'points' must be a list of coordinate lists");
    return doc;
  }

  /* A key file as TCB.build options, with the CLI's messages for what it cannot read. */
  function readKeyFile(name, text) {
    var lower = name.toLowerCase();
    if (/\.json$/.test(lower)) return readJson(name, text);
    if (/\.csv$/.test(lower)) return readCsv(name, text);
    var dot = lower.lastIndexOf(".");
    throw new Error(name + ": unknown kind of key file " + pyStr(dot > 0 ? name.slice(dot) : "") + "; use .csv or .json");
  }

  /* keyfile.close_loop: for a closed curve, the closing time from n + 1 times or a last row
   * that repeats the first point. */
  function closeLoop(keys, name) {
    var points = keys.points, n = points.length;
    if (n > 2 && JSON.stringify(points[n - 1]) === JSON.stringify(points[0])) {
      keys.points = points.slice(0, n - 1);
      ["tension", "continuity", "bias"].forEach(function (k) { if (Array.isArray(keys[k])) keys[k] = keys[k].slice(0, n - 1); });
      n -= 1;
    }
    if (Array.isArray(keys.times) && keys.times.length === n) {
      throw new Error(name + ": a closed curve needs one time more than its " + n + " keys: when the loop " +
        "returns to the first key. Add that time, end the keys with a row that repeats the first point at that time, or give --period");
    }
    return keys;
  }

  function perKey(value, n) {
    if (Array.isArray(value)) return value.slice();
    var v = value === undefined ? 0 : value, out = [];
    for (var i = 0; i < n; i++) out.push(v);
    return out;
  }

  /* The state a link carries, or null when the URL has none; {error} when it is not one. */
  function hashState() {
    var raw = window.location.hash.slice(1);
    if (!raw) return null;
    var text;
    try { text = decodeURIComponent(raw); } catch (e) { return { error: "the link's state is not readable: " + e.message }; }
    try { return { given: JSON.parse(text) }; } catch (e) { return { error: "the link's state is not JSON (" + e.message + ")" }; }
  }

  function Explorer(root) {
    this.root = root;
    this.selected = -1;
    this.history = [];
    this.future = [];
    this.spline = null;
    this.playTime = null;
    this.playing = false;
    this.dragging = undefined;
    this.frame = null;
    this.refreshers = [];
    var problems = [], start = defaultState();
    try {
      start = normalise(JSON.parse(root.getAttribute("data-config") || "{}"), start);
    } catch (e) {
      problems.push("the page's explorer configuration is not valid: " + e.message + "; showing the default curve");
    }
    this.initial = clone(start);
    // one URL hash per page: the first explorer on the page owns it, reads and writes it
    this.ownsHash = !window.TCBExplorer.instances.some(function (x) { return x.ownsHash; });
    if (this.ownsHash) {
      var found = this.fromHash(start);
      start = found.state;
      if (found.problem) problems.push(found.problem);
    }
    this.state = start;
    var self = this;
    this.layout();
    this.update(false, undefined, true);
    this.message.textContent = problems.join(" ");
    if (this.ownsHash) {
      // a link to this page with another state (back, forward, "Open in the explorer" from a
      // page already showing it) changes only the fragment: follow it
      window.addEventListener("hashchange", function () {
        if (window.location.hash === self.lastHash) return; // our own replaceState
        var found = self.fromHash(self.state);
        if (found.problem) { self.message.textContent = found.problem; return; }
        self.stopPlay();
        self.history.push(self.state);
        self.state = found.state;
        self.selected = -1;
        self.frame = null;
        self.update(true);
      });
    }
  }

  /* The state the URL hash asks for, over ``fallback``; a bad one keeps ``fallback`` and says why. */
  Explorer.prototype.fromHash = function (fallback) {
    var found = hashState();
    if (found === null) return { state: fallback };
    if (found.error) return { state: fallback, problem: found.error + "; kept the curve shown" };
    try {
      return { state: normalise(found.given, this.initial || fallback) };
    } catch (e) {
      return { state: fallback, problem: "the link's state is not valid: " + e.message + "; kept the curve shown" };
    }
  };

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
    check("beads", function (s) { return s.show.beads; }, function (s, v) { s.show.beads = v; });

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
    var constWrap = el("label", {}, playRow);
    this.constantBox = el("input", { type: "checkbox", "aria-label": "play at constant speed" }, constWrap);
    constWrap.appendChild(document.createTextNode(" constant speed"));
    this.constantBox.addEventListener("change", function () {
      var checked = self.constantBox.checked;
      self.change(function (st) { st.constantSpeed = checked; });
    });
    this.refreshers.push(function () { self.constantBox.checked = !!self.state.constantSpeed; });
    var undo = el("button", { type: "button", text: "undo" }, playRow);
    undo.addEventListener("click", function () { self.undo(); });
    var redo = el("button", { type: "button", text: "redo" }, playRow);
    redo.addEventListener("click", function () { self.redo(); });

    this.lengthLabel = el("p", { "class": "tx-length", "aria-live": "polite" }, panel);
    this.message = el("p", { "class": "tx-error", role: "alert" }, panel);
    var files = el("details", { "class": "tx-files" }, panel);
    el("summary", { text: "key file, Python, import, export" }, files);
    this.keyText = el("textarea", { readonly: "", rows: "6", "aria-label": "key file for tcbviz plot" }, files);
    this.pyText = el("textarea", { readonly: "", rows: "6", "aria-label": "Python that rebuilds this curve" }, files);
    // the same bytes as `tcbviz export` on the key file above (export.js, tested)
    var exports = el("div", { "class": "tx-row tx-export" }, files);
    var glbButton = el("button", { type: "button", text: "download .glb", "aria-label": "download the curve as glTF (.glb)" }, exports);
    glbButton.addEventListener("click", function () { self.download("glb"); });
    var svgButton = el("button", { type: "button", text: "download .svg", "aria-label": "download the curve as SVG" }, exports);
    svgButton.addEventListener("click", function () { self.download("svg"); });
    var tableButton = el("button", { type: "button", text: "copy key table", "aria-label": "copy the Hermite key table (CSV)" }, exports);
    tableButton.addEventListener("click", function () { self.copyTable(); });
    this.tableText = el("textarea", { readonly: "", rows: "4", "aria-label": "Hermite key table (CSV)", hidden: "" }, files);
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
  Explorer.prototype.update = function (full, key, first) {
    try {
      this.spline = this.build(this.state);
    } catch (e) {
      this.message.textContent = (e.name || "Error") + ": " + e.message;
      if (!this.spline) { // never without a curve: fall back to the default one
        this.state = defaultState();
        this.spline = this.build(this.state);
        this.draw();
      }
      return false;
    }
    this.message.textContent = "";
    if (full || first) {
      if (!first) this.writeHash();
      this.draw();
    } else {
      this.drawMoved(key);
    }
    return true;
  };

  Explorer.prototype.writeHash = function () {
    if (!this.ownsHash) return;
    var hash = "#" + encodeURIComponent(JSON.stringify(this.state));
    this.lastHash = hash;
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

  /* The canvas frame: the whole curve with its handles and a margin (kept fixed during a
   * drag). Each segment lies inside the hull of its Bézier control points P_i, P_i + Δ/3 T^O,
   * P_{i+1} - Δ/3 T^I, P_{i+1}, so their box holds every overshoot and every handle drawn. */
  Explorer.prototype.view = function () {
    var s = this.spline, n = s.points.length, x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    var add = function (x, y) { x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y); };
    for (var i = 0; i < s.times.length - 1; i++) {
      var a = s.points[i], b = s.points[(i + 1) % n], d = (s.times[i + 1] - s.times[i]) / 3;
      var to = s.outgoing[i], ti = s.incoming[(i + 1) % n];
      add(a[0], a[1] || 0); add(b[0], b[1] || 0);
      add(a[0] + d * to[0], (a[1] || 0) + d * (to[1] || 0));
      add(b[0] - d * ti[0], (b[1] || 0) - d * (ti[1] || 0));
    }
    var pad = Math.max(20, 0.1 * Math.max(x1 - x0, y1 - y0));
    return { x: x0 - pad, y: y0 - pad, w: x1 - x0 + 2 * pad, h: y1 - y0 + 2 * pad };
  };

  Explorer.prototype.draw = function () {
    var self = this, st = this.state, svg = this.svg;
    if (!this.frame || this.dragging === undefined) this.frame = this.view();
    var f = this.frame;
    svg.setAttribute("viewBox", [f.x, f.y, f.w, f.h].join(" "));
    var focused = this.keyNodes ? this.keyNodes.indexOf(document.activeElement) : -1;
    svg.innerHTML = "";
    // y up (as the figures and the note draw it) unless the state asks for y down
    var scene = el("svg:g", st.yDown ? {} : { transform: "matrix(1 0 0 -1 0 " + (2 * f.y + f.h) + ")" }, svg);
    this.scene = scene;
    svg = scene;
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
    // a redraw replaces the key circles: keep the keyboard focus on the same key
    if (focused >= 0 && this.keyNodes[focused]) this.keyNodes[focused].focus({ preventScroll: true });
    this.drawBeads();
    if (this.playTime !== null) {
      var last = this.spline.times[this.spline.times.length - 1];
    var q = this.spline.derivative(Math.min(last, Math.max(this.spline.times[0], this.playTime)), 0);
      el("svg:circle", { cx: q[0], cy: q[1] || 0, r: 6 * this.unit, "class": "tx-dot" }, svg);
    }
    this.drawSpeed();
    this.drawTimeline();
    this.refresh();
  };

  /* Beads at equal steps of arc length (a constant-speed motion), under the keys. */
  Explorer.prototype.drawBeads = function () {
    if (this.beadGroup && this.beadGroup.parentNode) this.beadGroup.parentNode.removeChild(this.beadGroup);
    this.beadTimes = [];
    if (!this.state.show.beads) return;
    var s = this.spline, total = s.length(), self = this;
    if (!(total > 0)) return;
    this.beadGroup = el("svg:g", { "class": "tx-beads" }, null);
    this.scene.insertBefore(this.beadGroup, this.scene.querySelector(".tx-keydot"));
    for (var k = 0; k < BEADS; k++) {
      var t = s.timeAtLength(total * k / (BEADS - 1)), q = s.derivative(t, 0);
      this.beadTimes.push(t);
      el("svg:circle", { cx: q[0], cy: q[1] || 0, r: 2.5 * self.unit, "class": "tx-bead" }, this.beadGroup);
    }
  };

  /* Given end tangents: the tips of the two end handles, draggable; the tip is P ± Δ/3 · T. */
  Explorer.prototype.drawEndTips = function () {
    var self = this, st = this.state, n = st.points.length, t = this.spline.times;
    [[0, t[1] - t[0], 1], [n - 1, t[n - 1] - t[n - 2], -1]].forEach(function (spec, which) {
      var i = spec[0], delta = spec[1], sign = spec[2], p = st.points[i], T = st.ends[which];
      var tip = [p[0] + sign * delta / 3 * T[0], (p[1] || 0) + sign * delta / 3 * (T[1] || 0)];
      var c = el("svg:circle", { cx: tip[0], cy: tip[1], r: 4 * self.unit, tabindex: "0", role: "button",
        "class": "tx-tip", "aria-label": (which ? "end" : "start") + " tangent handle" }, self.scene);
      c.addEventListener("pointerdown", function (e) {
        self.commitPending();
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
    if (this.state.show.beads) this.drawBeads();
    this.lengthLabel.textContent = "length " + TCB.pyFloat(Number(this.spline.length().toPrecision(6)));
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
        "aria-label": i < st.points.length ? "time of key " + i : "closing time: the loop returns to key 0", "aria-valuenow": t, "class": "tx-tick" + (i === self.selected ? " tx-selected" : "") }, svg);
      tick.addEventListener("pointerdown", function (e) {
        self.commitPending();
        e.preventDefault();
        svg.setPointerCapture(e.pointerId); // the tick is redrawn on every move; the timeline stays
        if (i < st.points.length) self.selected = i; // the closing time of a loop is no key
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
    var total = this.spline.length();
    this.lengthLabel.textContent = "length " + TCB.pyFloat(Number(total.toPrecision(6))) +
      (st.constantSpeed ? ", played at constant speed " + TCB.pyFloat(Number((total / (this.spline.times[this.spline.times.length - 1] - this.spline.times[0])).toPrecision(6))) : "");
    this.keyText.value = keyFile(st);
    this.pyText.value = pythonSnippet(st);
    this.root.setAttribute("data-state", JSON.stringify(st));
  };

  /* Pointer position in data coordinates of the canvas: the inverse of its screen matrix. */
  Explorer.prototype.toData = function (e) {
    var m = (this.scene || this.svg).getScreenCTM().inverse();
    return [m.a * e.clientX + m.c * e.clientY + m.e, m.b * e.clientX + m.d * e.clientY + m.f];
  };

  /* Drag a key. Capture and listeners live on the canvas, which persists across redraws
   * (the key's own circle is redrawn on every move). */
  /* A value typed into a field but not yet committed (no Enter, no blur: a press on a key
   * prevents the blur) is committed first, to the key it was typed for. */
  Explorer.prototype.commitPending = function () {
    var active = document.activeElement;
    if (active && this.root.contains(active) && active.tagName === "INPUT" && active.type === "number") active.blur();
  };

  Explorer.prototype.startDrag = function (e, i) {
    var self = this, svg = this.svg;
    this.commitPending();
    e.preventDefault();
    e.stopPropagation();
    this.selected = i;
    this.dragging = i;
    this.refresh();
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
      var n = st.points.length, i = st.ends === "closed" ? best : Math.min(best, n - 2);
      if (st.times.length === n && st.ends === "closed") st.times = fullTimes(st);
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
    if (!this.state.yDown) dy = -dy; // on screen, up is up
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

  /* The bytes `tcbviz export` writes for this curve (export.js ports the writers). */
  Explorer.prototype.exportBytes = function (kind) {
    var EX = window.TCBExport;
    if (kind === "glb") return EX.glb(this.spline);
    if (kind === "svg") return new TextEncoder().encode(EX.svg(this.spline, this.state.yDown ? "down" : "up"));
    return new TextEncoder().encode(EX.keysCsv(this.spline));
  };

  Explorer.prototype.download = function (kind) {
    var bytes;
    try { bytes = this.exportBytes(kind); } catch (e) { this.message.textContent = (e.name || "Error") + ": " + e.message; return; }
    var type = kind === "glb" ? "model/gltf-binary" : "image/svg+xml";
    var url = URL.createObjectURL(new Blob([bytes], { type: type }));
    var link = el("a", { href: url, download: "tcb-curve." + kind }, this.root);
    link.click();
    this.root.removeChild(link);
    setTimeout(function () { URL.revokeObjectURL(url); }, 0);
  };

  /* Copy the key table; the text also shows, selected, for a browser that refuses the copy. */
  Explorer.prototype.copyTable = function () {
    var text = new TextDecoder().decode(this.exportBytes("keys-csv"));
    var box = this.tableText, self = this;
    box.hidden = false;
    box.value = text;
    box.select();
    var done = function () { self.lengthLabel.setAttribute("data-copied", "key table"); };
    if (navigator.clipboard && navigator.clipboard.writeText) {
      navigator.clipboard.writeText(text).then(done, function () { done(); });
    } else {
      done();
    }
  };

  Explorer.prototype.importFile = function (file) {
    var self = this, reader = new FileReader();
    reader.onload = function () { self.importText(file.name, String(reader.result)); };
    reader.readAsText(file);
  };

  Explorer.prototype.importText = function (name, text) {
    var next;
    try {
      var keys = readKeyFile(name, text);
      if ((keys.ends || this.state.ends) === "closed") keys = closeLoop(keys, name);
      var given = {};
      Object.keys(keys).forEach(function (k) { given[k] = keys[k]; });
      if (!("rule" in given)) given.rule = this.state.rule;
      if (!("ends" in given)) given.ends = this.state.ends;
      if (!("match_speed" in given)) given.matchSpeed = this.state.matchSpeed;
      next = normalise(given, this.state);
    } catch (e) {
      var message = e.message.indexOf(name) === 0 ? e.message : name + ": " + e.message;
      this.message.textContent = "tcbviz: error: " + message;
      return false;
    }
    this.change(function (st) { Object.keys(next).forEach(function (k) { st[k] = next[k]; }); });
    this.frame = null;
    this.draw();
    return true;
  };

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
    this.draw();
  };

  Explorer.prototype.togglePlay = function () {
    if (this.playing) { this.stopPlay(); return; }
    var self = this, s = this.spline, t0 = s.times[0], t1 = s.times[s.times.length - 1];
    var start = performance.now() - Number(this.scrub.value) * (t1 - t0) * 1000;
    this.playing = true;
    this.playButton.textContent = "pause";
    var frame = function (now) {
      if (!self.playing) return;
      var t = t0 + (now - start) / 1000; // real time: one time unit per second
      if (t > t1) { start = now; t = t0; }
      t = Math.min(t1, Math.max(t0, t)); // the first frame's time can precede the click's
      var fraction = (t - t0) / (t1 - t0);
      self.playFraction = fraction; // the slider rounds to its step; this is exact
      self.playTime = self.timeAt(fraction);
      self.scrub.value = fraction;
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
