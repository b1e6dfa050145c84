"""The explorer as a reader meets it on a docs page: text above and below it, a page taller
than the screen. It must not take the page's keys or its wheel, read a cleared field as 0,
keep a stale link, or name a button by what it no longer does.

Oracles: the page's own state (data-state), the browser's scroll position and focus, and
axe-core for the accessible name. The site is a small Sphinx project built with the real
extension; each test opens it in a fresh page of the shared headless Chromium.
"""

from __future__ import annotations

import json
from urllib.parse import unquote

import pytest
from helpers import NOTE_KEYS, build_site, open_page, page_state, screen_of

LOREM = "A paragraph of the docs, long enough to read. " * 40

PAGE = f"""Explore
=======

{LOREM}

.. tcbviz-explorer::

{LOREM}

.. raw:: html

   <p><input id="docs-field" aria-label="a field of the docs"></p>

{LOREM * 4}
"""


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    return build_site(tmp_path_factory.mktemp("page"), {"index.rst": PAGE}, conf='html_theme = "furo"\n')


@pytest.fixture
def page(browser, site):
    ctx, page, problems = open_page(
        browser, (site / "index.html").as_uri(), viewport={"width": 1280, "height": 800}
    )
    yield page
    assert problems == []
    ctx.close()


def _click_key(page, i):
    page.locator(".tx-canvas").scroll_into_view_if_needed()
    page.mouse.click(*screen_of(page, NOTE_KEYS[i]))


def test_keys_belong_to_the_explorer_only_while_the_reader_is_in_it(page):
    _click_key(page, 2)
    page.keyboard.press("ArrowRight")
    assert page_state(page)["points"][2] == [143, 86]  # the explorer has the keys: key 2 moved
    page.click("p >> nth=0")  # the docs text above
    before = page_state(page)
    page.keyboard.press("ArrowDown")
    page.keyboard.press("Backspace")
    page.keyboard.press("Delete")
    assert page_state(page) == before  # nothing moved, nothing deleted
    page.focus("#docs-field")  # a field of the page gets its own keys
    page.keyboard.type("ab")
    page.keyboard.press("Backspace")
    assert page.input_value("#docs-field") == "a" and page_state(page) == before
    _click_key(page, 2)  # back in the explorer: the keys are its again
    page.keyboard.press("Delete")
    assert len(page_state(page)["points"]) == 5


