"""Ship file loading: the valid files load, every kind of bad input gives one clear InputError."""

from __future__ import annotations

import warnings

import pytest

import polarguide as pg
from polarguide.errors import InputError, StabilityWarning
from conftest import BOX_TOML, box_offsets

# loading the ship file and its messages
pytestmark = pytest.mark.regression


def _write(d, toml=BOX_TOML, csv=None):
    (d / "box.toml").write_text(toml)
    (d / "box.csv").write_text(box_offsets() if csv is None else csv)
    return d / "box.toml"


def test_valid_box_loads(box_ship_dir):
    s = pg.load_ship(box_ship_dir / "box.toml")
    assert s.name == "Test box"
    assert s.hull.n_stations == 11
    assert s.loading("even").kg_m == 7.0
    assert len(s.sha256) == 64


def test_demo_ship_is_shipped():
    s = pg.load_ship("demo")
    assert 255 < s.lpp_m < 270 and s.breadth_m == 40.0
    assert len(s.loadings) >= 2
    assert "synthetic" in s.description.lower()


@pytest.mark.parametrize("old,new,needle", [
    ("breadth_m = 20.0", "breadth_ft = 20.0", "breadth_ft"),          # typo key
    ("lpp_m = 100.0\n", "", "lpp_m"),                                  # missing field
    ("lpp_m = 100.0", "lpp_m = nan", "lpp_m"),                          # NaN
    ("depth_m = 10.0", "depth_m = -10.0", "depth_m"),                   # negative
    ("draft_m = 6.0", "draft_m = 12.0", "draft_m"),                     # draft above depth
    ("kxx_m = 7.0", "kxx_m = 0.0", "kxx_m"),                            # zero radius
    ("schema_version = 1", "schema_version = 2", "schema_version"),
    ("kg_m = 7.0", "kg_m = 7.0\ngm_m = 1.0", "exactly one of kg_m or gm_m"),
    ("lpp_m = 100.0", 'lpp_m = "long"', "lpp_m"),
    ('offsets = "box.csv"', 'offsets = "nothere.csv"', "nothere.csv"),
])
def test_bad_toml_names_key_and_value(tmp_path, old, new, needle):
    assert old in BOX_TOML
    p = _write(tmp_path, BOX_TOML.replace(old, new))
    with pytest.raises(InputError) as e:
        pg.load_ship(p)
    msg = str(e.value)
    assert str(p) in msg
    assert needle in msg


def test_unknown_loading_name(box_ship_dir):
    s = pg.load_ship(box_ship_dir / "box.toml")
    with pytest.raises(InputError, match="'heavy'.*'even'"):
        s.loading("heavy")


def test_gm_nonpositive_is_a_warning(tmp_path):
    p = _write(tmp_path, BOX_TOML.replace("kg_m = 7.0", "gm_m = -0.2"))
    with pytest.warns(StabilityWarning, match="GM <= 0"):
        s = pg.load_ship(p)
    assert s.loading("even").gm_m == -0.2


def test_positive_gm_gives_no_warning(tmp_path):
    p = _write(tmp_path, BOX_TOML.replace("kg_m = 7.0", "gm_m = 1.2"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        pg.load_ship(p)


@pytest.mark.parametrize("csv,needle", [
    ("x,y\n0,0\n", "header"),
    (box_offsets().replace("50.0,10.0,0", "50.0,abc,0"), "line"),           # not a number
    (box_offsets().replace("50.0,10.0,0", "50.0,nan,0"), "non-finite"),
    (box_offsets().replace("50.0,10.0,0", "50.0,10.0"), "expected 3 values"),
    (box_offsets().replace("100.0,0,0", "130.0,0,0"), "outside the hull's extent"),
    (box_offsets().replace("50.0,10.0,10.0", "50.0,10.0,-1.0"), "z = -1.0"),  # below keel
    (box_offsets().replace("50.0,10.0,0\n50.0,10.0,10.0", "50.0,10.0,10.0\n50.0,10.0,0"),
     "out of order"),
    (box_offsets().replace("50.0,10.0,0", "50.0,-3,0"), "negative"),
    (box_offsets().replace("50.0,10.0,0", "50.0,14,0"), "exceeds B/2"),
])
def test_bad_offsets_name_file_line_value(tmp_path, csv, needle):
    p = _write(tmp_path, csv=csv)
    with pytest.raises(InputError) as e:
        pg.load_ship(p)
    msg = str(e.value)
    assert "box.csv" in msg and needle in msg


def test_stations_out_of_order(tmp_path):
    rows = box_offsets().splitlines()
    # move the x = 0 station after the x = 10 station
    body = rows[1:]
    swapped = body[3:6] + body[0:3] + body[6:]
    p = _write(tmp_path, csv="\n".join([rows[0]] + swapped) + "\n")
    with pytest.raises(InputError, match="aft-to-fore"):
        pg.load_ship(p)


def test_unknown_shipped_name():
    with pytest.raises(InputError, match="no shipped ship"):
        pg.load_ship("no-such-ship")
