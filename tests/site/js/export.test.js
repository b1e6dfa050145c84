// Unit tests of the explorer's exporters (tcbviz/site/explorer/export.js) under node.
// Oracles: hand-derived Hermite keys and Bézier points of a two-key curve (eq 1 with given
// tangents), the glTF 2.0 binary layout (magic, version, length, chunk types), and the
// formats' stated conventions; tests/site/test_explorer_export.py holds the bytes to the CLI's.
"use strict";
const test = require("node:test");
const assert = require("node:assert/strict");
const path = require("node:path");

const EXPLORER = path.join(__dirname, "../../../tcbviz/site/explorer");
const TCB = require(path.join(EXPLORER, "tcb.js"));
const X = require(path.join(EXPLORER, "export.js"));

// two keys, natural ends: the tangent at each end is the chord per unit time, (3, 3)/3 = (1, 1)
const line = () => TCB.build({ points: [[0, 0], [3, 3]], times: [0, 3] });

test("the Hermite keys of a straight two-key curve: zero outer tangents, the chord rate inside", () => {
  const keys = X.hermiteKeys(line());
  assert.deepEqual(keys.times, [0, 3]);
  assert.deepEqual(keys.values, [[0, 0], [3, 3]]);
  assert.deepEqual(keys.incoming[0], [0, 0]); // glTF's convention: no tangent before the first key
  assert.deepEqual(keys.outgoing[1], [0, 0]);
  assert.deepEqual(keys.outgoing[0], [1, 1]);
  assert.deepEqual(keys.incoming[1], [1, 1]);
});

test("Bézier points sit a third of the step along the tangents", () => {
  const [[p0, p1, p2, p3]] = X.bezier(line());
  assert.deepEqual([p0, p1, p2, p3], [[0, 0], [1, 1], [2, 2], [3, 3]]);
});

test("the key table CSV: two comment lines, the header, one row per key, Python's digits", () => {
  const text = X.keysCsv(line());
  const rows = text.trimEnd().split("\n");
  assert.match(rows[0], /^# tcbviz 0\.1\.0 TCB curve: /);
  assert.equal(rows[2], "t,x,y,in_x,in_y,out_x,out_y");
  assert.equal(rows[3], "0.0,0.0,0.0,0.0,0.0,1.0,1.0");
  assert.equal(rows[4], "3.0,3.0,3.0,1.0,1.0,0.0,0.0");
});

test("a .glb is glTF 2.0's binary layout: header, a JSON chunk, a BIN chunk", () => {
  const bytes = X.glb(line());
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  assert.equal(view.getUint32(0, true), 0x46546c67); // "glTF"
  assert.equal(view.getUint32(4, true), 2);
  assert.equal(view.getUint32(8, true), bytes.byteLength);
  const jsonLength = view.getUint32(12, true);
  assert.equal(view.getUint32(16, true), 0x4e4f534a); // "JSON"
  assert.equal(jsonLength % 4, 0);
  const doc = JSON.parse(Buffer.from(bytes.buffer, bytes.byteOffset + 20, jsonLength).toString("utf8"));
  assert.equal(doc.asset.version, "2.0");
  assert.equal(doc.animations[0].samplers[0].interpolation, "CUBICSPLINE");
  assert.equal(view.getUint32(20 + jsonLength + 4, true), 0x004e4942); // "BIN\0"
});

test("SVG refuses a 3-D curve and a bad y, with the CLI's messages", () => {
  const space = TCB.build({ points: [[0, 0, 0], [1, 1, 1]] });
  assert.throws(() => X.svg(space, "up"), (e) => e.name === "ExportError");
  assert.throws(() => X.svg(line(), "sideways"), /y must be 'up' or 'down'; got 'sideways'/);
  assert.match(X.svg(line(), "down"), /<path [^>]*d="M/);
});
