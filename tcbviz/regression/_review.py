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

from tcbviz._atomic import write_inside
from tcbviz._files import FileRefused, confined, read_regular
from tcbviz.regression import _baseline as baseline
from tcbviz.regression._datadiff import describe_data
from tcbviz.regression._images import ImageComparisonError, diff_image, load_image

SUMMARY = "summary.json"
#: The largest results file read back for the page.
_MAX_BYTES = 512 * 2**20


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
    """Retire a figure's results folder (it passed): a stale diff must not outlive a green run.

    A link in the folder's place is left alone (never followed); writing there is refused.
    """
    folder = Path(results) / name
    if folder.is_symlink() or not folder.is_dir():
        return
    if (folder / SUMMARY).exists() or (folder / "result.png").exists():
        shutil.rmtree(folder, ignore_errors=True)


def _write(results: Path, path: Path, blob: bytes) -> None:
    """Write a results file, never through a link at it or at a folder of the results."""
    write_inside(results, path, blob)


def _read(results: Path, path: Path) -> bytes | None:
    """A results file tcbviz wrote, read back for the page (None: not there, or not a
    regular file reached without a link)."""
    try:
        confined(results, path)
        return read_regular(path, _MAX_BYTES, what="results file", follow_symlinks=False)
    except FileRefused:
        return None


def _decoded_png(blob: bytes) -> bytes | None:
    """``blob`` decoded as an image and encoded again as PNG (None: not an image).

    The results folder holds only images tcbviz decoded itself: a baseline "PNG" that is
    something else, or a PNG with other bytes appended, never reaches it as it is.
    """
    import io

    from PIL import Image

    try:
        pixels = load_image(blob)
    except ImageComparisonError:
        return None
    buffer = io.BytesIO()
    Image.fromarray(pixels).save(buffer, format="png")
    return buffer.getvalue()


def write_failure(results: Path, baselines: Path, outcome: Any) -> Path:
    """Write one figure's result, baseline copy, diffs, data difference and summary.

    The baseline is read as the store reads it (:func:`tcbviz.regression._baseline.read_stored`:
    no link followed, no FIFO opened) and copied only as the image it decodes to.

    Raises
    ------
    OSError
        If the results cannot be written (a link or a file where they go, a read-only or
        full file system).
    """
    results = Path(results)
    folder = results / outcome.name
    remove_results(results, outcome.name)  # nothing of an earlier run may mix in
    where = baseline.Baselines(baselines).paths(outcome.name)
    layers = {
        "": (where.png, outcome.results["png"]),
        "graphics-": (where.graphics, outcome.results.get("graphics")),
    }
    for prefix, (expected_path, result) in layers.items():
        if result is None or (prefix and outcome.passed):  # a drifted figure's text-free layer agreed
            continue
        _write(results, folder / f"{prefix}result.png", result)
        try:
            stored = baseline.read_stored(baselines, expected_path)
        except baseline.BaselineError:
            stored = None
        expected = None if stored is None else _decoded_png(stored)
        if expected is not None:
            _write(results, folder / f"{prefix}baseline.png", expected)
            with contextlib.suppress(ImageComparisonError):  # sizes differ: no pixel diff
                _write(results, folder / f"{prefix}diff.png", diff_image(expected, result))
    _write(results, folder / "result-data.json", baseline.data_bytes(outcome.results["data"]))
    lines = list(outcome.reasons)
    if outcome.data is not None:
        lines += [f"data: {describe_data(outcome.data)}", *outcome.data.details]
    _write(results, folder / "data-diff.txt", ("\n".join([*lines, *outcome.drift]) + "\n").encode())
    _write(results, folder / SUMMARY, (json.dumps(record(outcome), indent=1) + "\n").encode())
    return folder


def _uri(blob: bytes) -> str:
    return "data:image/png;base64," + base64.b64encode(blob).decode()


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


def _section(results: Path, folder: Path, summary: dict[str, Any]) -> dict[str, Any]:
    """What the page shows for one figure (the template escapes it): only images that
    decode, read without following a link."""
    read = {
        n: _read(results, folder / n) for n in ("result.png", "baseline.png", "diff.png", "data-diff.txt")
    }
    shown = {n: _decoded_png(b) for n, b in read.items() if n.endswith(".png") and b is not None}
    result, base, diff = shown.get("result.png"), shown.get("baseline.png"), shown.get("diff.png")
    data_diff = read["data-diff.txt"]
    return {
        "name": summary["name"],
        "status": summary["status"],
        "state": "fails" if summary["status"] == "failed" else "passes; its image drifted on another stack",
        "reasons": [*summary["reasons"], *summary["drift"]],
        "numbers": [(str(k), str(v)) for k, v in summary["numbers"]],
        "images": [
            (label, _uri(blob))
            for blob, label in ((base, "baseline"), (result, "result"), (diff, "diff"))
            if blob is not None
        ],
        "baseline_uri": _uri(base) if base is not None and result is not None else None,
        "result_uri": _uri(result) if base is not None and result is not None else None,
        "data_diff": data_diff.decode("utf-8", "replace") if data_diff is not None else None,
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
        blob = _read(results, results / name / SUMMARY)
        with contextlib.suppress(ValueError):
            summary = json.loads(blob) if blob is not None else None
            if isinstance(summary, dict) and summary.get("name") == name:
                summaries.append(summary)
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
        sections=[_section(results, results / s["name"], s) for s in summaries],
        failed_json=json.dumps(failed),
    )
    _write(results, page_path, page.encode())
    return page_path
