"""The explorer in real headless Chromium: its evaluator equals TCBSpline, and a reader's
drags, slider moves, keys, links and files do what the docs say.

Oracle: tcbviz.TCBSpline itself, for every number the page computes; the CLI, for the
messages of bad key files. The page is a small Sphinx project built with the real
extension (the same assets the site ships), opened over file:// and over a local server.
"""

from __future__ import annotations

import contextlib
import json
import math
from pathlib import Path

import numpy as np
import pytest
import warm
from helpers import (
    NOTE_KEYS,
    ROOT,
    build_site,
    key_file,
    open_page,
    page_state,
    screen_of,
    serve,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tcbviz import RULES, TCBSpline


@pytest.fixture(scope="module")
def evaluator(browser, site):
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    yield page
    assert problems == []
    ctx.close()


# ---- fidelity: 500 configurations through the page's evaluator ----

EVALUATE = """(c) => {
  try {
    const s = tcbviz.TCB.build(c.options);
    return {ok: true, incoming: s.incoming, outgoing: s.outgoing,
            d: [0, 1, 2].map(o => c.t.map(t => s.derivative(t, o)))};
  } catch (e) { return {ok: false, error: e.name + ': ' + e.message}; }
}"""


@st.composite
def configurations(draw):
    n = draw(st.integers(2, 12))
    d = draw(st.sampled_from([2, 3]))
    ends = draw(st.sampled_from(["natural", "duplicate", "reflect", "closed", "tangents"]))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    points = rng.normal(size=(n, d)) * draw(st.sampled_from([1.0, 50.0, 300.0]))
    steps = rng.uniform(0.05, 4.0, n if ends == "closed" else n - 1)
    times = np.concatenate([[draw(st.floats(-10, 10))], steps]).cumsum()
    per_key = draw(st.booleans())
    params = {
        name: (rng.uniform(-1, 1, n).tolist() if per_key else float(rng.uniform(-1, 1)))
        for name in ("tension", "continuity", "bias")
    }
    given_ends = [rng.normal(size=d).tolist(), rng.normal(size=d).tolist()] if ends == "tangents" else ends
    return {
        "points": points.tolist(),
        "times": times.tolist(),
        "rule": draw(st.sampled_from(list(RULES))),
        "ends": given_ends,
        "match_speed": draw(st.booleans()),
        **params,
    }


def _close(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return np.all(np.abs(a - b) <= 1e-12 * np.maximum(1.0, np.abs(b)))


@settings(max_examples=500, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(config=configurations())
def test_the_page_evaluator_equals_tcbspline(evaluator, config):
    """Positions, both tangents and derivatives 1-2 equal TCBSpline's to 1e-12 relative
    (1e-12 absolute near zero), over n = 2..12 keys in 2-D and 3-D, uneven times, per-key or
    shared τγβ, every rule, every end condition and both speed-matching settings."""
    spline = TCBSpline(
        config["points"], config["times"], **{k: v for k, v in config.items() if k not in ("points", "times")}
    )
    t = np.linspace(spline.times[0], spline.times[-1], 17)
    t = np.concatenate([t, spline.times])  # the keys themselves: the outgoing side
    options = {**{k: v for k, v in config.items() if k != "match_speed"}, "matchSpeed": config["match_speed"]}
    got = evaluator.evaluate(EVALUATE, {"options": options, "t": t.tolist()})
    assert got["ok"], got
    assert _close(got["incoming"], spline.incoming) and _close(got["outgoing"], spline.outgoing)
    for order in (0, 1, 2):
        assert _close(got["d"][order], spline.derivative(t, order)), order


BAD = [
    # the existing error tests' inputs that a page can express, with their options
    ({"points": [[0.0, 0.0]]}, "at least 2 keys; got 1"),
    ({"points": [[0.0, 0.0], [1.0]]}, "rectangular array; row 1 has 1 entries while row 0 has 2"),
    ({"points": [1.0, 2.0, 3.0]}, "for scalar keys pass points[:, None]"),
    ({"points": [["a", "b"], ["c", "d"]]}, "points must be real numbers"),
    ({"points": [[0.0, None], [1.0, 1.0]]}, "points[0, 1]=None is NoneType"),
    ({"points": "01"}, "points must be real numbers, not str"),
    ({"points": [[True, False], [False, True]]}, "points[0, 0]=True is bool"),
    ({"points": [[0.0, 0.0], [1.0, math.nan]]}, "points must be finite: points[1, 1]=nan"),
    ({"points": [[0.0, math.inf], [1.0, 1.0]]}, "points[0, 1]=inf"),
    ({"times": [0, 1]}, "times must have shape (3,); got shape (2,)"),
    ({"times": [0, 1, 2], "ends": "closed"}, "shape (4,) (n + 1 entries for a closed curve)"),
    ({"times": [0, 2, 2]}, "times[2]=2.0 is not greater than times[1]=2.0"),
    ({"times": [0, 3, 1]}, "increase strictly: times[2]=1.0"),
    ({"times": [0, math.nan, 2]}, "times must be finite: times[1]=nan"),
    ({"tension": 1.5}, "tension=1.5 is outside the valid range [-1, 1]"),
    ({"continuity": [0, -1.01, 0]}, "continuity[1]=-1.01 is outside the valid range [-1, 1]"),
    ({"bias": [0, 0]}, "bias must be a scalar or have one value per key, shape (3,); got shape (2,)"),
    ({"tension": "0.5"}, "tension must be real numbers, not str"),
    (
        {"rule": "catmull"},
        "rule must be one of 'eberly', 'kochanek-bartels', 'span', 'barry-goldman'; got 'catmull'",
    ),
    ({"ends": "open"}, "ends must be one of"),
    ({"ends": [[1, 0]]}, "must be a pair (start_tangent, end_tangent); got 1 items"),
    (
        {"ends": [[1, 0, 0], [0, 1]]},
        "ends[0] (start tangent) must have shape (2,) like a point; got shape (3,)",
    ),
    ({"ends": [[1, 0], [0, math.nan]]}, "ends[1] (end tangent)[1]=nan"),
]


@pytest.mark.parametrize(("change", "fragment"), BAD, ids=[b[1][:40] for b in BAD])
def test_bad_input_is_refused_with_pythons_message(evaluator, change, fragment):
    """Oracle: TCBSpline's own message for the same input; the page gives the same text."""
    options = {"points": [[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]], **change}
    python_kwargs = {k: v for k, v in options.items() if k not in ("points", "times")}
    if isinstance(python_kwargs.get("ends"), list):
        python_kwargs["ends"] = tuple(python_kwargs["ends"])
    with pytest.raises((ValueError, TypeError)) as raised:
        TCBSpline(options["points"], options.get("times"), **python_kwargs)
    got = evaluator.evaluate(EVALUATE, {"options": options, "t": []})
    assert not got["ok"]
    assert fragment in str(raised.value)
    assert got["error"] == f"{type(raised.value).__name__}: {raised.value}"


# ---- a reader's interactions ----


def test_a_mouse_drag_moves_the_key_and_the_key_file_by_exactly_the_drag(browser, site):
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    start = screen_of(page, NOTE_KEYS[3])
    scale = page.evaluate("() => document.querySelector('.tx-canvas').getScreenCTM().a")
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(start[0] + 40, start[1] - 25, steps=5)
    page.mouse.up()
    moved = key_file(page)["points"][3]
    # y up, as the note's figures: 25 px up the screen is +25/scale in data
    np.testing.assert_allclose(moved, [142 + 40 / scale, 256 + 25 / scale], atol=1e-9)
    drawn = page.evaluate("() => tcbviz.explorer.instances[0].spline.points[3]")
    np.testing.assert_allclose(drawn, moved)
    assert problems == []
    ctx.close()


def test_a_slider_gives_the_tangents_python_gives(browser, site, tmp_path):
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    page.focus(".tx-keydot >> nth=3")
    page.fill("input[aria-label='continuity value']", "-0.4")
    page.dispatch_event("input[aria-label='continuity value']", "change")
    page.fill("input[aria-label='bias value']", "0.7")
    page.dispatch_event("input[aria-label='bias value']", "change")
    keys = key_file(page)
    assert keys["continuity"][3] == -0.4 and keys["bias"][3] == 0.7 and keys["bias"][2] == 0
    spline = TCBSpline(
        keys["points"],
        keys["times"],
        continuity=keys["continuity"],
        bias=keys["bias"],
        tension=keys["tension"],
        rule=keys["rule"],
        ends=keys["ends"],
        match_speed=keys["match_speed"],
    )
    page_tangents = page.evaluate(
        "() => [tcbviz.explorer.instances[0].spline.incoming, tcbviz.explorer.instances[0].spline.outgoing]"
    )
    # the exported Python rebuilds the same curve, and `tcbviz plot` reads the key file
    snippet = page.input_value("textarea[aria-label='Python that rebuilds this curve']")
    scope: dict = {}
    exec(snippet, scope)
    np.testing.assert_allclose(scope["spline"].outgoing, spline.outgoing, rtol=0, atol=0)
    key_path = tmp_path / "keys.json"
    key_path.write_text(page.input_value("textarea[aria-label='key file for tcbviz plot']"))
    plotted = warm.run("tcbviz", "plot", str(key_path), "--out", str(tmp_path / "k.png"), text=True)
    assert plotted.returncode == 0, plotted.stderr
    np.testing.assert_allclose(page_tangents[0], spline.incoming, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(page_tangents[1], spline.outgoing, rtol=1e-12, atol=1e-12)
    assert problems == []
    ctx.close()


def test_add_delete_keyboard_undo_and_the_url_round_trip(browser, site):
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    # add: a click on empty canvas near the segment between keys 1 and 2
    page.mouse.click(*screen_of(page, [78, 70]))
    state = page_state(page)
    assert len(state["points"]) == 7 and state["times"][2] == 1.5
    # keyboard: the focused key moves by 1, with Shift by 10
    page.focus(".tx-keydot >> nth=0")
    page.keyboard.press("ArrowRight")
    page.keyboard.press("Shift+ArrowDown")
    assert page_state(page)["points"][0] == [15, 246]  # y up: Shift+ArrowDown moves it 10 down
    # delete with the Delete key, then undo it
    page.keyboard.press("Delete")
    assert len(page_state(page)["points"]) == 6
    page.keyboard.press("Control+z")
    assert len(page_state(page)["points"]) == 7
    page.keyboard.press("Control+Shift+z")
    assert len(page_state(page)["points"]) == 6
    # the whole state is in the URL: a reload restores it
    before = page_state(page)
    page.reload()
    page.wait_for_function(
        "window.tcbviz && window.tcbviz.explorer && window.tcbviz.explorer.instances.length > 0"
    )
    assert page_state(page)["points"] == before["points"] and page_state(page)["times"] == before["times"]
    # the last two keys stay
    for _ in range(6):
        page.focus(".tx-keydot >> nth=0")
        page.keyboard.press("Delete")
    assert len(page_state(page)["points"]) == 2
    assert problems == []
    ctx.close()


def test_a_time_that_breaks_the_order_shows_pythons_message_and_keeps_the_curve(browser, site):
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    page.focus(".tx-keydot >> nth=2")
    page.fill("input[aria-label='time of the selected key']", "0.5")
    page.dispatch_event("input[aria-label='time of the selected key']", "change")
    assert (
        page.inner_text(".tx-error")
        == "ValueError: times must increase strictly: times[2]=0.5 is not greater than times[1]=1.0"
    )
    assert page_state(page)["times"] == [0, 1, 2, 3, 4, 5]
    assert problems == []
    ctx.close()


def test_import_of_a_good_and_a_bad_key_file(browser, site, tmp_path):
    good = tmp_path / "keys.csv"
    good.write_text("\ufefft,x,y\n0,10,10\n1,100,50\n3,200,10\n")
    bad = tmp_path / "bad.csv"
    bad.write_text("t,x,weight\n0,0,0\n1,1,1\n")
    cli = warm.run("tcbviz", "plot", "bad.csv", "--out", "x.png", cwd=tmp_path, text=True)
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    page.set_input_files("input[type=file]", str(good))
    page.wait_for_function(
        "JSON.parse(document.querySelector('.tcbviz-explorer').dataset.state).points.length === 3"
    )
    assert page_state(page)["points"] == [[10, 10], [100, 50], [200, 10]] and page_state(page)["times"] == [
        0,
        1,
        3,
    ]
    page.set_input_files("input[type=file]", str(bad))
    page.wait_for_function("document.querySelector('.tx-error').textContent.length > 0")
    assert page.inner_text(".tx-error") == cli.stderr.strip()  # the CLI's own line
    assert len(page_state(page)["points"]) == 3  # the last good curve stays
    assert problems == []
    ctx.close()


@pytest.mark.parametrize("scheme", ["file", "http"])
def test_no_console_error_no_network_and_screenshots(browser, site, scheme, tmp_path_factory):
    """Light and dark, 360 px and 1280 px; the screenshots land beside the site to look at."""
    shots = site.parent / "screenshots"
    shots.mkdir(exist_ok=True)
    with contextlib.ExitStack() as stack:
        base = stack.enter_context(serve(site)) if scheme == "http" else None
        url = f"{base}/index.html" if base else (site / "index.html").as_uri()
        for width in (360, 1280):
            for scheme_name in ("light", "dark"):
                ctx, page, problems = open_page(
                    browser, url, viewport={"width": width, "height": 1100}, color_scheme=scheme_name
                )
                page.evaluate("() => document.querySelector('input[aria-label=\"all four rules\"]').click()")
                page.screenshot(
                    path=str(shots / f"explorer-{scheme}-{width}-{scheme_name}.png"), full_page=True
                )
                overflow = page.evaluate(
                    "() => { const e = document.querySelector('.tcbviz-explorer');"
                    " return e.scrollWidth - e.clientWidth; }"
                )
                assert overflow <= 1, (width, overflow)
                assert problems == [], problems
                ctx.close()


# ---- from a static figure to the explorer ----


@pytest.fixture(scope="module")
def linked_site(tmp_path_factory) -> Path:
    """An explore page and a page with every 2-D figure that has an explorer state."""
    from tcbviz.figures import REGISTRY

    names = [n for n, s in REGISTRY.items() if s.explore is not None]
    pages = {
        "index.rst": "Index\n=====\n\n.. toctree::\n\n   explore\n   figures/all\n   one\n",
        "explore.rst": "Explore\n=======\n\n.. tcbviz-explorer::\n",
        "one.rst": "One\n===\n\n.. tcbviz-explorer::\n   :figure: nonuniform-match-speed\n",
        "figures/all.rst": "Figures\n=======\n\n" + "".join(f".. tcbviz-figure:: {n}\n\n" for n in names),
    }
    return build_site(tmp_path_factory.mktemp("linked"), pages)


SAMPLE = """(ts) => ts.map(t => tcbviz.explorer.instances[0].spline.derivative(t, 0))"""


def _figure_lines(name):
    data = json.loads((ROOT / "figures" / "data" / f"{name}.json").read_text())
    return [np.array(line["xy"]) for ax in data["axes"] for line in ax["lines"] if len(line["xy"]) > 20]


def test_open_in_the_explorer_reproduces_each_figures_curve(browser, linked_site):
    """Oracle: the figure's own data layer. The link's state, evaluated by the page at the
    times the figure sampled, gives one of the curves the figure drew (to 1e-9)."""
    from tcbviz.figures import REGISTRY
    from tcbviz.figures._draw import sample_times

    ctx, page, problems = open_page(browser, (linked_site / "figures" / "all.html").as_uri(), wait=False)
    links = page.eval_on_selector_all(".tcbviz-explore-link a", "as => as.map(a => a.href)")
    names = [n for n, s in REGISTRY.items() if s.explore is not None]
    assert len(links) == len(names)
    for name, href in zip(names, links):
        page.goto(href)
        page.wait_for_function(
            "window.tcbviz && window.tcbviz.explorer && tcbviz.explorer.instances.length > 0"
        )
        state = page_state(page)
        assert state["points"] == REGISTRY[name].explore["points"], name
        times = np.array(page.evaluate("() => tcbviz.explorer.instances[0].spline.times"))
        candidates = [sample_times(times), *(np.linspace(times[0], times[-1], k) for k in (200, 600))]
        drawn = _figure_lines(name)
        found = False
        for t in candidates:
            xy = np.array(page.evaluate(SAMPLE, t.tolist()))
            found |= any(
                line.shape == xy.shape and np.allclose(line, xy, rtol=1e-9, atol=1e-9) for line in drawn
            )
        assert found, f"{name}: no drawn curve equals the explorer's"
    assert problems == []
    ctx.close()


def test_the_figure_option_starts_on_that_figure(browser, linked_site):
    from tcbviz.figures import get

    ctx, page, problems = open_page(browser, (linked_site / "one.html").as_uri())
    state = page_state(page)
    expected = get("nonuniform-match-speed").explore
    assert state["points"] == expected["points"] and state["continuity"] == expected["continuity"]
    assert state["matchSpeed"] is True
    assert problems == []
    ctx.close()


def test_given_end_tangents_with_draggable_handles(browser, site):
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    page.select_option("select[aria-label=ends]", "tangents")
    start = page.evaluate("() => tcbviz.explorer.instances[0].spline.outgoing[0]")
    assert page_state(page)["ends"][0] == start
    tip = page.locator(".tx-tip").first.bounding_box()
    page.mouse.move(tip["x"] + tip["width"] / 2, tip["y"] + tip["height"] / 2)
    page.mouse.down()
    page.mouse.move(tip["x"] + 30, tip["y"] + 20, steps=4)
    page.mouse.up()
    keys = key_file(page)
    assert keys["ends"][0] != start
    spline = TCBSpline(keys["points"], keys["times"], ends=tuple(keys["ends"]), rule=keys["rule"])
    page_out = page.evaluate("() => tcbviz.explorer.instances[0].spline.outgoing")
    np.testing.assert_allclose(page_out, spline.outgoing, rtol=1e-12, atol=1e-12)
    assert problems == []
    ctx.close()


def test_play_moves_in_real_time_pause_holds_and_scrub_jumps(browser, site):
    """One time unit a second, on Playwright's clock (no wall-clock timing: a loaded machine
    cannot break it): after 1 s of play the dot is within one frame of t = 1."""
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri(), clock=True)
    page.click('text="play"')
    page.clock.run_for(1000)
    page.click("text=pause")
    paused = page.evaluate("tcbviz.explorer.instances[0].playTime")
    assert 1.0 - 0.04 <= paused <= 1.0, paused
    assert page.locator(".tx-dot").count() == 1
    assert page.locator(".tx-speed .tx-now").count() == 1 and page.locator(".tx-graph .tx-now").count() == 1
    page.clock.run_for(500)
    assert page.evaluate("tcbviz.explorer.instances[0].playTime") == paused
    page.fill("input[aria-label='scrub the time']", "0.5")
    assert page.evaluate("tcbviz.explorer.instances[0].playTime") == 2.5
    assert problems == []
    ctx.close()


def test_play_survives_a_first_frame_stamped_before_the_click(browser, site):
    """The first animation frame's time can precede the click's (25-50 % of tries): t < t0
    threw, and the button still said 'pause'. Made certain here."""
    early = """
      const raf = window.requestAnimationFrame.bind(window);
      window.requestAnimationFrame = (cb) => raf((now) => cb(now - 40));  // every frame stamped early
    """
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri(), clock=True, init=early)
    page.click('text="play"')
    page.clock.run_for(17)  # one frame, stamped before the click
    first = page.evaluate(
        "[tcbviz.explorer.instances[0].playTime, Number(tcbviz.explorer.instances[0].scrub.value)]"
    )
    assert first == [0, 0], first  # clamped to the curve's first time
    page.clock.run_for(200)
    played = page.evaluate("tcbviz.explorer.instances[0].playTime")
    assert 0 < played <= 0.2 and page.locator("text=pause").count() == 1
    assert problems == []
    ctx.close()
