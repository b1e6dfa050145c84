"""What the explorer draws to be read: the canvas's axis numbers, the pointer's coordinates and
the key numbers, the arrowheads of the vectors, and the graph view (each coordinate against
time, with its keys and handles, editable there).

Oracles: the browser's own screen matrix of the canvas (where a data point is drawn), the
speed plot's time axis, TCBSpline for every value and tangent the graph draws, the grid's
own lines, and the pixels of a screenshot for the arrowheads.
"""

from __future__ import annotations

import io
import itertools
import re

import numpy as np
import pytest
from helpers import NOTE_KEYS, open_page, page_state, screen_of, spline_of


@pytest.fixture
def page(browser, site):
    ctx, page, problems = open_page(browser, (site / "index.html").as_uri())
    page.locator(".tx-canvas").scroll_into_view_if_needed()
    yield page
    assert problems == [], problems
    ctx.close()


def _run(page, code: str):
    return page.evaluate(f"() => {{ const ex = tcbviz.explorer.instances[0]; {code} }}")


# ---- the canvas: axis numbers, read-out, key numbers ------------------------------------------

AXIS_NUMBERS = """() => Array.from(document.querySelectorAll('.tx-axisnumbers text'), t => {
  const b = t.getBoundingClientRect();
  return [t.getAttribute('text-anchor') === 'middle' ? 'x' : 'y', Number(t.textContent),
          b.left + b.width / 2, b.top + b.height / 2];
})"""


@pytest.mark.parametrize(
    "setup",
    [
        "",
        "ex.zoomBy(0.3, [100, 120]);",
        "ex.change(s => { s.yDown = true; });",
        "ex.change(s => { s.show.grid = true; });",
    ],
    ids=["fitted", "zoomed", "y down", "grid"],
)
def test_each_axis_number_stands_where_its_value_is_drawn(page, setup):
    """Oracle: the canvas's screen matrix (the browser's), at each number's centre."""
    _run(page, setup)
    numbers = page.evaluate(AXIS_NUMBERS)
    xs = [n for n in numbers if n[0] == "x"]
    ys = [n for n in numbers if n[0] == "y"]
    assert len(xs) >= 3 and len(ys) >= 3, numbers
    box = page.locator(".tx-canvas").bounding_box()
    for _, value, cx, cy in xs:
        assert abs(screen_of(page, [value, 0])[0] - cx) < 1.0, (value, cx)
        assert box["y"] + box["height"] - 25 < cy < box["y"] + box["height"]  # along the bottom
    for _, value, cx, cy in ys:
        assert abs(screen_of(page, [0, value])[1] - cy) < 1.5, (value, cy)
        assert box["x"] < cx < box["x"] + 60  # along the left edge
    steps = {round(b[1] - a[1], 9) for axis in (xs, ys) for a, b in itertools.pairwise(axis)}
    assert len(steps) == 1, steps  # one step for both axes
    if setup.endswith("grid = true; });"):  # each number on a grid line
        lines = page.get_attribute(".tx-grid path", "d")
        grid_x = {round(float(x), 6) for x in re.findall(r"M(-?[\d.e+-]+) [-\d.e+]+V", lines)}
        assert {round(v, 6) for _, v, _, _ in xs} <= grid_x


def test_the_grid_covers_the_whole_canvas_beside_the_fitted_view(page):
    """Was a bug: the grid stopped at the fitted box, not at the canvas's edges."""
    _run(page, "ex.change(s => { s.show.grid = true; }); ex.zoomBy(3);")
    grid = page.evaluate(
        "() => { const b = document.querySelector('.tx-grid path').getBoundingClientRect();"
        " return [b.left, b.top, b.right, b.bottom]; }"
    )
    box = page.locator(".tx-canvas").bounding_box()
    assert grid[0] <= box["x"] + 2 and grid[1] <= box["y"] + 2
    assert grid[2] >= box["x"] + box["width"] - 2 and grid[3] >= box["y"] + box["height"] - 2


