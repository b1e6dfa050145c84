"""The command line, in-process through main(argv), and once as a killed subprocess."""

from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import time

import pytest
import warm
from PIL import Image

from tcbviz.cli import main
from tcbviz.figures import REGISTRY
from tcbviz.regression import _baseline as baseline


def test_list_shows_every_figure(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    for spec in REGISTRY.values():
        assert spec.name in out and spec.source in out


def test_figures_writes_baselines_and_is_idempotent(tmp_path, capsys):
    names = ["note-3-catmull-rom", "sweep-tension"]
    assert main(["figures", *names, "--out", str(tmp_path), "--format", "svg", "-j", "1"]) == 0
    out = capsys.readouterr().out
    assert "2 figures" in out and "2 new" in out
    for name in names:
        for path in baseline.Baselines(tmp_path).paths(name).all():
            assert path.stat().st_size > 0
        assert (tmp_path / f"{name}.svg").exists()
    manifest = json.loads((tmp_path / "MANIFEST.json").read_text())
    assert set(manifest["figures"]) == set(names)
    assert manifest["figures"]["sweep-tension"]["stack"]["opengl_renderer"] != "unknown"
    before = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
    assert main(["figures", *names, "--out", str(tmp_path), "--format", "svg"]) == 0
    assert "2 unchanged" in capsys.readouterr().out
    assert before == {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}


@pytest.mark.parametrize(
    ("argv", "code", "message"),
    [
        (["figures", "note-3-catmul"], 2, "did you mean 'note-3-catmull-rom'"),
        (["figures", "--jobs", "0"], 2, "expected at least 1, got 0"),
        (["figures", "--format", "gif"], 2, "invalid choice: 'gif'"),
        (["nonsense"], 2, "invalid choice: 'nonsense'"),
        ([], 2, "the following arguments are required: COMMAND"),
    ],
)
def test_usage_errors_exit_2(argv, code, message, capsys):
    assert main(argv) == code
    assert message in capsys.readouterr().err


def test_help_and_version_exit_0(capsys):
    assert main(["--version"]) == 0
    assert "tcbviz" in capsys.readouterr().out
    assert main(["figures", "--help"]) == 0


def test_plot_csv_and_json(tmp_path, capsys):
    csv = tmp_path / "keys.csv"
    csv.write_text("# my keys\nt,x,y,tension\n0,0,0,0\n1,1,2,0.5\n3,4,1,0\n")
    assert main(["plot", str(csv), "--out", str(tmp_path / "a.png"), "--bias", "0.2"]) == 0
    with Image.open(tmp_path / "a.png") as image:
        assert image.size == (900, 750)
    js = tmp_path / "keys.json"
    js.write_text(
        json.dumps({"points": [[0, 0, 0], [1, 2, 1], [3, 1, 2]], "times": [0, 1, 3], "rule": "span"})
    )
    assert main(["plot", str(js), "--out", str(tmp_path / "b.svg"), "--ends", "duplicate"]) == 0
    assert (tmp_path / "b.svg").read_bytes().startswith(b"<?xml")
    assert "3 keys plotted" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("name", "content", "message"),
    [
        ("k.csv", "t,x,y\n0,0,0\n1,1,oops\n", r"k.csv line 3: column 'y' is 'oops', not a number"),
        ("k.csv", "t,x,y\n0,0,0\n1,1\n", r"k.csv line 3: 2 fields, but the header has 3"),
        ("k.csv", "t,x,y\n0,0,0\n", r"1 key rows; a spline needs at least 2"),
        ("k.csv", "t,tension\n0,0\n1,0\n", r"no coordinate columns"),
        ("k.csv", "t,x,x\n0,0,0\n1,1,1\n", r"column 'x' appears twice"),
        ("k.csv", "t,x,y\n0,0,0\n1,1,nan\n", r"column 'y' is 'nan', not a number"),
        ("k.csv", "t,x,y\n0,0,0\n0,1,1\n", r"times\[1\]=0.0 is not greater than times\[0\]=0.0"),
        ("k.json", '{"points": [[0, 0], [1, 1]],\n "bias": 2}', r"bias=2.0 is outside"),
        ("k.json", '{"points": [[0, 0], [1, 1]]\n "x": 1}', r"k.json line 2 column 2: not valid JSON"),
        ("k.json", '{"times": [0, 1]}', r"field 'points' is missing"),
        ("k.json", '{"points": [[0, 0], [1, 1]], "tensoin": 0}', r"unknown field 'tensoin'"),
        ("k.json", "[1, 2]", r"k.json must be a JSON object with a 'points' field; got a JSON array"),
        ("k.txt", "0,0\n", r"unknown kind of key file '.txt'"),
    ],
)
def test_plot_bad_files_name_the_line_or_field(tmp_path, capsys, name, content, message):
    path = tmp_path / name
    path.write_text(content)
    assert main(["plot", str(path), "--out", str(tmp_path / "out.png")]) == 1
    err = capsys.readouterr().err
    assert err.startswith("tcbviz: error: ")
    assert re.search(message, err), err
    assert not (tmp_path / "out.png").exists()


