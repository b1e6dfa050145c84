"""The explorer as an editor (issue 18), in real headless Chromium: the table of keys, the
global dials and per-key overrides, zoom, pan, grid and snap, 3-D keys, loops, the phantom
keys, A/B comparison and presets, vectors and the curvature comb, the speed plot's numbers,
export, and several keys at once.

Oracles: TCBSpline for every number the page draws (tangents, positions, speeds, curvature),
ends.neighbours for the phantom keys, the figure registry for the presets, the CLI for key
files, node running the page's own JavaScript snippet, and geometry (a zoom keeps the point
under the pointer; a pan moves the view by the drag).
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess

import numpy as np
import pytest
import warm
from helpers import NOTE_KEYS, ROOT, key_file, open_page, page_state, screen_of, spline_of

from tcbviz import TCBSpline
from tcbviz.core._ends import neighbours

EXPLORER = ROOT / "tcbviz" / "site" / "explorer"


def _page_spline(page, field: str = "spline"):
    return page.evaluate(
        f"() => {{ const s = tcbviz.explorer.instances[0].{field}; "
        "return [s.incoming, s.outgoing, s.times]; }"
    )


def _assert_same_curve(page, state: dict | None = None) -> None:
    state = state or page_state(page)
    spline = spline_of(state)
    incoming, outgoing, times = _page_spline(page)
    np.testing.assert_allclose(incoming, spline.incoming, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(outgoing, spline.outgoing, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(times, spline.times)


def _open_table(page) -> None:
    page.click("summary:has-text('table of keys')")
    page.wait_for_selector(".tx-table input")


def _cell(page, row: int, col: str) -> str:
    return f".tx-table input[data-row='{row}'][data-col='{col}']"


# ---- 1. the table of keys ------------------------------------------------------------------


def test_the_table_edits_with_tab_between_cells_and_python_checks_each_cell(page):
    _open_table(page)
    assert page.input_value(_cell(page, 3, "x")) == "142.0"
    page.fill(_cell(page, 3, "tension"), "0.5")
    page.keyboard.press("Tab")  # commits the cell, and Tab goes on to the next one
    assert page.evaluate("document.activeElement.dataset.col") == "continuity"
    assert page_state(page)["tension"] == [0, 0, 0, 0.5, 0, 0]
    assert page.get_attribute(_cell(page, 3, "tension"), "class") == "tx-own"
    _assert_same_curve(page)
    # a value TCBSpline refuses: Python's message, under the table and marked on that cell
    for typed, kwargs in (("1.5", {"bias": [0, 0, 1.5, 0, 0, 0]}), ("abc", {"bias": [0, 0, "abc", 0, 0, 0]})):
        with pytest.raises((ValueError, TypeError)) as raised:
            TCBSpline(NOTE_KEYS, ends="duplicate", **kwargs)
        page.fill(_cell(page, 2, "bias"), typed)
        page.keyboard.press("Tab")
        expected = f"{type(raised.value).__name__}: {raised.value}"
        assert page.inner_text(".tx-error >> nth=0") == expected
        assert page.get_attribute(_cell(page, 2, "bias"), "aria-invalid") == "true"
        assert page.input_value(_cell(page, 2, "bias")) == typed  # what was typed stays to fix
        assert page_state(page)["bias"] == [0] * 6  # the last good curve stays
    page.fill(_cell(page, 2, "bias"), "0.25")
    page.keyboard.press("Tab")
    assert page.get_attribute(_cell(page, 2, "bias"), "aria-invalid") is None
    assert page_state(page)["bias"][2] == 0.25


def test_a_spreadsheet_paste_becomes_the_keys_and_copy_gives_it_back(page, tmp_path):
    _open_table(page)
    # what a spreadsheet puts on the clipboard: tab-separated, CRLF, a header row
    block = "x\ty\tt\ttension\r\n0\t0\t0\t0\r\n50\t80\t1.5\t0.3\r\n120\t10\t2\t0\r\n200\t90\t4\t-0.5\r\n"
    page.evaluate(
        """(text) => { const data = new DataTransfer(); data.setData('text', text);
           document.querySelector('.tx-paste').dispatchEvent(new ClipboardEvent('paste',
             {clipboardData: data, bubbles: true, cancelable: true})); }""",
        block,
    )
    state = page_state(page)
    assert state["points"] == [[0, 0], [50, 80], [120, 10], [200, 90]]
    assert state["times"] == [0, 1.5, 2, 4] and state["tension"] == [0, 0.3, 0, -0.5]
    # the CLI reads the same block (as CSV) to the same keys
    csv = tmp_path / "keys.csv"
    csv.write_text(block.replace("\t", ","))
    from tcbviz.keyfile import read_keys

    keys = read_keys(csv)
    assert np.asarray(keys["points"]).tolist() == state["points"]
    assert list(keys["tension"]) == state["tension"]
    # a block without a header is read in the table's column order; errors name the line
    page.fill(".tx-paste", "0\t0\t0\n1\tx\t1\n")
    page.dispatch_event(".tx-paste", "change")
    assert page.inner_text(".tx-error >> nth=0") == (
        "tcbviz: error: pasted text line 2: column 'y' is 'x', not a number"
    )
    # copy gives back what paste takes
    page.click("button:has-text('copy table')")
    copied = page.evaluate("tcbviz.explorer.instances[0].lastCopied")
    assert copied.splitlines()[0] == "x\ty\tt\ttension\tcontinuity\tbias"
    before = page_state(page)
    page.evaluate("(t) => tcbviz.explorer.instances[0].pasteKeys(t)", copied)
    after = page_state(page)
    for field in ("points", "times", "tension", "continuity", "bias"):
        assert after[field] == before[field]


# ---- 2. the global dials, and per-key values that override them ------------------------------


def test_global_dials_set_every_key_that_has_no_value_of_its_own(page):
    page.focus(".tx-keydot >> nth=3")
    page.fill("input[aria-label='tension value']", "0.8")
    page.dispatch_event("input[aria-label='tension value']", "change")
    page.fill("input[aria-label='tension for all keys value']", "-0.3")
    page.dispatch_event("input[aria-label='tension for all keys value']", "change")
    state = page_state(page)
    assert state["tension"] == [-0.3, -0.3, -0.3, 0.8, -0.3, -0.3]
    assert state["dials"]["tension"] == -0.3 and state["own"]["tension"][3] is True
    assert "tx-own" in page.get_attribute(".tx-keydot >> nth=3", "class")  # visibly its own
    _assert_same_curve(page)
    page.focus(".tx-keydot >> nth=3")
    page.click("button:has-text('follow the global dials')")
    assert page_state(page)["tension"] == [-0.3] * 6
    assert "tx-own" not in page.get_attribute(".tx-keydot >> nth=3", "class")
    _assert_same_curve(page)


# ---- 3. view: zoom, pan, fit, grid and snap ----------------------------------------------------


VIEWBOX = (
    "() => { const b = tcbviz.explorer.instances[0].svg.viewBox.baseVal; "
    "return [b.x, b.y, b.width, b.height]; }"
)
TO_DATA = "(p) => tcbviz.explorer.instances[0].toData({clientX: p[0], clientY: p[1]})"


def test_wheel_zooms_about_the_pointer_alt_drag_pans_and_fit_returns(page):
    fitted = page.evaluate(VIEWBOX)
    page.mouse.click(*screen_of(page, [200, 170]))  # in the explorer: the wheel is its (not the page's)
    page.keyboard.press("Control+z")  # that click added a key: take it back (the view may stay)
    screen = [round(c) for c in screen_of(page, [100, 150])]  # events carry whole pixels
    under = page.evaluate(TO_DATA, screen)
    page.mouse.move(*screen)
    page.mouse.wheel(0, -300)  # closer
    zoomed = page.evaluate(VIEWBOX)
    assert zoomed[2] < fitted[2] * 0.5
    np.testing.assert_allclose(page.evaluate(TO_DATA, screen), under, atol=1e-4)  # stays under the pointer
    # Alt+drag on empty space pans: the data point under the pointer follows it
    start = page.evaluate(TO_DATA, screen)
    page.keyboard.down("Alt")
    page.mouse.down()
    page.mouse.move(screen[0] + 60, screen[1] + 30, steps=4)
    page.mouse.up()
    page.keyboard.up("Alt")
    # to a ten-thousandth of a unit (the browser's screen matrices are single precision)
    np.testing.assert_allclose(page.evaluate(TO_DATA, [screen[0] + 60, screen[1] + 30]), start, atol=1e-4)
    assert len(page_state(page)["points"]) == 6  # no key added by the pan
    page.click("button:has-text('fit to curve')")
    assert page.evaluate(VIEWBOX) == pytest.approx(fitted)


def test_the_grid_snaps_a_dragged_key(page):
    page.evaluate("() => document.querySelector('input[aria-label=\"snap to grid\"]').click()")
    page.evaluate("() => document.querySelector('input[aria-label=\"grid\"]').click()")
    assert page.locator(".tx-grid path").count() == 1
    step = page.evaluate("tcbviz.explorer.instances[0].gridStep()")
    start = screen_of(page, NOTE_KEYS[2])
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(start[0] + 37, start[1] - 23, steps=3)
    page.mouse.up()
    moved = page_state(page)["points"][2]
    assert moved != NOTE_KEYS[2]
    assert all(abs(c / step - round(c / step)) < 1e-9 for c in moved), (moved, step)


def test_the_handles_follow_a_dragged_key_as_tcbviz_plot_draws_them(page):
    """Oracle: tcbviz.plot.handle_segments of the page's keys, after a drag has moved a key
    (and so its neighbours' tangents: every key's handles are read)."""
    from tcbviz.plot import handle_segments

    start = screen_of(page, NOTE_KEYS[2])
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(start[0] + 41, start[1] + 17, steps=4)
    page.mouse.up()
    state = page_state(page)
    assert state["points"][2] != NOTE_KEYS[2]
    drawn = page.evaluate(
        """() => ["tx-in", "tx-out"].map(c => Array.from(document.querySelectorAll("polyline." + c),
             l => l.getAttribute("points").split(" ").map(p => p.split(",").map(Number))))"""
    )
    incoming, outgoing = handle_segments(spline_of(state))
    np.testing.assert_allclose(drawn[0], incoming, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(drawn[1], outgoing, rtol=1e-12, atol=1e-9)


DRAWING = """() => { const ex = tcbviz.explorer.instances[0];
  return [ex.svg.getAttribute('viewBox'), ex.svg.innerHTML, ex.speed.innerHTML, ex.graph.innerHTML,
          ex.overlay.innerHTML, ex.timeline.innerHTML, ex.root.getAttribute('data-state')]; }"""
FULL_DRAWING = "() => { tcbviz.explorer.instances[0].draw(); }"


@pytest.mark.parametrize("move", [(9, -6), (0, -260)], ids=["inside the view", "out of the view"])
def test_a_release_and_an_undo_draw_what_a_full_redraw_draws(page, move):
    """A release redraws only the panels (and rescales the view when the curve has left it),
    an undone drag only the moved keys' neighbourhood: both must leave the very drawing that
    a full redraw of the same state gives (the oracle), and the undo the state before."""
    before = page_state(page)
    start = screen_of(page, NOTE_KEYS[3])
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(start[0] + move[0], start[1] + move[1], steps=3)
    page.mouse.up()
    released = page.evaluate(DRAWING)
    assert page_state(page)["points"][3] != NOTE_KEYS[3]
    page.evaluate(FULL_DRAWING)
    assert page.evaluate(DRAWING) == released
    page.keyboard.press("Control+z")
    undone = page.evaluate(DRAWING)
    assert page_state(page) == before
    page.evaluate(FULL_DRAWING)
    assert page.evaluate(DRAWING) == undone


# ---- 4. 3-D keys ------------------------------------------------------------------------------


def test_3d_keys_show_in_the_table_and_the_side_view_and_z_drags(page):
    page.select_option("select[aria-label=preset]", "camera path (3-D keys)")
    state = page_state(page)
    assert len(state["points"][0]) == 3
    _assert_same_curve(page)
    assert page.is_visible(".tx-side")
    # its label is 12 CSS px like the others (it was 12 of the view's data units, 29 px)
    label = page.evaluate("() => document.querySelector('.tx-side text').getBoundingClientRect().height")
    assert 10 <= label <= 20, label
    side_keys = page.locator(".tx-keydot-side")
    assert side_keys.count() == 8
    box = side_keys.nth(4).bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    page.mouse.down()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2 - 20, steps=4)
    page.mouse.up()
    after = page_state(page)
    assert after["points"][4][:2] == state["points"][4][:2]  # x and y stay
    assert after["points"][4][2] > state["points"][4][2]  # up the side view is up in z
    _assert_same_curve(page, after)
    _open_table(page)
    assert page.input_value(_cell(page, 4, "z")) == repr(after["points"][4][2])
    page.fill(_cell(page, 4, "z"), "33")
    page.keyboard.press("Tab")
    assert page_state(page)["points"][4][2] == 33
    # a 2-D curve gets z by the checkbox; dropping it needs every z at 0
    page.select_option("select[aria-label=preset]", "Figure 3: Catmull–Rom")
    page.check("input[aria-label='3-D keys (z)']")
    assert all(len(p) == 3 and p[2] == 0 for p in page_state(page)["points"])
    page.uncheck("input[aria-label='3-D keys (z)']")
    assert all(len(p) == 2 for p in page_state(page)["points"])


# ---- 5. loops: the closing time and per-segment durations -------------------------------------


def test_a_loops_closing_time_and_the_durations_are_typed_in_the_table(page):
    page.select_option("select[aria-label='ends']", "closed")
    _open_table(page)
    assert page.input_value(_cell(page, 6, "t")) == "6.0"  # the loop row: back to key 0
    page.fill(_cell(page, 6, "t"), "7.5")
    page.keyboard.press("Tab")
    assert page_state(page)["times"] == [0, 1, 2, 3, 4, 5, 7.5]
    _assert_same_curve(page)
    page.fill(_cell(page, 1, "Δt"), "2.5")  # key 1 to key 2 now takes 2.5: later keys keep their steps
    page.keyboard.press("Tab")
    assert page_state(page)["times"] == [0, 1, 3.5, 4.5, 5.5, 6.5, 9.0]
    spline = spline_of(page_state(page))
    assert spline.times[2] - spline.times[1] == 2.5
    assert page.locator(".tx-duration").count() == 6  # the durations, shown on the timeline


# ---- 6. the ends made visible ----------------------------------------------------------------


@pytest.mark.parametrize("ends", ["reflect", "duplicate"])
def test_the_phantom_keys_are_where_the_end_condition_puts_them(page, ends):
    page.select_option("select[aria-label='ends']", ends)
    page.evaluate("() => document.querySelector('input[aria-label=\"phantom keys\"]').click()")
    drawn = page.evaluate(
        "() => [...document.querySelectorAll('.tx-phantom')]"
        ".map(c => [Number(c.getAttribute('cx')), Number(c.getAttribute('cy'))])"
    )
    points = np.array(NOTE_KEYS, float)
    nb = neighbours(points, np.arange(6.0), ends)
    expected = [points[0] - nb.chord_prev[0], points[-1] + nb.chord_next[-1]]  # ends.neighbours' phantoms
    np.testing.assert_allclose(drawn, expected)
    assert page.locator(".tx-phantom-label").count() == 2
    assert page.locator(".tx-construction").count() == (2 if ends == "reflect" else 0)


# ---- 7. A/B comparison, presets ----------------------------------------------------------------


def test_ab_draws_a_over_b_with_the_speed_difference(page):
    page.click("button:has-text('keep as A')")
    page.focus(".tx-keydot >> nth=3")
    page.fill("input[aria-label='tension value']", "0.9")
    page.dispatch_event("input[aria-label='tension value']", "change")
    state = page_state(page)
    assert state["compare"]["tension"] == [0] * 6 and state["tension"][3] == 0.9
    assert page.locator(".tx-compare polyline").count() >= 1
    assert page.locator(".tx-speedcompare").count() == 1 and page.locator(".tx-diff").count() == 1
    a, b = spline_of(state["compare"]), spline_of(state)
    t = np.linspace(0, 5, 401)
    diff = np.abs(np.linalg.norm(b.derivative(t), axis=1) - np.linalg.norm(a.derivative(t), axis=1))
    text = page.inner_text(".tx-speedtext")
    most, at = (float(x) for x in re.search(r"B − A: ([\d.e+-]+) at t = ([\d.e+-]+)", text).groups())
    assert most == pytest.approx(diff.max(), rel=1e-5) and at == pytest.approx(t[diff.argmax()], rel=1e-5)
    page.click("button:has-text('swap A and B')")
    assert page_state(page)["tension"] == [0] * 6 and page_state(page)["compare"]["tension"][3] == 0.9
    page.click("button:has-text('clear A')")
    assert page_state(page)["compare"] is None and page.locator(".tx-compare").count() == 0


@pytest.mark.parametrize(
    ("label", "figure"),
    [("Figure 4: tension", "note-4-tension"), ("uneven times (steps 1, 3, 1, 2)", "nonuniform-rules")],
)
def test_a_preset_is_the_figures_own_curve(page, label, figure):
    from tcbviz.figures import get

    page.select_option("select[aria-label=preset]", label)
    state, explore = page_state(page), get(figure).explore
    for field in ("points", "times", "tension", "continuity", "bias", "rule", "ends"):
        assert state[field] == explore[field], field
    _assert_same_curve(page)


# ---- 8. velocity, acceleration and the curvature comb -----------------------------------------


def test_the_vectors_at_the_play_dot_are_the_derivatives(page):
    page.evaluate("() => document.querySelector('input[aria-label=\"velocity and acceleration\"]').click()")
    page.fill("input[aria-label='scrub the time']", "0.37")
    t = page.evaluate("tcbviz.explorer.instances[0].playTime")
    spline = spline_of(page_state(page))
    h = 5 / 5 / 3  # the drawing scale: the mean step over 3, as a handle
    for kind, order, scale in (("velocity", 1, h), ("acceleration", 2, h * h)):
        line = page.evaluate(
            f"() => ['x1','y1','x2','y2']"
            f".map(a => Number(document.querySelector('.tx-{kind}').getAttribute(a)))"
        )
        np.testing.assert_allclose(line[:2], spline(t), rtol=1e-12)
        np.testing.assert_allclose(line[2:], spline(t) + scale * spline.derivative(t, order), rtol=1e-12)


def test_the_curvature_comb_teeth_are_the_curvature(page):
    page.evaluate("() => document.querySelector('input[aria-label=\"curvature comb\"]').click()")
    d = page.get_attribute(".tx-comb", "d")
    teeth = [
        [float(v) for v in re.split(r"[ L]", m)] for m in re.findall(r"M([^ML]+ [^ML]+L[^ML]+ [^ML]+)", d)
    ]
    spline = spline_of(page_state(page))
    per = 4000 // 5
    samples = np.concatenate([i + np.arange(per) / per for i in range(5)])
    v, a = spline.derivative(samples, 1), spline.derivative(samples, 2)
    signed = (v[:, 0] * a[:, 1] - v[:, 1] * a[:, 0]) / np.linalg.norm(
        v, axis=1
    ) ** 3  # curvature of a plane curve
    typical = np.percentile(np.abs(signed), 90, method="lower")  # over every sample
    times, kappa = samples[:: round(4000 / 240)], signed[:: round(4000 / 240)]  # a tooth drawn in 17
    v = v[:: round(4000 / 240)]
    speed = np.linalg.norm(v, axis=1)
    teeth = np.array(teeth[: len(times)])
    assert len(teeth) == len(times)
    np.testing.assert_allclose(teeth[:, :2], spline(times), rtol=1e-9, atol=1e-9)
    lengths = np.hypot(teeth[:, 2] - teeth[:, 0], teeth[:, 3] - teeth[:, 1])
    view = page.evaluate(VIEWBOX)
    # the 90th percentile of |κ| at 15 % of the view, a tooth cut at twice that
    reach = 0.15 * max(view[2:])
    np.testing.assert_allclose(
        lengths, np.minimum(np.abs(kappa) / typical * reach, 2 * reach), rtol=1e-6, atol=1e-9
    )
    normal = np.stack([-v[:, 1], v[:, 0]], axis=1) / speed[:, None]
    tooth = np.stack([teeth[:, 2] - teeth[:, 0], teeth[:, 3] - teeth[:, 1]], axis=1)
    assert np.all(
        np.abs(np.sum(tooth * v, axis=1)) <= 1e-6 * np.maximum(lengths, 1) * speed
    )  # along the normal
    assert np.all(np.sum(tooth * normal, axis=1) * kappa <= 1e-9)  # on the outside of the bend


def test_one_sharp_key_leaves_the_other_teeth_readable_and_the_length_is_the_readers(page):
    """Was: the longest tooth set the scale, so tension 0.8 at one key shrank every other
    tooth to a pixel. Teeth are cut at twice the 90th percentile's length, and "comb length"
    scales them all (oracle: the teeth's own lengths, before and after)."""
    page.evaluate("() => document.querySelector('input[aria-label=\"curvature comb\"]').click()")
    page.evaluate(
        "() => tcbviz.explorer.instances[0].change(s => { s.tension[2] = 0.8; s.own.tension[2] = true; })"
    )

    def lengths():
        d = page.get_attribute(".tx-comb", "d")
        teeth = np.array(
            [
                [float(v) for v in re.split(r"[ L]", m)]
                for m in re.findall(r"M([^ML]+ [^ML]+L[^ML]+ [^ML]+)", d)
            ]
        )
        return np.hypot(teeth[:, 2] - teeth[:, 0], teeth[:, 3] - teeth[:, 1])[:-1]  # the last: the tips' line

    view = page.evaluate(VIEWBOX)
    first = lengths()
    per_px = page.evaluate("tcbviz.explorer.instances[0].unit")
    assert np.median(first) > 3 * per_px  # most teeth are more than 3 px long
    assert first.max() == pytest.approx(0.3 * max(view[2:]), rel=1e-6)  # the sharp key's, cut (view: float32)
    page.evaluate("() => document.querySelector('.tx-show').open = true")
    page.fill("input[aria-label='curvature comb length']", "1")  # 2^1: twice as long
    np.testing.assert_allclose(lengths(), 2 * first, rtol=1e-9)
    # the comb is drawn under the curve
    order = page.evaluate(
        "() => { const c = document.querySelector('.tx-comb'), k = document.querySelector('.tx-curve');"
        " return c.compareDocumentPosition(k) & Node.DOCUMENT_POSITION_FOLLOWING; }"
    )
    assert order


# ---- 9. numbers on the speed plot ------------------------------------------------------------------


def test_the_speed_plot_has_ticks_a_readout_and_both_one_sided_speeds(page):
    labels = page.evaluate("() => [...document.querySelectorAll('.tx-axes text')].map(t => t.textContent)")
    assert "0" in labels and "5" in labels  # speed 0 and time 5 on the axes
    page.locator(".tx-speed").scroll_into_view_if_needed()
    box = page.locator(".tx-speed").bounding_box()
    page.mouse.move(box["x"] + box["width"] * 0.6, box["y"] + box["height"] / 2)
    read = page.text_content(".tx-readout")
    t, v = (float(x) for x in re.fullmatch(r"t = ([\d.e+-]+), speed ([\d.e+-]+)", read).groups())
    spline = spline_of(page_state(page))
    assert v == pytest.approx(np.linalg.norm(spline.derivative(t)), rel=1e-5)
    # key 2 with continuity -0.6: a corner, two speeds
    page.focus(".tx-keydot >> nth=2")
    page.fill("input[aria-label='continuity value']", "-0.6")
    page.dispatch_event("input[aria-label='continuity value']", "change")
    spline = spline_of(page_state(page))
    text = page.inner_text(".tx-speedtext")
    before, after = (float(x) for x in re.search(r"arriving ([\d.e+-]+), leaving ([\d.e+-]+)", text).groups())
    assert before == pytest.approx(np.linalg.norm(spline.incoming[2]), rel=1e-5)
    assert after == pytest.approx(np.linalg.norm(spline.outgoing[2]), rel=1e-5)
    assert before != pytest.approx(after, rel=1e-3)


# ---- 10. export: the key file, and code in two languages --------------------------------------------


def test_download_key_file_and_copy_as_code_in_python_and_javascript(page, tmp_path):
    page.focus(".tx-keydot >> nth=1")
    page.fill("input[aria-label='bias value']", "0.4")
    page.dispatch_event("input[aria-label='bias value']", "change")
    page.click("summary:has-text('export, code and files')")
    with page.expect_download() as download:
        page.click("button:has-text('download key file')")
    keys = tmp_path / download.value.suggested_filename
    download.value.save_as(keys)
    assert keys.name == "tcb-keys.json"
    assert json.loads(keys.read_text()) == key_file(page)
    plotted = warm.run("tcbviz", "plot", str(keys), "--out", str(tmp_path / "k.png"), text=True)
    assert plotted.returncode == 0, plotted.stderr
    spline = spline_of(page_state(page))
    page.click("button:has-text('copy Python')")
    scope: dict = {}
    exec(page.evaluate("tcbviz.explorer.instances[0].lastCopied"), scope)
    np.testing.assert_array_equal(scope["spline"].outgoing, spline.outgoing)
    page.click("button:has-text('copy JavaScript')")
    snippet = page.evaluate("tcbviz.explorer.instances[0].lastCopied")
    node = shutil.which("node")
    assert node, "node is needed (bash .ci/setup installs it)"
    script = tmp_path / "run.js"
    for part in ("tcb.js", "tcb-repr.js", "tcb-length.js"):  # the evaluator and the parts it requires
        shutil.copy(EXPLORER / part, tmp_path / part)
    script.write_text(
        "const TCB = require('./tcb.js');\n"
        + snippet
        + "console.log(JSON.stringify([0, 0.5, 1.25, 4.9].map(t => spline.derivative(t, 0))));\n"
    )
    ran = subprocess.run([node, str(script)], capture_output=True, text=True, cwd=tmp_path)
    assert ran.returncode == 0, ran.stderr
    np.testing.assert_allclose(json.loads(ran.stdout), spline([0, 0.5, 1.25, 4.9]), rtol=1e-12)


# ---- 11. several keys at once ----------------------------------------------------------------------


def test_shift_click_and_box_choose_several_keys_that_move_and_dial_together(page):
    for i in (1, 4):
        page.keyboard.down("Shift")
        page.mouse.click(*screen_of(page, NOTE_KEYS[i]))
        page.keyboard.up("Shift")
    assert page.evaluate("tcbviz.explorer.instances[0].selection") == [1, 4]
    start = screen_of(page, NOTE_KEYS[1])
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(start[0] + 30, start[1] + 10, steps=3)
    page.mouse.up()
    points = page_state(page)["points"]
    d1 = np.subtract(points[1], NOTE_KEYS[1])
    d4 = np.subtract(points[4], NOTE_KEYS[4])
    np.testing.assert_allclose(d1, d4)  # moved together, by the same step
    assert np.linalg.norm(d1) > 10 and points[2] == NOTE_KEYS[2]
    page.fill("input[aria-label='tension value']", "0.6")
    page.dispatch_event("input[aria-label='tension value']", "change")
    assert page_state(page)["tension"] == [0, 0.6, 0, 0, 0.6, 0]
    _assert_same_curve(page)
    # a box drawn on empty space chooses the keys inside it: keys 2 and 3 (x = 142)
    a, b = screen_of(page, [120, 60]), screen_of(page, [165, 280])
    page.mouse.move(*a)
    page.mouse.down()
    page.mouse.move(*b, steps=5)
    page.mouse.up()
    assert page.evaluate("tcbviz.explorer.instances[0].selection") == [2, 3]
    assert len(page_state(page)["points"]) == 6  # a box adds no key
    page.keyboard.press("ArrowUp")  # the arrows move every chosen key
    moved = page_state(page)["points"]
    assert moved[2] == [142, 87] and moved[3] == [142, 257]


# ---- speed and size: what the benchmark measures, as properties --------------------------------


def test_play_moves_only_the_dot_and_undo_is_bounded(browser, site):
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri(), clock=True)
    page.evaluate(
        """() => { const ex = tcbviz.explorer.instances[0];
                   window.kept = [ex.keyNodes[2], ex.curveLayers[0].nodes[0], ex.speedLines[0]];
                   window.drawn = 0; const draw = ex.draw;
                   ex.draw = function () { drawn++; return draw.apply(this, arguments); }; }"""
    )
    page.click('text="play"')
    page.clock.run_for(700)
    page.click("text=pause")
    assert page.evaluate("tcbviz.explorer.instances[0].playTime") > 0.5
    assert page.evaluate("drawn") == 0  # no full redraw while playing
    assert page.evaluate("kept.every(n => n.isConnected)")  # keys, curve and speed plot untouched
    # 250 changes, then undo as far as it goes: the last 200 come back, no more
    page.evaluate(
        "() => { const ex = tcbviz.explorer.instances[0];"
        " for (let k = 1; k <= 250; k++) ex.change(st => { st.points[0] = [k, 0]; }, {}); }"
    )
    undone = page.evaluate(
        "() => { const ex = tcbviz.explorer.instances[0]; let n = 0;"
        " while (ex.history.past.length) { ex.undo(); n++; } return [n, ex.state.points[0]]; }"
    )
    assert undone == [200, [50, 0]]
    assert problems == []
    ctx.close()


