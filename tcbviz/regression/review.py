"""What a failed figure check leaves behind: result files, diffs and an offline review page.

For each figure that failed, or whose image drifted on another software stack, the results
folder gets ``NAME/result.png``, ``NAME/baseline.png``, ``NAME/diff.png`` (and the same three
for the text-free graphics layer), ``NAME/data-diff.txt``, ``NAME/result-data.json`` and
``NAME/summary.json`` (the verdict as data); ``index.html`` shows them all, side by side,
with a slider and a blink view. The page embeds its images and scripts, so it works offline
and can be mailed around as one file. It is built from the folders' summaries, so the
controller of a parallel (pytest-xdist) run can write it from its workers' results.
"""

from __future__ import annotations

import base64
import contextlib
import html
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
        if result is None:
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


_STYLE = """
body{font-family:system-ui,sans-serif;margin:2em;color:#222}
h2{border-top:1px solid #ccc;padding-top:1em}
.row{display:flex;gap:1em;flex-wrap:wrap}
figure{margin:0}figure img{max-width:32vw;border:1px solid #ddd}
figcaption{font-size:.9em;color:#555}
.slider{position:relative;display:inline-block}
.slider img{display:block;max-width:60vw;border:1px solid #ddd}
.slider .over{position:absolute;top:0;left:0}
table{border-collapse:collapse}th,td{text-align:left;padding:.2em .8em;border-bottom:1px solid #eee}
pre{background:#f6f6f6;padding:1em;overflow:auto;max-height:20em}
"""

_SCRIPT = """
document.querySelectorAll('.slider').forEach(function (box) {
  var over = box.querySelector('.over'), range = box.parentNode.querySelector('input[type=range]');
  // the result covers the part right of the handle: baseline | result
  function show() { over.style.clipPath = 'inset(0 0 0 ' + range.value + '%)'; }
  range.addEventListener('input', show); show();
});
document.querySelectorAll('.blink').forEach(function (box) {
  var img = box.querySelector('img'), toggle = box.querySelector('input'), a = img.dataset.a,
      b = img.dataset.b, on = false, timer = null;
  toggle.addEventListener('change', function () {
    if (toggle.checked) { timer = setInterval(function () { on = !on; img.src = on ? b : a; }, 600); }
    else { clearInterval(timer); img.src = a; }
  });
});
"""


def _section(folder: Path, summary: dict[str, Any]) -> str:
    name = html.escape(summary["name"])
    state = "fails" if summary["status"] == "failed" else "passes; its image drifted on another stack"
    numbers = "".join(
        f"<tr><th>{html.escape(str(k))}</th><td>{html.escape(str(v))}</td></tr>"
        for k, v in summary["numbers"]
    )
    parts = [
        f'<h2 id="{name}">{name} <small>({state})</small></h2>',
        "<ul>"
        + "".join(f"<li>{html.escape(r)}</li>" for r in [*summary["reasons"], *summary["drift"]])
        + "</ul>",
        f"<table>{numbers}</table>",
    ]
    result, base, diff = folder / "result.png", folder / "baseline.png", folder / "diff.png"
    images = [
        (p, label) for p, label in ((base, "baseline"), (result, "result"), (diff, "diff")) if p.exists()
    ]
    parts.append(
        '<div class="row">'
        + "".join(
            f'<figure><img alt="{label}" src="{_uri(p)}"><figcaption>{label}</figcaption></figure>'
            for p, label in images
        )
        + "</div>"
    )
    if base.exists():
        a, b = _uri(base), _uri(result)
        parts.append(
            '<h3>slider: baseline | result</h3><input type="range" min="0" max="100" value="50">'
            f'<div class="slider"><img alt="baseline" src="{a}">'
            f'<img class="over" alt="result" src="{b}"></div>'
            f'<h3>blink</h3><div class="blink"><label><input type="checkbox"> blink between '
            f'baseline and result</label><br><img alt="blink" src="{a}" data-a="{a}" data-b="{b}">'
            "</div>"
        )
    data_diff = folder / "data-diff.txt"
    if data_diff.exists():
        parts.append(f"<h3>data difference</h3><pre>{html.escape(data_diff.read_text())}</pre>")
    return "\n".join(parts)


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
    toc = "".join(
        f'<li><a href="#{html.escape(s["name"])}">{html.escape(s["name"])}</a> ({s["status"]})</li>'
        for s in summaries
    )
    body = "\n".join(_section(results / s["name"], s) for s in summaries)
    title = f"{len(failed)} figure(s) differ" + (f", {len(drifted)} drifted" if drifted else "")
    page = (
        "<!doctype html><html lang='en'><head><meta charset='utf-8'>"
        f"<title>tcbviz: {html.escape(title)}</title><style>{_STYLE}</style></head>"
        f"<body><h1>{html.escape(title)}</h1>"
        f"<p id='stack'>{html.escape(header)}</p>"
        f"<p>Baselines: <code>{html.escape(str(baselines))}</code>. {html.escape(approve)}</p>"
        f"<ul>{toc}</ul>{body}"
        f"<script>{_SCRIPT}</script>"
        f"<script type='application/json' id='summary'>{html.escape(json.dumps(failed))}</script>"
        "</body></html>"
    )
    write_bytes_atomic(page_path, page.encode())
    return page_path
