"""Measure, for every figure, what each comparison layer sees under noise, drift and change.

Rows: a fresh re-render (noise), a text-hinting change (a stand-in for FreeType drift), and
the mutations of ``tests/mutations.py``. Columns: data values that differ, pixels
of the text-free layer that differ, the full image's RMS and unexplained fraction, and the
verdict under each policy: on the baselines' own stack (any image difference fails: the
same figure there is the same bytes) and on a stack whose rasteriser differs (the
anti-aliasing-aware tolerance applies). The tolerances in tcbviz.regression._compare.DEFAULT_TOLERANCE
and the registry are chosen from this table.

With ``--write`` it also writes the files the docs' regression guide includes, so that the
numbers it quotes are generated, never typed: ``docs/tolerance-evidence.txt`` (the table) and
``docs/tolerance-summary.txt`` (the counts, the drift and allowance ranges and their ratio,
and every mutation row that passes, with the reason).

Run: ``.venv/bin/python benchmarks/tolerance_evidence.py [--write] [NAME ...]``
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from dataclasses import replace
from pathlib import Path

from tcbviz._atomic import write_bytes_atomic
from tcbviz.figures import REGISTRY, render
from tcbviz.regression import _baseline as baseline
from tcbviz.regression._compare import DEFAULT_TOLERANCE
from tcbviz.regression._datadiff import compare_data
from tcbviz.regression._images import compare_images

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))  # the suite's mutations
from mutations import MUTATIONS, font_drift

DOCS = Path(__file__).resolve().parent.parent / "docs"
NOISE, DRIFT = "re-render (noise)", "hinting change (drift)"
TEXT_ONLY = (DRIFT, "drawing shifted by 1 px", "math typeset in another font")
#: Figures that draw no TCB curve at all, so that no mutation of the mathematics reaches them.
NO_SPLINE = ("hermite-basis",)


def measure(name: str, context) -> tuple[int, int, float, float, bool]:
    spec = REGISTRY[name]
    where = baseline.Baselines("figures").paths(name)
    with context():
        result = render(spec)
    data = compare_data(baseline.Baselines("figures").load_data(name), result.data)
    image = compare_images(where.png.read_bytes(), result.files["png"], DEFAULT_TOLERANCE.channel)
    graphics = compare_images(where.graphics.read_bytes(), result.graphics, DEFAULT_TOLERANCE.channel)
    return data.mismatches, graphics.differing, image.rms, image.unexplained / image.pixels, image.identical


def table(names: list[str]) -> tuple[list[str], list[dict]]:
    cases = {NOISE: contextlib.nullcontext, DRIFT: font_drift, **MUTATIONS}
    lines = [
        f"{'figure':28} {'case':32} {'data':>7} {'graphics px':>11} {'RMS':>7} {'unexpl.':>8}"
        f" {'allowed':>8}  same stack  drifted"
    ]
    rows = []
    for name in names:
        for case, context in cases.items():
            if REGISTRY[name].kind == "3d" and case in TEXT_ONLY:
                continue  # 3-D figures draw no text and no matplotlib axes
            data, graphics, rms, unexplained, identical = measure(name, context)
            tol = replace(DEFAULT_TOLERANCE, **dict(REGISTRY[name].tolerance))
            layers_fail = data > 0 or graphics > tol.graphics_pixels
            same = layers_fail or not identical
            drifted = layers_fail or unexplained > tol.image_unexplained
            rows.append({"name": name, "case": case, "data": data, "graphics": graphics,
                         "unexplained": unexplained, "allowed": tol.image_unexplained,
                         "same": same, "drifted": drifted})  # fmt: skip
            verdicts = f"{'FAIL' if same else 'pass':>10}  {'FAIL' if drifted else 'pass':>7}"
            lines.append(
                f"{name:28} {case:32} {data:7d} {graphics:11d} {rms:7.2f} {unexplained:8.3%} "
                f"{tol.image_unexplained:8.1%}  {verdicts}"
            )
    return lines, rows


def summary(rows: list[dict]) -> list[str]:
    names = list(dict.fromkeys(r["name"] for r in rows))
    two_d = [n for n in names if REGISTRY[n].kind == "2d"]
    drift = {r["name"]: r["unexplained"] for r in rows if r["case"] == DRIFT}
    allowed = {n: next(r["allowed"] for r in rows if r["name"] == n) for n in two_d}
    ratios = {n: allowed[n] / drift[n] for n in two_d if drift[n] > 0}
    noise = any(r["same"] for r in rows if r["case"] == NOISE)
    lines = [
        f"figures: {len(names)} ({len(two_d)} 2-D, {len(names) - len(two_d)} 3-D)",
        f"re-render noise: {'NOT ZERO' if noise else 'zero on every layer of every figure'}",
        f"hinting drift (2-D), unexplained pixels: {min(drift.values()):.3%} to {max(drift.values()):.3%}",
        f"allowed on a drifted stack (2-D): {min(allowed.values()):.2%} to {max(allowed.values()):.2%}",
        f"allowance / drift per 2-D figure: {min(ratios.values()):.1f}x to {max(ratios.values()):.1f}x",
        "mutation rows that pass even on the baselines' own stack (the mutation changes nothing drawn):",
    ]
    for r in rows:
        if r["case"] in MUTATIONS and not r["same"]:
            why = {"tension": "it has no key 3", "math": "it draws no mathtext"}.get(
                r["case"].split()[0], "its drawn tangents do not depend on it"
            )
            if r["name"] in NO_SPLINE:
                why = "it draws the Hermite basis, no spline"
            lines.append(f"  {r['name']}: {r['case']} ({why})")
    lines.append("mutation rows that pass only on a drifted stack (reported as drift there):")
    for r in rows:
        if r["case"] in MUTATIONS and r["same"] and not r["drifted"]:
            lines.append(
                f"  {r['name']}: {r['case']} ({r['unexplained']:.3%} unexplained, {r['allowed']:.1%} allowed)"
            )
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", help="figures (default: all)")
    parser.add_argument("--write", action="store_true", help="write the docs' evidence and summary files")
    args = parser.parse_args(argv)
    lines, rows = table(args.names or list(REGISTRY))
    print("\n".join(lines))
    notes = summary(rows)
    print()
    print("\n".join(notes))
    if args.write:
        write_bytes_atomic(DOCS / "tolerance-evidence.txt", ("\n".join(lines) + "\n").encode())
        write_bytes_atomic(DOCS / "tolerance-summary.txt", ("\n".join(notes) + "\n").encode())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
