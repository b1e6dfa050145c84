/* What the canvas shows in screen pixels over the curve: the numbers of its two axes, the
 * pointer's coordinates, each key's number, and the key to the velocity and acceleration
 * arrows. One SVG laid over the canvas, in CSS pixels, hidden from assistive technology (each
 * key's accessible name already holds its number and coordinates; the read-out is for the
 * pointer, and the keys' table for the keyboard).
 *
 * Methods of the Explorer (explorer.js mixes them in); classic script, on the one
 * namespace window.tcbviz, loaded before explorer.js.
 */
(function (root) {
  "use strict";
  var ns = root.tcbviz, U = ns.view.ui;
  var el = U.el, fmt = U.fmt, tickText = U.tickText;
  var P = ns.view.overlay = {};

  var LABELS_UP_TO = 100; // keys numbered on the canvas; beyond, the chosen keys only
  var AXIS_GAP = 64; // CSS px: the least distance between two numbers of an axis

  P.layoutOverlay = function (wrap) {
    this.overlay = el("svg:svg", { "class": "tx-overlay", "aria-hidden": "true" }, wrap);
  };

  /* Where data lands on the canvas, in its CSS pixels: the viewBox ``f`` fitted whole into the
   * canvas ("meet", centred), y up unless the state asks for y down. ``box`` is the data the
   * whole canvas shows, the letterboxed strips beside the viewBox included. */
  P.screenMap = function (f) {
    var W = this.widths.canvas, H = this.widths.canvasHeight, u = this.pixel(f), down = this.state.yDown;
    var offX = (W - f.w / u) / 2, offY = (H - f.h / u) / 2;
    return {
      W: W, H: H, u: u,
      x: function (x) { return offX + (x - f.x) / u; },
      y: down ? function (y) { return offY + (y - f.y) / u; } : function (y) { return offY + (f.y + f.h - y) / u; },
      box: { x0: f.x - offX * u, x1: f.x + f.w + offX * u, y0: f.y - offY * u, y1: f.y + f.h + offY * u },
    };
  };

  /* The axes' step: the grid's when the grid is shown (each number on a grid line), made
   * coarser by 2, 5, 10, … until two numbers are AXIS_GAP px apart. */
  P.axisStep = function (m) {
    var base = this.state.show.grid ? this.gridStep() : U.niceStep(Math.max(m.box.x1 - m.box.x0, m.box.y1 - m.box.y0), 12);
    var factors = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000];
    for (var k = 0; k < factors.length; k++) if (base * factors[k] / m.u >= AXIS_GAP) return base * factors[k];
    return base * 1000;
  };

  /* Everything over the canvas, for the frame ``f`` (default: the one shown). */
  P.drawOverlay = function (f) {
    var svg = this.overlay;
    if (!svg) return;
    var m = this.screenMap(f || this.camera || this.frame);
    this.overlayMap = m;
    svg.setAttribute("viewBox", "0 0 " + m.W + " " + m.H);
    svg.style.width = m.W + "px";
    svg.style.height = m.H + "px";
    svg.innerHTML = "";
    this.drawAxisNumbers(m);
    this.keyLabelGroup = el("svg:g", { "class": "tx-keynumbers" }, svg);
    this.keyLabels = [];
    this.placeKeyNumbers(null);
    this.vectorKey = el("svg:g", { "class": "tx-vectorkey" }, svg);
    this.drawVectorKey();
    this.readoutText = el("svg:text", { x: m.W - 6, y: 16, "text-anchor": "end", "class": "tx-label tx-halo tx-coords" }, svg);
  };

  /* The numbers along the bottom (x) and the left edge (y), with a short tick at the edge. */
  P.drawAxisNumbers = function (m) {
    var g = el("svg:g", { "class": "tx-axisnumbers" }, this.overlay), step = this.axisStep(m), d = [];
    var first = function (lo) { return Math.ceil(lo / step - 1e-9) * step; };
    for (var x = first(m.box.x0); x <= m.box.x1 + step * 1e-9; x += step) {
      var px = m.x(x);
      if (px < 28 || px > m.W - 28) continue; // clear of the corner and the edges
      d.push("M" + px + " " + m.H + "v-5");
      el("svg:text", { x: px, y: m.H - 8, "text-anchor": "middle", "class": "tx-label tx-halo", text: tickText(Math.abs(x) < step * 1e-9 ? 0 : x) }, g);
    }
    for (var y = first(m.box.y0); y <= m.box.y1 + step * 1e-9; y += step) {
      var py = m.y(y);
      if (py < 28 || py > m.H - 28) continue;
      d.push("M0 " + py + "h5");
      el("svg:text", { x: 8, y: py + 4, "class": "tx-label tx-halo", text: tickText(Math.abs(y) < step * 1e-9 ? 0 : y) }, g);
    }
    el("svg:path", { d: d.join(""), "class": "tx-axis" }, g);
    this.axisNumberStep = step;
  };

  /* Each key's number beside it (up to LABELS_UP_TO keys; beyond, the chosen keys'); ``keys``
   * lists the ones to move (a drag), or null for all. */
  P.placeKeyNumbers = function (keys) {
    var self = this, st = this.state, m = this.overlayMap, n = st.points.length, g = this.keyLabelGroup;
    if (!g) return;
    var shown = function (i) { return n <= LABELS_UP_TO || self.selection.indexOf(i) >= 0; };
    (keys || st.points.map(function (_, i) { return i; })).forEach(function (i) {
      if (!shown(i)) return;
      var p = st.points[i], label = self.keyLabels[i];
      if (!label) label = self.keyLabels[i] = el("svg:text", { "class": "tx-label tx-halo tx-keynumber", text: String(i) }, g);
      label.setAttribute("x", m.x(p[0]) + 9);
      label.setAttribute("y", m.y(p[1] || 0) - 9);
    });
  };

  /* The key to the arrows at the play dot, while they show (drawn when that changes: not
   * on every frame of play). */
  P.drawVectorKey = function () {
    var g = this.vectorKey, shown = this.state.show.vectors && this.playTime !== null;
    if (!g || (g.childNodes.length > 0) === shown) return;
    g.innerHTML = "";
    if (!shown) return;
    [["tx-velocity", "velocity × Δ/3"], ["tx-acceleration", "acceleration × (Δ/3)²"]].forEach(function (item, k) {
      var y = this.overlayMap.H - 44 + 16 * k, x = this.overlayMap.W - 190;
      el("svg:line", { x1: x, x2: x + 22, y1: y - 4, y2: y - 4, "class": item[0], "stroke-width": 2, "marker-end": "url(#" + this.uid(item[0].slice(3) + "-head") + ")" }, g);
      el("svg:text", { x: x + 30, y: y, "class": "tx-label tx-halo", text: item[1] }, g);
    }, this);
  };

  /* The pointer's coordinates on the canvas, to the precision of a pixel; while a key is
   * dragged, that key's (drawMoved writes them, after the move). */
  P.readPointer = function (e) {
    if (this.dragging >= 0 || !this.readoutText || !this.overlayMap) return;
    this.readoutText.textContent = this.coordinates(this.toData(e));
  };

  P.readKey = function (i) {
    if (this.readoutText && this.overlayMap) this.readoutText.textContent = "key " + i + ": " + this.coordinates(this.state.points[i]);
  };

  P.coordinates = function (at) {
    var digits = Math.max(0, Math.min(12, -Math.floor(Math.log10(this.overlayMap.u))));
    return "x " + fmt(Number(at[0].toFixed(digits))) + ", y " + fmt(Number((at[1] || 0).toFixed(digits)));
  };

  P.clearPointer = function () { if (this.readoutText) this.readoutText.textContent = ""; };
})(globalThis);
