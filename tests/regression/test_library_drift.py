"""What a library chooses on its own is drift, not a failure, where that library differs from
the baselines' (issue 16's head-to-head found two such false alarms): the tick labels an
axis picks, and how matplotlib resamples an image. Everything the figure's own code draws
must still agree, and on the baselines' own stack every difference still fails.

Oracle: the verdict rules, applied through :func:`tcbviz.regression._compare.judge` with the
running stack given (``current_stack``), so that "another matplotlib" is exact and needs no
second installation; the figures are real matplotlib figures saved by the real engine.
"""

from __future__ import annotations

import numpy as np
import pytest
from matplotlib.figure import Figure

from tcbviz import _stacks as stacks
from tcbviz.regression._baseline import Baselines
from tcbviz.regression._compare import judge
from tcbviz.regression._user import rendered


def _decay(minor_labels=False, label="decay") -> Figure:
    fig = Figure(figsize=(4, 3), dpi=80)
    ax = fig.add_subplot()
    t = np.linspace(0, 5, 50)
    ax.semilogy(t, np.exp(-t) + 1e-3, label=label)
    ax.set_title(label)
    if minor_labels:  # the same ticks, labelled otherwise (as 3.9 and 3.11 label a log axis)
        from matplotlib.ticker import LogFormatterExponent

        ax.yaxis.set_major_formatter(LogFormatterExponent())
    return fig


def _heatmap(interpolation="nearest", line=0.0) -> Figure:
    fig = Figure(figsize=(4, 3), dpi=80)
    ax = fig.add_subplot()
    values = np.add.outer(np.arange(12.0), np.arange(9.0))
    ax.imshow(values, interpolation=interpolation, vmin=0, vmax=20)
    ax.axhline(2 + line, color="w")
    ax.set_axis_off()
    return fig


def _store(tmp_path, figure, name):
    store = Baselines(tmp_path / "figures")
    store.write(rendered(figure, name))
    return store.load(name)


def _stacks(kind="2d"):
    same = stacks.for_kind(kind)
    # another matplotlib and FreeType than the running ones, whichever those are
    other = {**same, "matplotlib": f"{same['matplotlib']}-other", "freetype": f"{same['freetype']}-other"}
    return same, other


def test_tick_labels_the_axis_chose_differently_are_drift_on_another_matplotlib(tmp_path):
    stored = _store(tmp_path, _decay(), "decay")
    assert "ticks" in stored.data
    same, other = _stacks()
    changed = rendered(_decay(minor_labels=True), "decay")
    on_other = judge(stored, changed, current_stack=other)
    assert on_other.passed and any("only the axes' tick labels differ" in d for d in on_other.drift)
    assert not judge(stored, changed, current_stack=same).passed  # on the baselines' stack: a change
    assert not judge(stored, changed, current_stack=other, strict=True).passed
    # a text of the figure's own (its title) is no library choice, on any stack
    retitled = rendered(_decay(label="decay!"), "decay")
    assert not judge(stored, retitled, current_stack=other).passed


def _compass(how: str, east: str = "N-E") -> Figure:
    """A figure whose code writes its tick labels, in one of the ways matplotlib offers."""
    from matplotlib.ticker import FixedFormatter, FixedLocator, FuncFormatter

    names = ["N", east, "E", "S-E"]
    fig = Figure(figsize=(4, 3), dpi=80)
    ax = fig.add_subplot(projection="polar" if how == "thetagrids" else None)
    ax.plot([0, 1, 2, 3], [1, 3, 2, 4])
    if how == "thetagrids":
        ax.set_thetagrids([0, 45, 90, 135], labels=names)
    elif how == "set_xticks":
        ax.set_xticks([0, 1, 2, 3], labels=names)
    elif how == "FixedFormatter":
        ax.xaxis.set_major_locator(FixedLocator([0, 1, 2, 3]))
        ax.xaxis.set_major_formatter(FixedFormatter(names))
    else:  # the code's own format at the code's own positions
        ax.xaxis.set_major_locator(FixedLocator([0, 1, 2, 3]))
        ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: names[int(x)]))
    return fig


