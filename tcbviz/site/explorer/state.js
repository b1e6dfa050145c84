/* The explorer's state, the first of its three parts (state.js, keyio.js, explorer.js).
 *
 * A state is a plain JSON object: the keys (points, times, and τ, γ, β per key), the global
 * dials they follow, the rule, the end condition and the view options. It is what the URL
 * hash carries and what data-state shows. This file knows how to check one (TCBSpline's
 * checks, through TCB.build), how to edit one key at a time, and how to undo; it draws
 * nothing and reads no file. Classic script, no dependencies beyond tcb.js: window.tcbviz.state
 * (or module.exports under node, for its unit tests).
 */
(function (root) {
  "use strict";
  var ns = root.tcbviz || {};
  var TCB = ns.TCB || require("./tcb.js");
  var DIALS = ["tension", "continuity", "bias"];
  var NOTE_KEYS = [[14, 256], [14, 86], [142, 86], [142, 256], [270, 256], [270, 86]];
  var SHOW = ["handles", "ghost", "allRules", "beads", "phantoms", "vectors", "comb", "grid", "snap", "graph"];
  var FIELDS = ["points", "times", "tension", "continuity", "bias", "dials", "own", "rule", "ends", "matchSpeed",
    "match_speed", "yDown", "constantSpeed", "show", "compare"];
  var HISTORY = 200; // undo steps kept: the oldest go first

  function clone(x) { return JSON.parse(JSON.stringify(x)); }

  /* A state's copy for one edit: the per-key arrays are copied, the rest shared until changed. */
  function copy(st) {
    var out = {};
    Object.keys(st).forEach(function (k) { out[k] = st[k]; });
    out.points = st.points.map(function (p) { return p.slice(); });
    out.times = st.times.slice();
    out.own = {};
    DIALS.forEach(function (d) { out[d] = st[d].slice(); out.own[d] = st.own[d].slice(); });
    out.dials = Object.assign({}, st.dials);
    out.show = Object.assign({}, st.show);
    if (Array.isArray(st.ends)) out.ends = st.ends.map(function (v) { return v.slice(); });
    return out;
  }

  function repeat(v, n) { var out = []; for (var i = 0; i < n; i++) out.push(v); return out; }

  function defaultState() {
    var n = NOTE_KEYS.length;
    return {
      points: NOTE_KEYS.map(function (p) { return p.slice(); }),
      times: [0, 1, 2, 3, 4, 5],
      tension: repeat(0, n), continuity: repeat(0, n), bias: repeat(0, n),
      dials: { tension: 0, continuity: 0, bias: 0 },
      own: { tension: repeat(false, n), continuity: repeat(false, n), bias: repeat(false, n) },
      rule: "eberly", ends: "duplicate", matchSpeed: false, yDown: false, constantSpeed: false,
      show: { handles: true, ghost: false, allRules: false, beads: false, phantoms: false, vectors: false, comb: false,
        grid: false, snap: false, graph: true },
      compare: null,
    };
  }

  /* The key times TCBSpline takes: with a closed curve, one more, when the loop closes. The
   * state keeps that closing time (times has n + 1 entries); an older link with n times gets
   * a closing step equal to the mean step. */
  function fullTimes(state) {
    var t = state.times, n = state.points.length;
    if (state.ends !== "closed" || t.length !== n) return t.slice();
    return t.concat([t[n - 1] + (t[n - 1] - t[0]) / Math.max(1, n - 1)]);
  }

  /* The value most keys have (the first of the most common): the global dial of a curve whose
   * per-key values came from a file, so that only the keys that differ show as overrides. */
  function commonest(values) {
    var counts = new Map(), best = values[0], most = 0;
    for (var i = 0; i < values.length; i++) {
      var c = (counts.get(values[i]) || 0) + 1;
      counts.set(values[i], c);
      if (c > most) { most = c; best = values[i]; }
    }
    return best;
  }

  function checkFlag(given, k) {
    if (typeof given !== "boolean") throw new Error(k + " must be true or false");
    return given;
  }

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
    var st = copy(base);
    if ("points" in given) {
      st.points = given.points;
      if (!("times" in given)) st.times = null;
      DIALS.forEach(function (k) { if (!(k in given)) st[k] = 0; });
    }
    ["times", "tension", "continuity", "bias", "rule", "ends"].forEach(function (k) { if (k in given) st[k] = given[k]; });
    if ("match_speed" in given) st.matchSpeed = given.match_speed;
    if ("matchSpeed" in given) st.matchSpeed = given.matchSpeed;
    ["yDown", "constantSpeed"].forEach(function (k) { if (k in given) st[k] = checkFlag(given[k], k); });
    if ("show" in given) {
      var show = given.show;
      if (show === null || typeof show !== "object" || Array.isArray(show)) throw new Error("show must be an object of " + SHOW.join(", "));
      Object.keys(show).forEach(function (k) {
        if (SHOW.indexOf(k) < 0) throw new Error("show." + k + " is not one of " + SHOW.join(", "));
        st.show[k] = checkFlag(show[k], "show." + k);
      });
    }
    // an older closed link gives n times (no closing one): the closing step is the mean step
    if (st.ends === "closed" && Array.isArray(st.times) && Array.isArray(st.points) && st.times.length === st.points.length &&
        st.times.length > 1 && st.times.every(function (t) { return typeof t === "number" && isFinite(t); })) {
      st.times = fullTimes(st);
    }
    // TCBSpline's own checks, with its messages; then the dials as lists, one per key
    var spline = TCB.build({ points: st.points, times: st.times === null ? undefined : st.times, tension: st.tension,
      continuity: st.continuity, bias: st.bias, rule: st.rule, ends: st.ends, matchSpeed: st.matchSpeed });
    var n = spline.points.length;
    st.points = spline.points.map(function (p) { return p.slice(); });
    st.times = spline.times.slice();
    st.tension = spline.tension.slice(); st.continuity = spline.continuity.slice(); st.bias = spline.bias.slice();
    // the global dials and which keys override them: given, or read off the per-key values
    var dials = given.dials === undefined ? null : given.dials;
    if (dials !== null && (typeof dials !== "object" || Array.isArray(dials))) throw new Error("dials must be an object of tension, continuity, bias");
    st.dials = {};
    st.own = {};
    DIALS.forEach(function (d) {
      var values = st[d], g = dials && d in dials ? dials[d] : ("points" in given || d in given ? commonest(values) : base.dials[d]);
      if (typeof g !== "number" || !(g >= -1 && g <= 1)) throw new Error("dials." + d + " must be a number in [-1, 1]; got " + TCB.pyRepr(g));
      st.dials[d] = g;
      var own = given.own && Array.isArray(given.own[d]) && given.own[d].length === n ? given.own[d]
        : !("points" in given) && !(d in given) && base.own && base.own[d].length === n ? base.own[d] : null;
      st.own[d] = values.map(function (v, i) { return own ? own[i] === true || v !== g : v !== g; });
    });
    if (given.compare !== undefined && given.compare !== null) st.compare = normalise(given.compare, defaultState());
    if (st.compare) delete st.compare.compare;
    return st;
  }

  /* What TCB.build takes for a state (times with the closing one). */
  function options(state, rule) {
    return { points: state.points, times: fullTimes(state), tension: state.tension, continuity: state.continuity,
      bias: state.bias, rule: rule || state.rule, ends: state.ends, matchSpeed: state.matchSpeed };
  }

  /* ---- edits: each takes a copy (copy()) and changes it in place ---- */

  /* Insert key ``p`` before index ``i`` at time ``t``, following the global dials. */
  function insertKey(st, i, p, t) {
    var closed = st.ends === "closed";
    if (closed && st.times.length === st.points.length) st.times = fullTimes(st);
    st.points.splice(i, 0, p);
    st.times.splice(i, 0, t);
    DIALS.forEach(function (d) { st[d].splice(i, 0, st.dials[d]); st.own[d].splice(i, 0, false); });
  }

  /* Remove the keys at ``indices`` (the last two stay); returns how many went. */
  function removeKeys(st, indices) {
    var sorted = indices.slice().sort(function (a, b) { return b - a; }), gone = 0;
    sorted.forEach(function (i) {
      if (st.points.length <= 2 || i < 0 || i >= st.points.length) return;
      st.points.splice(i, 1);
      st.times.splice(i, 1);
      DIALS.forEach(function (d) { st[d].splice(i, 1); st.own[d].splice(i, 1); });
      gone++;
    });
    return gone;
  }

  /* Set dial ``d`` of the keys ``indices`` (their own values: overrides), or with null every
   * key that follows the global dial, and the dial itself. */
  function setDial(st, d, value, indices) {
    if (indices === null) {
      st.dials[d] = value;
      for (var i = 0; i < st.points.length; i++) if (!st.own[d][i]) st[d][i] = value;
    } else {
      indices.forEach(function (k) { st[d][k] = value; st.own[d][k] = true; });
    }
  }

  /* Let keys ``indices`` (or all, with null) follow the global dials again. */
  function clearOverrides(st, indices) {
    DIALS.forEach(function (d) {
      for (var i = 0; i < st.points.length; i++) {
        if (indices === null || indices.indexOf(i) >= 0) { st[d][i] = st.dials[d]; st.own[d][i] = false; }
      }
    });
  }

  /* A block of numbers written into the table from row ``row`` on, its columns ``columns``
   * (x, y, z, t, Δt or a dial, the table's order from the cell pasted into), as a
   * spreadsheet pastes: rows past the last key add keys, a step after the last time unless
   * the block gives their times. */
  function pasteCells(st, row, columns, block) {
    block.forEach(function (cells, j) {
      var r = row + j, n = st.points.length;
      if (r >= n) {
        var times = fullTimes(st), step = n > 1 ? (times[n - 1] - times[0]) / (n - 1) : 1;
        insertKey(st, n, st.points[n - 1].slice(), times[n - 1] + step);
        r = n;
      }
      cells.forEach(function (v, k) {
        var col = columns[k], c = ["x", "y", "z"].indexOf(col);
        if (col === undefined) throw new Error("the pasted block has " + cells.length + " columns; from this cell the table has " + columns.length);
        if (c >= 0) st.points[r][c] = v;
        else if (col === "t") { st.times = fullTimes(st); st.times[r] = v; }
        else if (col === "Δt") setDuration(st, r, v);
        else setDial(st, col, v, [r]);
      });
    });
  }

  /* Set the duration of segment ``i`` (t[i+1] - t[i]): the later keys keep their own steps. */
  function setDuration(st, i, duration) {
    var times = fullTimes(st), shift = times[i] + duration - times[i + 1];
    for (var k = i + 1; k < times.length; k++) times[k] += shift;
    st.times = times;
  }

  /* The keys whose points alone differ between states ``a`` and ``b`` (an undone drag), or
   * null when anything else does (then the whole curve is drawn again). Points, times and
   * the per-key arrays are compared value by value; every other field must be the same
   * object or equal as JSON. */
  function movedKeys(a, b) {
    var n = a.points.length;
    if (b.points.length !== n || a.times.length !== b.times.length) return null;
    for (var i = 0; i < a.times.length; i++) if (a.times[i] !== b.times[i]) return null;
    var same = DIALS.every(function (d) {
      return a[d].every(function (v, k) { return v === b[d][k] && a.own[d][k] === b.own[d][k]; });
    });
    if (!same) return null;
    var rest = Object.keys(a).concat(Object.keys(b)).filter(function (k) {
      return ["points", "times", "own"].indexOf(k) < 0 && DIALS.indexOf(k) < 0;
    });
    for (var r = 0; r < rest.length; r++) {
      var k = rest[r];
      if (a[k] !== b[k] && JSON.stringify(a[k]) !== JSON.stringify(b[k])) return null;
    }
    var moved = [];
    for (var j = 0; j < n; j++) {
      var p = a.points[j], q = b.points[j];
      if (p.length !== q.length) return null;
      if (p.some(function (x, c) { return x !== q[c]; })) moved.push(j);
    }
    return moved;
  }

  /* ---- undo: a bounded history of whole states ---- */

  function History(limit) { this.limit = limit || HISTORY; this.past = []; this.future = []; }
  History.prototype.push = function (state) {
    this.past.push(state);
    if (this.past.length > this.limit) this.past.shift();
    this.future = [];
  };
  History.prototype.undo = function (current) {
    if (!this.past.length) return null;
    this.future.push(current);
    return this.past.pop();
  };
  History.prototype.redo = function (current) {
    if (!this.future.length) return null;
    this.past.push(current);
    if (this.past.length > this.limit) this.past.shift();
    return this.future.pop();
  };

  var api = { DIALS: DIALS, SHOW: SHOW, FIELDS: FIELDS, HISTORY: HISTORY, NOTE_KEYS: NOTE_KEYS, clone: clone,
    copy: copy, defaultState: defaultState, fullTimes: fullTimes, normalise: normalise, options: options,
    insertKey: insertKey, removeKeys: removeKeys, setDial: setDial, clearOverrides: clearOverrides,
    setDuration: setDuration, pasteCells: pasteCells, movedKeys: movedKeys, History: History };
  if (typeof module !== "undefined" && module.exports) module.exports = api;
  else ns.state = api;
})(globalThis);