def test_plot_missing_file_and_bad_output(tmp_path, capsys):
    assert main(["plot", str(tmp_path / "none.csv"), "--out", str(tmp_path / "a.png")]) == 1
    assert "no such file" in capsys.readouterr().err
    assert main(["plot", str(tmp_path / "none.csv"), "--out", str(tmp_path / "a.gif")]) == 2
    assert "unknown image format '.gif'" in capsys.readouterr().err


_KILLED_2D = [
    "note-2-catmull-rom-tangent", "note-3-catmull-rom", "note-4-tension", "note-5-continuity",
    "note-6-bias", "hermite-basis", "nonuniform-rules",
]  # fmt: skip


def test_killed_run_leaves_every_existing_file_whole(tmp_path, tmp_path_factory):
    """Kill `tcbviz figures` mid-run (SIGTERM, then SIGKILL): every file is old or new, whole.

    Eight figures of both kinds, the slowest (a 3-D scene) last, so that the run is still
    going when its first figure is on disk."""
    names = [*_KILLED_2D, "space-curve"]
    assert main(["figures", *names, "--out", str(tmp_path), "-j", "1", "-q"]) == 0
    originals = {p: p.read_bytes() for p in tmp_path.rglob("*") if p.is_file()}
    for sig in (signal.SIGTERM, signal.SIGKILL):
        for victim in originals:
            if victim.suffix == ".png" and victim.parent == tmp_path:
                victim.write_bytes(b"stale")  # make the run rewrite every figure
        # forked from the warm helper (a new interpreter where that would differ): the run
        # and its signal handling are tcbviz's own either way
        command = ["figures", *names, "--out", str(tmp_path), "-j", "1", "-q"]
        output = tmp_path_factory.mktemp("run") / "output"
        process = warm.popen("tcbviz", *command, cwd=tmp_path, output=output)
        # kill it mid-run: once it has rewritten its first figure (a sleep of a fixed time
        # proved nothing on a slow or loaded machine), and before it has finished
        stale = [p for p in originals if p.suffix == ".png" and p.parent == tmp_path]
        deadline = time.monotonic() + 120
        while all(p.read_bytes() == b"stale" for p in stale) and time.monotonic() < deadline:
            time.sleep(0.005)
        assert any(p.read_bytes() != b"stale" for p in stale), "no figure was written in 120 s"
        assert process.poll() is None, "the run finished before it could be interrupted"
        process.send_signal(sig)
        process.wait(timeout=60)
        assert process.returncode != 0 or sig == signal.SIGTERM
        leftovers = [p for p in tmp_path.rglob("*") if p.name.endswith(".tmp")]
        if sig == signal.SIGTERM:
            assert leftovers == []
        for path, blob in originals.items():
            now = path.read_bytes()
            if path.name == "MANIFEST.json":
                # rewritten figure by figure, so it may be in between, but always whole; that
                # its entries match the files is tests/regression/test_baselines.py's killed-run test
                # (here the test itself overwrote the PNGs behind the manifest's back)
                assert isinstance(json.loads(now)["figures"], dict)
                continue
            assert now in (blob, b"stale"), f"{path} is neither the old nor the new file"


