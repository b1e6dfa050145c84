"""The explorer's small things, each reproduced in the page first: the 3-D toggle on any
curve, a time typed with no key chosen, "delete key" and the console, the preset's name when
announced, pastes (where their errors show, bare lists, spaces, into a cell), one focus ring,
the arrows with snapping, zoom about the pointer, one meaning per colour, a message a drag
left, an older closed link, and key names and tick ranges.

Oracles: the page's own state and history, TCBSpline's checks (through the page's messages),
the browser's computed styles and console, and geometry (the canvas's screen matrix).
"""

from __future__ import annotations

import itertools
import json
import re
import urllib.parse

import numpy as np
import pytest
from helpers import NOTE_KEYS, open_page, page_state, screen_of


def _run(page, code: str):
    return page.evaluate(f"() => {{ const ex = tcbviz.explorer.instances[0]; {code} }}")


def _history(page) -> int:
    return _run(page, "return ex.history.past.length;")


def test_the_3d_toggle_extends_given_end_tangents_and_one_dimensional_keys(page):
    """Was: with ends "tangents" ticking 3-D failed on the tangents' shape; a 1-D curve
    became 2-D and the box stayed unticked."""
    page.select_option("select[aria-label=ends]", "tangents")
    page.check("input[aria-label='3-D keys (z)']")
    state = page_state(page)
    assert all(len(p) == 3 for p in state["points"]) and all(len(t) == 3 and t[2] == 0 for t in state["ends"])
    assert page.text_content(".tx-error") == ""
    page.select_option("select[aria-label=ends]", "duplicate")
    _run(page, "ex.importText('line.json', JSON.stringify({points: [[0], [1], [3], [4]]}));")
    assert len(page_state(page)["points"][0]) == 1
    page.check("input[aria-label='3-D keys (z)']")
    assert page_state(page)["points"] == [[0, 0, 0], [1, 0, 0], [3, 0, 0], [4, 0, 0]]
    assert page.is_checked("input[aria-label='3-D keys (z)']")


def test_a_time_typed_with_no_key_chosen_changes_nothing_and_says_why(page):
    """Was: it announced "key -1 time 7" and added an undo step that did nothing."""
    before, steps = page_state(page), _history(page)
    page.fill("input[aria-label='time of the selected key']", "7")
    page.press("input[aria-label='time of the selected key']", "Enter")
    assert page_state(page) == before and _history(page) == steps
    assert page.text_content(".tx-error") == "Choose a key first: the time field sets the chosen key's time."
    assert "-1" not in page.text_content(".tx-panel [aria-live=polite]")
    assert page.input_value("input[aria-label='time of the selected key']") == ""


def test_delete_key_leaves_the_console_quiet(page):
    """Was: four "The specified value "undefined" cannot be parsed" warnings per delete."""
    said = []
    page.on("console", lambda m: said.append(f"{m.type}: {m.text}"))
    page.focus(".tx-keydot >> nth=3")
    page.click("button:text('delete key')")
    assert len(page_state(page)["points"]) == 5
    assert said == []


def test_a_preset_is_announced_by_its_name(page):
    page.select_option("select[aria-label=preset]", index=1)
    name = page.evaluate("() => document.querySelector('select[aria-label=preset]').options[1].value")
    assert page.text_content(".tx-panel [aria-live=polite]") == f"preset {name}"


def _open_table(page):
    page.click("summary:text('table of keys')")
    page.wait_for_selector(".tx-table input")  # the details' toggle event, which draws it, comes later


def test_a_refused_paste_says_why_under_the_paste_box(page):
    """Was: a validation error (tension 2) showed only above the table, far from the paste."""
    _open_table(page)
    page.fill(".tx-paste", "x,y,tension\n0,0,0\n1,1,2\n2,0,0")
    page.dispatch_event(".tx-paste", "change")
    under = page.text_content(".tx-tablebox .tx-error")
    assert "tension" in under and "2" in under, under
    assert len(page_state(page)["points"]) == 6  # the curve stays


@pytest.mark.parametrize(
    ("text", "points"),
    [
        ("[[0, 0], [1, 2], [3, 1]]", [[0, 0], [1, 2], [3, 1]]),
        ("0 0\n1 2\n3 1", [[0, 0], [1, 2], [3, 1]]),
        ("0  0 \n 1   2\n3 1\n", [[0, 0], [1, 2], [3, 1]]),
    ],
    ids=["bare JSON list", "spaces", "ragged spaces"],
)
def test_a_bare_list_or_space_separated_cells_paste_as_keys(page, text, points):
    _open_table(page)
    page.fill(".tx-paste", text)
    page.dispatch_event(".tx-paste", "change")
    assert page_state(page)["points"] == points, page.text_content(".tx-tablebox .tx-error")


def _paste_into(page, selector: str, text: str) -> None:
    page.evaluate(
        """([selector, text]) => { const cell = document.querySelector(selector), data = new DataTransfer();
             data.setData('text/plain', text); cell.focus();
             const event = {clipboardData: data, bubbles: true, cancelable: true};
             cell.dispatchEvent(new ClipboardEvent('paste', event)); }""",
        [selector, text],
    )


