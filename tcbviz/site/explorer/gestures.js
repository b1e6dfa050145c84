/* The explorer's gestures: dragging keys, adding and deleting them, the wheel and the pinch,
 * and the keyboard while the explorer has focus.
 *
 * Methods of the Explorer (explorer.js mixes them in); classic script, on the one
 * namespace window.tcbviz, loaded before explorer.js.
 */
(function (root) {
  "use strict";
  var ns = root.tcbviz, U = ns.view.ui;
  var S = ns.state;
  var NODES_UP_TO = U.NODES_UP_TO, HIT = U.HIT, ACTIVE = U.ACTIVE, el = U.el, fmt = U.fmt, track = U.track;
  var P = ns.view.gestures = {};

  /* Pointer position in data coordinates of the canvas: the inverse of its screen matrix. */
  P.toData = function (e) {
    var m = (this.scene || this.svg).getScreenCTM().inverse();
    return [m.a * e.clientX + m.c * e.clientY + m.e, m.b * e.clientX + m.d * e.clientY + m.f];
  };

  /* A value typed into a field but not yet committed (no Enter, no blur: a press on a key
   * prevents the blur) is committed first, to the key it was typed for. */
  P.snap = function (p) {
    if (!this.state.show.snap) return p;
    var step = this.gridStep();
    return p.map(function (x, k) { return k < 2 ? Math.round(x / step) * step : x; });
  };

  /* Drag a key (and every other chosen key with it); shift-click adds or removes it from the choice. */
  P.startDrag = function (e, i) {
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

  /* A drag redrew the keys it moved as it went: at its end the view is fitted to the curve
   * (rescaled, not drawn again) and the panels follow. */
  P.endDrag = function () {
    this.dragging = undefined;
    this.clearPointer(); // the dragged key's read-out; the pointer's comes with its next move
    // a move the drag tried and TCBSpline refused left its message; the curve kept is good
    if (this.dragRefused) { this.message.textContent = ""; this.markCell(null); this.dragRefused = false; }
    this.writeHash();
    this.settle();
  };

  /* After a redraw of a few keys (a drag, an undone drag): the frame a full redraw would fit,
   * applied by rescaling what is drawn, and the panels; a full redraw where that cannot be. */
  P.settle = function () {
    var fit = this.viewFrame(), f = this.frame;
    var same = f && f.x === fit.x && f.y === fit.y && f.w === fit.w && f.h === fit.h; // nothing to rescale
    if (!this.keyNodes || !(this.camera || same || this.rescale(fit))) {
      this.frame = null;
      this.draw();
      return;
    }
    this.frame = fit;
    // the speed plot and the graph kept their scale through the drag: a full drawing's scale now
    var top = this.speedScale(1.15);
    if (top !== this.vmax) this.rescaleSpeed(top);
    if (this.graphScaleStale()) this.drawGraph();
    // the timeline stands: a drag of keys moves no time, and a drag of a time drew it as it went
    this.refresh();
  };

  /* On empty canvas: a click adds a key on the nearest segment, halfway in time (a near miss
   * on a key chooses that key instead); a drag draws a box that chooses the keys in it;
   * Alt/Ctrl/middle-button drag pans; two fingers pinch to zoom. */
  P.onCanvasDown = function (e) {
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
      if (self.pinching || cancelled) { if (band) band.remove(); return; }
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
  P.nearestKey = function (at, reach) {
    var best = -1, nearest = Infinity, pts = this.state.points;
    for (var k = 0; k < pts.length; k++) {
      var d = Math.hypot(pts[k][0] - at[0], (pts[k][1] || 0) - at[1]);
      if (d < nearest) { nearest = d; best = k; }
    }
    return nearest <= reach ? best : -1;
  };

  P.clickAt = function (e) {
    var at = this.toData(e), near = -1, nearest = Infinity, reach = HIT * 2 * this.unit;
    this.state.points.forEach(function (p, k) {
      var d = Math.hypot(p[0] - at[0], (p[1] || 0) - at[1]);
      if (d < nearest) { nearest = d; near = k; }
    });
    if (nearest <= reach) { this.select([near]); this.refreshSelection(); return; } // a near miss chooses, never adds
    this.addKeyAt(at); // the new key becomes the choice
  };

  /* A key on the nearest segment, halfway in time, where the click was. */
  P.addKeyAt = function (at) {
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
      S.insertKey(st, i + 1, p, self.snapTime((times[i] + times[i + 1]) / 2));
      added = i + 1;
    }, { say: "added a key" });
    if (added >= 0) { this.select([added]); this.refreshSelection(); }
  };

  /* From the keyboard (Insert or +): a key on the curve halfway in time to the next key (to the
   * one before, from the last key of an open curve), chosen and focused. */
  P.addKeyAfter = function (i) {
    var st = this.state, n = st.points.length, times = S.fullTimes(st), self = this;
    var a = st.ends === "closed" || i < n - 1 ? i : i - 1, t = this.snapTime((times[a] + times[a + 1]) / 2), added = a + 1;
    var ok = this.change(function (next) { S.insertKey(next, added, self.spline.derivative(t, 0).slice(), t); },
      { say: "added key " + added + " halfway to key " + (a === i ? (i + 1) % n : i - 1) });
    if (!ok) return;
    this.select([added]);
    this.refreshSelection();
    this.focusKey(added);
  };

  /* Frame snapping: a time to the nearest frame at this.fps (unchanged when off). */
  P.snapTime = function (t) {
    return this.fps > 0 ? Math.round(t * this.fps) / this.fps : t;
  };

  /* The frame rate from its field: empty or 0 is off; anything else not a positive number is
   * refused with a message, and the previous rate stays. */
  P.setFps = function (raw) {
    var text = String(raw).trim(), value = Number(text);
    if (text === "" || value === 0) { this.fps = 0; this.say("frame snapping off"); return; }
    if (!(value > 0) || !isFinite(value)) {
      this.message.textContent = "snap to fps must be a positive number of frames per second, or empty for off; got " + JSON.stringify(text);
      this.fpsInput.value = this.fps || "";
      return;
    }
    this.fps = value;
    this.message.textContent = "";
    this.say("key times snap to frames at " + value + " fps");
  };

  /* A key on the curve where the playhead is (the scrubbed or playing time), as animation
   * tools insert one: the curve keeps its position there; a key already at that time is said. */
  P.addKeyAtPlayhead = function () {
    var st = this.state, times = S.fullTimes(st);
    var t = this.snapTime(this.playTime === null ? this.timeAt(Number(this.scrub.value)) : this.playTime);
    var a = 0;
    while (a < times.length - 2 && t >= times[a + 1]) a++;
    if (times.some(function (k) { return Math.abs(k - t) <= 1e-9 * (1 + Math.abs(k)); })) {
      this.message.textContent = "A key is already at the playhead (t = " + t.toFixed(3) + "): scrub or play to another time first.";
      return;
    }
    var added = a + 1, at = this.spline.derivative(t, 0).slice();
    this.stopPlay();
    var ok = this.change(function (next) { S.insertKey(next, added, at, t); },
      { say: "added key " + added + " at the playhead, t = " + t.toFixed(3) });
    if (!ok) return;
    this.select([added]);
    this.refreshSelection();
  };

  /* The wheel zooms with Ctrl (a trackpad's pinch sends that too) or once the reader is in the
   * explorer (clicked or tabbed into it); else it scrolls the page, as on a map in a page,
   * and a hint says how to zoom. */
  P.onWheel = function (e) {
    if (!e.ctrlKey && !e.metaKey && ACTIVE.current !== this) { this.hintWheel(); return; }
    e.preventDefault();
    var at = this.toData(e);
    this.zoomBy(Math.exp(Math.max(-1, Math.min(1, e.deltaY / 300))), at);
  };

  P.hintWheel = function () {
    var hint = this.wheelHint;
    hint.hidden = false;
    clearTimeout(this.wheelHintTimer);
    this.wheelHintTimer = setTimeout(function () { hint.hidden = true; }, 1500);
  };

  /* Zoom by ``factor`` (below 1: closer) about a data point (default: the view's centre). */
  P.zoomBy = function (factor, at) {
    var f = this.camera || this.frame;
    at = at || [f.x + f.w / 2, f.y + f.h / 2];
    this.camera = { x: at[0] - (at[0] - f.x) * factor, y: at[1] - (at[1] - f.y) * factor, w: f.w * factor, h: f.h * factor };
    this.draw();
  };

  /* Two fingers: their spread zooms and their midpoint pans. The pinch lasts until every
   * finger is up (liftPointer), whatever the order they lift in, so that the finger left
   * down neither pans nor adds a key. */
  P.startPinch = function () {
    var self = this, ids = Object.keys(this.pointers), p = this.pointers;
    var spread = function () { return Math.hypot(p[ids[0]][0] - p[ids[1]][0], p[ids[0]][1] - p[ids[1]][1]); };
    var mid = function () { return [(p[ids[0]][0] + p[ids[1]][0]) / 2, (p[ids[0]][1] + p[ids[1]][1]) / 2]; };
    var d0 = spread(), m0 = mid(), f0 = Object.assign({}, this.camera || this.frame);
    var ctm = this.svg.getScreenCTM(), perPx = ctm && ctm.a ? 1 / ctm.a : this.pixel(f0);
    this.pinching = true;
    var move = function (ev) {
      if (!(ev.pointerId in p) || !(ids[0] in p) || !(ids[1] in p)) return;
      p[ev.pointerId] = [ev.clientX, ev.clientY];
      var d = spread(), m = mid();
      if (!(d > 0)) return;
      var factor = d0 / d, dx = (m[0] - m0[0]) * perPx * factor, dy = (m[1] - m0[1]) * perPx * factor;
      var c = [f0.x + f0.w / 2 - dx, f0.y + f0.h / 2 + (self.state.yDown ? -dy : dy)];
      self.camera = { x: c[0] - f0.w * factor / 2, y: c[1] - f0.h * factor / 2, w: f0.w * factor, h: f0.h * factor };
      self.draw();
    };
    var up = function (ev) {
      if (ids.indexOf(String(ev.pointerId)) < 0) return;
      self.svg.removeEventListener("pointermove", move);
      self.svg.removeEventListener("pointerup", up);
      self.svg.removeEventListener("pointercancel", up);
    };
    this.svg.addEventListener("pointermove", move);
    this.svg.addEventListener("pointerup", up);
    this.svg.addEventListener("pointercancel", up);
  };

  /* A finger or button is up (or cancelled): forget it, and when none is left the pinch is
   * over. Listened for on the document, so that it runs after the gesture's own handlers. */
  P.liftPointer = function (e) {
    if (!(e.pointerId in this.pointers)) return;
    delete this.pointers[e.pointerId];
    if (!Object.keys(this.pointers).length) this.pinching = false;
  };

  /* ---------------------------------------------------------------- keys ---- */

  P.deleteSelected = function () {
    var keys = this.selection.slice(), self = this;
    if (!keys.length || this.state.points.length <= 2) return; // the last two keys stay
    this.select([]); // first: the redraw must not read the deleted keys' values
    var done = this.change(function (st) { S.removeKeys(st, keys); }, { say: keys.length === 1 ? "deleted key " + keys[0] : "deleted " + keys.length + " keys" });
    if (!done) this.select(keys);
    self.refreshSelection();
  };

  P.onKey = function (e) {
    var tag = (e.target.tagName || "").toLowerCase();
    // in a text field, Ctrl+Z and the arrows belong to the field (its own undo), not the curve
    if (tag === "input" || tag === "textarea" || tag === "select") return;
    var mod = e.ctrlKey || e.metaKey;
    if (mod && (e.key === "z" || e.key === "Z")) { e.preventDefault(); if (e.shiftKey) this.redo(); else this.undo(); return; }
    if (mod && (e.key === "y" || e.key === "Y")) { e.preventDefault(); this.redo(); return; }
    var i = this.selected, n = this.state.points.length, onKey = this.keyNodes && this.keyNodes.indexOf(e.target) >= 0;
    if (e.key === "Escape" && this.selection.length) { // the choice goes; the focus stays where it was
      e.preventDefault();
      var at = this.keyNodes ? this.keyNodes.indexOf(e.target) : -1;
      this.select([]);
      this.refreshSelection();
      if (at >= 0) this.focusKey(at);
      this.say("no key chosen");
      return;
    }
    if (onKey && (e.key === "Insert" || e.key === "+")) { e.preventDefault(); this.addKeyAfter(this.keyNodes.indexOf(e.target)); return; }
    if (onKey && e.key === " ") { // Space adds the focused key to the choice, or takes it out
      e.preventDefault();
      var k = this.keyNodes.indexOf(e.target), chosen = this.selection.indexOf(k) >= 0;
      var keep = this.selection.filter(function (j) { return j !== k; });
      this.select(chosen ? keep : keep.concat([k]), chosen ? (keep.length ? keep[keep.length - 1] : -1) : k);
      this.refreshSelection();
      this.focusKey(k);
      this.say((chosen ? "key " + k + " left out; " : "key " + k + " chosen; ") + this.selection.length + " chosen");
      return;
    }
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
      // with Shift the choice grows to the key reached (a keyboard multi-select), else it moves there
      this.select(e.shiftKey ? this.selection.concat([from, to]).filter(function (j, k, all) { return all.indexOf(j) === k; }) : [to], to);
      this.refreshSelection();
      this.focusKey(to);
      this.say(this.describeKey(to) + (this.selection.length > 1 ? "; " + this.selection.length + " chosen" : ""));
      return;
    }
    // with "snap to grid" an arrow moves by a grid step (ten with Shift) and lands on the grid
    var snapping = this.state.show.snap, step = (e.shiftKey ? 10 : 1) * (snapping ? this.gridStep() : 1), dx = 0, dy = 0;
    if (e.key === "ArrowLeft") dx = -step; else if (e.key === "ArrowRight") dx = step;
    else if (e.key === "ArrowUp") dy = -step; else if (e.key === "ArrowDown") dy = step;
    if (!this.state.yDown) dy = -dy; // on screen, up is up
    if ((dx || dy) && this.selection.length) {
      e.preventDefault();
      var keys = this.selection.slice();
      var self = this;
      this.change(function (st) {
        keys.forEach(function (k) {
          var p = st.points[k], moved = [p[0] + dx].concat(p.length > 1 ? [p[1] + dy] : []);
          if (snapping) moved = self.snap(moved);
          st.points[k] = moved.concat(p.slice(moved.length));
        });
      },
        { say: (keys.length === 1 ? "key " + keys[0] : keys.length + " keys") + " moved" });
      this.focusKey(i);
    }
  };

  P.focusKey = function (i) {
    if (this.keyNodes && !this.keyNodes[i] && i >= 0 && i < this.state.points.length) { this.select([i]); this.draw(); }
    var dot = this.keyNodes && this.keyNodes[i];
    if (dot) { this.keyNodes.forEach(function (c, k) { if (c) c.setAttribute("tabindex", k === i ? "0" : "-1"); }); dot.focus(); }
  };
})(globalThis);
