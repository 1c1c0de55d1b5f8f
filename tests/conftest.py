"""Shared fixtures: paths to the shared folder (KCS, reference data) and small ship files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"
TESTS_DATA = Path(__file__).resolve().parent / "data"

pytest_plugins = ["e2e_fixtures"]      # the browser tests' fixtures


def shared_path(*parts) -> Path:
    """A path under ../shared; skips the test with a stated reason when it is absent."""
    p = SHARED.joinpath(*parts)
    if not p.exists():
        pytest.skip(f"{p} not present: this check needs the ../shared folder beside the clone "
                    "(CI has it)")
    return p


BOX_TOML = """schema_version = 1

[ship]
name = "Test box"
lpp_m = 100.0
breadth_m = 20.0
depth_m = 10.0
service_speed_kn = 12.0

[hull]
offsets = "box.csv"

[[loading]]
name = "even"
draft_m = 6.0
trim_m = 0.0
kg_m = 7.0
kxx_m = 7.0
"""


def box_offsets(length=100.0, breadth=20.0, depth=10.0, n=11) -> str:
    rows = ["x,y,z"]
    for x in np.linspace(0.0, length, n):
        rows += [f"{x},0,0", f"{x},{breadth / 2},0", f"{x},{breadth / 2},{depth}"]
    return "\n".join(rows) + "\n"


@pytest.fixture
def box_ship_dir(tmp_path):
    """A folder with a valid box-barge ship file (box.toml + box.csv)."""
    (tmp_path / "box.toml").write_text(BOX_TOML)
    (tmp_path / "box.csv").write_text(box_offsets())
    return tmp_path


@pytest.fixture(scope="session", autouse=True)
def _no_server_thread_outlives_the_session():
    """Stop dashboard server threads a failed test left running.

    A Panel server thread is not a daemon: one left running keeps the interpreter alive after
    the summary, and the CI job then runs into its time limit instead of reporting the failure.
    """
    yield
    import sys
    import threading

    threads_mod = sys.modules.get("panel.io.threads")
    if threads_mod is None:
        return
    for t in threading.enumerate():
        if isinstance(t, threads_mod.StoppableThread) and t.is_alive():
            try:
                t.stop()
            except Exception:  # noqa: BLE001 - best effort at exit
                pass
            t.join(timeout=10)
