"""The explorer's accessibility (issue 18), in real headless Chromium: axe-core finds nothing
in any mode, light or dark, at 360, 768 and 1280 px; and each item axe cannot judge has a
test of its own: the timeline's sliders, the speed plot's text alternative, one tab stop for
hundreds of keys, contrast, 24 px targets and near misses, Ctrl+Z in a field, the live region.

Oracles: axe-core 4.14 (npm, pinned in .ci/node), WCAG's contrast formula, TCBSpline for the
speeds the text alternative reads out, and the DOM's own hit testing for the targets.
Screenshots of every mode land beside the test site, to look at.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from helpers import (
    NOTE_KEYS,
    ROOT,
    open_page,
    page_state,
    require,
    screen_of,
    spline_of,
)

from tcbviz import TCBSpline

AXE = ROOT / ".ci" / "node" / "node_modules" / "axe-core" / "axe.min.js"
TAGS = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa", "wcag22aa", "best-practice"]


def _axe(page) -> list[dict]:
    """axe-core's violations inside the explorer (the theme around it is not ours to judge)."""
    require(AXE.exists(), "axe-core (npm ci in .ci/node)")
    page.add_script_tag(path=str(AXE))
    return page.evaluate(
        """(tags) => axe.run(document.querySelector('.tcbviz-explorer'),
                             {runOnly: {type: 'tag', values: tags}, preload: false})
             .then(r => r.violations.map(v => ({id: v.id, help: v.help,
                nodes: v.nodes.slice(0, 3).map(n => n.target.join(' ') + ': ' + n.failureSummary)})))""",
        TAGS,
    )


MODES = {
    "plain": "",
    "table": "document.querySelector('.tx-tablebox').open = true;",
    "ab": "ex.keepA(); ex.change(st => { st.tension[3] = 0.8; }, {});",
    "3d": "ex.root.querySelector('select[aria-label=preset]').value = 'camera path (3-D keys)';"
    " ex.root.querySelector('select[aria-label=preset]').dispatchEvent(new Event('change'));",
    "zoomed": "ex.zoomBy(0.4); ex.root.querySelector('.tx-show').open = true;"
    " ex.root.querySelector('.tx-files').open = true;",
    # every overlay at once: the grid and its numbers, the comb and its length, the vectors'
    # key, beads, phantoms, all four rules, and the graph view with a key chosen
    "overlays": "ex.change(st => { Object.keys(st.show).forEach(k => { st.show[k] = true; }); }, {});"
    " ex.select([2]); ex.refreshSelection(); ex.showTime(0.4);"
    " ex.root.querySelector('.tx-show').open = true;",
    # axe runs while the motion plays (times stretched so that it plays for an hour, however
    # slow the machine): the button then reads "pause", and so must its name
    "playing": "ex.change(st => { st.times = st.times.map(t => t * 720); }, {}); ex.playButton.click();",
}


WIDTHS = (360, 768, 1280)


def _schemes(width: int) -> list[str]:
    """The colour scheme each mode is scanned in at ``width``, light and dark in turn.

    Every pair of mode and width, mode and scheme, and width and scheme is scanned (a
    pairwise cover of the 42 combinations in 21): the explorer's CSS has one width query
    (the canvas's height) and one scheme query (its colours), neither inside the other, so
    what a width changes (layout, overflow, targets) and what a scheme changes (contrast)
    are each seen in every mode."""
    start = WIDTHS.index(width)
    return [("light", "dark")[(start + i) % 2] for i in range(len(MODES))]