@pytest.mark.parametrize("how", ["set_xticks", "thetagrids", "FixedFormatter", "FuncFormatter"])
def test_tick_labels_the_code_wrote_are_data_on_every_stack(tmp_path, how):
    """Oracle: the labels are the code's strings, so "N-E" becoming "NE" is a change of the
    figure on every stack, while the axis's own labels of the other axis stay its choice."""
    stored = _store(tmp_path, _compass(how), "compass")
    marked = {stored.data["texts"][i]["text"] for i in stored.data.get("ticks", [])}
    assert not marked & {"N", "N-E", "E", "S-E"}  # not recorded as the axis's choice
    assert marked  # the y axis's labels are (the default locator and formatter)
    same, other = _stacks()
    renamed = rendered(_compass(how, east="NE"), "compass")
    for stack in (same, other):
        verdict = judge(stored, renamed, current_stack=stack)
        assert not verdict.passed and any("data:" in r for r in verdict.reasons), verdict.drift
    assert judge(stored, rendered(_compass(how), "compass"), current_stack=other).passed


def test_an_image_resampled_otherwise_is_drift_but_a_change_beside_it_fails(tmp_path):
    stored = _store(tmp_path, _heatmap(), "heatmap")
    assert "frame" in stored.data["axes"][0]["images"][0]
    same, other = _stacks()
    resampled = rendered(_heatmap(interpolation="bilinear"), "heatmap")  # same values, other pixels
    on_other = judge(stored, resampled, current_stack=other)
    assert on_other.passed, on_other.reasons
    assert any("only inside images" in d for d in on_other.drift)
    assert not judge(stored, resampled, current_stack=same).passed
    # the line across the image moved: the data layer sees it on every stack
    moved = rendered(_heatmap(line=0.3), "heatmap")
    assert not judge(stored, moved, current_stack=other).passed


def test_a_baseline_recorded_before_ticks_were_marked_still_passes(tmp_path):
    """Old data baselines (no ``ticks`` key) keep passing: the mark is left out of the
    comparison (and the drift rule needs it on both sides)."""
    import json

    stored = _store(tmp_path, _decay(), "decay")
    path = stored.paths.data
    old = json.loads(path.read_text())
    del old["ticks"]
    path.write_text(json.dumps(old))
    again = Baselines(tmp_path / "figures").load("decay")
    same, _ = _stacks()
    assert judge(again, rendered(_decay(), "decay"), current_stack=same).passed


def _red_block(title: str = "a title") -> Figure:
    """A solid red image under a title and a two-line label: text that a tight crop follows."""
    fig = Figure(figsize=(4, 3), dpi=80)
    ax = fig.add_subplot()
    ax.imshow(np.zeros((12, 9)), cmap="Reds", vmin=-1, vmax=0, interpolation="nearest")
    ax.set_title(title)
    ax.set_ylabel("a long label\nover two lines")
    return fig


@pytest.mark.parametrize(
    ("bbox", "dpi"), [(None, "figure"), ("tight", "figure"), ("tight", 150), ("tight", 72)]
)
def test_an_image_frame_is_where_the_png_shows_the_image(bbox, dpi):
    """Oracle: the text-free layer's PNG itself, which the drift rule reads. The frame, as
    fractions of that PNG, is within 2 px (the rule's margin) of the red pixels, whether the
    PNG is the whole figure or cropped to its tight box (savefig.bbox: tight, at any
    savefig.dpi)."""
    import io

    import matplotlib
    from PIL import Image

    with matplotlib.rc_context({"savefig.bbox": bbox, "savefig.dpi": dpi}):
        drawn = rendered(_red_block(), "red")
        layer = drawn.graphics_layer()
    png = np.asarray(Image.open(io.BytesIO(layer)).convert("RGB")).astype(int)
    height, width = png.shape[:2]
    rows, cols = np.nonzero((png[..., 0] > 80) & (png[..., 1] < 40) & (png[..., 2] < 40))
    shown = [cols.min(), height - rows.max() - 1, cols.max() + 1, height - rows.min()]  # x0, y0, x1, y1
    ((x0, y0, x1, y1),) = [image["frame"] for ax in drawn.data["axes"] for image in ax.get("images", [])]
    np.testing.assert_allclose([x0 * width, y0 * height, x1 * width, y1 * height], shown, atol=2)


