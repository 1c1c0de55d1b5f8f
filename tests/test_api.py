"""The package's front door: the names a Python user needs resolve, and importing is cheap."""

from __future__ import annotations

import subprocess
import sys

import pytest

import polarguide


@pytest.mark.regression
def test_public_names_resolve_and_the_stable_ones_are_there():
    for name in polarguide.__all__:
        assert getattr(polarguide, name) is not None, name
    # interfaces section 6
    for name in ("load_ship", "mathieu_unstable", "encounter_frequency"):
        assert callable(getattr(polarguide, name))
    with pytest.raises(AttributeError):
        polarguide.no_such_name  # noqa: B018


@pytest.mark.regression
def test_import_loads_no_physics_until_asked():
    code = ("import sys, polarguide; "
            "sys.exit(int(any(m.startswith(('polarguide.roll', 'numba', 'xarray')) "
            "for m in sys.modules)))")
    assert subprocess.run([sys.executable, "-c", code], timeout=120).returncode == 0


@pytest.mark.regression
def test_query_a_polar_from_the_front_door():
    guide = polarguide.load_guide("demo")
    polar = guide.query("full load", 1.5, 6.0, 12.0, guide.thresholds("full load"))
    assert polar.zone_at(10.0, 180.0) in (0, 1, 2, 3, 4)
    assert "Model hp" in polarguide.describe_cube(polarguide.open_cube("demo"))
