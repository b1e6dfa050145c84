"""Baseline files: reproducible across CPUs, never lost under concurrency, repaired when corrupt."""

from __future__ import annotations

import hashlib
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import warm
from helpers import FIGURES, copy_baselines, copy_figures

from tcbviz.cli import main
from tcbviz.figures import REGISTRY, render
from tcbviz.regression import _baseline as baseline
from tcbviz.regression._compare import check_figure
from tcbviz.regression._datadiff import canonical

NAME = "note-3-catmull-rom"


def _jittered(tree, factor=1.0 + 4e-16):
    """The tree with every float moved in its last bits, as another CPU's SVD or SIMD sum does."""
    if isinstance(tree, dict):
        return {k: _jittered(v, factor) for k, v in tree.items()}
    if isinstance(tree, list):
        return [_jittered(v, factor) for v in tree]
    return tree * factor if isinstance(tree, float) else tree


def test_committed_data_is_rounded_to_the_recorded_precision():
    """Policy: every number in data/*.json has at most 12 significant digits."""
    for path in sorted((FIGURES / "data").glob("*.json")):
        data = json.loads(path.read_text())
        assert canonical(data) == data, path


def test_last_bit_differences_change_no_file(tmp_path):
    """Another CPU's last bits (camera values from OpenBLAS, SIMD sums) must leave every
    baseline file and the manifest as they are, so the main job keeps git status clean."""
    copy_figures(tmp_path / "figures")
    root = tmp_path / "figures"
    before = {p: p.read_bytes() for p in root.rglob("*") if p.is_file()}
    for name in (NAME, "space-curve"):
        rendered = render(REGISTRY[name])
        rendered.data = _jittered(rendered.data)
        assert set(baseline.Baselines(root).write(rendered).values()) == {"unchanged"}
    assert before == {p: p.read_bytes() for p in root.rglob("*") if p.is_file()}


def test_the_changed_line_names_the_file_that_changed(tmp_path, capsys):
    copy_figures(tmp_path / "figures")
    data = tmp_path / "figures" / "data" / f"{NAME}.json"
    data.write_text(data.read_text().replace('"size":[', '"size":[1,', 1))
    assert main(["figures", NAME, "--out", str(tmp_path / "figures"), "-j", "1"]) == 0
    out = capsys.readouterr().out
    assert f"changed  {data}\n" in out and f"{NAME}.png" not in out


def _manifest_matches_files(root: Path) -> None:
    """Every manifest entry's hashes are those of the files on disk."""
    for name, entry in baseline.Baselines(root).read_manifest()["figures"].items():
        for layer, path in zip(("png", "graphics", "data"), baseline.Baselines(root).paths(name).all()):
            assert entry["sha256"][layer] == hashlib.sha256(path.read_bytes()).hexdigest(), (name, layer)


def test_two_runs_into_one_folder_keep_every_manifest_entry(tmp_path):
    """Concurrent runs used to lose manifest entries 3 times in 8; the folder lock merges them."""
    names = ["note-1-key-tangents", "note-2-catmull-rom-tangent", NAME, "note-4-tension"]
    for attempt in range(3):
        out = tmp_path / f"race{attempt}"
        runs = [
            subprocess.Popen(
                [sys.executable, "-m", "tcbviz", "figures", "--out", str(out), "-j", "1", "-q", *pair],
                stdout=subprocess.DEVNULL,
            )
            for pair in (names[:2], names[2:])
        ]
        assert [run.wait(timeout=120) for run in runs] == [0, 0]
        assert sorted(baseline.Baselines(out).read_manifest()["figures"]) == sorted(names)
        _manifest_matches_files(out)


def test_the_folder_lock_serialises_manifest_updates(tmp_path):
    """The race above needs the two runs to overlap, which a machine's timing may not give;
    this holds the lock itself. An update waits while another holds the folder's lock (a
    loaded machine can only make it wait longer, never pass wrongly) and then merges, so
    neither entry is lost."""
    import threading

    (tmp_path / "MANIFEST.json").write_text('{"figures": {}}')
    inside, release = threading.Event(), threading.Event()

    def holder():
        with baseline._locked(tmp_path):
            figures = baseline.Baselines(tmp_path).read_manifest()["figures"]
            inside.set()
            release.wait(60)
            figures[NAME] = {"kind": "2d"}
            (tmp_path / "MANIFEST.json").write_text(json.dumps({"figures": figures}))

    first = threading.Thread(target=holder)
    first.start()
    assert inside.wait(60)
    second = threading.Thread(
        target=baseline._update_manifest, args=(tmp_path, "note-4-tension", {"kind": "2d"})
    )
    second.start()
    second.join(0.5)
    assert second.is_alive(), "the update did not wait for the lock"
    release.set()
    first.join(60)
    second.join(60)
    assert sorted(baseline.Baselines(tmp_path).read_manifest()["figures"]) == sorted([NAME, "note-4-tension"])