def test_the_read_out_gives_the_pointers_coordinates_and_a_dragged_keys(page):
    at = screen_of(page, [100, 150])
    page.mouse.move(*at)
    text = page.text_content(".tx-coords")
    x, y = map(float, re.fullmatch(r"x (-?[\d.]+), y (-?[\d.]+)", text).groups())
    per_pixel = _run(page, "return ex.overlayMap.u;")
    assert abs(x - 100) <= per_pixel and abs(y - 150) <= per_pixel, text
    start = screen_of(page, NOTE_KEYS[2])
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(start[0] + 20, start[1] - 10, steps=3)
    point = _run(page, "return ex.state.points[2];")
    shown = re.fullmatch(r"key 2: x (-?[\d.]+), y (-?[\d.]+)", page.text_content(".tx-coords")).groups()
    assert abs(float(shown[0]) - point[0]) <= per_pixel and abs(float(shown[1]) - point[1]) <= per_pixel
    page.mouse.up()
    page.mouse.move(5, 5)  # off the canvas
    assert page.text_content(".tx-coords") == ""


KEY_NUMBERS = """() => Array.from(document.querySelectorAll('.tx-keynumber'), t => {
  const b = t.getBoundingClientRect();
  return [Number(t.textContent), b.left + b.width / 2, b.top + b.height / 2]; })"""


def _import_keys(page, n: int, point: str) -> None:
    """Import ``n`` keys, key i at the JavaScript expression ``point``, and wait for them."""
    _run(
        page,
        f"const p = []; for (let i = 0; i < {n}; i++) p.push({point});"
        " ex.importText('k.json', JSON.stringify({points: p}));",
    )
    page.wait_for_function("!tcbviz.explorer.instances[0].importing")


def test_each_key_is_numbered_beside_it_and_the_number_follows_a_drag(page):
    labels = page.evaluate(KEY_NUMBERS)
    assert sorted(n for n, _, _ in labels) == list(range(6))
    for n, cx, cy in labels:
        kx, ky = screen_of(page, NOTE_KEYS[n])
        assert 5 < cx - kx < 20 and 5 < ky - cy < 20, (n, cx - kx, ky - cy)  # up and to the right
    start = screen_of(page, NOTE_KEYS[3])
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(start[0] - 40, start[1] + 30, steps=4)
    ((n, cx, cy),) = [label for label in page.evaluate(KEY_NUMBERS) if label[0] == 3]
    kx, ky = screen_of(page, _run(page, "return ex.state.points[3];"))  # data-state waits for the release
    assert 5 < cx - kx < 20 and 5 < ky - cy < 20
    page.mouse.up()


def test_beyond_a_hundred_keys_only_the_chosen_keys_are_numbered(page):
    _import_keys(page, 150, "[i, (i % 7) * 3]")
    assert page.locator(".tx-keynumber").count() == 0
    _run(page, "ex.select([17, 90]); ex.refreshSelection(); ex.draw();")
    assert sorted(n for n, _, _ in page.evaluate(KEY_NUMBERS)) == [17, 90]


def _velocity_pixels(page, heads: bool) -> int:
    """Pixels of the velocity's colour in a box around its arrow's tip."""
    from PIL import Image

    _run(page, "ex.change(s => { s.show.vectors = true; s.show.handles = false; }); ex.showTime(0.3);")
    if not heads:
        _run(page, "document.querySelectorAll('.tx-velocity').forEach(l => l.removeAttribute('marker-end'));")
    tip = page.evaluate(
        """() => { const l = document.querySelector('.tx-canvas .tx-velocity'), m = l.getScreenCTM();
             const x = Number(l.getAttribute('x2')), y = Number(l.getAttribute('y2'));
             return [m.a * x + m.c * y + m.e, m.b * x + m.d * y + m.f]; }"""
    )
    colour = page.evaluate("() => getComputedStyle(document.querySelector('.tx-canvas .tx-velocity')).stroke")
    want = np.array([float(v) for v in re.findall(r"[\d.]+", colour)[:3]])
    shot = Image.open(
        io.BytesIO(page.screenshot(clip={"x": tip[0] - 10, "y": tip[1] - 10, "width": 20, "height": 20}))
    )
    pixels = np.asarray(shot.convert("RGB"), dtype=float).reshape(-1, 3)
    return int((np.abs(pixels - want).max(axis=1) < 40).sum())