def test_in_a_tight_png_a_resampled_image_is_drift_and_a_longer_title_is_not(tmp_path):
    """A tight crop follows the text: the frames move with it, and they are not data. On a
    stack that resamples otherwise the image is drift; a real text change still fails."""
    import matplotlib

    def red(interpolation="nearest", title="a title"):
        fig = _red_block(title)
        fig.axes[0].images[0].set_data(np.add.outer(np.arange(12.0), np.arange(9.0)) / -20)
        fig.axes[0].images[0].set_interpolation(interpolation)
        return fig

    same, other = _stacks()
    with matplotlib.rc_context({"savefig.bbox": "tight"}):  # the layers are drawn as judged
        stored = _store(tmp_path, red(), "red")
        on_other = judge(stored, rendered(red(interpolation="bilinear"), "red"), current_stack=other)
        assert on_other.passed, on_other.reasons
        assert any("only inside images" in d for d in on_other.drift)
        assert not judge(stored, rendered(red(interpolation="bilinear"), "red"), current_stack=same).passed
        assert not judge(stored, rendered(red(title="a title, longer"), "red"), current_stack=other).passed


def test_frames_are_not_data_so_old_tight_baselines_still_pass(tmp_path):
    """A baseline recorded when a tight PNG got no frame passes against a render that has
    one: frames are never compared as data."""
    import json

    import matplotlib

    same, _ = _stacks()
    with matplotlib.rc_context({"savefig.bbox": "tight"}):
        stored = _store(tmp_path, _red_block(), "red")
        path = stored.paths.data
        old = json.loads(path.read_text())
        for ax in old["axes"]:
            for image in ax.get("images", []):
                del image["frame"]
        path.write_text(json.dumps(old))
        again = rendered(_red_block(), "red")
        assert judge(Baselines(tmp_path / "figures").load("red"), again, current_stack=same).passed


# ---- legends: laid out from their text's extents ---------------------------------------------


def _legended(colour: str = "C1", loc: str = "upper right", peak: float = 1.0) -> Figure:
    fig = Figure(figsize=(4, 3), dpi=80)
    ax = fig.add_subplot()
    t = np.linspace(0, 3, 40)
    ax.plot(t, peak * np.sin(t), color="C0", label="a sine, long enough to lay out")
    ax.plot(t, np.cos(t), color=colour, label="cosine")
    ax.legend(loc=loc)
    return fig


@pytest.fixture
def wider_text(monkeypatch):
    """Text measured 12 % wider, as another FreeType or matplotlib measures it: the strings,
    sizes, fonts and positions (the data) stay, the legend's frame and handles move."""
    from matplotlib.backends.backend_agg import RendererAgg

    measure = RendererAgg.get_text_width_height_descent

    def wider(self, s, prop, ismath):
        w, h, d = measure(self, s, prop, ismath)
        return w * 1.12, h, d

    def apply():
        monkeypatch.setattr(RendererAgg, "get_text_width_height_descent", wider)

    return apply