def test_ten_thousand_keys_import_with_a_note_and_beyond_the_limit_are_refused(page):
    limit = page.evaluate("tcbviz.explorer.KEY_LIMIT")
    note = page.evaluate(
        """async () => { const ex = tcbviz.explorer.instances[0], pts = [];
             for (let i = 0; i < 10000; i++) pts.push([i, Math.sin(i / 50) * 100]);
             ex.importText('big.json', JSON.stringify({points: pts}));
             const note = ex.message.textContent;
             while (ex.importing) await new Promise(r => setTimeout(r, 10));
             return note; }"""
    )
    assert note == "reading 10000 keys from big.json…"
    assert page.evaluate("tcbviz.explorer.instances[0].state.points.length") == 10000
    # one path draws the keys, one node is the keys' tab stop
    assert page.locator(".tx-keypath").count() == 1 and page.locator(".tx-keydot").count() == 1
    assert page.get_attribute(".tx-keypath", "d").count("M") == 9999
    # a key drawn in the path is still dragged by the mouse, alone
    before = page.evaluate("tcbviz.explorer.instances[0].state.points[5000]")
    at = screen_of(page, before)
    page.mouse.move(*at)
    page.mouse.down()
    page.mouse.move(at[0], at[1] - 30, steps=3)
    page.mouse.up()
    after = page.evaluate(
        "[tcbviz.explorer.instances[0].state.points[5000], tcbviz.explorer.instances[0].state.points[4999]]"
    )
    assert after[0][1] > before[1] + 100 and after[0][0] == pytest.approx(before[0], abs=1e-6)  # 30 px up
    assert after[1] == page.evaluate("tcbviz.explorer.instances[0].spline.points[4999]")
    assert page.locator(".tx-canvas polyline").count() <= 300  # runs of segments, not 10,000 nodes
    page.evaluate(
        f"""() => {{ const pts = []; for (let i = 0; i <= {limit}; i++) pts.push([i, 0]);
              tcbviz.explorer.instances[0].importText('huge.json', JSON.stringify({{points: pts}})); }}"""
    )
    assert page.inner_text(".tx-error >> nth=0") == (
        f"tcbviz: error: huge.json: {limit + 1} keys is more than the explorer draws ({limit}); "
        "tcbviz plot and tcbviz export take any number"
    )
    assert page.evaluate("tcbviz.explorer.instances[0].state.points.length") == 10000  # the last curve stays


