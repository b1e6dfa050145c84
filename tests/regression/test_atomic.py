"""Atomic writes: an interrupted write leaves the old file whole and no temporary behind."""

from __future__ import annotations

import os

import pytest

from tcbviz import _atomic as atomic
from tcbviz._atomic import write_bytes_atomic


def test_writes_and_reports_unchanged(tmp_path):
    target = tmp_path / "sub" / "a.png"
    assert write_bytes_atomic(target, b"one") is True
    assert target.read_bytes() == b"one"
    before = target.stat().st_mtime_ns
    assert write_bytes_atomic(target, b"one") is False
    assert target.stat().st_mtime_ns == before
    assert write_bytes_atomic(target, b"two") is True
    assert target.read_bytes() == b"two"
    assert oct(target.stat().st_mode & 0o777) == oct(0o666 & ~atomic._umask())


@pytest.mark.parametrize("failure", [KeyboardInterrupt(), OSError("disk full")])
def test_interrupted_write_keeps_the_old_file(tmp_path, monkeypatch, failure):
    target = tmp_path / "a.png"
    target.write_bytes(b"old")

    def broken_fsync(fd):
        raise failure

    monkeypatch.setattr(os, "fsync", broken_fsync)
    with pytest.raises(type(failure)):
        write_bytes_atomic(target, b"new and longer")
    assert target.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.png"]


def test_a_symlink_is_written_through_and_the_mode_is_kept(tmp_path):
    """Like an editor: the link stays a link to the new content, a 0600 file stays 0600."""
    target = tmp_path / "real.png"
    target.write_bytes(b"old")
    target.chmod(0o600)
    link = tmp_path / "link.png"
    link.symlink_to(target)
    assert write_bytes_atomic(link, b"new")
    assert link.is_symlink() and link.read_bytes() == b"new"
    assert (target.stat().st_mode & 0o777) == 0o600
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.png", "real.png"]


@pytest.mark.parametrize(
    ("make", "path", "message"),
    [
        (lambda d: (d / "file").write_bytes(b"x"), "file/out.png", "a parent on the path is not a folder"),
        (lambda d: (d / "out.png").mkdir(), "out.png", "a folder of that name exists"),
    ],
)
def test_unwritable_paths_raise_an_oserror_naming_the_path(tmp_path, make, path, message):
    make(tmp_path)
    with pytest.raises(OSError, match=message) as caught:
        write_bytes_atomic(tmp_path / path, b"data")
    assert ".tmp" not in str(caught.value.filename)