@pytest.mark.parametrize("width", WIDTHS)
def test_axe_finds_no_violation_in_any_mode(browser, site, width):
    shots = site.parent / "screenshots"
    shots.mkdir(exist_ok=True)
    for (mode, setup), scheme in zip(MODES.items(), _schemes(width)):
        ctx, page, problems = open_page(
            browser,
            (site / "index.html").as_uri(),
            viewport={"width": width, "height": 1000},
            color_scheme=scheme,
        )
        page.evaluate(f"() => {{ const ex = tcbviz.explorer.instances[0]; {setup} }}")
        page.wait_for_timeout(50)
        playing = "tcbviz.explorer.instances[0].playing"
        assert page.evaluate(playing) is (mode == "playing")
        page.screenshot(path=str(shots / f"explorer-{mode}-{width}-{scheme}.png"), full_page=True)
        assert _axe(page) == [], (mode, width, scheme)
        assert page.evaluate(playing) is (mode == "playing")  # axe saw the mode it was meant to
        overflow = page.evaluate(
            "() => { const e = document.querySelector('.tcbviz-explorer');"
            " return e.scrollWidth - e.clientWidth; }"
        )
        assert overflow <= 1, (mode, width, overflow)
        assert problems == [], problems
        ctx.close()


def test_the_timeline_ticks_are_sliders_that_the_arrow_keys_move(browser, site):
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    ticks = page.locator(".tx-tick[role=slider]")
    assert ticks.count() == 6
    tick = ticks.nth(2)
    assert tick.get_attribute("aria-valuemin") == "1" and tick.get_attribute("aria-valuemax") == "3"
    assert tick.get_attribute("aria-valuetext") == "t = 2.0" and tick.get_attribute("aria-valuenow") == "2"
    assert [ticks.nth(i).get_attribute("tabindex") for i in range(6)] == ["0"] + ["-1"] * 5  # one tab stop
    tick.focus()
    page.keyboard.press("ArrowRight")
    assert page_state(page)["times"][2] == 2.01
    page.keyboard.press("Shift+ArrowLeft")
    assert page_state(page)["times"][2] == 1.91
    focused = "document.activeElement.getAttribute('aria-label')"
    assert page.evaluate(focused) == "time of key 2"
    page.keyboard.press("Control+ArrowRight")  # on to the next tick
    assert page.evaluate(focused) == "time of key 3"
    assert page.evaluate("document.activeElement.getAttribute('aria-valuetext')") == "t = 3.0"
    assert problems == []
    ctx.close()


def test_the_speed_plot_has_a_text_alternative_with_the_speeds_at_the_keys(browser, site):
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    page.evaluate("() => tcbviz.explorer.instances[0].change(st => { st.continuity[2] = -0.5; }, {})")
    plot = page.locator(".tx-speed")
    assert plot.get_attribute("role") == "img"
    described = page.locator("#" + plot.get_attribute("aria-describedby")).text_content()
    state = page_state(page)
    spline = TCBSpline(state["points"], state["times"], continuity=state["continuity"], ends=state["ends"])
    number = r"[\d.e+-]*\d"
    pattern = rf"key (\d+) at t = [\d.]+: (?:arriving ({number}))?(?:, )?(?:leaving ({number}))?"
    found = re.findall(pattern, described)
    assert len(found) == 6
    for key, arriving, leaving in found:
        i = int(key)
        if arriving:
            assert float(arriving) == pytest.approx(np.linalg.norm(spline.incoming[i]), rel=1e-5)
        if leaving:
            assert float(leaving) == pytest.approx(np.linalg.norm(spline.outgoing[i]), rel=1e-5)
    assert problems == []
    ctx.close()


def test_five_hundred_keys_are_one_tab_stop_with_ctrl_arrows_between_them(browser, site):
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    page.evaluate(
        """() => { const pts = []; for (let i = 0; i < 500; i++) pts.push([i * 4, 50 * Math.sin(i / 9)]);
                   tcbviz.explorer.instances[0].importText('k.json', JSON.stringify({points: pts})); }"""
    )
    assert page.locator(".tx-keydot").count() == 500
    stops = page.evaluate(
        "() => [...document.querySelector('.tcbviz-explorer').querySelectorAll('[tabindex]')]"
        ".filter(e => e.tabIndex >= 0 && e.getAttribute('tabindex') !== '-1').length"
    )
    focusable = page.evaluate(
        "() => [...document.querySelector('.tcbviz-explorer')"
        ".querySelectorAll('button, input, select, textarea, summary')]"
        ".filter(e => !e.disabled).length"
    )
    assert stops == 2  # one for the keys, one for the timeline's ticks
    assert stops + focusable < 80  # not a thousand tab stops
    page.focus(".tx-keydot[tabindex='0']")
    page.keyboard.press("Control+ArrowRight")
    page.keyboard.press("Control+ArrowRight")
    assert page.evaluate("tcbviz.explorer.instances[0].keyNodes.indexOf(document.activeElement)") == 2
    page.keyboard.press("End")
    assert page.evaluate("tcbviz.explorer.instances[0].keyNodes.indexOf(document.activeElement)") == 499
    assert page.locator(".tx-keydot[tabindex='0']").count() == 1
    assert problems == []
    ctx.close()