def test_a_block_pasted_into_a_cell_goes_in_from_that_cell(page):
    """As a spreadsheet pastes: from key 4's y, two rows of (y, t); the second row is a new key."""
    _open_table(page)
    _paste_into(page, "input[data-row='4'][data-col='y']", "200\t4.5\n150\t6")
    state = page_state(page)
    assert state["points"][:4] == NOTE_KEYS[:4]
    assert state["points"][4] == [270, 200] and state["times"][4] == 4.5
    assert state["points"][5] == [270, 150] and state["times"][5] == 6
    assert len(state["points"]) == 6
    _paste_into(page, "input[data-row='5'][data-col='x']", "1\n2")  # past the end: a key is added
    state = page_state(page)
    assert len(state["points"]) == 7 and state["points"][6] == [2, 150]
    assert state["times"][6] == pytest.approx(6 + 6 / 5)  # a mean step after the last
    _paste_into(page, "input[data-row='0'][data-col='tension']", "5\t0")  # refused: TCBSpline's message
    assert "tension" in page.text_content(".tx-tablebox .tx-error")
    assert len(page_state(page)["points"]) == 7


def test_a_key_has_one_focus_ring_however_it_got_the_focus(page):
    """Was: after a checkbox, a key focused by a mouse drag showed the browser's 5 px black
    outline instead of the explorer's ring."""
    page.click("text=match speed")
    page.locator(".tx-canvas").scroll_into_view_if_needed()
    start = screen_of(page, NOTE_KEYS[2])
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(start[0] + 20, start[1] + 10, steps=3)
    page.mouse.up()
    mouse = page.evaluate(
        "() => { const s = getComputedStyle(document.activeElement); return [s.outlineStyle, s.stroke]; }"
    )
    page.keyboard.press("Control+ArrowRight")  # the keyboard's way to the next key
    keyboard = page.evaluate(
        "() => { const s = getComputedStyle(document.activeElement); return [s.outlineStyle, s.stroke]; }"
    )
    assert mouse == keyboard and mouse[0] == "none" and mouse[1] != "none", (mouse, keyboard)


def test_the_arrows_move_a_key_by_a_grid_step_onto_the_grid_when_snapping(page):
    """Was: with snapping on, an arrow moved x from 160 to 161."""
    _run(page, "ex.change(s => { s.show.grid = true; s.show.snap = true; s.points[2] = [143, 86]; });")
    step = _run(page, "return ex.gridStep();")
    page.focus(".tx-keydot >> nth=2")
    page.keyboard.press("ArrowRight")
    x = page_state(page)["points"][2][0]
    assert x == pytest.approx(round(143 / step) * step + step), (x, step)
    page.keyboard.press("Shift+ArrowLeft")
    assert page_state(page)["points"][2][0] == pytest.approx(x - 10 * step)


@pytest.mark.parametrize("width", [360, 768, 1280])
def test_five_wheel_steps_keep_the_point_under_the_pointer(browser, site, width):
    """The review measured 6-11 px of drift at a point between pixels; a wheel event comes at
    whole pixels, and the point there stays put (oracle: the canvas's screen matrix)."""
    ctx, page, problems = open_page(
        browser, (site / "index.html").as_uri(), viewport={"width": width, "height": 900}
    )
    page.locator(".tx-canvas").scroll_into_view_if_needed()
    at = [round(v) for v in screen_of(page, [100, 150])]
    page.mouse.move(*at)
    data = page.evaluate("([x, y]) => tcbviz.explorer.instances[0].toData({clientX: x, clientY: y})", at)
    for _ in range(5):
        page.keyboard.down("Control")
        page.mouse.wheel(0, -120)
        page.keyboard.up("Control")
        page.wait_for_function("tcbviz.explorer.instances[0].camera !== null")
    page.wait_for_timeout(100)
    zoom = 600 / page.evaluate("tcbviz.explorer.instances[0].camera.w")
    assert zoom > 5
    now = screen_of(page, data)
    assert abs(now[0] - at[0]) < 0.01 and abs(now[1] - at[1]) < 0.01, (now, at)
    assert problems == []
    ctx.close()


COLOURS = """() => {
  const ex = tcbviz.explorer.instances[0], root = ex.root, css = getComputedStyle(root);
  const probe = (cls, prop) => { const g = document.createElementNS('http://www.w3.org/2000/svg', 'line');
    g.setAttribute('class', cls); ex.scene.appendChild(g);
    const v = getComputedStyle(g)[prop]; g.remove(); return v; };
  const rgb = (hex) => { const s = document.createElement('span'); s.style.color = hex; root.appendChild(s);
    const v = getComputedStyle(s).color; s.remove(); return v; };
  const rules = {};
  for (const [r, c] of Object.entries(tcbviz.view.ui.RULE_COLOURS)) rules['rule ' + r] = rgb(c);
  return Object.assign(rules, {
    'in-handle': probe('tx-in', 'stroke'), 'out-handle and velocity': probe('tx-out', 'stroke'),
    'comparison A': probe('tx-compare', 'stroke'), 'acceleration': probe('tx-acceleration', 'stroke'),
    'comb': probe('tx-comb', 'stroke'), 'beads': probe('tx-bead', 'stroke'),
    'chosen, focus, now': rgb(css.getPropertyValue('--tx-sel')),
  });
}"""


