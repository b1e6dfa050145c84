"""Every failure a user can cause, through the real command line: one line, no traceback.

Each row runs ``python -m tcbviz`` in a subprocess and asserts the exit code, the one-line
``tcbviz: error: ...`` message and that no Python traceback reached the terminal.
"""

from __future__ import annotations

import contextlib
import subprocess
from pathlib import Path

import pytest
import warm

GOOD_CSV = "t,x,y\n0,0,0\n1,10,5\n10,0,3\n"


def _files(folder: Path) -> dict[str, str | bytes]:
    big_field = '0,"' + "1" * 200_000 + '"\n'
    return {
        "good.csv": GOOD_CSV,
        "bom.csv": "\ufeff" + GOOD_CSV,
        "ambiguous.csv": "t,time,x\n0,0,0\n1,1,1\n",
        "unknown.csv": "t,x,weight\n0,0,0\n1,1,1\n",
        "skipped.csv": "t,y\n0,0\n1,1\n",
        "huge-field.csv": "t,x\n" + big_field + "1,2\n",
        "ragged.csv": "t,x\n0,0\n1\n",
        "deep.json": "[" * 100_000 + "]" * 100_000,
        "int400.json": '{"points": [[1' + "0" * 400 + ", 0], [1, 2]]}",
        "int5000.json": '{"points": [[1' + "0" * 5000 + ", 0], [1, 2]]}",
        "four-d.json": '{"points": [[0, 0, 0, 0], [1, 1, 1, 1]]}',
        "latin1.csv": "t,x\n0,0\n1,\xe9\n".encode("latin-1"),
        "open-times.csv": "t,x,y\n0,0,0\n1,10,5\n3,0,3\n",
    }


CASES = [
    # (argv after the key file, exit code, message fragment)
    (["ambiguous.csv", "--out", "a.png"], 1, "ambiguous.csv line 1: both 't' and 'time' are given"),
    (["unknown.csv", "--out", "a.png"], 1, "unknown.csv line 1: unknown column 'weight' (column 3)"),
    (["skipped.csv", "--out", "a.png"], 1, "skipped.csv line 1: coordinates y without x"),
    (["huge-field.csv", "--out", "a.png"], 1, "huge-field.csv line 2: not valid CSV: field larger than"),
    (["ragged.csv", "--out", "a.png"], 1, "ragged.csv line 3: 1 fields, but the header has 2"),
    (["deep.json", "--out", "a.png"], 1, "deep.json: not valid key JSON: nested too deeply"),
    (["int400.json", "--out", "a.png"], 1, "points[0, 0] is an integer of 401 digits"),
    (["int5000.json", "--out", "a.png"], 1, "int5000.json: not valid key JSON: Exceeds the limit"),
    (["four-d.json", "--out", "a.png"], 1, "plot draws keys of 1, 2 or 3 coordinates; these have 4"),
    (
        ["latin1.csv", "--out", "a.png"],
        1,
        "latin1.csv: is not UTF-8 text (byte 0xe9 at offset 10); save it as UTF-8",
    ),
    (["missing.csv", "--out", "a.png"], 1, "missing.csv: no such file"),
    (["good.csv", "--out", "a.gif"], 2, "unknown image format '.gif'"),
    (
        ["good.csv", "--out", "a.png", "--title", r"$\foo$"],
        1,
        r"--title '$\\foo$': \foo ^ ParseFatalException",
    ),
    (["good.csv", "--out", "a.png", "--tension", "2"], 1, "good.csv: tension=2.0 is outside"),
    (
        ["good.csv", "--out", "good.csv/a.png"],
        1,
        "cannot write good.csv: a parent on the path is not a folder",
    ),
    (["good.csv", "--out", "folder.png"], 1, "cannot write folder.png: a folder of that name exists"),
    (["good.csv", "--out", "a.png", "--period", "3"], 1, "--period applies to closed curves only"),
    (["open-times.csv", "--out", "a.png", "--ends", "closed"], 1, "a closed curve needs one time more"),
    (["open-times.csv", "--out", "a.png", "--ends", "closed", "--period", "-1"], 1, "--period must be"),
]


def run(folder: Path, *argv: str) -> subprocess.CompletedProcess[str]:
    return warm.run("tcbviz", *argv, cwd=folder, timeout=120, text=True)


def assert_one_line_error(result: subprocess.CompletedProcess[str], code: int, fragment: str) -> None:
    assert "Traceback" not in result.stderr, result.stderr
    lines = result.stderr.strip().splitlines()
    if code == 2 and len(lines) > 1:  # argparse prints its usage line first
        lines = lines[-1:]
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("tcbviz: error: "), lines[0]
    assert fragment in lines[0], lines[0]
    assert result.returncode == code, (result.returncode, result.stderr)


@pytest.fixture(scope="module")
def workdir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("cli-errors")
    for name, content in _files(folder).items():
        path = folder / name
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8")
    (folder / "folder.png").mkdir()
    return folder


@pytest.mark.parametrize(("argv", "code", "fragment"), CASES, ids=[c[0][0] + ":" + c[2][:30] for c in CASES])
def test_user_caused_failure_is_one_line(workdir, argv, code, fragment):
    assert_one_line_error(run(workdir, "plot", *argv), code, fragment)


def test_figures_into_a_file_is_one_line(workdir):
    result = run(workdir, "figures", "note-3-catmull-rom", "--out", "good.csv", "-j", "2")
    assert_one_line_error(result, 1, "cannot write good.csv: a parent on the path is not a folder")


@contextlib.contextmanager
def _tmpfs(folder: Path, size: str):
    """A real small file system (tmpfs) mounted at ``folder``; needs root, as CI has."""
    folder.mkdir()
    mounted = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(folder)], check=False
    )
    if mounted.returncode != 0:
        pytest.skip("mounting a tmpfs needs root (CI runs as root): read-only/full disk not exercised")
    try:
        yield folder
    finally:
        subprocess.run(["umount", str(folder)], check=False)


def test_full_disk_and_read_only_file_system_are_one_line(tmp_path):
    with _tmpfs(tmp_path / "full", "16k") as full:
        with contextlib.suppress(OSError):
            (full / "filler").write_bytes(b"\0" * 65536)
        (tmp_path / "good.csv").write_text(GOOD_CSV)
        result = run(tmp_path, "plot", "good.csv", "--out", "full/a.png")
        assert_one_line_error(result, 1, "cannot write full/a.png: No space left on device")
        result = run(tmp_path, "figures", "note-3-catmull-rom", "--out", "full/figs", "-j", "1")
        assert_one_line_error(result, 1, "No space left on device")
        leftovers = [p.name for p in full.rglob("*") if p.is_file() and p.name != "filler"]
        assert leftovers == []  # no temporary or half-written file
    with _tmpfs(tmp_path / "ro", "64k") as read_only:
        subprocess.run(["mount", "-o", "remount,ro", str(read_only)], check=True)
        result = run(tmp_path, "plot", "good.csv", "--out", "ro/a.png")
        assert_one_line_error(result, 1, "cannot write ro/a.png: Read-only file system")
