/* The explorer's panels: the toolbar, the dials, the canvas and its view row, the key panel, the
 * key table's box and the export box, each built once (the view part that lays out).
 *
 * Methods of the Explorer (explorer.js mixes them in); classic script, on the one
 * namespace window.tcbviz, loaded before explorer.js.
 */
(function (root) {
  "use strict";
  var ns = root.tcbviz, U = ns.view.ui;
  var S = ns.state, K = ns.keyio, TCB = ns.TCB, DIALS = ns.state.DIALS;
  var SYMBOL = U.SYMBOL, el = U.el;
  var P = ns.view.panels = {};

  P.layoutBar = function () {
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
      // on: every key (and given end tangents) gets z = 0, whatever its dimension (a 1-D curve too)
      var toThree = function (p) { return p.concat([0, 0, 0]).slice(0, 3); };
      if (v) { s.points = s.points.map(toThree); if (Array.isArray(s.ends)) s.ends = s.ends.map(toThree); return; }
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
      var name = preset.value, given = self.presets[name];
      preset.value = "";
      if (!given) return;
      var next;
      try { next = S.normalise(given, S.defaultState()); } catch (e) { self.message.textContent = "preset: " + e.message; return; }
      next.compare = self.state.compare;
      self.replace(next, "preset " + name);
    });
    var show = el("details", { "class": "tx-show" }, bar);
    el("summary", { text: "show" }, show);
    var box = el("div", { "class": "tx-show-list" }, show);
    [["handles", "handles"], ["ghost", "Catmull–Rom"], ["allRules", "all four rules"], ["beads", "beads"],
      ["phantoms", "phantom keys"], ["vectors", "velocity and acceleration"], ["comb", "curvature comb"],
      ["grid", "grid"], ["snap", "snap to grid"], ["graph", "graph view"]].forEach(function (item) {
      self.check(box, item[1], function (s) { return s.show[item[0]]; }, function (s, v) { s.show[item[0]] = v; });
    });
    // the comb's length: a factor on its scale (the view's own setting, not the curve's)
    var combWrap = el("label", { "class": "tx-check", text: "comb length " }, box);
    this.combInput = el("input", { type: "range", min: "-2", max: "2", step: "0.1", value: "0", "aria-label": "curvature comb length",
      "aria-valuetext": "× 1" }, combWrap);
    this.combInput.addEventListener("input", function () {
      self.combScale = Math.pow(2, Number(self.combInput.value));
      self.combInput.setAttribute("aria-valuetext", "× " + U.fmt(Number(self.combScale.toPrecision(3))));
      if (self.state.show.comb) self.drawComb();
    });
    show.open = false;
  };

  P.check = function (parent, label, get, set) {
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
  P.layoutDials = function () {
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
      gnum.addEventListener("change", function () { var v = self.readDial(gnum, name + " for all keys"); if (v !== null) setGlobal(v); });
      range.addEventListener("input", function () { setKeys(Number(range.value)); self.sliding = name; });
      number.addEventListener("change", function () { var v = self.readDial(number, name); if (v !== null) setKeys(v); });
      [grange, range].forEach(function (r) { r.addEventListener("change", function () { self.sliding = null; }); });
      self.sliders[name] = { range: range, number: number };
      self.globals[name] = { range: grange, number: gnum };
    });
  };

  /* A dial's typed value, or null (with the message, and the field back to its value) when it
   * is cleared, unreadable or outside [-1, 1]: never read as 0. */
  P.readDial = function (input, label) {
    var text = input.value.trim(), v = text === "" ? NaN : Number(text);
    if (v >= -1 && v <= 1) return v;
    var got = input.validity && input.validity.badInput ? "an unreadable number" : text === "" ? "nothing" : text;
    this.message.textContent = "ValueError: " + label + " must be a number in [-1, 1]; got " + got + ", so it keeps its value";
    this.refresh();
    return null;
  };

  P.layoutCanvas = function (main) {
    var self = this;
    var wrap = el("div", { "class": "tx-canvas-wrap" }, main);
    this.svg = el("svg:svg", { "class": "tx-canvas", role: "application", "aria-roledescription": "curve editor",
      "aria-label": "curve canvas: drag a key, click to add one, drag on empty space to choose keys, Alt+drag to pan, Ctrl+wheel to zoom" }, wrap);
    this.svg.addEventListener("pointerdown", function (e) { if (!e.target.classList.contains("tx-keydot") && !e.target.classList.contains("tx-tip")) self.onCanvasDown(e); });
    this.svg.addEventListener("wheel", function (e) { self.onWheel(e); }, { passive: false });
    this.svg.addEventListener("pointermove", function (e) { self.readPointer(e); });
    this.svg.addEventListener("pointerleave", function () { if (self.dragging === undefined) self.clearPointer(); });
    this.layoutOverlay(wrap);
    ["pointerup", "pointercancel"].forEach(function (type) {
      document.addEventListener(type, function (e) { self.liftPointer(e); });
    });
    this.wheelHint = el("p", { "class": "tx-hint", text: "Ctrl + wheel zooms, or click the curve first", hidden: "" }, wrap);
    var viewRow = el("div", { "class": "tx-row tx-viewrow" }, main);
    [["fit to curve", function () { self.camera = null; self.frame = null; self.draw(); }],
      ["zoom in", function () { self.zoomBy(1 / 1.5); }], ["zoom out", function () { self.zoomBy(1.5); }]].forEach(function (b) {
      el("button", { type: "button", text: b[0] }, viewRow).addEventListener("click", b[1]);
    });
    // for the pointer; from the keyboard, z is a column of the table of keys
    this.side = el("svg:svg", { "class": "tx-side", role: "img",
      "aria-label": "side view: x across, z up; drag a key up or down to change its z, or type z in the table of keys" }, main);
    this.layoutGraph(main);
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
  P.layoutPanel = function () {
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
      var v = self.snapTime(Number(self.timeInput.value)), i = self.selected;
      if (i < 0) { // no key to give it to: nothing changes, nothing is added to the undo history
        self.timeInput.value = "";
        self.message.textContent = "Choose a key first: the time field sets the chosen key's time.";
        return;
      }
      self.change(function (st) { st.times[i] = v; }, { say: "key " + i + " time " + v });
    });
    var fpsRow = el("div", { "class": "tx-row" }, panel);
    el("label", { "for": this.uid("fps"), text: "snap to fps" }, fpsRow);
    this.fpsInput = el("input", { id: this.uid("fps"), type: "number", min: "0", step: "1", placeholder: "off",
      "aria-label": "snap key times to frames at this many per second (empty: off)" }, fpsRow);
    this.fpsInput.addEventListener("change", function () { self.setFps(self.fpsInput.value); });
    el("button", { type: "button", text: "snap times to frames" }, fpsRow).addEventListener("click", function () {
      if (!self.fps) { self.message.textContent = "Give a frame rate (snap to fps) first."; return; }
      self.change(function (st) { st.times = S.fullTimes(st).map(function (t) { return self.snapTime(t); }); },
        { say: "key times snapped to frames at " + self.fps + " fps" });
    });
    el("button", { type: "button", text: "uniform times" }, timeRow).addEventListener("click", function () {
      self.change(function (st) { st.times = st.times.map(function (_, i) { return i; }); }, { say: "uniform times" });
    });
    var playRow = el("div", { "class": "tx-row" }, panel);
    this.playButton = el("button", { type: "button", text: "play", "aria-label": "play the motion in real time" }, playRow);
    this.playButton.addEventListener("click", function () { self.togglePlay(); });
    this.scrub = el("input", { type: "range", min: "0", max: "1", step: "0.001", value: "0", "aria-label": "scrub the time" }, playRow);
    this.scrub.addEventListener("input", function () { self.stopPlay(); self.showTime(Number(self.scrub.value)); });
    el("button", { type: "button", text: "insert key at playhead" }, playRow)
      .addEventListener("click", function () { self.addKeyAtPlayhead(); });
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
   * the next); a block of numbers pasted into a cell goes in from there, a header or a key
   * file pasted anywhere replaces the keys, and "copy table" gives them back. */
  P.layoutTable = function () {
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
      if (text && /[\t\n, ]/.test(text.trim()) && e.target.dataset.col) { e.preventDefault(); self.pasteAtCell(e.target, text); }
    });
    this.table.addEventListener("focusin", function (e) {
      var row = e.target.dataset && e.target.dataset.row;
      if (row !== undefined && Number(row) < self.state.points.length && Number(row) !== self.selected) {
        self.select([Number(row)]); self.refreshSelection();
      }
    });
    box.addEventListener("toggle", function () { if (box.open) self.drawTable(); });
  };

  P.layoutExport = function () {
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
    this.exportNote = el("p", { "class": "tx-note" }, files);
    this.keyText = el("textarea", { readonly: "", rows: "6", "aria-label": "key file for tcbviz plot" }, files);
    this.pyText = el("textarea", { readonly: "", rows: "6", "aria-label": "Python that rebuilds this curve" }, files);
    this.jsText = el("textarea", { readonly: "", rows: "6", "aria-label": "JavaScript that rebuilds this curve with tcb.js" }, files);
    this.tableText = el("textarea", { readonly: "", rows: "4", "aria-label": "Hermite key table (CSV)", hidden: "" }, files);
    var picker = el("input", { type: "file", accept: ".json,.csv", "aria-label": "import a key file" }, files);
    picker.addEventListener("change", function () { if (picker.files[0]) self.importFile(picker.files[0]); });
  };
})(globalThis);
