"""What ``tcbviz plot`` draws: every key on the drawn curve, handles of the right length, key files."""

from __future__ import annotations

import numpy as np
import pytest

from tcbviz import TCBSpline
from tcbviz.cli import main
from tcbviz.figures._draw import CURVE
from tcbviz.keyfile import KeyFileError, close_loop, read_keys
from tcbviz.plot import handle_segments, plot_spline
from tcbviz.rendering._mpl import style

UNEVEN = [0.0, 1.0, 10.0, 10.5]


def _curve_vertices(fig) -> np.ndarray:
    """The drawn curve's vertices, read back from the figure (the line in the curve colour)."""
    from matplotlib.colors import same_color

    ax = fig.axes[0]
    (line,) = [line for line in ax.lines if same_color(line.get_color(), CURVE)]
    if hasattr(line, "get_data_3d"):
        return np.column_stack(line.get_data_3d())
    return np.asarray(line.get_xydata())


@pytest.mark.parametrize(
    ("points", "ends"),
    [
        ([[0.0], [10.0], [0.0], [4.0]], "natural"),  # 1-D: drawn against time
        ([[0.0, 0.0], [10.0, 5.0], [0.0, 3.0], [2.0, 2.0]], "natural"),
        ([[0.0, 0.0], [10.0, 5.0], [0.0, 3.0], [2.0, 2.0]], "closed"),
        ([[0.0, 0.0, 0.0], [10.0, 5.0, 1.0], [0.0, 3.0, 2.0], [2.0, 2.0, 0.0]], "reflect"),
    ],
)
def test_every_key_lies_on_the_drawn_curve(points, ends):
    """Property of the drawing: the polyline passes through every key at uneven times (1-D
    keys were drawn against an even grid over the whole domain and missed their keys)."""
    times = [*UNEVEN, 12.0] if ends == "closed" else UNEVEN
    spline = TCBSpline(points, times, ends=ends)
    with style():
        drawn = _curve_vertices(plot_spline(spline))
    keys = np.asarray(points)
    expected = np.column_stack([spline.times[: len(keys)], keys]) if spline.dim == 1 else keys
    for key in expected:
        assert np.abs(drawn - key).max(axis=1).min() < 1e-12, key


def test_the_1d_curve_is_the_spline_at_each_sample_time():
    """Oracle: the spline itself; each drawn (t, x) is x(t)."""
    spline = TCBSpline([[0.0], [10.0], [0.0]], [0.0, 1.0, 10.0])
    with style():
        drawn = _curve_vertices(plot_spline(spline))
    np.testing.assert_allclose(drawn[:, 1], spline(drawn[:, 0])[:, 0], rtol=0, atol=1e-12)


def test_closed_handles_use_the_closing_step_at_key_0():
    """Hand-derived: key 0's incoming handle is P0 - (t_n - t_{n-1})/3 · T^I_0."""
    spline = TCBSpline([[0.0, 0.0], [4.0, 0.0], [4.0, 3.0]], [0.0, 1.0, 3.0, 9.0], ends="closed")
    incoming, outgoing = handle_segments(spline)
    np.testing.assert_allclose(incoming[0, 0], spline.points[0] - 6.0 / 3 * spline.incoming[0])
    np.testing.assert_allclose(outgoing[0, 1], spline.points[0] + 1.0 / 3 * spline.outgoing[0])
    np.testing.assert_allclose(incoming[2, 0], spline.points[2] - 2.0 / 3 * spline.incoming[2])


def test_handles_match_the_bezier_control_points_of_each_segment():
    """Oracle: a cubic Hermite segment's Bézier control points are P0 + Δ/3 T0 and P1 - Δ/3 T1,
    so the handle tips are where the curve's derivative at s = 0 and 1 points."""
    spline = TCBSpline([[0.0, 0.0], [1.0, 2.0], [3.0, 0.0], [5.0, 1.0]], [0.0, 1.0, 4.0, 5.0])
    incoming, outgoing = handle_segments(spline)
    for i in range(3):
        delta = spline.times[i + 1] - spline.times[i]
        a, b, c, d = spline.coefficients[:, i]
        np.testing.assert_allclose(outgoing[i, 1], a + b / 3)  # Bézier P1 = A + B/3
        np.testing.assert_allclose(incoming[i + 1, 0], a + b + c + d - (b + 2 * c + 3 * d) / 3)
        assert delta > 0


