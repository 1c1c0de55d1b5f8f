"""Cube build: grid validation, schema and attributes, Dask build = in-process build, resume."""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import polarguide as pg
from polarguide.cube.build import build_cube, cube_info, load_grid
from polarguide.cube.io import open_cube
from polarguide.errors import CubeFileError, GridFileError

DATA = Path(__file__).resolve().parent / "data"
TINY = DATA / "grid_tiny.toml"


@pytest.fixture(scope="module")
def demo():
    return pg.load_ship("demo")


@pytest.fixture(scope="module")
def tiny_cube(tmp_path_factory):
    out = tmp_path_factory.mktemp("cube") / "tiny.nc"
    build_cube("demo", TINY, out, in_process=True, progress=False)
    return out


@pytest.mark.regression
@pytest.mark.parametrize("edit,needle,key", [
    ('loadings = ["full load"]', 'loadings = ["heavy"]', "'heavy'"),
    ("gm_m = [1.2, 2.0]", "gm_m = []", "grid.gm_m"),
    ("hs_m = [6.0]", "hs_m = [-1.0]", "grid.hs_m"),
    ("heading_deg = [0, 90, 180]", "heading_deg = [0, 90, 200]", "200"),
    ("tp_s = [12.0, 14.0]", "tp_s = [14.0, 12.0]", "strictly increasing"),
    ("speed_kn = [0, 8]", "speed_kn = [0, 80]", "grid.speed_kn"),
    ('model = "1.5dof"', 'model = "6dof"', "6dof"),
    ("realizations = 2", "realizations = 0", "simulation.realizations"),
    ("[simulation]", "[simulation]\ndt = 0.1", "simulation.dt"),
])
def test_grid_errors_name_field_and_value(tmp_path, demo, edit, needle, key):
    text = TINY.read_text()
    assert edit in text
    p = tmp_path / "g.toml"
    p.write_text(text.replace(edit, needle))
    with pytest.raises(GridFileError) as e:
        load_grid(p, demo)
    msg = str(e.value)
    assert str(p) in msg
    assert key in msg


@pytest.mark.regression
def test_grid_empty_loadings_means_all(tmp_path, demo):
    p = tmp_path / "g.toml"
    p.write_text(TINY.read_text().replace('loadings = ["full load"]', "loadings = []"))
    g = load_grid(p, demo)
    assert g.loadings == ("full load", "light load")


@pytest.mark.regression
def test_cube_schema_units_and_provenance(tiny_cube, demo):
    ds = open_cube(tiny_cube)
    assert ds["max_roll_deg"].dims == ("loading", "gm_m", "hs_m", "tp_s", "speed_kn", "heading_deg")
    assert ds["p_exceed"].dims[-1] == "threshold_deg"
    for name in list(ds.data_vars) + ["gm_m", "hs_m", "tp_s", "speed_kn", "heading_deg"]:
        assert "units" in ds[name].attrs, name
        assert "long_name" in ds[name].attrs, name
    for key in ("ship_name", "ship_sha256", "polarguide_version", "model", "duration_s",
                "realizations", "seed", "grid", "created"):
        assert key in ds.attrs, key
    assert ds.attrs["ship_sha256"] == demo.sha256
    assert ds.attrs["realizations"] == 2
    roll = ds["max_roll_deg"].values
    # every run starts at rest: the short-crested sea alone rolls the ship, at 0 and 180 deg too
    assert np.all(roll > 0.01) and np.all(roll < 90)
    p = ds["p_exceed"].values
    pu = ds["p_exceed_upper"].values
    assert np.all((p >= 0) & (p <= 1))
    assert np.all(pu >= p) and np.all(pu <= 1)
    # exceedance of a higher threshold is never more likely
    assert np.all(p[..., 1] <= p[..., 0])
    assert np.all(ds["n_realizations"].values == 2)
    assert np.all(ds["p_capsize_upper"].values >= ds["p_capsize"].values)
    for key in ("exposure_s", "confidence", "zone_definition", "warmup_s", "spreading"):
        assert key in ds.attrs, key
    assert ds.attrs["exposure_s"] == 200.0 and ds.attrs["warmup_s"] == 100.0
    # natural roll period falls with GM
    tphi = ds["natural_roll_period_s"].values[0]
    assert tphi[1] < tphi[0]
    # encounter period: zero speed equals Tp
    te = ds["encounter_period_s"].sel(speed_kn=0).values
    assert np.allclose(te, ds["tp_s"].values[:, None], rtol=1e-6)


