// Unit tests of the explorer's state (tcbviz/site/explorer/state.js) under node's own runner.
// Oracles: hand-derived values (the note's six keys, a bounded history's arithmetic) and
// properties (an edit copies, undo then redo is the identity).
"use strict";
const test = require("node:test");
const assert = require("node:assert/strict");
const path = require("node:path");

const S = require(path.join(__dirname, "../../../tcbviz/site/explorer/state.js"));

test("the default state is the note's six keys at times 0..5, every dial 0", () => {
  const st = S.defaultState();
  assert.deepEqual(st.points, [[14, 256], [14, 86], [142, 86], [142, 256], [270, 256], [270, 86]]);
  assert.deepEqual(st.times, [0, 1, 2, 3, 4, 5]);
  for (const d of S.DIALS) {
    assert.deepEqual(st[d], [0, 0, 0, 0, 0, 0]);
    assert.equal(st.dials[d], 0);
  }
  assert.equal(st.rule, "eberly");
});

test("a copy shares nothing that an edit changes", () => {
  const st = S.defaultState();
  const edited = S.copy(st);
  S.insertKey(edited, 1, [50, 50], 0.5);
  S.setDial(edited, "tension", 0.5, [0]);
  assert.equal(st.points.length, 6);
  assert.equal(st.tension[0], 0);
  assert.equal(st.own.tension[0], false);
  assert.equal(edited.points.length, 7);
});

test("an inserted key follows the global dials and is not an override", () => {
  const st = S.copy(S.defaultState());
  S.setDial(st, "continuity", -0.25, null);
  S.insertKey(st, 2, [78, 86], 1.5);
  assert.deepEqual(st.points[2], [78, 86]);
  assert.equal(st.times[2], 1.5);
  assert.equal(st.continuity[2], -0.25);
  assert.equal(st.own.continuity[2], false);
});

test("the global dial leaves overrides alone; clearing an override restores it", () => {
  const st = S.copy(S.defaultState());
  S.setDial(st, "bias", 0.75, [3]);
  S.setDial(st, "bias", -0.5, null);
  assert.deepEqual(st.bias, [-0.5, -0.5, -0.5, 0.75, -0.5, -0.5]);
  S.clearOverrides(st, [3]);
  assert.equal(st.bias[3], -0.5);
  assert.equal(st.own.bias[3], false);
});

test("removing keys keeps two, and skips indices out of range", () => {
  const st = S.copy(S.defaultState());
  assert.equal(S.removeKeys(st, [0, 9, -1]), 1);
  assert.equal(st.points.length, 5);
  assert.equal(S.removeKeys(st, [0, 1, 2, 3, 4]), 3);
  assert.equal(st.points.length, 2);
});

test("a closed curve keeps its closing time: n + 1 times, the mean step added for an old link", () => {
  const st = S.defaultState();
  st.ends = "closed";
  assert.deepEqual(S.fullTimes(st), [0, 1, 2, 3, 4, 5, 6]);
  st.times = [0, 2, 3, 4, 5, 10];
  assert.deepEqual(S.fullTimes(st), [0, 2, 3, 4, 5, 10, 12]);
});

test("setting a segment's duration shifts the later keys and keeps their steps", () => {
  const st = S.copy(S.defaultState());
  S.setDuration(st, 1, 3);
  assert.deepEqual(st.times, [0, 1, 4, 5, 6, 7]);
});

test("the history is bounded, and undo then redo gives the state back", () => {
  const h = new S.History(3);
  for (let k = 0; k < 5; k++) h.push(k);
  assert.deepEqual(h.past, [2, 3, 4]);
  assert.equal(h.undo(5), 4);
  assert.equal(h.undo(4), 3);
  assert.equal(h.redo(3), 4);
  assert.equal(h.redo(4), 5);
  assert.equal(h.redo(5), null);
  h.push(6);
  assert.deepEqual(h.future, []);
  assert.equal(new S.History().limit, S.HISTORY);
});

test("normalise refuses a dial outside [-1, 1] with the dial's name and value", () => {
  const given = S.clone(S.defaultState());
  given.dials.tension = 1.5;
  assert.throws(() => S.normalise(given, S.defaultState()), /dials\.tension must be a number in \[-1, 1\]; got 1\.5/);
});

test("options are what TCB.build takes: the state's keys, the closing time, the rule asked for", () => {
  const st = S.defaultState();
  const o = S.options(st, "span");
  assert.equal(o.rule, "span");
  assert.equal(o.points, st.points);
  assert.deepEqual(o.times, st.times);
  assert.equal(o.matchSpeed, false);
});

test("movedKeys names the keys whose points alone changed, and null for any other change", () => {
  const st = S.defaultState();
  const dragged = S.copy(st);
  dragged.points[2] = [150, 90];
  dragged.points[4] = [271, 256];
  assert.deepEqual(S.movedKeys(st, dragged), [2, 4]);
  assert.deepEqual(S.movedKeys(dragged, st), [2, 4]);
  assert.deepEqual(S.movedKeys(st, S.copy(st)), []);
  const timed = S.copy(dragged);
  timed.times[3] = 3.5;
  assert.equal(S.movedKeys(dragged, timed), null);
  const dialled = S.copy(dragged);
  S.setDial(dialled, "bias", 0.3, [1]);
  assert.equal(S.movedKeys(dragged, dialled), null);
  const ruled = S.copy(dragged);
  ruled.rule = "span";
  assert.equal(S.movedKeys(dragged, ruled), null);
  const added = S.copy(dragged);
  S.insertKey(added, 1, [0, 0], 0.5);
  assert.equal(S.movedKeys(dragged, added), null);
  const shown = S.copy(dragged);
  shown.show.grid = !shown.show.grid;
  assert.equal(S.movedKeys(dragged, shown), null);
});

test("a block pasted from a cell writes from there and adds keys past the end", () => {
  // hand-derived: from key 4's y, rows (y, t) = (200, 4.5) and (150, 6); then from key 5's x,
  // rows 1 and 2: the second is a new key a mean step (6 / 5) after the last time
  const st = S.copy(S.defaultState());
  S.pasteCells(st, 4, ["y", "t", "Δt", "tension"], [[200, 4.5], [150, 6]]);
  assert.deepEqual(st.points.slice(4), [[270, 200], [270, 150]]);
  assert.deepEqual(st.times, [0, 1, 2, 3, 4.5, 6]);
  S.pasteCells(st, 5, ["x", "y"], [[1], [2]]);
  assert.equal(st.points.length, 7);
  assert.deepEqual(st.points[6], [2, 150]);
  assert.equal(st.times[6], 6 + 6 / 5);
  assert.equal(st.tension[6], st.dials.tension);
  assert.throws(() => S.pasteCells(st, 0, ["bias"], [[0.1, 0.2]]), /the pasted block has 2 columns; from this cell the table has 1/);
});

test("an older closed link with one time per key gets a closing step equal to the mean step", () => {
  const st = S.normalise({ points: [[0, 0], [10, 0], [10, 10], [0, 10]], times: [0, 1, 3, 4], ends: "closed" }, S.defaultState());
  assert.deepEqual(st.times, [0, 1, 3, 4, 4 + 4 / 3]);
});
