/* The explorer's files, the second of its three parts (state.js, keyio.js, explorer.js).
 *
 * Reading and writing what leaves or enters the page as text: the key files `tcbviz plot`
 * reads (keyfile.py's grammar, with its messages; tests/data/keyfile_cases.json holds both
 * readers to the same table), a block pasted from a spreadsheet, the table copied back, and
 * the Python and JavaScript that rebuild the curve. Pure functions of text and state; it
 * draws nothing. Classic script: window.tcbviz.keyio (or module.exports under node, for its
 * unit tests).
 */
(function (root) {
  "use strict";
  var ns = root.tcbviz || {};
  var TCB = ns.TCB || require("./tcb.js");
  var S = ns.state || require("./state.js");


  /* The key file `tcbviz plot` reads (JSON, with TCBSpline's names). */
  function keyFile(state) {
    var doc = { points: state.points, times: S.fullTimes(state), tension: state.tension, continuity: state.continuity,
      bias: state.bias, rule: state.rule, ends: state.ends, match_speed: state.matchSpeed };
    return JSON.stringify(doc, null, 1);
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
        var cell = r.cells[i], shown = pyStr(cell.replace(/^[ \t]+|[ \t]+$/g, "").slice(0, 40));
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
    try { doc = JSON.parse(text); } catch (e) { throw new Error(name + ": not valid JSON: " + e.message, { cause: e }); }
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


  /* ---- the table of keys as text: copy gives what paste takes ---- */

  /* The table's columns for a state: x, y (z), t, and the dials. */
  function tableColumns(state) {
    return ["x", "y", "z"].slice(0, state.points[0].length).concat(["t"], S.DIALS);
  }

  /* The keys as tab-separated rows with a header (what a spreadsheet pastes and copies), every
   * number as Python prints it; a closed curve ends with the row that returns to key 0. */
  function tableText(state) {
    var cols = tableColumns(state), times = S.fullTimes(state);
    var rows = [cols.join("\t")];
    var row = function (i, t) {
      return state.points[i].map(TCB.pyFloat).concat([TCB.pyFloat(t)],
        S.DIALS.map(function (d) { return TCB.pyFloat(state[d][i]); })).join("\t");
    };
    for (var i = 0; i < state.points.length; i++) rows.push(row(i, times[i]));
    if (state.ends === "closed") rows.push(row(0, times[state.points.length]));
    return rows.join("\n") + "\n";
  }

  function quoteCell(cell) { return /[",\r\n]/.test(cell) ? '"' + cell.replace(/"/g, '""') + '"' : cell; }

  /* A block pasted into the table: a key file's JSON, or rows of cells separated by tabs (a
   * spreadsheet) or commas (a CSV key file). Without a header row, the cells are read in the
   * table's own column order. Returns TCB.build options; throws the CLI's messages. */
  function readPaste(text, state) {
    var trimmed = text.replace(/^\ufeff/, "").trim();
    if (!trimmed) throw new Error("pasted text: empty");
    if (trimmed[0] === "{") return readJson("pasted text", trimmed);
    if (trimmed[0] === "[") return readJson("pasted text", '{"points": ' + trimmed + "}"); // a bare list of points
    var lines = trimmed.split(/\r\n|\r|\n/);
    var spaced = lines[0].indexOf("\t") < 0 && lines[0].indexOf(",") < 0 && /\S\s+\S/.test(lines[0].trim());
    var csv = lines[0].indexOf("\t") >= 0 ? lines.map(function (line) {
      return line.split("\t").map(quoteCell).join(",");
    }) : spaced ? lines.map(function (line) { return line.trim().split(/\s+/).join(","); }) : lines;
    var first = csvRecords(csv[0])[0].cells.map(function (c) { return c.trim(); });
    if (first.some(function (c) { return NUMBER.test(c); })) { // a header has no number
      var cols = tableColumns(state);
      if (first.length < cols.length) cols = cols.filter(function (c) { return c !== "z"; }).slice(0, Math.max(first.length, 2));
      if (first.length === 3 && cols.indexOf("t") < 0) cols = ["x", "y", "t"];
      csv = [cols.slice(0, first.length).join(",")].concat(csv);
      try { return readCsv("pasted text", csv.join("\n")); } catch (e) { // the lines as pasted, without our header
        throw new Error(e.message.replace(/ line (\d+):/, function (m, k) { return " line " + (Number(k) - 1) + ":"; }), { cause: e });
      }
    }
    return readCsv("pasted text", csv.join("\n"));
  }

  /* ---- code that rebuilds the curve ---- */

  function pythonSnippet(state) {
    var py = function (v) { return JSON.stringify(v).replace(/true/g, "True").replace(/false/g, "False"); };
    return "from tcbviz import TCBSpline\n\nspline = TCBSpline(\n    " + py(state.points) +
      ",\n    times=" + py(S.fullTimes(state)) + ",\n    tension=" + py(state.tension) + ",\n    continuity=" +
      py(state.continuity) + ",\n    bias=" + py(state.bias) + ",\n    rule=" + py(state.rule) + ",\n    ends=" +
      py(state.ends) + ",\n    match_speed=" + py(state.matchSpeed) + ",\n)\n";
  }

  /* The same curve through tcb.js (under node: const TCB = require("./tcb.js"), its parts beside it). */
  function javascriptSnippet(state) {
    var o = S.options(state);
    return "// tcb.js with its parts tcb-repr.js and tcb-length.js beside it; under node:\n" +
      "// const TCB = require(\"./tcb.js\"); in a page, load the three (the parts first): tcbviz.TCB\n" +
      "const spline = TCB.build({\n  points: " + JSON.stringify(o.points) + ",\n  times: " + JSON.stringify(o.times) +
      ",\n  tension: " + JSON.stringify(o.tension) + ",\n  continuity: " + JSON.stringify(o.continuity) +
      ",\n  bias: " + JSON.stringify(o.bias) + ",\n  rule: " + JSON.stringify(o.rule) + ",\n  ends: " +
      JSON.stringify(o.ends) + ",\n  matchSpeed: " + JSON.stringify(o.matchSpeed) + ",\n});\n" +
      "const position = spline.derivative(" + JSON.stringify(o.times[0]) + ", 0); // order 0-3\n";
  }

  /* The state a link carries, or null when the URL has none; {error} when it is not one. */
  function hashState(hash) {
    var raw = hash.slice(1);
    if (!raw) return null;
    var text;
    try { text = decodeURIComponent(raw); } catch (e) { return { error: "the link's state is not readable: " + e.message }; }
    try { return { given: JSON.parse(text) }; } catch (e) { return { error: "the link's state is not JSON (" + e.message + ")" }; }
  }

  /* A block of numbers pasted into a cell: rows of cells (tabs, commas or spaces between
   * them), every cell a number; null when it is not one (a header, a key file), which then
   * replaces the keys. */
  function readBlock(text) {
    var lines = text.replace(/^\ufeff/, "").trim().split(/\r\n|\r|\n/);
    var rows = lines.map(function (line) { return line.trim().split(/\t|,|\s+/).map(function (c) { return c.trim(); }); });
    var numbers = rows.every(function (r) { return r.every(function (c) { return NUMBER.test(c); }); });
    if (!numbers || !rows.length || !rows[0][0]) return null;
    return rows.map(function (r) { return r.map(Number); });
  }

  var api = { NUMBER: NUMBER, readBlock: readBlock, readKeyFile: readKeyFile, readCsv: readCsv, readJson: readJson, closeLoop: closeLoop,
    keyFile: keyFile, tableColumns: tableColumns, tableText: tableText, readPaste: readPaste, pythonSnippet: pythonSnippet,
    javascriptSnippet: javascriptSnippet, hashState: hashState };
  if (typeof module !== "undefined" && module.exports) module.exports = api;
  else ns.keyio = api;
})(globalThis);