def test_two_fingers_pinch_to_zoom_about_the_view_and_add_no_key(page):
    """Touch: two pointers moving apart zoom in by the ratio of their spread (geometry)."""
    before = page.evaluate(VIEWBOX)
    centre = screen_of(page, [142, 170])
    page.evaluate(
        """([x, y]) => { const svg = tcbviz.explorer.instances[0].svg;
          const send = (type, id, px) => svg.dispatchEvent(new PointerEvent(type,
            {pointerId: id, pointerType: 'touch', clientX: px, clientY: y, bubbles: true,
             isPrimary: id === 1}));
          send('pointerdown', 1, x - 40); send('pointerdown', 2, x + 40);
          for (let k = 1; k <= 10; k++) {
            send('pointermove', 1, x - 40 - 4 * k); send('pointermove', 2, x + 40 + 4 * k); }
          send('pointerup', 1, x - 80); send('pointerup', 2, x + 80); }""",
        centre,
    )
    after = page.evaluate(VIEWBOX)
    assert after[2] == pytest.approx(before[2] * 80 / 160) and after[3] == pytest.approx(before[3] * 80 / 160)
    # about the view's centre
    assert after[0] + after[2] / 2 == pytest.approx(before[0] + before[2] / 2)
    assert len(page_state(page)["points"]) == 6