@pytest.mark.regression
def test_cube_info(tiny_cube):
    info = cube_info(tiny_cube)
    assert info["cells"] == 1 * 2 * 1 * 2 * 2 * 3
    assert info["axes"]["heading_deg"] == [0.0, 90.0, 180.0]


@pytest.mark.equivalence
def test_dask_two_workers_equals_in_process(tmp_path, tiny_cube):
    out = tmp_path / "dask.nc"
    build_cube("demo", TINY, out, workers=2, progress=False)
    a, b = open_cube(tiny_cube), open_cube(out)
    for v in ("max_roll_deg", "max_roll_q90_deg", "p_exceed", "p_capsize"):
        assert np.array_equal(a[v].values, b[v].values), v


@pytest.mark.equivalence
def test_interrupted_build_resumes_to_the_same_cube(tmp_path):
    grid = DATA / "grid_resume.toml"
    out = tmp_path / "resume.nc"
    parts = tmp_path / "resume.nc.parts"
    proc = subprocess.Popen([sys.executable, "-m", "polarguide", "cube", "build", "demo",
                             "--grid", str(grid), "--out", str(out), "--in-process", "--quiet"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and not list(parts.glob("*.npz")):
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done = len(list(parts.glob("*.npz")))
    assert 1 <= done < 6, "the kill should land between the first and the last sea state"
    assert not out.exists(), "no cube may be written before the build completes"
    build_cube("demo", grid, out, in_process=True, progress=False)
    assert not parts.exists()
    ref = tmp_path / "ref.nc"
    build_cube("demo", grid, ref, in_process=True, progress=False)
    a, b = xr.open_dataset(out), xr.open_dataset(ref)
    assert np.array_equal(a["max_roll_deg"].values, b["max_roll_deg"].values)
    a.close()
    b.close()


@pytest.mark.regression
def test_open_cube_errors(tmp_path):
    with pytest.raises(CubeFileError, match="not found"):
        open_cube(tmp_path / "missing.nc")
    bad = tmp_path / "bad.nc"
    bad.write_bytes(b"not a netcdf file")
    with pytest.raises(CubeFileError, match="not a readable netCDF"):
        open_cube(bad)
    other = tmp_path / "other.nc"
    xr.Dataset({"x": ("a", [1.0])}).to_netcdf(other)
    with pytest.raises(CubeFileError, match="not a polarguide cube"):
        open_cube(other)


@pytest.mark.equivalence
def test_embedded_demo_cube_is_reproducible_by_its_command(tmp_path):
    """A slice of data/grids/demo.toml rebuilt now equals the shipped data/cubes/demo.nc there
    (realisation seeds are keyed by the cell's values, so a sub-grid shares them)."""
    from polarguide.ship.model import data_dir

    shipped = open_cube("demo")
    text = (data_dir() / "grids" / "demo.toml").read_text()
    text = text.replace("loadings = []", 'loadings = ["full load"]')
    for key in ("gm_m", "hs_m", "tp_s"):
        start = text.index(f"{key} = [")
        stop = text.index("]", start) + 1
        # two GMs: the members that run in lockstep on one sea (simulate_hproll_members)
        value = {"gm_m": "1.5, 2.5", "hs_m": 10.0, "tp_s": 13.0}[key]
        text = text[:start] + f"{key} = [{value}]" + text[stop:]
    grid = tmp_path / "slice.toml"
    grid.write_text(text)
    out = tmp_path / "slice.nc"
    build_cube("demo", grid, out, in_process=True, progress=False)
    new = open_cube(out)
    ref = shipped.sel(loading=["full load"], gm_m=[1.5, 2.5], hs_m=[10.0], tp_s=[13.0])
    for v in ("max_roll_deg", "p_capsize", "p_exceed_upper", "n_realizations"):
        assert np.array_equal(new[v].values, ref[v].values), v
    assert float(ref["max_roll_deg"].max()) > 15.0     # a sea state with parametric roll


@pytest.mark.regression
def test_grid_new_simulation_keys(tmp_path, demo):
    base = TINY.read_text().replace("duration_s = 300\n", "").replace("realizations = 2\n", "")
    p = tmp_path / "g.toml"
    p.write_text(base.replace("[simulation]", "[simulation]\nexposure_h = 0.5\nwarmup_s = 120\n"
                              "spreading_s = 25\nrealizations_min = 3\nrealizations_max = 9\n"
                              "confidence = 0.95"))
    g = load_grid(p, demo)
    assert (g.exposure_s, g.warmup_s, g.duration_s) == (1800.0, 120.0, 1920.0)
    assert g.spreading_s == 25 and g.confidence == 0.95
    assert g.schedule() == [3, 5, 9] and g.adaptive
    p.write_text(base.replace("[simulation]", "[simulation]\nlong_crested = true"))
    g = load_grid(p, demo)
    assert g.long_crested and g.realizations_min == 4 and g.realizations_max == 22
    # an older grid: duration_s alone sets the simulated time, the warm-up is a third of it
    g = load_grid(TINY, demo)
    assert (g.duration_s, g.warmup_s, g.exposure_s) == (300.0, 100.0, 200.0)
    assert g.realizations_min == g.realizations_max == 2
    for extra, key in (("long_crested = true\nspreading_s = 4", "simulation.spreading_s"),
                       ("realizations = 3\nrealizations_min = 2", "simulation.realizations"),
                       ("realizations_min = 5\nrealizations_max = 3", "realizations_max"),
                       ("exposure_h = 1\nduration_s = 100", "simulation.duration_s"),
                       ("spreading_s = -1", "simulation.spreading_s"),
                       ("confidence = 1.5", "simulation.confidence")):
        p.write_text(base.replace("[simulation]", "[simulation]\n" + extra))
        with pytest.raises(GridFileError, match=key):
            load_grid(p, demo)


@pytest.mark.regression
def test_adaptive_effort_adds_realisations_only_where_the_verdict_is_unclear(demo):
    """run_sea_state: cells below the most realisations have a clear verdict at their count;
    cells at the most were unclear at the round before (recomputed from the stored maxima)."""
    from polarguide.risk import exposure
    from polarguide.cube.build import Grid, _specs, run_sea_state

    # zone angles of 1 and 2 deg make a short run hold both kinds of cell (a regression
    # of this sea state: some cells exceed both angles in every realisation, some do not)
    grid = Grid(loadings=("full load",), gm_m=np.array([1.0, 1.5]), hs_m=np.array([10.0]),
                tp_s=np.array([15.0]), speed_kn=np.array([0.0, 6.0]),
                heading_deg=np.array([0.0, 90.0, 180.0]), duration_s=900.0, warmup_s=300.0,
                exposure_s=600.0, realizations_min=3, realizations_max=8, dt_s=0.5,
                caution_deg=1.0, danger_deg=2.0)
    _, _, specs = _specs(demo, grid, parallel=False)
    res = run_sea_state(specs[0])
    roll = np.rad2deg(res["max_roll_rad"][0])
    cap = res["capsized"][0]
    n = np.isfinite(roll).sum(axis=-1)
    sched = grid.schedule()
    assert set(np.unique(n)) <= set(sched)
    assert n.min() < n.max(), "the sea state should hold clear and unclear cells"
    angles = [grid.caution_deg, grid.danger_deg]
    assert np.all(np.isnan(res["max_roll_rad"][0][n == sched[0]][:, sched[0]:]))
    for idx in np.ndindex(n.shape):
        done = n[idx]
        k, nn, _ = exposure.exceedance_counts(roll[idx][:done], cap[idx][:done], angles)
        unclear_now = exposure.verdict_unclear(k, nn).any()
        if done < sched[-1]:
            assert not unclear_now, idx
        prev = sched[sched.index(done) - 1] if done > sched[0] else None
        if prev is not None:
            k, nn, _ = exposure.exceedance_counts(roll[idx][:prev], cap[idx][:prev], angles)
            assert exposure.verdict_unclear(k, nn).any(), idx