ACTIVE = """() => { const e = document.activeElement;
  return [e.tagName.toLowerCase(), e.getAttribute('aria-label') || e.textContent.trim().slice(0, 40),
          !!e.closest('.tcbviz-explorer')]; }"""
KEY_IN_FOCUS = "tcbviz.explorer.instances[0].keyNodes.indexOf(document.activeElement)"
CHOSEN = "tcbviz.explorer.instances[0].selection"


def _tab_order(page) -> list[list]:
    """What Tab reaches, from the explorer's first control until the focus leaves it."""
    page.focus(".tcbviz-explorer select")
    stops = []
    for _ in range(200):
        stop = page.evaluate(ACTIVE)
        if not stop[2]:
            return stops
        stops.append(stop[:2])
        page.keyboard.press("Tab")
    raise AssertionError("Tab never left the explorer")


def test_tab_reaches_only_named_controls_and_the_end_tangent_handles(browser, site):
    """Was: the group of keys was a tab stop of its own (nothing to do there: Chromium makes an
    SVG element with a focus listener focusable), and the end-tangent handles were unreachable."""
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    stops = _tab_order(page)
    assert [tag for tag, _ in stops if tag in ("g", "svg")] == []
    assert all(name for _, name in stops), stops
    assert sum(name.startswith("key ") for _, name in stops) == 1  # one stop for all keys
    assert not any("tangent handle" in name for _, name in stops)  # no given tangents yet
    page.select_option("select[aria-label=ends]", "tangents")
    handles = [name for _, name in _tab_order(page) if "tangent handle" in name]
    assert handles == ["start tangent handle: arrows move it", "end tangent handle: arrows move it"]
    assert problems == []
    ctx.close()


def test_the_arrows_move_an_end_tangent_handle_as_a_drag_would(browser, site):
    """Oracle, by hand: the tip is P0 + (Δ0/3) T0, so a tip moved by (1, 0) gives
    T0 + (3/Δ0, 0); the page's spline then leaves key 0 with that tangent (TCBSpline's)."""
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    page.select_option("select[aria-label=ends]", "tangents")
    before = page_state(page)
    page.focus(".tx-tip >> nth=0")
    page.keyboard.press("ArrowRight")
    page.keyboard.press("Shift+ArrowUp")  # ten units up on screen: +10 in y, y pointing up
    after = page_state(page)
    delta = before["times"][1] - before["times"][0]
    expected = [before["ends"][0][0] + 3 / delta, before["ends"][0][1] + 30 / delta]
    assert after["ends"][0] == pytest.approx(expected, rel=1e-12) and after["ends"][1] == before["ends"][1]
    assert after["points"] == before["points"]  # the keys stayed where they were
    spline = spline_of(after)
    assert spline.outgoing[0] == pytest.approx(expected, rel=1e-12)
    assert page.evaluate("document.activeElement.getAttribute('aria-label')").startswith("start tangent")
    assert problems == []
    ctx.close()