def test_a_legend_laid_out_from_other_text_metrics_is_drift_on_another_stack(tmp_path, wider_text):
    """Was: every figure with a legend failed its text-free layer on another FreeType (20 of
    windrose's 28). Oracle: the verdict rules through judge, and the legend's own frame."""
    stored = _store(tmp_path, _legended(), "legended")
    assert "frame" in stored.data["legends"][0] and stored.data["legends"][0]["loc"] == 1
    wider_text()
    drifted = rendered(_legended(), "legended")
    assert drifted.data["legends"][0]["frame"] != stored.data["legends"][0]["frame"]  # it did move
    same, other = _stacks()
    on_other = judge(stored, drifted, current_stack=other)
    assert on_other.passed, on_other.reasons
    assert any("only inside legends" in d for d in on_other.drift), on_other.drift
    assert not judge(stored, drifted, current_stack=same).passed  # on the baselines' stack: a change
    assert not judge(stored, drifted, current_stack=other, strict=True).passed


@pytest.mark.parametrize(
    "change",
    [{"colour": "C3"}, {"loc": "lower left"}, {"peak": 1.01}],
    ids=["a handle's colour", "the legend's place", "a line beside it"],
)
def test_what_the_code_sets_in_and_beside_a_legend_fails_on_every_stack(tmp_path, wider_text, change):
    stored = _store(tmp_path, _legended(), "legended")
    wider_text()
    changed = rendered(_legended(**change), "legended")
    _, other = _stacks()
    verdict = judge(stored, changed, current_stack=other)
    assert not verdict.passed and any(r.startswith("data:") for r in verdict.reasons), verdict.reasons


def test_a_baseline_recorded_before_legends_were_data_still_passes(tmp_path):
    import json

    stored = _store(tmp_path, _legended(), "legended")
    old = json.loads(stored.paths.data.read_text())
    del old["legends"]
    stored.paths.data.write_text(json.dumps(old))
    again = Baselines(tmp_path / "figures").load("legended")
    same, _ = _stacks()
    assert judge(again, rendered(_legended(), "legended"), current_stack=same).passed


def _picture(origin: str, flip_array: bool, extent=(0, 9, 0, 12)) -> Figure:
    """An image drawn with ``origin``; with ``flip_array`` its array is flipped first, as an
    artist that keeps one picture for both origins does (mpl-scatter-density's)."""
    fig = Figure(figsize=(4, 3), dpi=80)
    ax = fig.add_subplot()
    values = np.add.outer(np.arange(12.0) ** 2, np.arange(9.0))
    ax.imshow(values[::-1] if flip_array else values, origin=origin, extent=extent, vmin=0, vmax=130)
    return fig


def test_an_image_is_data_as_drawn_whatever_its_origin(tmp_path):
    """Oracle: the picture. One picture drawn with either origin (the array flipped for
    "upper") is the same data and the same pixels; the same array with the other origin is
    another picture, and fails on every stack; so does an extent that runs the other way."""
    stored = _store(tmp_path, _picture("lower", flip_array=False), "picture")
    assert stored.data["axes"][0]["images"][0]["drawn"] == []
    same, other = _stacks()
    upper = rendered(_picture("upper", flip_array=True), "picture")
    assert upper.data["axes"][0]["images"][0]["drawn"] == ["rows"]
    assert judge(stored, upper, current_stack=same).passed
    turned = rendered(_picture("upper", flip_array=False), "picture")
    for stack in (same, other):
        assert not judge(stored, turned, current_stack=stack).passed
    mirrored = rendered(_picture("lower", flip_array=False, extent=(9, 0, 0, 12)), "picture")
    assert mirrored.data["axes"][0]["images"][0]["drawn"] == ["columns"]
    assert not judge(stored, mirrored, current_stack=same).passed


def test_an_image_recorded_in_stored_order_says_to_accept_it_again(tmp_path):
    """A baseline recorded before images were read as drawn (no ``drawn``, values in their
    stored order): where the order differs, the failure says why and what to do."""
    stored = _store(tmp_path, _picture("upper", flip_array=False), "picture")
    image = stored.data["axes"][0]["images"][0]
    image.pop("drawn")
    image["values"] = image["values"][::-1]  # as the earlier reading stored an "upper" image
    verdict = judge(stored, rendered(_picture("upper", flip_array=False), "picture"))
    assert not verdict.passed
    assert any("recorded in its stored order" in r and "--tcbviz-accept" in r for r in verdict.reasons)