def test_the_wheel_scrolls_the_page_until_the_reader_is_in_the_explorer(page):
    canvas = page.locator(".tx-canvas")
    canvas.scroll_into_view_if_needed()
    box = canvas.bounding_box()
    centre = (box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    view = "() => JSON.stringify(tcbviz.explorer.instances[0].camera)"
    camera = page.evaluate(view)
    top = page.evaluate("() => window.scrollY")
    page.mouse.move(*centre)
    page.mouse.wheel(0, 300)
    page.wait_for_timeout(100)
    assert page.evaluate("() => window.scrollY") > top  # the page scrolled
    assert page.evaluate(view) == camera  # and the view did not zoom
    assert page.is_visible(".tx-hint") and "Ctrl" in page.inner_text(".tx-hint")
    canvas.scroll_into_view_if_needed()
    box = canvas.bounding_box()
    centre = (box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    page.mouse.move(*centre)
    page.keyboard.down("Control")
    page.mouse.wheel(0, 300)
    page.keyboard.up("Control")
    assert page.evaluate(view) != camera  # Ctrl + wheel zooms
    page.click("p >> nth=0")
    zoomed = page.evaluate(view)
    canvas.scroll_into_view_if_needed()
    page.mouse.click(*screen_of(page, [200, 170]))  # empty canvas: the reader is in it
    zoomed = page.evaluate(view)
    top = page.evaluate("() => window.scrollY")
    page.mouse.wheel(0, -300)
    assert page.evaluate(view) != zoomed and page.evaluate("() => window.scrollY") == top


@pytest.mark.parametrize("field", ["tension for all keys value", "tension value"])
@pytest.mark.parametrize("typed", ["", "1.5", "-"])
def test_a_cleared_or_bad_dial_is_refused_and_keeps_its_value(page, field, typed):
    _click_key(page, 3)
    box = page.locator(f"input[aria-label='{field}']")
    box.fill("0.25")
    box.press("Enter")
    box.blur()
    before = page_state(page)
    assert 0.25 in before["tension"]
    box.fill("")
    box.press_sequentially(typed)  # "-" alone is an unreadable number: the field's value is ""
    box.press("Enter")
    box.blur()
    assert page_state(page) == before  # not read as 0
    assert box.input_value() == "0.25"  # the field shows the value kept
    message = page.inner_text(".tx-error >> nth=0")
    assert message.startswith("ValueError: tension") and "must be a number in [-1, 1]" in message, message


def test_play_is_named_for_what_it_does_and_axe_passes_while_playing(page):
    from test_explorer_access import _axe

    button = page.locator("button:text-is('play')")
    assert button.get_attribute("aria-label") == "play the motion in real time"
    button.click()
    pause = page.locator("button:has-text('pause')")
    assert pause.get_attribute("aria-label") == "pause the motion"
    assert _axe(page) == []
    pause.click()
    assert (
        page.locator("button:text-is('play')").get_attribute("aria-label") == "play the motion in real time"
    )


def test_beyond_the_link_limit_the_page_address_is_cleared_and_says_why(page):
    link = lambda: unquote(page.evaluate("() => window.location.hash"))  # noqa: E731
    _click_key(page, 2)
    page.keyboard.press("ArrowRight")
    assert json.loads(link()[1:])["points"][2] == [143, 86]  # a small curve lives in the link
    rows = "t,x,y\n" + "".join(f"{k},{k % 7},{k % 5}\n" for k in range(2001))
    page.evaluate("(text) => tcbviz.explorer.instances[0].importText('big.csv', text)", rows)
    page.wait_for_function("() => tcbviz.explorer.instances[0].state.points.length === 2001")
    assert link() == ""  # no stale curve: a reload would not bring the old one back
    message = page.inner_text(".tx-error >> nth=0")
    assert "up to 2000 keys" in message and "2001" in message and "key file" in message, message


def _touch(cdp, kind, points, page=None):
    cdp.send(
        "Input.dispatchTouchEvent",
        {"type": kind, "touchPoints": [{"x": x, "y": y, "id": i} for i, (x, y) in points.items()]},
    )
    if page is not None:  # touch moves reach the page aligned to frames: let two pass
        page.evaluate("() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")


@pytest.mark.parametrize("lift", ["first-then-second", "second-then-first", "both-at-once", "cancelled"])
def test_after_a_pinch_in_any_lift_order_taps_add_keys_and_one_finger_does_not_zoom(browser, site, lift):
    """Was a bug: in three of four lift orders a stale pointer kept the pinch on until reload.
    Touches go through Chromium's own input pipeline (CDP Input.dispatchTouchEvent)."""
    ctx, page, problems = open_page(
        browser, (site / "index.html").as_uri(), viewport={"width": 768, "height": 900}, has_touch=True
    )
    page.locator(".tx-canvas").scroll_into_view_if_needed()
    cdp = ctx.new_cdp_session(page)
    camera = "() => JSON.stringify(tcbviz.explorer.instances[0].camera)"
    a, b = screen_of(page, [100, 150]), screen_of(page, [200, 190])
    _touch(cdp, "touchStart", {0: a})
    _touch(cdp, "touchStart", {0: a, 1: b})
    for k in range(1, 6):  # spread apart and drift right: zoom in and pan
        _touch(cdp, "touchMove", {0: (a[0] - 3 * k, a[1] - 4 * k), 1: (b[0] + 13 * k, b[1] + 4 * k)}, page)
    pinched = page.evaluate(camera)
    assert pinched != "null"
    last = {0: (a[0] - 15, a[1] - 20), 1: (b[0] + 65, b[1] + 20)}
    if lift == "first-then-second":
        _touch(cdp, "touchEnd", {1: last[1]}, page)
        _touch(cdp, "touchEnd", {}, page)
    elif lift == "second-then-first":
        _touch(cdp, "touchEnd", {0: last[0]}, page)
        _touch(cdp, "touchEnd", {}, page)
    elif lift == "both-at-once":
        _touch(cdp, "touchEnd", {}, page)
    else:
        _touch(cdp, "touchCancel", {}, page)
    keys = len(page_state(page)["points"])
    assert page.evaluate("() => tcbviz.explorer.instances[0].pinching") is False
    assert page.evaluate("() => Object.keys(tcbviz.explorer.instances[0].pointers).length") == 0
    assert page.evaluate(camera) == pinched  # lifting the fingers moved nothing
    spot = screen_of(page, [78, 170])  # inside the first loop, far from every key
    box = page.locator(".tx-canvas").bounding_box()
    assert box["x"] < spot[0] < box["x"] + box["width"] and box["y"] < spot[1] < box["y"] + box["height"]
    _touch(cdp, "touchStart", {5: spot}, page)  # a tap on empty canvas adds a key
    _touch(cdp, "touchEnd", {}, page)
    assert len(page_state(page)["points"]) == keys + 1
    after = page.evaluate(camera)
    _touch(cdp, "touchStart", {6: spot}, page)  # one finger drags out a box: no zoom
    for k in range(1, 5):
        _touch(cdp, "touchMove", {6: (spot[0] + 15 * k, spot[1] + 10 * k)}, page)
    _touch(cdp, "touchEnd", {}, page)
    assert page.evaluate(camera) == after
    assert problems == []
    ctx.close()


def test_two_fingers_moved_together_pan_the_view(browser, site):
    """Their spread kept, their midpoint moved 60 px right and 30 px down: the view moves with
    them, so the data under the fingers stays under them (to the pixel), and nothing zooms."""
    ctx, page, problems = open_page(
        browser, (site / "index.html").as_uri(), viewport={"width": 768, "height": 900}, has_touch=True
    )
    page.locator(".tx-canvas").scroll_into_view_if_needed()
    cdp = ctx.new_cdp_session(page)
    a, b = screen_of(page, [100, 150]), screen_of(page, [200, 190])
    width = page.evaluate("() => tcbviz.explorer.instances[0].svg.viewBox.baseVal.width")
    _touch(cdp, "touchStart", {0: a}, page)
    _touch(cdp, "touchStart", {0: a, 1: b}, page)
    for k in range(1, 7):
        _touch(cdp, "touchMove", {0: (a[0] + 10 * k, a[1] + 5 * k), 1: (b[0] + 10 * k, b[1] + 5 * k)}, page)
    _touch(cdp, "touchEnd", {}, page)
    moved = screen_of(page, [100, 150])
    assert moved == pytest.approx([a[0] + 60, a[1] + 30], abs=1.0)
    assert page.evaluate("() => tcbviz.explorer.instances[0].svg.viewBox.baseVal.width") == pytest.approx(
        width
    )
    assert problems == []
    ctx.close()


@pytest.mark.parametrize("scale", [1e-3, 1.0, 1e4])
def test_a_curve_of_any_size_fills_the_fitted_view(page, scale):
    """Was a bug: a padding of at least 20 data units drew a curve in [0, 1] on 1-15 % of the
    canvas. The fitted view holds the curve's Bézier hull with a tenth of its size around it."""
    keys = json.dumps({"points": [[0, 0], [0.5 * scale, scale], [scale, 0]]})
    page.evaluate("(t) => tcbviz.explorer.instances[0].importText('small.json', t)", keys)
    page.click("button:has-text('fit to curve')")
    ratio = page.evaluate(
        """() => { const ex = tcbviz.explorer.instances[0], c = ex.svg.getBoundingClientRect();
                   let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
                   ex.svg.querySelectorAll('.tx-keydot').forEach(d => { const r = d.getBoundingClientRect();
                     x0 = Math.min(x0, r.x + r.width / 2); x1 = Math.max(x1, r.x + r.width / 2);
                     y0 = Math.min(y0, r.y + r.height / 2); y1 = Math.max(y1, r.y + r.height / 2); });
                   return Math.max((x1 - x0) / c.width, (y1 - y0) / c.height); }"""
    )
    assert ratio > 0.5, ratio  # the keys span more than half the canvas
