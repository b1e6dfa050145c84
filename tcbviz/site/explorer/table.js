/* The explorer's key table: rows of times, coordinates and dials, edited in place, pasted from
 * a spreadsheet, and the curve's length below it.
 *
 * Methods of the Explorer (explorer.js mixes them in); classic script, on the one
 * namespace window.tcbviz, loaded before explorer.js.
 */
(function (root) {
  "use strict";
  var ns = root.tcbviz, U = ns.view.ui;
  var S = ns.state, K = ns.keyio, TCB = ns.TCB, DIALS = ns.state.DIALS;
  var SYMBOL = U.SYMBOL, ROWS = U.ROWS, PROGRESS_FROM = U.PROGRESS_FROM, el = U.el, fmt = U.fmt;
  var P = ns.view.table = {};

  P.columns = function () {
    return ["x", "y", "z"].slice(0, this.state.points[0].length).concat(["t", "Δt"], DIALS);
  };

  P.cellValue = function (row, col) {
    var st = this.state, n = st.points.length, times = S.fullTimes(st);
    if (row >= n) return col === "t" ? times[n] : ""; // a loop's closing row: its time only
    var c = ["x", "y", "z"].indexOf(col);
    if (c >= 0) return st.points[row][c];
    if (col === "t") return times[row];
    if (col === "Δt") return row + 1 < times.length ? times[row + 1] - times[row] : "";
    return st[col][row];
  };

  P.drawTable = function () {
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

  P.cellText = function (r, c) {
    var v = this.cellValue(r, c);
    return v === "" ? "" : TCB.pyFloat(v);
  };

  /* Rows of moved keys, rewritten in place (the rest of the table stays as it is). */
  P.refreshRows = function (keys) {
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
  P.editCell = function (input) {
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
  P.markCell = function (message) {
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

  /* Keys pasted as a whole (the paste box, or a header or key file pasted anywhere): they
   * replace the curve; a refusal shows under the paste box too, where the reader looks. */
  P.pasteKeys = function (text) {
    var keys;
    try { keys = K.readPaste(text, this.state); } catch (e) { this.message.textContent = "tcbviz: error: " + e.message; this.tableError.textContent = e.message; return false; }
    this.pasteBox.value = "";
    var ok = this.importKeys(keys, "pasted text");
    if (!ok || /error/i.test(this.message.textContent)) this.tableError.textContent = this.message.textContent;
    return ok;
  };

  /* A block of numbers pasted into a cell goes in from that cell, as a spreadsheet pastes. */
  P.pasteAtCell = function (input, text) {
    var block = K.readBlock(text);
    if (!block) return this.pasteKeys(text); // a header or a key file: the keys as a whole
    var row = Number(input.dataset.row), cols = this.columns(), from = cols.indexOf(input.dataset.col);
    var ok = this.change(function (st) { S.pasteCells(st, row, cols.slice(from), block); },
      { say: "pasted " + block.length + " rows from key " + row + " " + input.dataset.col });
    this.drawTable();
    this.tableError.textContent = ok ? "" : "Error: " + this.message.textContent.replace(/^Error: /, "");
    return ok;
  };

  /* ---------------------------------------------------------------- panel ---- */

  P.lengthText = function () {
    var s = this.spline, total = s.length(), span = s.times[s.times.length - 1] - s.times[0];
    return "length " + fmt(total) + (this.state.constantSpeed ? ", played at constant speed " + fmt(total / span) : "");
  };

  /* The length label. A new curve of thousands of keys integrates every segment (0.1 s at
   * 10^4): that waits until the curve is on screen. */
  P.refreshLength = function () {
    var self = this, spline = this.spline;
    if (spline._lengths || spline.points.length <= PROGRESS_FROM) { this.lengthLabel.textContent = this.lengthText(); return; }
    this.lengthLabel.textContent = "length: measuring…";
    setTimeout(function () { if (self.spline === spline) self.lengthLabel.textContent = self.lengthText(); }, 0);
  };
})(globalThis);
