/* The explorer's timeline and speed plot: the key times as sliders, the speed against time with
 * its read-out, the A/B difference, and playback along the curve.
 *
 * Methods of the Explorer (explorer.js mixes them in); classic script, on the one
 * namespace window.tcbviz, loaded before explorer.js.
 */
(function (root) {
  "use strict";
  var ns = root.tcbviz, U = ns.view.ui;
  var S = ns.state;
  var TICKS_UP_TO = U.TICKS_UP_TO, HIT = U.HIT, el = U.el, fmt = U.fmt, speedOf = U.speedOf, samplesFor = U.samplesFor, track = U.track, addPaints = U.addPaints, chunkSize = U.chunkSize, chunksOf = U.chunksOf;
  var P = ns.view.speed = {};

  P.measure = function () {
    this.widths = { canvas: this.svg.clientWidth || 600, canvasHeight: this.svg.clientHeight || this.svg.clientWidth || 600,
      speed: this.speed.clientWidth || 600 };
  };

  P.speedFrame = function () {
    if (!this.widths) this.measure();
    var W = Math.max(280, Math.round(this.widths.speed)), H = 170;
    var s = this.spline, t0 = s.times[0], t1 = s.times[s.times.length - 1];
    if (this.compareSpline) { t0 = Math.min(t0, this.compareSpline.times[0]); t1 = Math.max(t1, this.compareSpline.times[this.compareSpline.times.length - 1]); }
    return { W: W, H: H, t0: t0, t1: t1, left: 52, right: 12, top: 22, bottom: 24 };
  };

  /* ``scale``: the top of the plot (default: what speedScale gives). */
  P.drawSpeed = function (scale) {
    var svg = this.speed, self = this, F = this.speedFrame();
    svg.setAttribute("viewBox", "0 0 " + F.W + " " + F.H);
    svg.innerHTML = "";
    var compare = this.compareSamples();
    this.vmax = scale || this.speedScale(this.dragging !== undefined ? 1.5 : 1.15); // a drag gets headroom: fewer rescales
    this.speedF = F;
    this.speedX = function (t) { return F.left + (F.W - F.left - F.right) * (t - F.t0) / (F.t1 - F.t0); };
    this.speedY = function (v) { return F.H - F.bottom - (F.H - F.top - F.bottom) * v / self.vmax; };
    this.speedT = function (x) { return F.t0 + (F.t1 - F.t0) * (x - F.left) / (F.W - F.left - F.right); }; // speedX's inverse
    this.axisGroup = el("svg:g", { "class": "tx-axes" }, svg);
    this.drawSpeedAxes();
    // the curves in (time across, speed up): the group's matrix is the speed scale, so a new
    // scale is one attribute, not thousands of points written again
    this.speedGroup = el("svg:g", { "class": "tx-speedcurves", transform: this.speedMatrix() }, svg);
    if (compare.length) {
      this.diffNode = el("svg:polygon", { "class": "tx-diff" }, this.speedGroup);
      el("svg:polyline", { fill: "none", "class": "tx-speedcompare", points: compare.map(function (q) { return self.speedX(q[0]) + "," + q[1]; }).join(" ") }, this.speedGroup);
    } else this.diffNode = null;
    var m = this.mainSegments.length, size = chunkSize(m);
    this.speedSize = size;
    this.speedStride = Math.max(1, Math.floor(samplesFor(m) * m / (4 * F.W)));
    this.speedLines = [];
    this.speedPoints = [];
    this.speedAtKeys = [];
    for (var c = 0; c * size < m; c++) this.speedLines.push(el("svg:polyline", { fill: "none", "class": "tx-speedline" }, this.speedGroup));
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

  /* The group matrix from (x, speed) to the plot: speed 0 on the axis, vmax at the top. */
  P.speedMatrix = function () {
    var F = this.speedF, k = (F.H - F.top - F.bottom) / this.vmax;
    return "matrix(1 0 0 " + -k + " 0 " + (F.H - F.bottom) + ")";
  };

  /* A new top for the plot: the matrix, the axes and the dots at the keys; nothing else. */
  P.rescaleSpeed = function (scale) {
    var self = this;
    this.vmax = scale || this.speedScale(this.dragging !== undefined ? 1.5 : 1.15);
    this.speedGroup.setAttribute("transform", this.speedMatrix());
    this.drawSpeedAxes();
    if (this.speedDots) {
      this.speedDots.forEach(function (nodes, i) {
        var at = self.speedAtKeys[i];
        if (!at) return;
        nodes.left.setAttribute("cy", self.speedY(at[0]));
        nodes.right.setAttribute("cy", self.speedY(at[1]));
      });
    }
  };

  P.drawSpeedAxes = function () {
    this.axisGroup.innerHTML = "";
    U.plotAxes(this.axisGroup, this.speedF, this.speedF, 0, this.vmax, this.speedX, this.speedY);
  };

  /* The top of the speed plot: the largest speed of both curves, times ``headroom``. */
  P.speedScale = function (headroom) {
    var vmax = this.largestSpeed();
    if (this.compareSpline) vmax = Math.max(vmax, this.compareMax);
    return vmax * headroom;
  };

  /* The comparison curve's speed as [t, |v|] pairs (empty without one); its largest speed is
   * kept in compareMax, for the same curve, since it changes only with the curve. */
  P.compareSamples = function () {
    var c = this.compareSpline, out = [];
    if (!c) return out;
    if (this.compareMaxOf === c) return this.compareCache;
    var m = c.segments.length, per = samplesFor(m);
    for (var i = 0; i < m; i++) {
      for (var k = 0; k <= per; k++) {
        var t = k === per ? c.times[i + 1] : c.times[i] + k * (c.times[i + 1] - c.times[i]) / per;
        out.push([t, speedOf(c.derivative(t, 1))]);
      }
    }
    this.compareMaxOf = c;
    this.compareCache = out;
    this.compareMax = out.reduce(function (most, q) { return Math.max(most, q[1]); }, 0);
    return out;
  };

  /* Rewrite segments ``segs`` of the speed plot; false when the scale no longer fits. */
  P.updateSpeed = function (segs) {
    var s = this.spline, X = this.speedX, Y = this.speedY, m = s.segments.length, top = this.vmax, fits = true;
    for (var a = 0; a < segs.length; a++) {
      var i = segs[a], samples = this.mainSegments[i].samples, stride = this.speedStride;
      var end = s.times[i + 1], left = speedOf(s.evaluate(end - (end - s.times[i]) * 1e-9, 1));
      if (!(left <= top)) fits = false;
      var pts = [];
      for (var k = 0; k < samples.length; k += stride) { // the plot is a few hundred px wide
        if (!samples[k].v) continue;
        var v = speedOf(samples[k].v);
        if (!(v <= top)) fits = false;
        pts.push(X(samples[k].t) + "," + v);
      }
      pts.push(X(end) + "," + left);
      this.speedPoints[i] = pts.join(" ");
      if (!this.speedDots) continue;
      var nodes = this.speedDots[i], interior = i < m - 1 || this.state.ends === "closed";
      var right = i + 1 < m ? speedOf(s.derivative(end, 1)) : left;
      this.speedAtKeys[i] = [left, right];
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
    return fits;
  };

  /* The difference between B's speed and A's, shaded between the two speed curves over the
   * times both cover, and its largest value in words. */
  P.drawDifference = function () {
    var a = this.compareSpline, b = this.spline, X = this.speedX;
    var lo = Math.max(a.times[0], b.times[0]), hi = Math.min(a.times[a.times.length - 1], b.times[b.times.length - 1]);
    if (!(hi > lo)) { this.diffNode.setAttribute("points", ""); this.diffText = ""; return; }
    var count = 400, top = [], bottom = [], most = 0, at = lo;
    for (var k = 0; k <= count; k++) {
      var t = k === count ? hi : lo + (hi - lo) * k / count, va = speedOf(a.derivative(t, 1)), vb = speedOf(b.derivative(t, 1));
      top.push(X(t) + "," + vb);
      bottom.unshift(X(t) + "," + va);
      if (Math.abs(vb - va) > most) { most = Math.abs(vb - va); at = t; }
    }
    this.diffNode.setAttribute("points", top.concat(bottom).join(" "));
    this.diffText = "largest speed difference B − A: " + fmt(most) + " at t = " + fmt(at);
  };

  /* The largest sampled speed (at least 1e-9), without a call per sample. */
  P.largestSpeed = function () {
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

  /* The value under the pointer: the time there and both curves' speed at it. */
  P.readSpeed = function (e) {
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
  P.oneSided = function (i) {
    var s = this.spline, t = s.times, m = s.segments.length, closed = this.state.ends === "closed";
    var after = i < m ? speedOf(s.derivative(t[i], 1)) : null;
    var before = i > 0 ? speedOf(s.derivative(t[i] - (t[i] - t[i - 1]) * 1e-9, 1)) : null;
    if (closed && i === 0) before = speedOf(s.derivative(t[m] - (t[m] - t[m - 1]) * 1e-9, 1));
    return { before: before, after: after };
  };

  /* The text alternative of the plot (aria-describedby): the speeds at the keys, and the
   * readout line under the plot for the chosen key. */
  P.describeSpeed = function () {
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

  P.drawTimeline = function () {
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
  P.dragTick = function (e, i) {
    var self = this, svg = this.timeline, F = this.speedF;
    this.commitPending();
    e.preventDefault();
    if (i < this.state.points.length) { this.select([i]); this.refresh(); }
    var box = svg.getBoundingClientRect(), first = true, W = F.W;
    this.dragging = -2;
    track(svg, e, function (ev) {
      var at = self.speedT((ev.clientX - box.left) * (W / box.width));
      var snapped = self.fps > 0 ? self.snapTime(at) : Math.round(at * 100) / 100;
      self.change(function (next) { next.times[i] = snapped; }, { merge: !first });
      first = false;
    }, function () { self.endDrag(); });
  };

  /* A press on the timeline off the sliders: the nearest tick within 12 px, as if pressed. */
  P.onTimelineDown = function (e) {
    if (e.target.getAttribute("role") === "slider") return;
    var box = this.timeline.getBoundingClientRect(), F = this.speedF, x = (e.clientX - box.left) * (F.W / box.width);
    var times = S.fullTimes(this.state), best = -1, dist = Infinity, self = this;
    times.forEach(function (t, i) { var d = Math.abs(self.speedX(t) - x); if (d < dist) { dist = d; best = i; } });
    if (best >= 0 && dist <= HIT * F.W / box.width) this.dragTick(e, best);
  };

  P.tickSlider = function (svg, times, i, tabbable) {
    var self = this, X = this.speedX, n = this.state.points.length, t = times[i], closing = i >= n;
    // the first and the last key may go anywhere before or after: their range is one curve's span more
    var span = times[times.length - 1] - times[0];
    var lo = i > 0 ? times[i - 1] : times[0] - span, hi = i + 1 < times.length ? times[i + 1] : times[times.length - 1] + span;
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

  /* Arrow keys on a focused tick: ±0.01 (Shift ±0.1), or a frame (Shift ten) when snapping to
   * frames; Ctrl+arrows go to the next tick. */
  P.onTickKey = function (e, i) {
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
    var self = this, fps = this.fps, by = step * (e.shiftKey ? 10 : 1) * (fps > 0 ? 1 / fps : 0.01);
    var moved = fps > 0 ? this.snapTime(this.state.times[i] + by) : Math.round((this.state.times[i] + by) * 1e6) / 1e6;
    this.change(function (st) { st.times[i] = moved; },
      { say: (i < self.state.points.length ? "key " + i : "closing") + " time " + fmt(moved) });
    this.focusTick(i);
  };

  P.focusTick = function (i) {
    if (!this.tickNodes[i]) this.tickNodes[i] = this.tickSlider(this.timeline, S.fullTimes(this.state), i, true);
    this.tickNodes.forEach(function (t, k) { if (t) t.setAttribute("tabindex", k === i ? "0" : "-1"); });
    this.tickNodes[i].focus();
  };

  /* ---- the table ---- */

  P.timeAt = function (fraction) {
    var s = this.spline, t0 = s.times[0], t1 = s.times[s.times.length - 1];
    fraction = Math.min(1, Math.max(0, fraction));
    if (this.state.constantSpeed && s.length() > 0) return s.timeAtLength(fraction * s.length());
    return t0 + fraction * (t1 - t0);
  };

  P.showTime = function (fraction) {
    this.playFraction = fraction;
    this.playTime = this.timeAt(fraction);
    this.placeDot();
  };

  P.togglePlay = function () {
    if (this.playing) { this.stopPlay(); return; }
    var self = this, s = this.spline, t0 = s.times[0], t1 = s.times[s.times.length - 1];
    var start = performance.now() - Number(this.scrub.value) * (t1 - t0) * 1000;
    this.playing = true;
    this.playButton.textContent = "pause";
    this.playButton.setAttribute("aria-label", "pause the motion");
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
  P.playFrame = function (fraction) {
    this.playFraction = fraction; // the slider rounds to its step; this is exact
    this.playTime = this.timeAt(fraction);
    this.scrub.value = fraction;
    this.placeDot();
  };

  P.stopPlay = function () {
    this.playing = false;
    if (this.playButton) {
      this.playButton.textContent = "play";
      this.playButton.setAttribute("aria-label", "play the motion in real time");
    }
  };
})(globalThis);