def _laid_out(layout: str | None, grid: bool = False, peak: float = 1.0, labels: bool = True) -> Figure:
    fig = Figure(figsize=(5, 3.5), dpi=80, layout=layout)
    ax = fig.add_subplot(121)
    ax.plot([0, 1, 2], [1, 3 * peak, 2], color="C0")
    ax.grid(grid)
    right = fig.add_subplot(122)
    mesh = right.pcolormesh(np.add.outer(np.arange(3.0), np.arange(4.0)), vmin=0, vmax=6)
    fig.colorbar(mesh, ax=right, label="level" if labels else None)
    if labels:
        ax.set_title("a title above the ticks")
        ax.set_ylabel("a label beside them")
    else:
        for each in fig.axes:
            each.tick_params(labelbottom=False, labelleft=False, labelright=False)
    return fig


@pytest.mark.parametrize("layout", ["constrained", "tight", None])
def test_what_a_layout_derives_from_text_extents_is_drift_on_another_stack(tmp_path, wider_text, layout):
    """Was: on another FreeType a figure under a tight or constrained layout failed both its
    data (the axes' positions) and its text-free layer (every axes moved), and any figure its
    axis labels' positions. Oracle: the verdict rules through judge, and the positions."""
    stored = _store(tmp_path, _laid_out(layout), "laid-out")
    assert stored.data.get("layout") == layout and stored.data["placed"]
    wider_text()
    drifted = rendered(_laid_out(layout), "laid-out")
    moved = [
        not np.allclose(a["position"], b["position"], rtol=1e-9)
        for a, b in zip(stored.data["axes"], drifted.data["axes"])
    ]
    assert any(moved) == (layout is not None)  # the layout engine did place them otherwise
    same, other = _stacks()
    on_other = judge(stored, drifted, current_stack=other)
    assert on_other.passed, on_other.reasons
    assert any("derives from the text's extents" in d for d in on_other.drift), on_other.drift
    assert not judge(stored, rendered(_laid_out(layout), "laid-out"), current_stack=same).passed
    assert not judge(stored, rendered(_laid_out(layout), "laid-out"), current_stack=other, strict=True).passed


@pytest.mark.parametrize("change", [{"grid": True}, {"peak": 1.01}], ids=["a grid, pixels only", "a value"])
@pytest.mark.parametrize("layout", ["constrained", "tight"])
def test_what_the_code_draws_under_a_layout_engine_fails_on_every_stack(tmp_path, wider_text, layout, change):
    """The text-free layer is drawn again where the baseline's text placed the axes, and must
    then agree pixel for pixel: a grid the data layer does not record still fails."""
    stored = _store(tmp_path, _laid_out(layout), "laid-out")
    wider_text()
    _, other = _stacks()
    verdict = judge(stored, rendered(_laid_out(layout, **change), "laid-out"), current_stack=other)
    assert not verdict.passed, verdict.drift
    layer = "graphics" if "grid" in change else "data"
    assert any(r.startswith(layer) for r in verdict.reasons), verdict.reasons


