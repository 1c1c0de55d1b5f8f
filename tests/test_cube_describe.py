"""The method in words (:func:`polarguide.cube.io.describe_cube`) says what the cube records.

The printed manual's cover and sheets, the dashboard header and ``polarguide cube info`` print
the same text, made from the cube's own attributes. A cube of the "hp" model in short-crested
seas with adaptive effort is built here and its words are read back from each of them.
"""

from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pytest
import xarray as xr

from polarguide.cli import main as cli_main
from polarguide.cube.build import build_cube
from polarguide.cube.io import describe_cube, open_cube

GRID = """
[grid]
loadings = ["full load"]
gm_m = [1.5]
hs_m = [8.0]
tp_s = [13.0]
speed_kn = [0, 8]
heading_deg = [150, 180]

[simulation]
model = "hp"
spreading_s = 10
exposure_h = 0.05
warmup_s = 120
realizations_min = 2
realizations_max = 4
dt_s = 0.5
seed = 3
"""


def _attrs_cube(**attrs):
    ds = xr.Dataset({"max_roll_deg": ("x", np.zeros(1))})
    ds.attrs.update(attrs)
    return ds


@pytest.mark.regression
def test_words_follow_the_attributes():
    hp = describe_cube(_attrs_cube(model="hp", spectrum="jonswap", gamma=3.3,
                                   spreading="cos-2s, s = 10", spreading_s=10.0, exposure_s=3600.0,
                                   warmup_s=1800.0, realizations_min=4, realizations_max=22,
                                   realizations_total=1234, dt_s=0.5, seed=1))
    assert "Model hp:" in hp and "heave and pitch following the waves dynamically" in hp
    assert "short-crested" in hp and "s = 10" in hp and "long-crested" not in hp
    assert "4 to 22 independent realisations per cell (adaptive" in hp and "1,234 in all" in hp
    assert "each a 1 h exposure after a 1800 s warm-up" in hp
    long = describe_cube(_attrs_cube(model="1.5dof", spectrum="jonswap", gamma=3.3,
                                     spreading="long-crested", spreading_s=-1.0,
                                     exposure_s=1800.0, warmup_s=600.0, realizations_min=10,
                                     realizations_max=10, dt_s=0.25, seed=2))
    assert "long-crested" in long and "short-crested" not in long
    assert "10 independent realisations per cell" in long and "adaptive" not in long
    assert "each a 0.5 h exposure" in long and "Grim's effective wave" in long
    # a cube made before exposure times: its realisations and their length, nothing invented
    old = describe_cube(_attrs_cube(model="1.5dof", spectrum="jonswap", realizations=5,
                                    duration_s=1800.0))
    assert "5 independent realisations per cell, each 1800 s long" in old
    assert "long-crested" in old and "exposure" not in old
    bare = describe_cube(_attrs_cube())
    assert "not recorded" in bare


@pytest.fixture(scope="module")
def hp_cube(tmp_path_factory):
    d = tmp_path_factory.mktemp("hpcube")
    grid = d / "grid.toml"
    grid.write_text(GRID)
    out = d / "hp.nc"
    build_cube("demo", grid, out, in_process=True, progress=False)
    return out


@pytest.mark.regression
def test_hp_short_crested_adaptive_cube_is_described_on_sheet_header_and_info(hp_cube, capsys):
    ds = open_cube(hp_cube)
    words = describe_cube(ds)
    assert ds.attrs["model"] == "hp" and ds.attrs["realizations_max"] > ds.attrs["realizations_min"]
    assert "Model hp" in words and "short-crested" in words and "adaptive" in words
    assert "each a 180 s exposure after a 120 s warm-up" in words
    # no absolute path of this machine in the file
    assert ds.attrs["ship_path"] == "demo" and "/" not in ds.attrs["history"].split(" ", 1)[1].split("--grid")[0]

    # cube info prints it
    assert cli_main(["cube", "info", str(hp_cube)]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "Model hp:" in out and "short-crested" in out and "long-crested" not in out

    # the dashboard header
    from polarguide.dashboard import build_dashboard

    dash = build_dashboard(str(hp_cube))
    header = " ".join(dash._header_html().split())
    assert "Model hp:" in header and "short-crested" in header

    # the printed manual: cover and sheet
    if shutil.which("pdftotext") is None:
        pytest.skip("pdftotext (poppler-utils) not installed: the PDF's words cannot be read")
    from polarguide.sheets import make_manual

    res = make_manual(hp_cube, hp_cube.with_suffix(".pdf"))
    text = subprocess.run(["pdftotext", str(res.path), "-"], capture_output=True, text=True,
                          check=True).stdout
    flat = " ".join(text.replace("-\n", "").split())
    assert flat.count("Model hp:") >= 2                     # the cover and the sheet
    assert "short-crested" in flat and "long-crested" not in flat
    assert "realisations of" not in flat                   # the old "N realisations of T s each"
    assert "recalled, not verified against the text" in flat  # the exposure time's status
