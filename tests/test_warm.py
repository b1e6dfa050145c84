"""warm.py: a forked run is the run a new interpreter gives, or a new interpreter is used.

Oracle: what a module run by ``python -m`` reports about its own process (its parent, folder,
arguments, path, environment, streams and modules), compared with a real subprocess's report.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
import warm

REPORT = """
import json, os, sys
line = sys.stdin.read()
print(json.dumps({
    "parent": os.getppid(), "cwd": os.getcwd(), "argv": sys.argv[1:], "path0": sys.path[0],
    "env": os.environ.get("WARM_PROBE"), "stdin": line,
    "tcbviz": any(m == "tcbviz" or m.startswith("tcbviz.") for m in sys.modules),
    "mutated": getattr(json, "MUTATED", False),
}))
json.MUTATED = True  # a change a later run must not see
print("to stderr", file=sys.stderr)
sys.exit(int(sys.argv[1]))
"""


@pytest.fixture
def probe(tmp_path, monkeypatch):
    (tmp_path / "probe.py").write_text(REPORT)
    monkeypatch.setenv("WARM_PROBE", "set here")
    return tmp_path


def _report(done: subprocess.CompletedProcess) -> dict:
    return json.loads(done.stdout)


def test_a_forked_run_reports_what_a_new_interpreter_reports(probe):
    forked = warm.run("probe", "3", "x y", cwd=probe, input=b"fed", text=True)
    fresh = subprocess.run(
        [sys.executable, "-m", "probe", "3", "x y"], cwd=probe, input="fed", capture_output=True, text=True
    )
    assert (forked.returncode, forked.stderr) == (fresh.returncode, fresh.stderr) == (3, "to stderr\n")
    mine, theirs = _report(forked), _report(fresh)
    assert mine.pop("parent") != os.getpid() and theirs.pop("parent") == os.getpid()  # really forked
    assert mine == theirs == {
        "cwd": str(probe), "argv": ["3", "x y"], "path0": str(probe), "env": "set here",
        "stdin": "fed", "tcbviz": False, "mutated": False,
    }  # fmt: skip


def test_one_runs_changes_die_with_it(probe):
    assert [_report(warm.run("probe", "0", cwd=probe))["mutated"] for _ in range(2)] == [False, False]


def test_an_environment_that_changes_start_up_gets_a_new_interpreter(probe, monkeypatch):
    monkeypatch.setenv("MPLBACKEND", "svg")
    assert _report(warm.run("probe", "0", cwd=probe))["parent"] == os.getpid()
    monkeypatch.delenv("MPLBACKEND")
    monkeypatch.setenv("PYVISTA_OFF_SCREEN", "true")  # pyvista, preloaded, reads it on import
    assert _report(warm.run("probe", "0", cwd=probe))["parent"] == os.getpid()
    monkeypatch.delenv("PYVISTA_OFF_SCREEN")
    (probe / "matplotlibrc").write_text("lines.linewidth: 3\n")  # read when matplotlib starts
    assert _report(warm.run("probe", "0", cwd=probe))["parent"] == os.getpid()


def test_a_run_past_its_timeout_is_killed(tmp_path):
    (tmp_path / "sleeper.py").write_text("import time\ntime.sleep(60)\n")
    with pytest.raises(subprocess.TimeoutExpired):
        warm.run("sleeper", cwd=tmp_path, timeout=1)
    (tmp_path / "quick.py").write_text("print('after')\n")
    assert warm.run("quick", cwd=tmp_path, text=True).stdout == "after\n"  # the helper still serves


def test_a_started_run_polls_takes_a_signal_and_keeps_its_output(tmp_path):
    """Oracle: a Popen of the same module. poll() is None while the run goes on and its exit
    status once it has ended; a signal ends it as it ends a new interpreter (-15: SIGTERM)."""
    import signal
    import time

    (tmp_path / "sleeper.py").write_text(
        "import sys, time\nprint('up', flush=True)\nprint('err', file=sys.stderr, flush=True)\n"
        "time.sleep(60)\n"
    )
    output = tmp_path / "output"
    run = warm.popen("sleeper", cwd=tmp_path, output=output)
    assert isinstance(run, warm.WarmRun), "the helper forks this run"
    reference = subprocess.Popen(
        [sys.executable, "-m", "sleeper"], cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL
    )
    deadline = time.monotonic() + 60
    while output.read_text() != "up\nerr\n" and time.monotonic() < deadline:
        time.sleep(0.01)
    assert reference.stdout.readline() == b"up\n"
    assert run.poll() is None and reference.poll() is None
    for process in (run, reference):
        process.send_signal(signal.SIGTERM)
    assert run.wait(timeout=60) == reference.wait(timeout=60) == -signal.SIGTERM
    assert run.poll() == -signal.SIGTERM
    assert output.read_text() == "up\nerr\n"  # both streams, in order, as in one file
    reference.stdout.close()
    (tmp_path / "quick.py").write_text("print('after')\n")
    assert warm.run("quick", cwd=tmp_path, text=True).stdout == "after\n"  # the helper still serves
