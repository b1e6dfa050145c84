// Unit tests of the explorer's text in and out (tcbviz/site/explorer/keyio.js) under node.
// Oracles: keyfile.py's grammar and messages as tests/data/keyfile_cases.json holds them for
// both readers (that file is written from the Python reader's answers and checked against it
// by tests/core), hand-written tables, and the property that copy gives what paste takes.
"use strict";
const test = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const path = require("node:path");

const EXPLORER = path.join(__dirname, "../../../tcbviz/site/explorer");
const TCB = require(path.join(EXPLORER, "tcb.js"));
const S = require(path.join(EXPLORER, "state.js"));
const K = require(path.join(EXPLORER, "keyio.js"));

test("the number grammar is ASCII decimals only", () => {
  for (const ok of ["1", "-2.5", "+.5", "1e-3", " 7 ", "3.", "1E+300"]) assert.ok(K.NUMBER.test(ok), ok);
  for (const bad of ["", "nan", "inf", "0x10", "1,5", "١", "1e", "--1", "1_000"]) assert.ok(!K.NUMBER.test(bad), bad);
});

test("a CSV key file with a header, a BOM and CRLF lines reads as TCBSpline takes it", () => {
  const keys = K.readKeyFile("keys.csv", "\ufefft,x,y,tension\r\n0,0,0,0.5\r\n1,2,1,0\r\n3,4,0,-0.5\r\n");
  assert.deepEqual(keys.points, [[0, 0], [2, 1], [4, 0]]);
  assert.deepEqual(keys.times, [0, 1, 3]);
  assert.deepEqual(keys.tension, [0.5, 0, -0.5]);
});

test("an unknown suffix and bad JSON get the CLI's messages", () => {
  assert.throws(() => K.readKeyFile("keys.txt", "1,2"), /keys\.txt: unknown kind of key file '\.txt'; use \.csv or \.json/);
  assert.throws(() => K.readKeyFile("keys.json", "{"), /keys\.json: not valid JSON: /);
});

test("the shared key-file cases give the Python reader's answers and messages", () => {
  // as the explorer shows them: a CSV error after the file's name, a JSON one from TCB.build
  const cases = JSON.parse(fs.readFileSync(path.join(__dirname, "../../data/keyfile_cases.json"), "utf8"));
  const read = (name, text) => {
    try { return { keys: TCB.build(K.readKeyFile(name, text)) }; } catch (e) { return { error: e.message }; }
  };
  for (const c of cases.csv) {
    const got = read("k.csv", "t,x\n0,0\n1," + c.cell + "\n");
    if ("error" in c) assert.equal(got.error, "k.csv " + c.error, c.cell);
    else assert.equal(got.keys.points[1][0], c.value, c.cell);
  }
  for (const c of cases.csv_files) {
    const got = read("k.csv", c.text);
    if ("error" in c) assert.equal(got.error, "k.csv " + c.error, c.about);
    else assert.deepEqual(got.keys.points, c.points, c.about);
  }
  for (const c of cases.json) {
    const got = read("k.json", c.text);
    if ("error" in c) assert.ok(got.error === c.error || got.error === "k.json: " + c.error, c.text + " -> " + got.error);
    else if ("error_prefix" in c) assert.ok(got.error.startsWith("k.json: " + c.error_prefix), c.text + " -> " + got.error);
    else assert.deepEqual(got.keys.points, c.points, c.text);
  }
  assert.ok(cases.csv.length + cases.json.length + cases.csv_files.length > 20);
});

test("the table copied is what a paste reads back, closed curves included", () => {
  const st = S.defaultState();
  S.setDial(st, "tension", 0.25, [2]);
  const back = K.readPaste(K.tableText(st), st);
  assert.deepEqual(back.points, st.points);
  assert.deepEqual(back.times, st.times);
  assert.deepEqual(back.tension, st.tension);
  const closed = S.defaultState();
  closed.ends = "closed";
  const text = K.tableText(closed);
  assert.equal(text.trim().split("\n").length, 1 + 6 + 1); // header, keys, the row back to key 0
});

test("a paste without a header takes the table's columns, and its line numbers are the pasted ones", () => {
  const st = S.defaultState();
  const keys = K.readPaste("0\t0\t0\n1\t1\t1\n2\t0\t2\n", st);
  assert.deepEqual(keys.points, [[0, 0], [1, 1], [2, 0]]);
  assert.throws(() => K.readPaste("0\t0\t0\n1\tx\t1\n", st), / line 2:/);
});

test("a closed curve needs its closing time: the CLI's message", () => {
  assert.throws(() => K.closeLoop({ points: [[0, 0], [1, 0], [1, 1]], times: [0, 1, 2] }, "loop.csv"),
    /loop\.csv: a closed curve needs one time more than its 3 keys/);
  const repeated = K.closeLoop({ points: [[0, 0], [1, 0], [1, 1], [0, 0]], times: [0, 1, 2, 3] }, "loop.csv");
  assert.deepEqual(repeated.points, [[0, 0], [1, 0], [1, 1]]);
});

test("a link's state: none, unreadable, not JSON, or the state", () => {
  assert.equal(K.hashState(""), null);
  assert.equal(K.hashState("#"), null);
  assert.match(K.hashState("#%E0%A4%A").error, /not readable/);
  assert.match(K.hashState("#{nope").error, /not JSON/);
  assert.deepEqual(K.hashState("#" + encodeURIComponent('{"rule":"span"}')).given, { rule: "span" });
});

test("the snippets carry the state's numbers and Python's spelling of booleans", () => {
  const st = S.defaultState();
  const py = K.pythonSnippet(st);
  assert.match(py, /match_speed=False/);
  assert.match(py, /times=\[0,1,2,3,4,5\]/);
  assert.match(K.javascriptSnippet(st), /matchSpeed: false/);
});

test("a paste may be a bare JSON list of points or cells separated by spaces", () => {
  const st = S.defaultState();
  assert.deepEqual(K.readPaste("[[0, 0], [1, 2], [3, 1]]", st).points, [[0, 0], [1, 2], [3, 1]]);
  assert.deepEqual(K.readPaste(" 0  0\n1 2 \n3   1\n", st).points, [[0, 0], [1, 2], [3, 1]]);
});

test("a block of numbers is read cell by cell; a header or a key file is not a block", () => {
  assert.deepEqual(K.readBlock("1\t2\n3\t4\n"), [[1, 2], [3, 4]]);
  assert.deepEqual(K.readBlock("1,2\n3 4"), [[1, 2], [3, 4]]);
  assert.equal(K.readBlock("x\ty\n1\t2"), null);
  assert.equal(K.readBlock('{"points": [[0, 0]]}'), null);
});
