/* The explorer's side view: a 3-D curve's z against x, beside the canvas.
 *
 * Methods of the Explorer (explorer.js mixes them in); classic script, on the one
 * namespace window.tcbviz, loaded before explorer.js.
 */
(function (root) {
  "use strict";
  var ns = root.tcbviz, U = ns.view.ui;
  var RULE_COLOURS = U.RULE_COLOURS, HIT = U.HIT, el = U.el, track = U.track;
  var P = ns.view.side = {};

  P.drawSide = function () {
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
})(globalThis);