def test_the_keyboard_chooses_several_keys_clears_the_choice_and_adds_a_key(browser, site):
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    page.focus(".tx-keydot[tabindex='0']")
    page.keyboard.press("Control+ArrowRight")  # key 1, chosen
    page.keyboard.press("Control+Shift+ArrowRight")
    page.keyboard.press("Control+Shift+ArrowRight")
    assert page.evaluate(CHOSEN) == [1, 2, 3] and page.evaluate(KEY_IN_FOCUS) == 3
    page.keyboard.press(" ")  # key 3 out again
    assert page.evaluate(CHOSEN) == [1, 2] and page.evaluate(KEY_IN_FOCUS) == 3
    page.keyboard.press("Control+ArrowLeft")
    page.keyboard.press("Control+ArrowLeft")
    page.keyboard.press("Control+ArrowLeft")  # key 0: the choice moves there
    page.keyboard.press(" ")
    assert page.evaluate(CHOSEN) == [], "Space takes a chosen key out"
    page.keyboard.press(" ")
    page.keyboard.press("Control+Shift+End")
    assert page.evaluate(CHOSEN) == [0, 5]
    page.keyboard.press("ArrowUp")  # both chosen keys move
    moved = page_state(page)["points"]
    assert moved[0] == [14, 257] and moved[5] == [270, 87] and moved[2] == NOTE_KEYS[2]
    page.keyboard.press("Escape")
    assert page.evaluate(CHOSEN) == [] and page.evaluate(KEY_IN_FOCUS) == 5
    assert page.text_content(".tcbviz-explorer [aria-live=polite]") == "no key chosen"

    # Insert adds a key on the curve halfway in time to the next key: Python's point there
    state = page_state(page)
    page.keyboard.press("Control+Home")
    page.keyboard.press("Control+ArrowRight")
    page.keyboard.press("Control+ArrowRight")  # key 2
    page.keyboard.press("Insert")
    added = page_state(page)
    t = (state["times"][2] + state["times"][3]) / 2
    assert len(added["points"]) == 7 and added["times"][3] == t
    spline = spline_of(state)
    assert added["points"][3] == pytest.approx(spline(t), abs=1e-9)
    assert page.evaluate(KEY_IN_FOCUS) == 3 and page.evaluate(CHOSEN) == [3]
    page.keyboard.press("End")
    page.keyboard.press("+")  # from the last key of an open curve: halfway to the one before
    assert len(page_state(page)["points"]) == 8 and page.evaluate(CHOSEN) == [6]
    assert problems == []
    ctx.close()


def _luminance(rgb: tuple[float, ...]) -> float:
    """WCAG 2 relative luminance of an sRGB colour (0-255 channels)."""
    c = [v / 255 for v in rgb[:3]]
    lin = [v / 12.92 if v <= 0.04045 else ((v + 0.055) / 1.055) ** 2.4 for v in c]
    return 0.2126 * lin[0] + 0.7152 * lin[1] + 0.0722 * lin[2]


def _contrast(a, b) -> float:
    la, lb = sorted((_luminance(a), _luminance(b)), reverse=True)
    return (la + 0.05) / (lb + 0.05)


def _rgb(text: str) -> tuple[float, ...]:
    return tuple(float(v) for v in re.findall(r"[\d.]+", text)[:3])


@pytest.mark.parametrize("scheme", ["light", "dark"])
def test_every_text_has_contrast_of_at_least_4_5(browser, site, scheme):
    """Was a bug: the dark-mode error text was 3.7:1. Every text node's colour against the
    background it is drawn on (the explorer's, which is opaque, or a hint's own), computed
    with WCAG's formula."""
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri(), color_scheme=scheme)
    page.evaluate(
        "() => tcbviz.explorer.instances[0].change(st => { st.tension[2] = 3; }, {})"
    )  # an error shows
    assert page.inner_text(".tx-error >> nth=0") != ""
    pairs = page.evaluate(
        """() => { const root = document.querySelector('.tcbviz-explorer');
          root.querySelectorAll('details').forEach(d => d.open = true);
          const bg = getComputedStyle(root).backgroundColor, out = [];
          const walk = document.createTreeWalker(root, NodeFilter.SHOW_TEXT);
          for (let n = walk.nextNode(); n; n = walk.nextNode()) {
            if (!n.textContent.trim()) continue;
            const e = n.parentElement, s = getComputedStyle(e);
            if (s.visibility === 'hidden' || e.closest('.tx-sr')) continue;
            const colour = e.namespaceURI.endsWith('svg') ? s.fill : s.color;
            let under = bg;  // the nearest opaque background: the explorer's, or a badge's own
            for (let a = e; a && a !== root; a = a.parentElement) {
              const b = getComputedStyle(a).backgroundColor;
              if (b && b !== 'rgba(0, 0, 0, 0)' && b !== 'transparent') { under = b; break; }
            }
            out.push([e.tagName + '.' + (e.getAttribute('class') || ''), colour, under]);
          }
          return out; }"""
    )
    assert len(pairs) > 30
    low = [
        (name, round(_contrast(_rgb(fg), _rgb(bg)), 2))
        for name, fg, bg in pairs
        if _contrast(_rgb(fg), _rgb(bg)) < 4.5
    ]
    assert low == []
    assert problems == []
    ctx.close()