def test_a_large_plot_is_drawn_at_its_resolution():
    """Scale: samples are capped at the budget and handles left out past the limit."""
    from tcbviz.plot import HANDLE_LIMIT, SAMPLE_BUDGET

    rng = np.random.default_rng(0)
    spline = TCBSpline(rng.normal(size=(50_000, 2)))
    with style():
        fig = plot_spline(spline)
    drawn = _curve_vertices(fig)
    assert len(spline.points) <= len(drawn) <= max(SAMPLE_BUDGET, len(spline.points)) + 1
    assert not fig.axes[0].collections and len(spline.points) > HANDLE_LIMIT


def test_bom_csv_reads_like_plain(tmp_path):
    plain, bom = tmp_path / "plain.csv", tmp_path / "bom.csv"
    plain.write_text("t,x,y\n0,0,0\n1,1,1\n", encoding="utf-8")
    bom.write_text("\ufefft,x,y\n0,0,0\n1,1,1\n", encoding="utf-8")
    assert read_keys(bom) == read_keys(plain) == {"points": [[0.0, 0.0], [1.0, 1.0]], "times": [0.0, 1.0]}


def test_columns_in_any_order_and_case(tmp_path):
    path = tmp_path / "k.csv"
    path.write_text("Y,Tension,X,TIME\n5,0.5,1,0\n6,0,2,3\n")
    assert read_keys(path) == {"points": [[1.0, 5.0], [2.0, 6.0]], "times": [0.0, 3.0], "tension": [0.5, 0.0]}


def test_close_loop_by_a_repeated_row_or_a_period():
    keys = {
        "points": [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 0.0]],
        "times": [0, 1, 2, 4],
        "bias": [0, 1, 0, 0],
    }
    closed = close_loop(keys, None, "k.csv")
    assert closed["points"] == keys["points"][:3] and closed["times"] == [0, 1, 2, 4]
    assert closed["bias"] == [0, 1, 0]
    TCBSpline(closed.pop("points"), closed.pop("times"), ends="closed", **closed)
    open_keys = {"points": [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]], "times": [0.0, 1.0, 2.0]}
    assert close_loop(open_keys, 5.0, "k.csv")["times"] == [0.0, 1.0, 2.0, 5.0]
    with pytest.raises(KeyFileError, match=r"k.csv: a closed curve needs one time more than its 3 keys"):
        close_loop(open_keys, None, "k.csv")


@pytest.mark.parametrize("by", ["length", "time"])
def test_beads_are_drawn_at_equal_steps_of_arc_length_or_time(by):
    """Oracle: the spline's own arc length (tested against mpmath in test_arclength.py) and
    its key times; the beads are read back from the drawn artist."""
    from tcbviz.plot import BEAD, plot_spline

    spline = TCBSpline([[14, 256], [14, 86], [142, 86], [142, 256]], ends="duplicate", tension=[0, 0.5, 0, 0])
    fig = plot_spline(spline, beads=9, by=by)
    (line,) = [a for a in fig.axes[0].lines if a.get_color() == BEAD]
    xy = np.c_[line.get_xdata(), line.get_ydata()]
    times = spline.at_constant_speed(9) if by == "length" else np.linspace(0, 3, 9)
    np.testing.assert_allclose(xy, spline(times), rtol=1e-12)
    if by == "length":
        np.testing.assert_allclose(np.diff(spline.arc_length(times)), spline.length / 8, rtol=1e-12)


def test_beads_through_the_cli(tmp_path, capsys):
    keys = tmp_path / "k.csv"
    keys.write_text("t,x,y\n0,0,0\n1,1,1\n2,3,0\n")
    assert main(["plot", str(keys), "--beads", "12", "--out", str(tmp_path / "a.png")]) == 0
    assert main(["plot", str(keys), "--beads", "1", "--out", str(tmp_path / "a.png")]) == 2
    assert "expected at least 2 beads, got 1" in capsys.readouterr().err
    dot = tmp_path / "dot.csv"
    dot.write_text("t,x,y\n0,1,1\n1,1,1\n")
    assert main(["plot", str(dot), "--beads", "3", "--out", str(tmp_path / "b.png")]) == 1
    assert "--beads by length: the curve has length 0" in capsys.readouterr().err
