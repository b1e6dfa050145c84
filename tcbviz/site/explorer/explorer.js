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
(function (root) {
  "use strict";
  var ns = root.tcbviz, U = ns.view.ui, V = ns.view, S = ns.state, K = ns.keyio, TCB = ns.TCB;
  var DIALS = S.DIALS;
  var SHOWN_UP_TO = 20000; // characters of an export text shown in its box
  var RULE_COLOURS = U.RULE_COLOURS, KEY_LIMIT = U.KEY_LIMIT, PROGRESS_FROM = U.PROGRESS_FROM, EXPORTS_LIVE_UP_TO = U.EXPORTS_LIVE_UP_TO, LINK_KEYS = U.LINK_KEYS, ACTIVE = U.ACTIVE, el = U.el;

  function Explorer(root) {
    this.root = root;
    this.selected = -1; // the key the panel shows (the last one chosen)
    this.selection = []; // every chosen key
    this.history = new S.History();
    this.spline = null;
    this.compareSpline = null;
    this.comparedState = null; // the state compareSpline was built from
    this.playTime = null;
    this.fps = 0; // frames per second key times snap to; 0: no snapping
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
    this.overlayMap = null; // data to the overlay's CSS px (overlay.js screenMap)
    this.keyLabels = []; // the key numbers over the canvas
    this.graphF = null; // the graph view's frame and value range (graph.js)
    this.graphR = null;
    this.graphNodes = null; // per channel, the key dots (null entries: drawn in the path)
    this.graphLines = null; // per channel, its polylines
    this.compareMaxOf = null; // the comparison curve whose speeds compareCache holds
    this.compareCache = [];
    this.compareMax = 0;
    this.dragRefused = false; // a move of the drag under way was refused (its message is up)
    this.combScale = 1; // the comb's length, a factor the reader sets
    this.hashPending = null; // a link write waiting for the frame (writeHash)
    this.hashTimer = null;
    this.speedAtKeys = []; // both one-sided speeds at each key, as the speed plot draws them
    var problems = [], start = S.defaultState();
    try {
      start = S.normalise(JSON.parse(root.getAttribute("data-config") || "{}"), start);
    } catch (e) {
      problems.push("the page's explorer configuration is not valid: " + e.message + "; showing the default curve");
    }
    try { this.presets = JSON.parse(root.getAttribute("data-presets") || "{}"); } catch (e) { this.presets = {}; }
    this.initial = S.clone(start);
    // one URL hash per page: the first explorer on the page owns it, reads and writes it
    this.ownsHash = !ns.explorer.instances.some(function (x) { return x.ownsHash; });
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


  var P = Explorer.prototype;
  [V.panels, V.canvas, V.overlay, V.side, V.graph, V.speed, V.table, V.gestures].forEach(function (part) { Object.assign(P, part); });

  /* The state the URL hash asks for, over ``fallback``; a bad one keeps ``fallback`` and says why. */
  P.fromHash = function (fallback) {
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
  P.followHash = function () {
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

  P.layout = function () {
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

  P.select = function (indices, primary) {
    this.selection = indices.slice().sort(function (a, b) { return a - b; });
    this.selected = primary !== undefined ? primary : (this.selection.length ? this.selection[this.selection.length - 1] : -1);
    if (this.selected >= 0 && this.selection.indexOf(this.selected) < 0) this.selection.push(this.selected);
  };

  P.keyPaint = function (i) {
    var chosen = this.selection.indexOf(i) >= 0, st = this.state, own = DIALS.some(function (d) { return st.own[d][i]; });
    return "url(#" + this.uid(chosen ? (own ? "ownsel" : "sel") : own ? "own" : "key") + ")";
  };

  var UID = 0;
  P.uid = function (name) { if (!this.id) this.id = "tx" + (++UID); return this.id + "-" + name; };

  P.listen = function () {
    var self = this, root = this.root;
    root.addEventListener("dragover", function (e) { e.preventDefault(); });
    root.addEventListener("drop", function (e) { e.preventDefault(); if (e.dataTransfer.files[0]) self.importFile(e.dataTransfer.files[0]); });
    // keys reach the explorer the reader last touched, even when the focused key was just
    // deleted or redrawn (focus then falls back to the page), and only until the reader
    // clicks or tabs elsewhere on the page: then the page's keys are the page's again
    root.addEventListener("pointerdown", function () { ACTIVE.current = self; });
    root.addEventListener("focusin", function (e) { ACTIVE.current = self; self.onKeyFocus(e); });
    if (!ACTIVE.listening) {
      ACTIVE.listening = true;
      var leave = function (e) {
        var inside = e.target && e.target.closest && e.target.closest(".tcbviz-explorer");
        if (!inside) ACTIVE.current = null;
      };
      document.addEventListener("pointerdown", leave, true);
      document.addEventListener("focusin", leave, true);
      document.addEventListener("keydown", function (e) { if (ACTIVE.current) ACTIVE.current.onKey(e); });
      window.addEventListener("hashchange", function () {
        ns.explorer.instances.forEach(function (x) { if (x.ownsHash) x.followHash(); });
      });
      window.addEventListener("pagehide", function () { // a link not yet written is written now
        ns.explorer.instances.forEach(function (x) { if (x.hashPending) x.writeHashNow(); });
      });
      window.addEventListener("resize", function () {
        ns.explorer.instances.forEach(function (x) { x.draw(); });
      });
    }
  };

  /* ---------------------------------------------------------------- state ---- */

  /* Apply a change to a copy of the state; keep it if TCBSpline would accept it.
   * opts.merge folds it into the previous undo step (the moves of one drag); opts.moved lists
   * the only keys that moved, so that only the segments they touch are redrawn; opts.say is
   * what the live region announces. */
  P.change = function (mutate, opts) {
    opts = opts || {};
    var next = S.copy(this.state), before = this.state;
    try { mutate(next); } catch (e) { this.message.textContent = e.message; this.refresh(); return false; }
    this.state = next;
    if (this.update(!opts.moved, opts.moved)) {
      this.dragRefused = false;
      if (!opts.merge) this.history.push(before);
      if (opts.say) this.say(opts.say);
      return true;
    }
    this.state = before; // keep the last good curve; the message stays up
    if (this.dragging !== undefined) this.dragRefused = true;
    if (opts.moved) this.drawMoved(opts.moved); else this.draw();
    return false;
  };

  /* Replace the whole state (a preset, an import), as one undo step. */
  P.replace = function (next, say) {
    this.stopPlay();
    this.select([]);
    this.camera = null;
    this.frame = null;
    this.playTime = null;
    this.change(function (st) { Object.keys(next).forEach(function (k) { st[k] = next[k]; }); }, { say: say });
  };

  P.say = function (text) { this.live.textContent = text; };

  P.build = function (state, rule) { return TCB.build(S.options(state, rule)); };

  /* Rebuild the spline; on an error show the message (Python's) and return false. */
  P.update = function (full, moved, first) {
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

  /* The link follows the state. A curve of hundreds of keys is a link of a hundred kilobytes
   * (10 ms to write at 2,000 keys): that waits until the frame is on screen, and a page left
   * before then writes it as it goes. */
  P.writeHash = function () {
    if (!this.ownsHash) return;
    var self = this, n = this.state.points.length;
    clearTimeout(this.hashTimer);
    this.hashTimer = null;
    if (n <= EXPORTS_LIVE_UP_TO || n > LINK_KEYS) { this.writeHashNow(); return; }
    var frame = window.requestAnimationFrame || function (f) { return setTimeout(f, 16); };
    var pending = this.hashPending = {};
    frame(function () {
      if (self.hashPending !== pending) return;
      self.hashTimer = setTimeout(function () { if (self.hashPending === pending) self.writeHashNow(); }, 0);
    });
  };

  P.writeHashNow = function () {
    // a link holds up to LINK_KEYS keys (beyond that the URL would be megabytes: use a key file)
    this.hashPending = null;
    var hash = "#" + encodeURIComponent(JSON.stringify(this.state));
    if (this.state.points.length > LINK_KEYS) { // no stale link: the old curve must not come back on reload
      hash = window.location.pathname + window.location.search;
      if (window.location.hash) {
        this.message.textContent = "tcbviz: note: the link holds curves of up to " + LINK_KEYS + " keys and this one has " +
          this.state.points.length + ", so the page address no longer holds a curve; download the key file to keep it";
      }
    }
    this.lastHash = hash;
    if (window.history && window.history.replaceState) window.history.replaceState(null, "", hash);
  };

  /* ---------------------------------------------------------------- drawing ---- */

  /* Samples of segment i: evenly spaced times from its start; the last segment also gets its
   * end. Each is {t, p: position, v: velocity}. */
  P.refresh = function () {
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
    // the key file and the code snippets of hundreds of keys: written when their panel opens
    if (this.filesBox.open || st.points.length <= EXPORTS_LIVE_UP_TO) this.refreshExports();
    else this.exportsStale = true;
    if (this.tableBox.open && !this.editing) this.drawTable();
    this.describeSpeed();
    // the state for tests and tools to read (as the URL holds it: up to LINK_KEYS keys)
    if (st.points.length <= LINK_KEYS) this.root.setAttribute("data-state", JSON.stringify(st));
    else this.root.setAttribute("data-state", JSON.stringify({ keys: st.points.length, note: "too many keys to show; read tcbviz.explorer.instances[i].state" }));
  };

  /* The texts of the export panel. A long one shows its first SHOWN_UP_TO characters (whole
   * lines) and a note says so: a browser lays out every line of a text box, and the key file of
   * 10^4 keys is half a megabyte. The downloads and the copy buttons give the whole text. */
  P.refreshExports = function () {
    var cut = [];
    [[this.keyText, K.keyFile(this.state), "the key file"], [this.pyText, K.pythonSnippet(this.state), "the Python"],
      [this.jsText, K.javascriptSnippet(this.state), "the JavaScript"]].forEach(function (item) {
      var text = item[1];
      if (text.length > SHOWN_UP_TO) {
        cut.push(item[2] + " (" + text.length.toLocaleString("en") + " characters)");
        var line = text.lastIndexOf("\n", SHOWN_UP_TO);
        text = text.slice(0, line > 0 ? line + 1 : SHOWN_UP_TO);
      }
      item[0].value = text;
    });
    this.exportNote.textContent = cut.length ? "The boxes show the beginning of " + cut.join(", ") +
      ": download the key file or copy the code for all of it." : "";
    this.exportsStale = false;
  };

  /* ---------------------------------------------------------------- pointer ---- */

  P.commitPending = function () {
    var active = document.activeElement;
    if (active && this.root.contains(active) && active.tagName === "INPUT" && (active.type === "number" || active.type === "text")) active.blur();
  };

  P.undo = function () { this.travel(this.history.undo(this.state), "undone"); };
  P.redo = function () { this.travel(this.history.redo(this.state), "redone"); };

  /* Go to a state from the history (null: there was none), keeping the choice that still exists. */
  P.travel = function (state, say) {
    if (!state) return;
    // an undone drag moved a few keys: redraw their neighbourhood, as the drag did
    var moved = S.movedKeys(this.state, state);
    this.state = state;
    this.select(this.selection.filter(function (k) { return k < state.points.length; }));
    if (!moved) {
      this.update(true);
    } else if (moved.length && this.update(false, moved)) {
      this.writeHash();
      this.settle();
    }
    this.say(say);
  };

  /* ---------------------------------------------------------------- compare ---- */

  P.keepA = function () {
    var a = S.copy(this.state);
    a.compare = null;
    this.change(function (st) { st.compare = a; }, { say: "kept this curve as A; changes now show against it" });
    this.frame = null;
    this.draw();
  };

  P.swapAB = function () {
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
  P.exportBytes = function (kind) {
    var EX = ns.exporter;
    if (kind === "glb") return EX.glb(this.spline);
    if (kind === "svg") return new TextEncoder().encode(EX.svg(this.spline, this.state.yDown ? "down" : "up"));
    if (kind === "json") return new TextEncoder().encode(K.keyFile(this.state) + "\n");
    return new TextEncoder().encode(EX.keysCsv(this.spline));
  };

  P.download = function (kind) {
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
  P.copyText = function (text, what, box) {
    var self = this;
    if (box) { box.hidden = false; box.value = text; box.select(); }
    this.lastCopied = text;
    var done = function () { self.lengthLabel.setAttribute("data-copied", what); self.say("copied the " + what); };
    if (navigator.clipboard && navigator.clipboard.writeText) navigator.clipboard.writeText(text).then(done, function () { done(); });
    else done();
  };

  P.copyTable = function () {
    this.copyText(new TextDecoder().decode(this.exportBytes("keys-csv")), "key table", this.tableText);
  };

  P.importFile = function (file) {
    var self = this, reader = new FileReader();
    if (file.size > 50e6) { this.message.textContent = "tcbviz: error: " + file.name + ": " + Math.round(file.size / 1e6) + " MB is more than the explorer reads (50 MB); use tcbviz plot"; return; }
    reader.onload = function () { self.importText(file.name, String(reader.result)); };
    reader.readAsText(file);
  };

  P.importText = function (name, text) {
    var keys;
    try { keys = K.readKeyFile(name, text); } catch (e) {
      var message = e.message.indexOf(name) === 0 ? e.message : name + ": " + e.message;
      this.message.textContent = "tcbviz: error: " + message;
      return false;
    }
    return this.importKeys(keys, name);
  };

  /* Keys read from a file or a paste become the curve. What the keys do not give (the rule,
   * the ends, speed matching: a CSV file never gives them) is the page's own settings, which
   * act as tcbviz export's options do; the announcement and the message say which applied,
   * as the options that make tcbviz export write the same bytes. Beyond KEY_LIMIT keys:
   * refused; from PROGRESS_FROM: a note first, then the work (so the note shows). */
  P.importKeys = function (keys, name) {
    var self = this, count = Array.isArray(keys.points) ? keys.points.length : 0;
    if (count > KEY_LIMIT) {
      this.message.textContent = "tcbviz: error: " + name + ": " + count + " keys is more than the explorer draws (" + KEY_LIMIT +
        "); tcbviz plot and tcbviz export take any number";
      return false;
    }
    var run = function () {
      var next;
      try {
        var base = self.state;
        if ((keys.ends || base.ends) === "closed") keys = K.closeLoop(keys, name);
        var given = {}, filled = [], missing = [];
        Object.keys(keys).forEach(function (k) { given[k] = keys[k]; });
        if (!("rule" in given)) { given.rule = base.rule; filled.push("--rule " + base.rule); missing.push("rule"); }
        if (!("ends" in given)) { given.ends = base.ends; filled.push("--ends " + base.ends); missing.push("ends"); }
        if (!("match_speed" in given)) {
          given.matchSpeed = base.matchSpeed;
          if (base.matchSpeed) { filled.push("--match-speed"); missing.push("match-speed"); }
        }
        next = S.normalise(given, self.state);
      } catch (e) {
        var message = e.message.indexOf(name) === 0 ? e.message : name + ": " + e.message;
        self.message.textContent = "tcbviz: error: " + message;
        self.importing = false;
        return false;
      }
      next.compare = self.state.compare;
      var said = "read " + next.points.length + " keys from " + name;
      if (filled.length) said += "; what it does not say is this page's setting: " + filled.join(" ");
      self.replace(next, said);
      if (filled.length && !self.message.textContent) { // a refused curve's message stays first
        self.message.textContent = "tcbviz: note: " + name + " gives no " + missing.join(", ") + ": this page applies " + filled.join(" ") +
          " (tcbviz export " + name + " " + filled.join(" ") + " writes the same downloads)";
      }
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

  ns.explorer = { Explorer: Explorer, readKeyFile: K.readKeyFile, keyFile: K.keyFile, fullTimes: S.fullTimes, instances: [],
    KEY_LIMIT: KEY_LIMIT };
  function boot() {
    document.querySelectorAll(".tcbviz-explorer").forEach(function (node) {
      ns.explorer.instances.push(new Explorer(node));
    });
  }
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", boot);
  else boot();
})(globalThis);
