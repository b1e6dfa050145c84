"""Latency of the explorer in headless Chromium: from a pointer event to the finished redraw.

Builds a one-page Sphinx site with the explorer and, for each size (6, 500, 2,000 keys), loads
that many keys and measures inside the page:

- **drag**: real pointer events on a key, each timed from its dispatch to the end of the
  redraw it triggers (everything the page computes and writes to the DOM; the browser's paint
  follows);
- **play**: one play frame (the time, the dot, its velocity and acceleration vectors and the
  speed plot's "now" line), with the vectors shown;
- **import**: a key file of 10,000 keys, from the call to the finished drawing (the progress
  note first), and one beyond the limit, which is refused with a message.

- **release** and **undo**: a drag's release and an undo, from the event to the next frame
  on screen (after the redraw);
- the 10^4-key import again with the table of keys and the export panel open.

Prints the median and the 95th percentile. Targets: drag and play under 8 ms median and 16 ms
p95 at 2,000 keys; 500 keys keeps 1.3 ms median; a release and an undo on screen in under
50 ms at 2,000 keys; a 10^4-key import under 1 s whatever panels are open.

Run: ``.venv/bin/python benchmarks/bench_explorer.py [--keys 6 500 2000] [--moves 200]``
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

KEYS = """(n) => {
  const pts = [], times = [];
  for (let i = 0; i < n; i++) { pts.push([i * 10, 100 + 60 * Math.sin(i / 3)]); times.push(i); }
  return JSON.stringify({points: pts, times: times});
}"""

LOAD = """async ([n, text]) => {
  const ex = tcbviz.explorer.instances[0];
  ex.importText('keys.json', text);
  while (ex.importing) await new Promise(r => setTimeout(r, 5));
  return ex.state.points.length;
}"""

DRAG = """async ([n, moves]) => {
  const ex = tcbviz.explorer.instances[0];
  const k = Math.floor(n / 2);
  if (!ex.keyNodes[k]) { ex.select([k]); ex.draw(); } // above 2,000 keys only chosen keys are nodes
  const dot = ex.keyNodes[k];
  const box = dot.getBoundingClientRect();
  const x = box.left + box.width / 2, y = box.top + box.height / 2;
  dot.dispatchEvent(new PointerEvent('pointerdown', {clientX: x, clientY: y, pointerId: 1, bubbles: true}));
  const spent = [];
  for (let k = 1; k <= moves; k++) {
    const event = new PointerEvent('pointermove',
        {clientX: x + k % 40, clientY: y - k % 25, pointerId: 1, bubbles: true});
    const start = performance.now();
    ex.svg.dispatchEvent(event);
    spent.push(performance.now() - start);
    if (k % 20 === 0) await new Promise(r => requestAnimationFrame(r));
  }
  ex.svg.dispatchEvent(new PointerEvent('pointerup', {clientX: x, clientY: y, pointerId: 1, bubbles: true}));
  spent.sort((a, b) => a - b);
  return [spent[Math.floor(spent.length / 2)], spent[Math.floor(spent.length * 0.95)]];
}"""

PLAY = """async (frames) => {
  const ex = tcbviz.explorer.instances[0];
  ex.state.show.vectors = true;
  ex.draw();
  const spent = [];
  for (let k = 0; k < frames; k++) {
    const start = performance.now();
    ex.playFrame((k % 97) / 97);
    spent.push(performance.now() - start);
    if (k % 20 === 0) await new Promise(r => requestAnimationFrame(r));
  }
  spent.sort((a, b) => a - b);
  return [spent[Math.floor(spent.length / 2)], spent[Math.floor(spent.length * 0.95)]];
}"""

RELEASE_UNDO = """async ([n, times]) => {
  // a drag's release (the full redraw after the light ones during the drag) and an undo,
  // each from the event to the end of its redraw, then to the next frame on screen
  const ex = tcbviz.explorer.instances[0];
  const k = Math.floor(n / 2), release = [], undo = [];
  for (let r = 0; r < times; r++) {
    if (!ex.keyNodes[k]) { ex.select([k]); ex.draw(); }
    const dot = ex.keyNodes[k], box = dot.getBoundingClientRect();
    const x = box.left + box.width / 2, y = box.top + box.height / 2;
    dot.dispatchEvent(new PointerEvent('pointerdown', {clientX: x, clientY: y, pointerId: 1, bubbles: true}));
    const to = {clientX: x + 7, clientY: y - 5, pointerId: 1, bubbles: true};
    ex.svg.dispatchEvent(new PointerEvent('pointermove', to));
    await new Promise(res => requestAnimationFrame(res));
    let start = performance.now();
    ex.svg.dispatchEvent(new PointerEvent('pointerup', to));
    await new Promise(res => requestAnimationFrame(res));
    release.push(performance.now() - start);
    start = performance.now();
    ex.undo();
    await new Promise(res => requestAnimationFrame(res));
    undo.push(performance.now() - start);
  }
  const mid = (a) => a.sort((p, q) => p - q)[Math.floor(a.length / 2)];
  return [mid(release), Math.max(...release), mid(undo), Math.max(...undo)];
}"""

IMPORT = """async (text) => {
  const ex = tcbviz.explorer.instances[0];
  const start = performance.now();
  ex.importText('big.json', text);
  const note = ex.message.textContent;
  while (ex.importing) await new Promise(r => setTimeout(r, 2));
  await new Promise(r => requestAnimationFrame(r));
  return [performance.now() - start, note, ex.state.points.length];
}"""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keys", type=int, nargs="+", default=[6, 500, 2000])
    parser.add_argument("--moves", type=int, default=200)
    args = parser.parse_args(argv)
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as folder:
        project = Path(folder)
        (project / "conf.py").write_text('extensions = ["tcbviz.site.sphinxext"]\nproject = "bench"\n')
        (project / "index.rst").write_text("Bench\n=====\n\n.. tcbviz-explorer::\n")
        subprocess.run(
            [sys.executable, "-m", "sphinx", "-q", "-b", "html", str(project), str(project / "out")],
            check=True,
        )
        chromium = shutil.which("chromium") or "/usr/bin/chromium"
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=chromium, args=["--no-sandbox", "--disable-gpu"])
            page = browser.new_page(viewport={"width": 1280, "height": 1000})
            page.goto((project / "out" / "index.html").as_uri())
            page.wait_for_function(
                "window.tcbviz && window.tcbviz.explorer && tcbviz.explorer.instances.length"
            )
            measured: dict[int, tuple[float, ...]] = {}
            head = ("drag median", "p95", "play median", "p95", "release", "max", "undo", "max")
            print(f"{'keys':>6}" + "".join(f"{h:>13}" for h in head) + "   ms")
            for n in args.keys:
                assert page.evaluate(LOAD, [n, page.evaluate(KEYS, n)]) == n
                drag = page.evaluate(DRAG, [n, args.moves])
                play = page.evaluate(PLAY, args.moves)
                edits = page.evaluate(RELEASE_UNDO, [n, 9])
                print(f"{n:>6}" + "".join(f"{v:13.2f}" for v in (*drag, *play, *edits)))
                measured[n] = (*drag, *edits)
            print("targets at 2,000 keys: drag 8 ms median, 16 ms p95; release and undo on screen < 50 ms")
            if 2000 in measured:
                drag_median, drag_p95, release, _, undo, _ = measured[2000]
                ratios = [("drag median", drag_median / 8), ("drag p95", drag_p95 / 16),
                          ("release", release / 50), ("undo", undo / 50)]  # fmt: skip
                print("as ratios to the targets (below 1 meets them): "
                      + ", ".join(f"{name} {r:.2f}" for name, r in ratios))  # fmt: skip
            limit = page.evaluate("tcbviz.explorer.KEY_LIMIT")
            imports = [(10_000, "panels closed"), (10_000, "table and export open"), (limit + 1, "")]
            for n, panels in imports:
                if panels == "table and export open":
                    page.evaluate(
                        "() => { const r = tcbviz.explorer.instances[0].root;"
                        " r.querySelectorAll('details').forEach(d => { d.open = true; }); }"
                    )
                text = page.evaluate(KEYS, n)
                wall = time.perf_counter()
                spent, note, drawn = page.evaluate(IMPORT, text)
                wall = time.perf_counter() - wall
                message = page.inner_text(".tx-error")
                print(
                    f"import {n} keys{', ' + panels if panels else ''}: {spent:.0f} ms in the page "
                    f"({wall:.2f} s with the transfer"
                    + (f", {wall / 1.0:.2f} of the 1 s target" if drawn == n else "")
                    + f"); first note {note!r}; keys drawn {drawn}"
                    + (f"; refused: {message!r}" if drawn != n else "")
                )
            browser.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
