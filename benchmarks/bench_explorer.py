"""Latency of the explorer in headless Chromium: from a pointer event to the finished redraw.

Builds a one-page Sphinx site with the explorer, loads N keys (6, 50, 500) at 64 samples per
segment, drags a key with real pointer events and times, inside the page, each event from
its dispatch to the end of the redraw it triggers (everything the page computes and writes
to the DOM; the browser's paint follows). Prints the median and the 95th percentile.
Targets: under 4 ms at 50 keys, under 16 ms (one frame at 60 Hz) at 500 keys.

Run: ``.venv/bin/python benchmarks/bench_explorer.py [--keys 6 50 500] [--moves 200]``
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

MEASURE = """async ([n, moves]) => {
  const ex = TCBExplorer.instances[0];
  const pts = [], times = [];
  for (let i = 0; i < n; i++) { pts.push([i * 10, 100 + 60 * Math.sin(i / 3)]); times.push(i); }
  ex.importText('keys.json', JSON.stringify({points: pts, times: times}));
  const dot = () => ex.svg.querySelectorAll('.tx-keydot')[Math.floor(n / 2)];
  const box = dot().getBoundingClientRect();
  const x = box.left + box.width / 2, y = box.top + box.height / 2;
  dot().dispatchEvent(new PointerEvent('pointerdown', {clientX: x, clientY: y, pointerId: 1, bubbles: true}));
  const times_ = [];
  for (let k = 1; k <= moves; k++) {
    const event = new PointerEvent('pointermove',
        {clientX: x + k % 40, clientY: y - k % 25, pointerId: 1, bubbles: true});
    const start = performance.now();
    ex.svg.dispatchEvent(event);
    times_.push(performance.now() - start);
    if (k % 20 === 0) await new Promise(r => requestAnimationFrame(r));
  }
  ex.svg.dispatchEvent(new PointerEvent('pointerup', {clientX: x, clientY: y, pointerId: 1, bubbles: true}));
  times_.sort((a, b) => a - b);
  return [times_[Math.floor(times_.length / 2)], times_[Math.floor(times_.length * 0.95)]];
}"""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keys", type=int, nargs="+", default=[6, 50, 500])
    parser.add_argument("--moves", type=int, default=200)
    args = parser.parse_args(argv)
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as folder:
        project = Path(folder)
        (project / "conf.py").write_text('extensions = ["tcbviz.sphinxext"]\nproject = "bench"\n')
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
            page.wait_for_function("window.TCBExplorer && TCBExplorer.instances.length")
            print(
                f"{'keys':>6}{'median ms':>12}{'p95 ms':>10}   (targets: < 4 ms at 50 keys, < 16 ms at 500)"
            )
            for n in args.keys:
                median, p95 = page.evaluate(MEASURE, [n, args.moves])
                print(f"{n:>6}{median:12.2f}{p95:10.2f}")
            browser.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
