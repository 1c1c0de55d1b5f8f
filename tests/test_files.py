"""Atomic writes: the whole file under its name, or the old one and nothing beside it."""

from __future__ import annotations

from pathlib import Path

import pytest

from polarguide.files import atomic_write


@pytest.mark.regression
def test_atomic_write_replaces_the_file_whole(tmp_path):
    target = tmp_path / "sub" / "out.txt"
    assert atomic_write(target, lambda tmp: Path(tmp).write_text("first")) == target
    atomic_write(target, lambda tmp: Path(tmp).write_text("second"))
    assert target.read_text() == "second"
    assert sorted(p.name for p in target.parent.iterdir()) == ["out.txt"]


@pytest.mark.regression
def test_atomic_write_leaves_the_old_file_and_no_part_on_failure(tmp_path):
    target = tmp_path / "out.txt"
    target.write_text("old")

    def fails(tmp):
        Path(tmp).write_text("half")
        raise OSError("disk full")

    with pytest.raises(OSError, match="disk full"):
        atomic_write(target, fails)
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.txt"]