def test_accept_rewrites_only_failing_or_new_baselines(tmp_path, capsys):
    """`tcbviz figures --accept` leaves passing baselines alone and rewrites the rest."""
    import mutations

    assert (
        main(["figures", "note-3-catmull-rom", "note-5-continuity", "--out", str(tmp_path), "-q", "-j", "1"])
        == 0
    )
    capsys.readouterr()
    before = {p: p.stat().st_mtime_ns for p in tmp_path.rglob("*") if p.is_file()}
    # the sign error changes only figures with continuity != 0: note-5, not note-3
    with mutations.weight_sign_error():
        assert (
            main(
                [
                    "figures",
                    "note-3-catmull-rom",
                    "note-5-continuity",
                    "note-4-tension",
                    "--out",
                    str(tmp_path),
                    "--accept",
                    "-j",
                    "1",
                ]
            )
            == 0
        )
    out = capsys.readouterr().out
    assert "1 new, 1 changed, 1 kept (pass their regression check)" in out, out
    for path in baseline.Baselines(tmp_path).paths("note-3-catmull-rom").all():
        assert path.stat().st_mtime_ns == before[path]
    for path in baseline.Baselines(tmp_path).paths("note-5-continuity").all()[::2]:  # png and data
        assert path.stat().st_mtime_ns != before[path]
    assert baseline.Baselines(tmp_path).paths("note-4-tension").png.exists()


def test_list_into_a_closed_pipe_exits_quietly():
    """`tcbviz list | head -1`: no BrokenPipeError traceback, exit 0."""
    done = subprocess.run(
        f"{sys.executable} -m tcbviz list | head -1", shell=True, capture_output=True, text=True
    )
    assert "Traceback" not in done.stderr, done.stderr
    assert done.stdout.startswith("note-1-key-tangents")


def test_accept_with_another_format_writes_it_for_a_passing_figure(tmp_path, capsys):
    """--accept keeps a passing baseline but still makes the SVG asked for."""
    from helpers import copy_baselines

    root = copy_baselines(tmp_path / "figures")
    assert main(["figures", "--accept", "--format", "svg", "note-3-catmull-rom", "--out", str(root)]) == 0
    out = capsys.readouterr().out
    assert (root / "note-3-catmull-rom.svg").read_bytes().startswith(b"<?xml")
    assert f"new  {root / 'note-3-catmull-rom.svg'}" in out and "1 kept" in out


@pytest.mark.parametrize(
    ("command", "module", "extra"),
    [
        (["plot", "KEYS", "--out", "a.png"], "matplotlib", "plot"),
        (["figures", "space-curve"], "pyvista", "3d"),
    ],
)
def test_a_base_install_names_the_extra_to_install(tmp_path, command, module, extra):
    """Without the optional dependency: one line naming the pip command, no traceback (D.3)."""
    keys = tmp_path / "k.csv"
    keys.write_text("t,x,y\n0,0,0\n1,1,1\n")
    argv = [str(keys) if a == "KEYS" else a for a in command] + (
        ["--out", str(tmp_path)] * (command[0] == "figures")
    )
    code = (
        f"import sys; sys.modules[{module!r}] = None\n"
        "from tcbviz.cli import main; sys.exit(main(sys.argv[1:]))"
    )
    done = subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 1, done.stderr
    assert "Traceback" not in done.stderr
    assert f'needs {module}, an optional dependency: pip install "tcbviz[{extra}]"\n' in done.stderr
