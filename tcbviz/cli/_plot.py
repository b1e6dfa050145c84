"""``tcbviz plot``: a user's keys drawn in the figures' style."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from tcbviz.cli._common import _at_least_two, _error, _output_file, _UserError, _written
from tcbviz.cli._curve import _curve, add_curve_options
from tcbviz.cli._figures import FORMATS


def add_plot(commands: Any) -> None:
    plot = commands.add_parser(
        "plot",
        help="plot your own keys from a CSV or JSON file",
        description="Plot key frames from a CSV file (header row: t,x,y[,z][,tension,"
        'continuity,bias]) or a JSON file ({"points": [[x, y], ...], "times": [...], '
        "...}). Options given here apply to every key and override the file.",
    )
    plot.add_argument("keys", type=Path, metavar="KEYS", help="a .csv or .json key file")
    plot.add_argument(
        "--out",
        type=_output_file,
        required=True,
        metavar="FILE",
        help="output image; its suffix (.png, .svg, .pdf) picks the format",
    )
    add_curve_options(plot)
    plot.add_argument(
        "--beads",
        type=_at_least_two,
        default=0,
        metavar="N",
        help="mark N beads on the curve, at equal steps of arc length (or of time with --by time)",
    )
    plot.add_argument(
        "--by",
        choices=("length", "time"),
        default="length",
        help="space the beads by arc length (default: a constant-speed motion) or by time",
    )
    plot.add_argument("--title", default="", help="title above the plot ($...$ is mathtext)")


def _plot(args: argparse.Namespace) -> int:
    from tcbviz.plot import plot_spline
    from tcbviz.rendering import _mpl as render

    fmt = args.out.suffix.lower().lstrip(".")
    if fmt not in FORMATS:
        _error(
            f"--out {args.out}: unknown image format {args.out.suffix!r}; use "
            f"{', '.join('.' + f for f in FORMATS)}",
            sys.stderr,
        )
        return 2
    try:
        spline = _curve(args)
        if spline.dim > 3:
            raise _UserError(
                f"{args.keys}: plot draws keys of 1, 2 or 3 coordinates; these have {spline.dim}"
            )
        if args.beads and args.by == "length" and spline.length == 0.0:
            raise _UserError(
                f"{args.keys}: --beads by length: the curve has length 0 (every key at one point)"
            )
    except _UserError as exc:
        _error(str(exc), sys.stderr)
        return 1
    try:
        with render.style():
            blob = render.save(plot_spline(spline, title=args.title, beads=args.beads, by=args.by), fmt)
    except (ValueError, OverflowError) as exc:
        # the only text the user gives is the title: drawn alone, does it fail too?
        title_problem = _mathtext_problem(args.title)
        if title_problem:
            _error(f"--title {args.title!r}: {title_problem}", sys.stderr)
        else:  # the title is fine: the numbers are too large to draw
            _error(
                f"{args.keys}: matplotlib cannot draw this curve ({' '.join(str(exc).split())}): its "
                "extent is too close to float64's limit (about 1.8e308); rescale the points",
                sys.stderr,
            )
        return 1
    if not _written(args.out, blob):
        return 1
    print(f"tcbviz: {len(spline.points)} keys plotted into {args.out}")
    return 0


def _mathtext_problem(title: str) -> str:
    """Why matplotlib cannot draw ``title`` (its ``$...$`` mathtext), or ""."""
    if not title:
        return ""
    from matplotlib.figure import Figure

    from tcbviz.rendering import _mpl as render

    figure = Figure()
    figure.suptitle(title)
    try:
        with render.style():
            render.save(figure, "png")
    except ValueError as exc:
        return " ".join(str(exc).split())
    return ""
