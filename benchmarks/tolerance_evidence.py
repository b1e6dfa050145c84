"""Measure, for every figure, what each comparison layer sees under noise, drift and change.

Rows: a fresh re-render (noise), a text-hinting change (a stand-in for FreeType drift), and
the mutations of :data:`tcbviz.testing.MUTATIONS`. Columns: data values that differ, pixels
of the text-free layer that differ, and the full image's RMS and unexplained fraction.
The tolerances in tcbviz.compare.DEFAULT_TOLERANCE are chosen from this table; the docs'
regression guide reproduces it.

Run: ``.venv/bin/python benchmarks/tolerance_evidence.py [NAME ...]``
"""

from __future__ import annotations

import contextlib
import sys
from dataclasses import replace

from tcbviz import baseline
from tcbviz.compare import DEFAULT_TOLERANCE, compare_data, compare_images
from tcbviz.figures import REGISTRY, render
from tcbviz.testing import MUTATIONS, font_drift


def measure(name: str, context) -> tuple[int, int, float, float]:
    spec = REGISTRY[name]
    where = baseline.paths("figures", name)
    with context():
        result = render(spec)
    data = compare_data(baseline.load_data(where.data), result.data)
    image = compare_images(where.png.read_bytes(), result.files["png"], DEFAULT_TOLERANCE.channel)
    graphics = compare_images(where.graphics.read_bytes(), result.graphics, DEFAULT_TOLERANCE.channel)
    return data.mismatches, graphics.differing, image.rms, image.unexplained / image.pixels


def main(argv: list[str]) -> int:
    names = argv or list(REGISTRY)
    cases = {"re-render (noise)": contextlib.nullcontext, "hinting change (drift)": font_drift, **MUTATIONS}
    print(
        f"{'figure':28} {'case':32} {'data':>7} {'graphics px':>11} {'RMS':>7} {'unexpl.':>8}"
        f" {'allowed':>8}  verdict"
    )
    for name in names:
        for case, context in cases.items():
            if REGISTRY[name].kind == "3d" and case in (
                "hinting change (drift)",
                "drawing shifted by 1 px",
                "math typeset in another font",
            ):
                continue  # 3-D figures draw no text and no matplotlib axes
            data, graphics, rms, unexplained = measure(name, context)
            tol = replace(DEFAULT_TOLERANCE, **dict(REGISTRY[name].tolerance))
            fails = data > 0 or graphics > tol.graphics_pixels or unexplained > tol.image_unexplained
            print(
                f"{name:28} {case:32} {data:7d} {graphics:11d} {rms:7.2f} {unexplained:8.3%} "
                f"{tol.image_unexplained:8.1%}  {'FAIL' if fails else 'pass'}"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
