"""Comparing two PNGs: tcbviz's compare_images against matplotlib's, side by side, in one run.

matplotlib's ``matplotlib.testing.compare`` is what pytest-mpl and matplotlib's own image
tests call: ``calculate_rms`` on decoded arrays, and ``compare_images`` on two files (it
decodes both, and on a failure writes a diff PNG). tcbviz's ``compare_images`` gives more
for the same pair: the RMS, the largest difference, the pixels beyond the channel tolerance
and those that anti-aliasing does not explain (each differing pixel's 3x3 neighbourhood).

Three pairs of every 2-D figure in ``figures/``: the baseline with itself (every clean run),
with itself moved by one pixel (a real change everywhere the figure has ink), and with a
copy whose every tenth row is a shade lighter (small differences spread over the image).
Each line gives the median seconds per pair over the figures and the ratio to tcbviz.

Run: ``.venv/bin/python benchmarks/bench_images.py [--repeat 5]``
"""

from __future__ import annotations

import argparse
import io
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
from matplotlib.testing import compare as mpl
from PIL import Image

from tcbviz.figures import REGISTRY
from tcbviz.regression import compare_images
from tcbviz.regression._images import load_image

ROOT = Path(__file__).resolve().parents[1]


def _png(array: np.ndarray) -> bytes:
    buffer = io.BytesIO()
    Image.fromarray(array).save(buffer, format="png")
    return buffer.getvalue()


def _pairs(folder: Path) -> dict[str, list[tuple[Path, Path]]]:
    """For each kind of pair, (baseline, other) files of every 2-D figure."""
    pairs: dict[str, list[tuple[Path, Path]]] = {"identical": [], "shifted by 1 px": [], "lighter rows": []}
    for name, spec in REGISTRY.items():
        if spec.kind != "2d":
            continue
        baseline = ROOT / "figures" / f"{name}.png"
        image = load_image(baseline)
        shifted = np.roll(image, 1, axis=1)
        lighter = image.copy()
        lighter[::10] = np.minimum(lighter[::10].astype(np.int16) + 3, 255).astype(np.uint8)
        for kind, other in (("identical", image), ("shifted by 1 px", shifted), ("lighter rows", lighter)):
            path = folder / f"{name}-{kind.replace(' ', '-')}.png"
            path.write_bytes(_png(other))
            pairs[kind].append((baseline, path))
    return pairs


def _median(job, pairs: list[tuple], repeat: int) -> float:
    """The median over the pairs of each pair's best time of ``repeat``."""
    best = []
    for pair in pairs:
        times = []
        for _ in range(repeat):
            start = time.perf_counter()
            job(*pair)
            times.append(time.perf_counter() - start)
        best.append(min(times))
    return statistics.median(best)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as folder:
        pairs = _pairs(Path(folder))
        print(f"{len(pairs['identical'])} figures, best of {args.repeat}, median per pair")
        for kind, files in pairs.items():
            arrays = [(load_image(a), load_image(b)) for a, b in files]
            decoded = [(np.asarray(Image.open(a).convert("RGB")), np.asarray(Image.open(b).convert("RGB")))
                       for a, b in files]  # fmt: skip
            jobs = {
                "tcbviz compare_images, arrays": (lambda a, b: compare_images(a, b), arrays),
                "matplotlib calculate_rms, arrays": (mpl.calculate_rms, decoded),
                "tcbviz compare_images, files": (lambda a, b: compare_images(a, b), files),
                "matplotlib compare_images, files": (lambda a, b: mpl.compare_images(a, b, tol=2), files),
            }
            times = {label: _median(job, inputs, args.repeat) for label, (job, inputs) in jobs.items()}
            print(f"\n{kind}:")
            for label, seconds in times.items():
                reference = times[f"tcbviz compare_images, {label.rsplit(', ', 1)[1]}"]
                print(f"  {label:36s} {seconds * 1e3:8.2f} ms  x{seconds / reference:5.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