def test_the_velocity_and_acceleration_end_in_arrowheads_of_their_colour(page):
    """Oracle: a screenshot; the head adds pixels of the line's colour around the tip."""
    with_heads = _velocity_pixels(page, heads=True)
    pairs = page.evaluate(
        """() => Array.from(document.querySelectorAll('.tx-canvas .tx-dotgroup line'), l => {
             const id = l.getAttribute('marker-end').slice(5, -1);
             const head = document.getElementById(id).querySelector('path');
             return [getComputedStyle(l).stroke, getComputedStyle(head).fill]; })"""
    )
    assert len(pairs) == 2 and all(stroke == fill for stroke, fill in pairs), pairs
    assert page.locator(".tx-vectorkey text").all_text_contents() == [
        "velocity × Δ/3",
        "acceleration × (Δ/3)²",
    ]
    without = _velocity_pixels(page, heads=False)
    assert with_heads >= without + 12, (with_heads, without)


# ---- the graph view ----------------------------------------------------------------------------

GRAPH = """() => {
  const svg = document.querySelector('.tx-graph');
  const ticks = (anchor) => Array.from(svg.querySelectorAll('.tx-axes text'))
      .filter(t => t.getAttribute('text-anchor') === anchor)
      .map(t => [Number(t.textContent), Number(t.getAttribute(anchor === 'middle' ? 'x' : 'y'))]);
  const lines = (name) => Array.from(svg.querySelectorAll('.tx-plot .tx-channel-' + name + ' polyline'),
                                      l => l.getAttribute('points'));
  const keys = Array.from(svg.querySelectorAll('.tx-graphkey'), c =>
      [Number(c.dataset.key), Number(c.dataset.channel),
       Number(c.getAttribute('cx')), Number(c.getAttribute('cy'))]);
  const path = (cls) => svg.querySelector('.tx-graphhandles .' + cls).getAttribute('d');
  return { times: ticks('middle'), values: ticks('end'), x: lines('x'), y: lines('y'), z: lines('z'),
           keys: keys, incoming: path('tx-in'), outgoing: path('tx-out') };
}"""


def _axis(pairs):
    """The linear map from drawn coordinate to value that the axis's numbers give."""
    (v0, p0), (v1, p1) = pairs[0], pairs[-1]
    return lambda p: v0 + (np.asarray(p, dtype=float) - p0) * (v1 - v0) / (p1 - p0)


def _graph(page):
    g = page.evaluate(GRAPH)
    # the value numbers are drawn 4 px below their tick (their baseline): the tick is at y - 4
    g["T"], g["V"] = _axis(g["times"]), _axis([(v, y - 4) for v, y in g["values"]])
    return g


def _points(polylines: list[str]) -> np.ndarray:
    pts = [p.split(",") for line in polylines for p in line.split(" ") if p]
    return np.array(pts, dtype=float)