def test_a_key_is_inserted_at_the_playhead_where_the_curve_already_is(page):
    """Animation tools' "insert key at the playhead": scrub to a time, press the button; a key
    appears at that time, on the curve as it was (oracle: TCBSpline of the state before), and
    is chosen. At a key's own time it is refused with a message, and nothing changes."""
    before = page_state(page)
    page.locator("input[aria-label='scrub the time']").fill("0.37")  # an input event, as a drag
    t = page.evaluate("tcbviz.explorer.instances[0].playTime")
    expected = spline_of(before)(t)
    page.click("button:has-text('insert key at playhead')")
    after = page_state(page)
    k = int(np.searchsorted(before["times"], t))
    assert len(after["points"]) == len(before["points"]) + 1
    assert after["times"][k] == pytest.approx(t, abs=0) and after["times"][:k] == before["times"][:k]
    np.testing.assert_allclose(after["points"][k], expected, rtol=0, atol=1e-9)
    assert page.evaluate("tcbviz.explorer.instances[0].selected") == k
    assert f"added key {k} at the playhead" in page.text_content(".tx-sr[aria-live]")
    page.locator("input[aria-label='scrub the time']").fill("0")  # the first key's time
    page.click("button:has-text('insert key at playhead')")
    assert len(page_state(page)["points"]) == len(after["points"])
    assert "A key is already at the playhead" in page.text_content(".tx-error")


