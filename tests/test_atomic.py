"""Atomic writes: an interrupted write leaves the old file whole and no temporary behind."""

from __future__ import annotations

import os

import pytest

from tcbviz import atomic
from tcbviz.atomic import write_bytes_atomic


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