def test_a_killed_run_leaves_a_manifest_that_describes_the_files(tmp_path, tmp_path_factory):
    """SIGKILL as soon as the first figure is recorded: every entry matches its files."""
    command = ["figures", "--out", str(tmp_path), "-j", "1", "-q"]
    process = warm.popen("tcbviz", *command, cwd=tmp_path, output=tmp_path_factory.mktemp("run") / "output")
    deadline = time.monotonic() + 60
    while not baseline.Baselines(tmp_path).read_manifest()["figures"] and time.monotonic() < deadline:
        time.sleep(0.005)
    process.send_signal(signal.SIGKILL)
    process.wait(timeout=60)
    entries = baseline.Baselines(tmp_path).read_manifest()["figures"]
    assert 0 < len(entries) < len(REGISTRY), "killed mid-run: some figures done, some not"
    _manifest_matches_files(tmp_path)


def test_a_hand_edited_png_fails_and_accept_repairs_it(tmp_path, capsys):
    """A tampered PNG (its SHA-256 no longer the manifest's) fails on the baselines' own
    stack, however small the edit, and --accept puts the rendered one back."""
    from PIL import Image

    root = copy_baselines(tmp_path / "figures")
    png = baseline.Baselines(root).paths("note-4-tension").png
    image = np.asarray(Image.open(png).convert("RGB")).copy()
    image[50:70, 50:70] = (255, 0, 0)  # a solid 20 x 20 red block
    Image.fromarray(image).save(png)
    outcome = check_figure(root, render(REGISTRY["note-4-tension"], graphics=False), strict=True)
    assert not outcome.passed
    assert main(["figures", "--accept", "note-4-tension", "--out", str(root), "-j", "1"]) == 0
    assert png.read_bytes() == (FIGURES / "note-4-tension.png").read_bytes()
    assert f"changed  {png}" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("layer", "junk", "reason"),
    [
        ("data", b"{broken", "data: baseline .* is not readable data"),
        ("data", b"[1, 2]", "data: baseline .* a JSON list"),
        ("graphics", b"junk", "graphics \\(text hidden\\): baseline .* not a readable image"),
        ("png", b"\x89PNG junk", "image: expected image .* not a readable image"),
    ],
)
def test_a_corrupt_baseline_is_a_reported_mismatch_and_accept_repairs_it(
    tmp_path, capsys, layer, junk, reason
):
    root = copy_baselines(tmp_path / "figures")  # the running stack is the baselines' own
    where = dict(zip(("png", "graphics", "data"), baseline.Baselines(root).paths(NAME).all()))
    where[layer].write_bytes(junk)
    outcome = check_figure(root, render(REGISTRY[NAME], graphics=False))
    assert not outcome.passed
    assert any(__import__("re").search(reason, r) for r in outcome.reasons), outcome.reasons
    assert main(["figures", "--accept", NAME, "--out", str(root), "-j", "1"]) == 0
    assert str(where[layer]) in capsys.readouterr().out
    assert where[layer].read_bytes() == (FIGURES / where[layer].relative_to(root)).read_bytes()
    assert check_figure(root, render(REGISTRY[NAME], graphics=False)).passed


def test_a_valid_but_wrong_graphics_baseline_does_not_pass_on_the_fast_path(tmp_path):
    """The PNG is byte-identical, so the fast path used to skip the graphics baseline."""
    copy_figures(tmp_path / "figures")
    root = tmp_path / "figures"
    other = baseline.Baselines(root).paths("note-4-tension").graphics.read_bytes()
    baseline.Baselines(root).paths(NAME).graphics.write_bytes(other)
    outcome = check_figure(root, render(REGISTRY[NAME], graphics=False))
    assert not outcome.passed and outcome.reasons[0].startswith("graphics")


def test_a_fifo_or_folder_in_a_baselines_place_is_refused_not_read(tmp_path):
    """A FIFO would block the read forever and a folder would raise IsADirectoryError: each is
    a failed verdict naming the file. Oracle: the verdict's reasons, in bounded time."""
    import os

    root = copy_figures(tmp_path / "figures")
    where = baseline.Baselines(root).paths(NAME)
    where.png.unlink()
    os.mkfifo(where.png)
    outcome = check_figure(root, render(REGISTRY[NAME], graphics=False))
    assert not outcome.passed and outcome.reasons[0].startswith(f"baseline {where.png} is a FIFO")
    where.png.unlink()
    where.graphics.unlink()
    where.graphics.mkdir()
    outcome = check_figure(root, render(REGISTRY[NAME], graphics=False))
    assert not outcome.passed and outcome.reasons[0].startswith(f"baseline {where.graphics} is a folder")