@pytest.mark.parametrize("three_d", [False, True], ids=["2-D", "3-D"])
def test_the_graph_draws_each_coordinate_against_time_as_tcbspline_gives_it(page, three_d):
    """Oracle: TCBSpline at the time each drawn point stands for (read off the axis numbers);
    a drawn point is within half a pixel of the value."""
    if three_d:
        page.select_option("select[aria-label=preset]", "camera path (3-D keys)")
    g, state = _graph(page), page_state(page)
    spline = spline_of(state)
    channels = ["x", "y", "z"][: len(state["points"][0])]
    assert g["z"] == [] if not three_d else len(g["z"]) > 0
    per_px = abs(g["V"](1) - g["V"](0))
    for c, name in enumerate(channels):
        drawn = _points(g[name])
        t = np.clip(g["T"](drawn[:, 0]), spline.times[0], spline.times[-1])
        np.testing.assert_allclose(g["V"](drawn[:, 1]), spline(t)[:, c], atol=0.6 * per_px + 1e-9)
    # a dot per key per channel, at (time, value)
    assert len(g["keys"]) == len(state["points"]) * len(channels)
    for i, c, x, y in g["keys"]:
        assert g["T"](x) == pytest.approx(spline.times[i], abs=1e-6)
        assert g["V"](y) == pytest.approx(
            state["points"][i][c], abs=1e-6 * max(1, abs(state["points"][i][c]))
        )


def test_the_graph_handles_are_each_channels_bezier_controls(page):
    """Oracle: TCBSpline's tangents: key value ∓ Δ/3 · T, a third of a step away in time."""
    g, state = _graph(page), page_state(page)
    spline = spline_of(state)
    n, times = len(state["points"]), spline.times
    segments = {"incoming": [], "outgoing": []}
    for which in segments:
        for part in g[which].split("M")[1:]:
            a, b = part.split("L")
            segments[which].append([list(map(float, a.split())), list(map(float, b.split()))])
    assert len(segments["incoming"]) == len(segments["outgoing"]) == 2 * n
    for k, ((x0, y0), (x1, _)) in enumerate(segments["incoming"]):
        i, c = divmod(k, 2)
        before = times[i] - times[i - 1] if i else times[1] - times[0]
        assert g["T"](x0) == pytest.approx(times[i] - before / 3, abs=1e-9)
        assert g["V"](y0) == pytest.approx(spline.points[i][c] - before / 3 * spline.incoming[i][c], abs=1e-6)
        assert g["T"](x1) == pytest.approx(times[i], abs=1e-9)
    for k, (_, (x1, y1)) in enumerate(segments["outgoing"]):
        i, c = divmod(k, 2)
        after = times[i + 1] - times[i] if i < n - 1 else times[-1] - times[-2]
        assert g["T"](x1) == pytest.approx(times[i] + after / 3, abs=1e-9)
        assert g["V"](y1) == pytest.approx(spline.points[i][c] + after / 3 * spline.outgoing[i][c], abs=1e-6)


def _graph_key(page, i: int, c: int) -> list[float]:
    return page.evaluate(
        f"""() => {{ const d = document.querySelector('.tx-graphkey[data-key="{i}"][data-channel="{c}"]')
                 .getBoundingClientRect();
             return [d.left + d.width / 2, d.top + d.height / 2]; }}"""
    )


def test_dragging_a_key_in_the_graph_changes_its_time_and_that_coordinate(page):
    page.locator(".tx-graph").scroll_into_view_if_needed()
    g = _graph(page)
    per_t, per_v = g["T"](1) - g["T"](0), g["V"](1) - g["V"](0)  # per viewBox unit
    scale = page.evaluate(
        "() => 1 / document.querySelector('.tx-graph').getScreenCTM().a"
    )  # units per CSS px
    x, y = _graph_key(page, 2, 1)  # key 2's y
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + 30, y - 20, steps=5)
    page.mouse.up()
    state = page_state(page)
    assert state["times"][2] == pytest.approx(round(2 + 30 * scale * per_t, 2), abs=1e-12)  # to 0.01
    assert state["points"][2][1] == pytest.approx(86 + 20 * scale * -per_v, rel=1e-9)
    assert state["points"][2][0] == 142  # the other coordinate stays
    assert state["times"][:2] == [0, 1] and state["times"][3:] == [3, 4, 5]
    assert _run(page, "return ex.selected;") == 2
    # the canvas's key is there too, and one undo takes the whole drag back
    assert page.evaluate("() => document.querySelectorAll('.tx-keydot')[2].getAttribute('cy')") == str(
        state["points"][2][1]
    )
    page.keyboard.press("Control+z")
    assert page_state(page)["times"][2] == 2 and page_state(page)["points"][2] == [142, 86]