def test_key_times_snap_to_frames_at_a_chosen_fps(page):
    """Frame snapping, as animation tools have it. Oracle: the frame grid k / fps. A tick's
    arrow key moves one frame, a typed time and an inserted key land on a frame, "snap times
    to frames" moves every key there; a bad rate is refused and the old one kept; empty is off."""
    fps = page.locator("input[aria-label^='snap key times to frames']")
    fps.fill("24")
    fps.dispatch_event("change")

    def on_frames(times):
        return all(abs(t * 24 - round(t * 24)) < 1e-9 for t in times)

    tick = page.locator(".tx-tick[role=slider]").nth(2)
    tick.focus()
    page.keyboard.press("ArrowRight")  # from t = 2: one frame
    assert page_state(page)["times"][2] == pytest.approx(2 + 1 / 24, abs=1e-12)
    page.keyboard.press("Shift+ArrowLeft")  # ten frames back
    assert page_state(page)["times"][2] == pytest.approx(2 - 9 / 24, abs=1e-12)
    page.locator("input[aria-label='scrub the time']").fill("0.37")
    page.click("button:has-text('insert key at playhead')")
    state = page_state(page)
    assert len(state["points"]) == 7 and on_frames(state["times"])
    page.evaluate("tcbviz.explorer.instances[0].change(st => { st.times[4] = 3.333; }, {})")
    assert not on_frames(page_state(page)["times"])
    page.click("button:has-text('snap times to frames')")
    assert on_frames(page_state(page)["times"])
    fps.fill("-3")
    fps.dispatch_event("change")
    assert "snap to fps must be a positive number" in page.text_content(".tx-error")
    assert fps.input_value() == "24" and page.evaluate("tcbviz.explorer.instances[0].fps") == 24
    fps.fill("")
    fps.dispatch_event("change")
    before = page_state(page)["times"][1]
    page.locator(".tx-tick[role=slider]").nth(1).focus()
    page.keyboard.press("ArrowRight")  # snapping off: 0.01 again
    assert page_state(page)["times"][1] == pytest.approx(before + 0.01, abs=1e-9)
