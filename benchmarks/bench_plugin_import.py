"""What loading each figure-regression pytest plugin costs a project that never uses it.

A plugin registered through the ``pytest11`` entry point is imported by every pytest run of
every project that installs its package. For tcbviz's plugin and pytest-mpl's, side by side
in one run, each in fresh processes: ``python -X importtime -c "import pytest; import
PLUGIN"`` (pytest first, so that its own cost is not counted), the plugin's cumulative import
time (median of ``--runs``), how many modules it brings in, and whether numpy or matplotlib
is among them.

Run: ``.venv/bin/python benchmarks/bench_plugin_import.py [--runs 7]``
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys

PLUGINS = {"tcbviz": "tcbviz.regression._plugin", "pytest-mpl": "pytest_mpl.plugin"}
HEAVY = ("numpy", "matplotlib", "scipy", "PIL", "vtkmodules", "pyvista")


def measure(module: str) -> tuple[float, int, list[str]]:
    """(cumulative µs, modules imported, heavy packages among them) for one fresh import."""
    done = subprocess.run(
        [sys.executable, "-X", "importtime", "-c", f"import pytest; import {module}"],
        capture_output=True,
        text=True,
        check=True,
    )
    lines = [line for line in done.stderr.splitlines() if line.startswith("import time:")]
    start = next(i for i, line in enumerate(lines) if line.rstrip().endswith(" pytest"))
    mine = lines[start + 1 :]
    names = [line.split("|")[2].strip() for line in mine]
    total = int(mine[-1].split("|")[1])
    heavy = sorted({n.split(".")[0] for n in names if n.split(".")[0] in HEAVY})
    return float(total), len(names), heavy


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7)
    runs = parser.parse_args().runs
    results = {}
    for name, module in PLUGINS.items():
        try:
            samples = [measure(module) for _ in range(runs)]
        except subprocess.CalledProcessError:
            print(f"{name}: {module} is not installed here")
            continue
        results[name] = (statistics.median(s[0] for s in samples), samples[0][1], samples[0][2])
    print(f"importing each plugin after pytest, median of {runs} fresh processes:")
    base = results.get("pytest-mpl", (None,))[0]
    for name, (micros, count, heavy) in results.items():
        ratio = f"   ratio to pytest-mpl {micros / base:.2f}" if base else ""
        heavy_text = ", ".join(heavy) or "none"
        print(f"  {name:<11} {micros / 1000:7.1f} ms  {count:4d} modules  heavy: {heavy_text}{ratio}")


if __name__ == "__main__":
    main()