def test_a_key_dragged_past_its_neighbour_in_time_stops_before_it(page):
    page.locator(".tx-graph").scroll_into_view_if_needed()
    x, y = _graph_key(page, 2, 0)
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + 400, y, steps=8)
    page.mouse.up()
    times = page_state(page)["times"]
    assert times[1] < times[2] < times[3] == 3, times
    assert page.text_content(".tx-error") == ""


def test_with_frame_snapping_a_graph_drag_lands_on_frames(page):
    page.fill("input[aria-label^='snap key times to frames']", "24")
    page.press("input[aria-label^='snap key times to frames']", "Enter")
    page.locator(".tx-graph").scroll_into_view_if_needed()
    x, y = _graph_key(page, 3, 0)
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + 17, y, steps=3)
    page.mouse.up()
    t = page_state(page)["times"][3]
    assert t != 3 and t * 24 == pytest.approx(round(t * 24), abs=1e-9)


def test_a_canvas_drag_moves_the_graph_keys_as_a_full_drawing_places_them(page):
    start = screen_of(page, NOTE_KEYS[4])
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(start[0] + 25, start[1] + 40, steps=4)
    during = page.evaluate("() => document.querySelector('.tx-graph').innerHTML")
    _run(page, "ex.drawGraph();")
    assert page.evaluate("() => document.querySelector('.tx-graph').innerHTML") == during
    page.mouse.up()


def test_the_graph_view_can_be_turned_off_and_the_link_keeps_it(page):
    page.click("summary:text('show')")
    page.uncheck("input[aria-label='graph view']")
    assert not page.is_visible(".tx-graph")
    assert page_state(page)["show"]["graph"] is False
    assert _run(page, "return decodeURIComponent(location.hash).includes('\"graph\":false');")


def test_two_thousand_keys_draw_in_the_graph_as_paths_with_the_chosen_keys_as_dots(page):
    _import_keys(page, 2000, "[i, 50 * Math.sin(i / 9)]")
    assert page.locator(".tx-graphkeypath").count() == 2 and page.locator(".tx-graphkey").count() == 0
    _run(page, "ex.select([700]); ex.refreshSelection();")
    assert page.locator(".tx-graphkey").count() == 2
    assert page.locator(".tx-graph polyline").count() <= 2 * 256 + 2


# ---- the view holds still ------------------------------------------------------------------------


def test_an_edit_inside_the_view_keeps_it_and_one_that_leaves_it_refits(page):
    """A view that moved under the pointer after every edit was hard to work in: the view now
    stays while the curve fits in it (and fills 60 % of it across); a curve that leaves it,
    "fit to curve" and a new curve fit it afresh (oracle: the canvas's viewBox)."""
    view = "() => document.querySelector('.tx-canvas').getAttribute('viewBox')"
    fitted = page.evaluate(view)
    start = screen_of(page, NOTE_KEYS[2])
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(start[0] + 15, start[1] - 15, steps=3)  # inside: the view stays
    page.mouse.up()
    assert page.evaluate(view) == fitted
    _run(page, "ex.change(s => { s.tension = s.tension.map(() => 0.5); });")  # a dial: the same
    assert page.evaluate(view) == fitted
    start = screen_of(page, page_state(page)["points"][2])
    page.mouse.move(*start)
    page.mouse.down()
    page.mouse.move(start[0], start[1] + 400, steps=4)  # far below: the curve leaves the view
    page.mouse.up()
    refitted = page.evaluate(view)
    assert refitted != fitted
    page.keyboard.press("Control+z")  # back inside the (larger) view: it stays
    assert page.evaluate(view) == refitted
    page.click("button:has-text('fit to curve')")
    assert page.evaluate(view) != refitted
