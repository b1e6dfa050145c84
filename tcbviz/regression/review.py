"""What a failed figure check leaves behind: result files, diffs and an offline review page.

For each figure that failed, or whose image drifted on another software stack, the results
folder gets ``NAME/result.png``, ``NAME/baseline.png``, ``NAME/diff.png`` (and the same
three for the text-free graphics layer of a figure that failed), ``NAME/data-diff.txt``,
``NAME/result-data.json`` and ``NAME/summary.json`` (the verdict as data); ``index.html``
shows them all, side by side, with a slider and a blink view. The page embeds its images
and scripts, so it works offline and can be mailed around as one file. It is built from the
folders' summaries, so the controller of a parallel (pytest-xdist) run can write it from its
workers' results.
"""

from __future__ import annotations

import base64
import contextlib
import json
import shutil
from pathlib import Path
from typing import Any

from tcbviz.regression import baseline
from tcbviz.regression.atomic import write_bytes_atomic
from tcbviz.regression.compare import ImageComparisonError, diff_image

SUMMARY = "summary.json"


def record(outcome: Any) -> dict[str, Any]:
    """A figure check's verdict as plain data (what pytest-xdist can carry to its controller)."""
    status = "failed" if not outcome.passed else ("drift" if outcome.drift else "passed")
    return {
        "name": outcome.name,
        "kind": getattr(outcome, "kind", None),
        "status": status,
        "reasons": list(outcome.reasons),
        "drift": list(outcome.drift),
        "stack": {key: list(pair) for key, pair in outcome.stack.items()},
        "numbers": _numbers(outcome),
    }


def remove_results(results: Path, name: str) -> None:
    """Retire a figure's results folder (it passed): a stale diff must not outlive a green run."""
    folder = Path(results) / name
    if (folder / SUMMARY).exists() or (folder / "result.png").exists():
        shutil.rmtree(folder, ignore_errors=True)


def write_failure(results: Path, baselines: Path, outcome: Any) -> Path:
    """Write one figure's result, baseline copy, diffs, data difference and summary."""
    folder = Path(results) / outcome.name
    remove_results(results, outcome.name)  # nothing of an earlier run may mix in
    where = baseline.paths(baselines, outcome.name)
    layers = {
        "": (where.png, outcome.results["png"]),
        "graphics-": (where.graphics, outcome.results.get("graphics")),
    }
    for prefix, (expected_path, result) in layers.items():
        if result is None or (prefix and outcome.passed):  # a drifted figure's text-free layer agreed
            continue
        write_bytes_atomic(folder / f"{prefix}result.png", result)
        if expected_path.exists():
            expected = expected_path.read_bytes()
            write_bytes_atomic(folder / f"{prefix}baseline.png", expected)
            with contextlib.suppress(ImageComparisonError):  # sizes differ: no pixel diff
                write_bytes_atomic(folder / f"{prefix}diff.png", diff_image(expected, result))
    write_bytes_atomic(folder / "result-data.json", baseline.data_bytes(outcome.results["data"]))
    lines = list(outcome.reasons)
    if outcome.data is not None:
        lines += [
            f"data: {outcome.data.mismatches} of {outcome.data.compared} values differ, "
            f"largest by {outcome.data.max_abs:.6g}",
            *outcome.data.details,
        ]
    write_bytes_atomic(folder / "data-diff.txt", ("\n".join([*lines, *outcome.drift]) + "\n").encode())
    write_bytes_atomic(folder / SUMMARY, (json.dumps(record(outcome), indent=1) + "\n").encode())
    return folder


def _uri(path: Path) -> str:
    return "data:image/png;base64," + base64.b64encode(path.read_bytes()).decode()


def _numbers(outcome: Any) -> list[tuple[str, str]]:
    rows = []
    if outcome.data is not None:
        rows.append(("data values differing", f"{outcome.data.mismatches} / {outcome.data.compared}"))
        rows.append(("largest data difference", f"{outcome.data.max_abs:.6g}"))
    for label, diff in (("image", outcome.image), ("graphics (text hidden)", outcome.graphics)):
        if diff is not None:
            rows.append((f"{label}: RMS", f"{diff.rms:.3f}"))
            rows.append((f"{label}: largest channel difference", str(diff.max_difference)))
            rows.append((f"{label}: pixels differing", f"{diff.differing} of {diff.pixels}"))
            rows.append((f"{label}: beyond anti-aliasing", str(diff.unexplained)))
    return rows


def _section(folder: Path, summary: dict[str, Any]) -> dict[str, Any]:
    """What the page shows for one figure (the template escapes it)."""
    result, base, diff = folder / "result.png", folder / "baseline.png", folder / "diff.png"
    data_diff = folder / "data-diff.txt"
    return {
        "name": summary["name"],
        "status": summary["status"],
        "state": "fails" if summary["status"] == "failed" else "passes; its image drifted on another stack",
        "reasons": [*summary["reasons"], *summary["drift"]],
        "numbers": [(str(k), str(v)) for k, v in summary["numbers"]],
        "images": [
            (label, _uri(p))
            for p, label in ((base, "baseline"), (result, "result"), (diff, "diff"))
            if p.exists()
        ],
        "baseline_uri": _uri(base) if base.exists() else None,
        "result_uri": _uri(result) if base.exists() else None,
        "data_diff": data_diff.read_text() if data_diff.exists() else None,
    }


def _template() -> Any:
    """The review page's Jinja2 template (Jinja2 comes with Sphinx), autoescaping HTML."""
    import jinja2

    source = (Path(__file__).parent / "review.html.jinja").read_text(encoding="utf-8")
    return jinja2.Environment(autoescape=True, keep_trailing_newline=True).from_string(source)


def write_review(results: Path, baselines: Path, names: list[str], header: str, approve: str) -> Path | None:
    """Write ``index.html`` for the figures ``names`` (failed or drifted), from their folders.

    Returns its path, or None (and removes any earlier page) when there is nothing to show.
    """
    results = Path(results)
    page_path = results / "index.html"
    summaries = []
    for name in names:
        with contextlib.suppress(OSError, ValueError):
            summaries.append(json.loads((results / name / SUMMARY).read_text()))
    if not summaries:
        with contextlib.suppress(OSError):
            page_path.unlink()
        with contextlib.suppress(OSError):
            results.rmdir()  # only if empty
        return None
    failed = [s["name"] for s in summaries if s["status"] == "failed"]
    drifted = [s["name"] for s in summaries if s["status"] != "failed"]
    title = f"{len(failed)} figure(s) differ" + (f", {len(drifted)} drifted" if drifted else "")
    page = _template().render(
        title=title,
        header=header,
        baselines=str(baselines),
        approve=approve,
        sections=[_section(results / s["name"], s) for s in summaries],
        failed_json=json.dumps(failed),
    )
    write_bytes_atomic(page_path, page.encode())
    return page_path