BOUNDARIES = """() => { const root = document.querySelector('.tcbviz-explorer');
  root.querySelectorAll('details').forEach(d => d.open = true);
  const bg = getComputedStyle(root).backgroundColor;
  return [...root.querySelectorAll('select, input:not([type=range]):not([type=checkbox]), button, textarea,'
                                    + ' .tx-canvas, .tx-side')]
    .filter(e => e.getClientRects().length)
    .map(e => [e.tagName + '.' + (e.getAttribute('class') || '') + ' ' + (e.getAttribute('aria-label') || ''),
               getComputedStyle(e).borderTopColor, bg]); }"""


@pytest.mark.parametrize("scheme", ["light", "dark"])
def test_every_control_boundary_has_contrast_of_at_least_3(browser, site, scheme):
    """Was 1.18:1 (light) and 1.45:1 (dark): the fields', buttons' and the canvas's borders
    took the theme's hairline colour. WCAG 1.4.11 asks 3:1 for what shows a control's extent."""
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri(), color_scheme=scheme)
    boundaries = page.evaluate(BOUNDARIES)
    assert len(boundaries) > 20 and any("tx-canvas" in name for name, _, _ in boundaries)
    low = [
        (n, round(_contrast(_rgb(c), _rgb(bg)), 2))
        for n, c, bg in boundaries
        if _contrast(_rgb(c), _rgb(bg)) < 3
    ]
    assert low == []
    assert problems == []
    ctx.close()


def _dial_widths(page) -> dict[str, float]:
    return page.evaluate(
        "() => Object.fromEntries([...document.querySelectorAll('.tx-dials input[type=range]')]"
        ".map(e => [e.getAttribute('aria-label'), e.getBoundingClientRect().width]))"
    )


def _first_dial(page) -> tuple[dict, dict]:
    """Where the first dial's name and its all-keys slider pair are."""
    return tuple(
        page.locator(sel).first.bounding_box() for sel in (".tx-dials > label", ".tx-dials .tx-pair")
    )


def test_the_dials_are_wide_on_a_phone_and_side_by_side_on_a_desk(browser, site):
    """Was 44 px per slider at 360 px: the name, the all-keys and the chosen-keys dials shared
    one row. On a narrow explorer the name goes above, the two sliders share the width, each
    with its number under it."""
    url = (site / "index.html").as_uri()
    ctx, page, problems = open_page(browser, url, viewport={"width": 360, "height": 800})
    narrow = _dial_widths(page)
    assert len(narrow) == 6 and min(narrow.values()) >= 120, narrow
    label, pair = _first_dial(page)
    assert label["y"] + label["height"] <= pair["y"] + 1  # the name above its sliders
    assert problems == []
    ctx.close()
    ctx, page, problems = open_page(browser, url, viewport={"width": 1280, "height": 800})
    label, pair = _first_dial(page)
    assert label["x"] + label["width"] <= pair["x"] and abs(label["y"] - pair["y"]) < pair["height"]
    assert min(_dial_widths(page).values()) >= 80
    assert problems == []
    ctx.close()