@pytest.mark.parametrize("scheme", ["light", "dark"])
def test_each_colour_has_one_meaning(browser, site, scheme):
    """Was: violet was A, a key's own values and barry-goldman; green the out-handle, the
    beads and span; red the chosen key and kochanek-bartels. Every hue now means one thing;
    the ink greys (the keys, A, the beads, the comb) are told apart by shape: A is dashed,
    the beads are hollow rings, and a key with values of its own is a ring."""
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri(), color_scheme=scheme)
    colours = page.evaluate(COLOURS)
    seen: dict[str, str] = {}
    for meaning, colour in colours.items():
        r, g, b = (float(v) for v in re.findall(r"[\d.]+", colour)[:3])
        if (
            max(r, g, b) - min(r, g, b) <= 12
        ):  # ink, a grey (the theme's may be a shade off): shape tells it, below
            continue
        assert colour not in seen, f"{meaning} and {seen.get(colour)} are both {colour}"
        seen[colour] = meaning
    assert len(seen) == 8, seen  # four rules, two handles, acceleration, the chosen
    hues = [[float(v) for v in re.findall(r"[\d.]+", c)[:3]] for c in seen]
    for (a, name_a), (b, name_b) in itertools.combinations(zip(hues, seen.values()), 2):
        assert np.linalg.norm(np.subtract(a, b)) >= 60, f"{name_a} and {name_b} are too alike"
    shapes = page.evaluate(
        """() => { const ex = tcbviz.explorer.instances[0], probe = (cls) => {
             const g = document.createElementNS('http://www.w3.org/2000/svg', 'circle');
             g.setAttribute('class', cls); ex.scene.appendChild(g);
             const s = getComputedStyle(g), v = [s.strokeDasharray, s.fill]; g.remove(); return v; };
             return [probe('tx-compare'), probe('tx-bead'), getComputedStyle(ex.root).backgroundColor]; }"""
    )
    assert shapes[0][0] not in ("none", "") and shapes[1][1] == shapes[2]  # A dashed; beads hollow
    stops = page.evaluate(
        "() => Array.from(document.querySelectorAll('radialGradient[id$=\"-own\"] stop'),"
        " s => s.getAttribute('style'))"
    )
    assert "stop-opacity: 0" in stops[0] and "--tx-key" in stops[1]  # a ring: clear inside, the key's colour
    assert problems == []
    ctx.close()


def test_a_message_a_drag_left_goes_when_the_drag_ends(page):
    """Was: a tick dragged past its neighbour left "times[3]=... is not greater than ..." up
    after the release, although the curve shown is good."""
    page.locator(".tx-timeline").scroll_into_view_if_needed()
    tick = page.locator(".tx-tick >> nth=2").bounding_box()
    x, y = tick["x"] + tick["width"] / 2, tick["y"] + tick["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + 400, y, steps=6)
    assert "not greater than" in page.text_content(".tx-error") or "greater" in page.text_content(".tx-error")
    page.mouse.up()
    assert page.text_content(".tx-error") == ""
    times = page_state(page)["times"]
    assert times[1] < times[2] < times[3]


def test_an_older_closed_link_with_one_time_per_key_gets_a_mean_closing_step(browser, site):
    """Was refused ("times must have shape (5,)"); state.js documents the mean-step fallback."""
    state = {"points": [[0, 0], [10, 0], [10, 10], [0, 10]], "times": [0, 1, 3, 4], "ends": "closed"}
    url = (site / "index.html").as_uri() + "#" + urllib.parse.quote(json.dumps(state))
    ctx, page, problems = open_page(browser, url)
    got = page_state(page)
    assert got["times"] == [0, 1, 3, 4, 4 + 4 / 3]
    assert page.text_content(".tx-error") == ""
    assert problems == []
    ctx.close()


def test_key_names_keep_their_digits_and_the_end_ticks_have_finite_ranges(page):
    """Was: (0.25, 0.04) read "0.3, 0.0"; key 0's tick had aria-valuemin -1000000."""
    _run(page, "ex.change(s => { s.points[1] = [0.25, 0.04]; });")
    assert page.get_attribute(".tx-keydot >> nth=1", "aria-label").startswith("key 1 at 0.25, 0.04, time 1")
    ticks = page.locator(".tx-tick")
    first, last = ticks.nth(0), ticks.nth(5)
    assert (
        float(first.get_attribute("aria-valuemin")) == -5 and float(first.get_attribute("aria-valuemax")) == 1
    )
    assert (
        float(last.get_attribute("aria-valuemin")) == 4 and float(last.get_attribute("aria-valuemax")) == 10
    )
    assert re.fullmatch(r"t = 0(\.0)?", first.get_attribute("aria-valuetext"))