def test_hidden_text_stays_hidden_when_a_layout_engine_adds_tick_labels(monkeypatch):
    """A tight layout laid out again without the text gives the axes room for more ticks, and
    the labels an axis then adds are texts no one hid (they showed, cut off at the figure's
    edge). Oracle: the same drawing with matplotlib's Text.draw made to draw nothing."""
    from matplotlib.text import Text

    from tcbviz.rendering import _mpl as r2d

    fig = Figure(figsize=(5, 3.5), layout="tight")
    ax = fig.add_subplot(121)
    ax.plot([0, 1, 2], [1, 3, 2])
    ax.set_title("left")
    ax.set_ylabel("value")
    fig.suptitle("both")
    right = fig.add_subplot(122)
    fig.colorbar(right.imshow(np.arange(12.0).reshape(3, 4)), ax=right, label="level")
    rendered(fig, "tight")  # drawn once with its text and read, as the engine does first
    with r2d.texts_hidden(fig):
        hidden = r2d.save(fig, "png")
    monkeypatch.setattr(Text, "draw", lambda self, renderer: None)
    with r2d.texts_hidden(fig):
        none_drawn = r2d.save(fig, "png")
    assert hidden == none_drawn


def test_a_baseline_recorded_before_the_layout_was_kept_says_to_accept_it_again(tmp_path, wider_text):
    """Before, the text-free layer was laid out again without its text, and the data had no
    ``layout``. Such a baseline still passes on its own stack (the PNG is the same bytes); on
    another, its text-free layer cannot be redrawn as it was, and the failure says why."""
    from dataclasses import replace

    from tcbviz.rendering import _mpl as r2d

    fig = _laid_out("constrained")
    now = rendered(fig, "laid-out")
    with r2d.texts_hidden(fig):  # the old text-free layer: laid out again, without the text
        relaid = r2d.save(fig, "png")
    old = replace(now, graphics=relaid, data={k: v for k, v in now.data.items() if k != "layout"})
    store = Baselines(tmp_path / "figures")
    store.write(old)
    stored = store.load("laid-out")
    same, other = _stacks()
    assert judge(stored, rendered(_laid_out("constrained"), "laid-out"), current_stack=same).passed
    wider_text()
    verdict = judge(stored, rendered(_laid_out("constrained"), "laid-out"), current_stack=other)
    assert not verdict.passed
    assert any("accept it again" in r for r in verdict.reasons), verdict.reasons


def _tinted(clear_end: float = 0.0) -> Figure:
    """An image in a one-colour map made on the spot, as mpl-scatter-density makes its own:
    every such map is called "custom"."""
    from matplotlib.colors import LinearSegmentedColormap

    ramp = [(0.0, clear_end, clear_end), (1.0, 1.0, 1.0)]
    red = LinearSegmentedColormap("custom", {"red": [(0, 1, 1), (1, 1, 1)], "green": [(0, 0, 0), (1, 0, 0)],
                                             "blue": [(0, 0, 0), (1, 0, 0)], "alpha": ramp})  # fmt: skip
    fig = Figure(figsize=(3, 3), dpi=80)
    ax = fig.add_subplot()
    ax.imshow(np.add.outer(np.arange(6.0), np.arange(6.0)), cmap=red, interpolation="bilinear")
    return fig


def test_a_colour_map_changed_under_the_same_name_fails_on_every_stack(tmp_path):
    """Was: on another matplotlib a change inside an image whose values agree was taken for
    resampling, and a map of the same name ("custom") painting otherwise passed
    (mpl-scatter-density, its clear end made 10 % opaque). Oracle: the verdict rules."""
    stored = _store(tmp_path, _tinted(), "tinted")
    same, other = _stacks()
    for stack in (same, other):
        verdict = judge(stored, rendered(_tinted(clear_end=0.1), "tinted"), current_stack=stack)
        assert not verdict.passed and any("colors" in r for r in verdict.reasons), verdict.reasons


def test_a_baseline_recorded_before_map_colours_were_data_still_passes(tmp_path):
    import json

    stored = _store(tmp_path, _tinted(), "tinted")
    old = json.loads(stored.paths.data.read_text())
    for image in old["axes"][0]["images"]:
        del image["colors"], image["alpha"]
    stored.paths.data.write_text(json.dumps(old))
    again = Baselines(tmp_path / "figures").load("tinted")
    same, _ = _stacks()
    assert judge(again, rendered(_tinted(), "tinted"), current_stack=same).passed
