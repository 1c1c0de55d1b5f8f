"""The optional per-loading roll limit `max_roll_deg` (interfaces section 7) and its use as the
loading's danger angle in the cube."""

from __future__ import annotations

import json
import shutil

import pytest

import polarguide as pg
from polarguide.cube.build import build_cube, danger_angle, load_grid
from polarguide.cube.io import open_cube
from polarguide.errors import ShipFileError
from polarguide.ship.model import data_dir

# reading the field, its messages and its wiring into the cube
pytestmark = pytest.mark.regression


@pytest.fixture()
def demo_copy(tmp_path):
    src = data_dir() / "ships" / "demo"
    dst = tmp_path / "demo"
    shutil.copytree(src, dst)
    return dst / "demo.toml"


def _limit(path, value):
    text = path.read_text()
    path.write_text(text.replace('name = "full load"\n', f'name = "full load"\nmax_roll_deg = '
                                 f'{value}\n', 1))


def test_max_roll_deg_is_read_and_absent_means_none(demo_copy):
    assert pg.load_ship(demo_copy).loading("full load").max_roll_deg is None
    _limit(demo_copy, 18.5)
    ship = pg.load_ship(demo_copy)
    assert ship.loading("full load").max_roll_deg == 18.5
    assert ship.loading("light load").max_roll_deg is None


@pytest.mark.parametrize("value", ["-3", "95", '"high"'])
def test_bad_max_roll_deg_names_field_and_value(demo_copy, value):
    _limit(demo_copy, value)
    with pytest.raises(ShipFileError, match="max_roll_deg"):
        pg.load_ship(demo_copy)


def test_roll_limit_is_the_loadings_danger_angle_in_the_cube(demo_copy, tmp_path):
    _limit(demo_copy, 20)
    ship = pg.load_ship(demo_copy)
    grid_text = ("[grid]\nloadings = []\ngm_m = [1.5]\nhs_m = [4.0]\ntp_s = [12.0]\n"
                 "speed_kn = [0, 10]\nheading_deg = [0, 180]\n[simulation]\nduration_s = 300\n"
                 "realizations = 2\ndt_s = 0.5\n")
    grid_path = tmp_path / "g.toml"
    grid_path.write_text(grid_text)
    grid = load_grid(grid_path, ship)
    assert danger_angle(ship, "full load", grid) == 20.0
    assert danger_angle(ship, "light load", grid) == grid.danger_deg == 25.0
    out = build_cube(demo_copy, grid_path, tmp_path / "c.nc", in_process=True, progress=False)
    ds = open_cube(out)
    assert json.loads(ds.attrs["max_roll_deg_by_loading"]) == {"full load": 20.0,
                                                               "light load": 25.0}