def test_targets_are_24_px_at_360_px_and_a_near_miss_never_adds_a_key(browser, site):
    ctx, page, problems = open_page(
        browser, (site / "index.html").as_uri(), viewport={"width": 360, "height": 900}
    )
    for i, key in enumerate(NOTE_KEYS):
        box = page.locator(".tx-keydot").nth(i).bounding_box()
        assert box["width"] >= 24 - 1e-6 and box["height"] >= 24 - 1e-6, box
        x, y = screen_of(page, key)
        hit = page.evaluate("([x, y]) => document.elementFromPoint(x, y).getAttribute('class')", [x + 11, y])
        assert "tx-keydot" in hit  # 11 px off the centre is still the key
    small = page.evaluate(
        """() => [...document.querySelector('.tcbviz-explorer')
              .querySelectorAll('button, select, input, summary')]
            .filter(e => e.offsetParent !== null && e.type !== 'file')
            .map(e => e.type === 'checkbox' ? e.closest('label') : e)  // a checkbox's target is its label
            .map(e => [e.tagName + ' ' + (e.getAttribute('aria-label') || e.textContent),
                       e.getBoundingClientRect().height])
            .filter(([_, h]) => h < 24)"""
    )
    assert small == []
    # a near miss (18 px from key 2, beyond its target): chooses key 2, adds nothing
    x, y = screen_of(page, NOTE_KEYS[2])
    page.mouse.click(x + 18, y)
    assert len(page_state(page)["points"]) == 6
    assert page.evaluate("tcbviz.explorer.instances[0].selection") == [2]
    assert problems == []
    ctx.close()


def test_ctrl_z_in_a_text_field_undoes_the_field_not_the_curve(browser, site):
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    page.evaluate("() => tcbviz.explorer.instances[0].change(st => { st.points[1] = [20, 90]; }, {})")
    page.focus(".tx-keydot >> nth=2")
    field = "input[aria-label='time of the selected key']"
    page.click(field)
    page.keyboard.type("7")
    page.keyboard.press("Control+z")
    assert page_state(page)["points"][1] == [20, 90]  # the curve's last change stays
    page.focus(".tx-keydot >> nth=2")
    page.keyboard.press("Control+z")  # outside a field, Ctrl+Z undoes the curve
    assert page_state(page)["points"][1] == [14, 86]
    assert problems == []
    ctx.close()


def test_a_polite_live_region_says_what_changed(browser, site):
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    live = page.locator(".tx-panel [aria-live=polite]")
    assert live.count() == 1
    page.focus(".tx-keydot >> nth=3")
    page.fill("input[aria-label='tension value']", "0.5")
    page.dispatch_event("input[aria-label='tension value']", "change")
    assert live.text_content() == "key 3 tension 0.5"
    page.focus(".tx-keydot >> nth=3")
    page.keyboard.press("Delete")
    assert live.text_content() == "deleted key 3"
    assert problems == []
    ctx.close()


def test_at_768_px_the_themes_back_to_top_button_stays_off_and_labels_are_readable(browser, site):
    """Was a bug: furo's "back to top" button covered the legend at 768 px, and the speed plot's
    label was 6.6 px tall at 360 px (an SVG text scaled down with its plot)."""
    for width in (360, 768):
        ctx, page, problems = open_page(
            browser, (site / "index.html").as_uri(), viewport={"width": width, "height": 700}
        )
        page.mouse.wheel(0, 600)
        page.evaluate("() => window.scrollTo(0, 500)")
        page.wait_for_timeout(100)
        shown = page.evaluate(
            "() => [...document.querySelectorAll('.back-to-top')]"
            ".filter(b => getComputedStyle(b).display !== 'none').length"
        )
        assert shown == 0
        heights = page.evaluate(
            "() => [...document.querySelectorAll('.tx-speed text')].filter(t => t.textContent)"
            ".map(t => t.getBoundingClientRect().height)"
        )
        assert heights and min(heights) >= 11, (width, min(heights))
        assert problems == []
        ctx.close()
