"""Wave forecasts: GRIB 1/2 written by ecCodes from its own samples (ECMWF and WAVEWATCH III
parameter sets), CF netCDF, period kinds, interpolation, no forecast outside."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
from scipy import integrate, special

from polarguide.voyage import forecast as fc
from polarguide.voyage import synthetic as sy
from polarguide.voyage.route import parse_time

RUN = parse_time("2027-01-10T00:00Z")
LAT, LON = sy.grid_axes((40.0, 50.0), (-40.0, -20.0), 2.0)
HOURS = np.array([0.0, 6.0, 12.0])


def linear_sea(systems=("wind_sea", "swell1", "swell2")):
    """Fields linear in latitude, longitude and time: bilinear interpolation is exact."""
    T, Y, X = np.meshgrid(HOURS, LAT, LON, indexing="ij")
    out = {}
    for k, name in enumerate(systems):
        out[name] = {"hs": 1.0 + k + 0.05 * (Y - 40) + 0.02 * (X + 40) + 0.01 * T,
                     "dir": 200.0 + 20 * k + 0.5 * (Y - 40) + 0.1 * T,
                     "tp": 8.0 + 2 * k + 0.03 * (X + 40) + 0.02 * T}
    return sy.SyntheticSea(RUN + 3600 * HOURS, RUN, LAT, LON, out)


def exact(sea, system, q, lat, lon, h):
    k = list(sea.systems).index(system)
    if q == "hs":
        return 1.0 + k + 0.05 * (lat - 40) + 0.02 * (lon + 40) + 0.01 * h
    if q == "dir":
        return 200.0 + 20 * k + 0.5 * (lat - 40) + 0.1 * h
    return 8.0 + 2 * k + 0.03 * (lon + 40) + 0.02 * h


@pytest.fixture(scope="module")
def gribs(tmp_path_factory):
    d = tmp_path_factory.mktemp("grib")
    sea = linear_sea()
    files = {"ecmwf2": sy.write_grib(sea, d / "ecmwf.grib2", "ecmwf", 2),
             "ecmwf1": sy.write_grib(sea, d / "ecmwf.grib1", "ecmwf", 1),
             "ww3": sy.write_grib(sea, d / "ww3.grib2", "ww3", 2, lon_0_360=True)}
    return sea, d, files


# ----------------------------------------------------------------------------------------------
# period kinds
@pytest.mark.independent
def test_period_conversions_bretschneider_closed_forms():
    # Bretschneider m_n = A/4 B^((n-4)/4) Gamma(1 - n/4), B = 5/4 wp^4:
    # Tm01/Tp = 1 / ((5/4)^(1/4) Gamma(3/4)), Tm02/Tp = 1 / ((5/4)^(1/4) pi^(1/4))
    r1 = 1.0 / (1.25 ** 0.25 * special.gamma(0.75))
    r2 = 1.0 / (1.25 ** 0.25 * math.pi ** 0.25)
    assert fc.tp_from_period(12.0, "peak", "bretschneider")[0] == pytest.approx(12.0)
    assert fc.tp_from_period(9.0, "tm01", "bretschneider")[0] == pytest.approx(9.0 / r1, rel=1e-6)
    assert fc.tp_from_period(9.0, "tm02", "bretschneider")[0] == pytest.approx(9.0 / r2, rel=1e-6)
    assert math.isnan(fc.tp_from_period(float("nan"), "tm01")[0])


@pytest.mark.independent
def test_period_conversions_jonswap_by_quadrature():
    gamma, wp = 3.3, 1.0

    def s(w):
        sig = 0.07 if w <= wp else 0.09
        return w ** -5 * math.exp(-1.25 * (wp / w) ** 4) * gamma ** math.exp(
            -((w - wp) ** 2) / (2 * sig ** 2 * wp ** 2))

    m = [integrate.quad(lambda w, n=n: w ** n * s(w), 0.05, 50, points=[wp], limit=400)[0]
         for n in range(3)]
    tp = 2 * math.pi / wp
    tm01, tm02 = 2 * math.pi * m[0] / m[1], 2 * math.pi * math.sqrt(m[0] / m[2])
    assert fc.tp_from_period(tm01, "tm01", "jonswap", gamma)[0] == pytest.approx(tp, rel=2e-3)
    assert fc.tp_from_period(tm02, "tm02", "jonswap", gamma)[0] == pytest.approx(tp, rel=2e-3)


@pytest.mark.regression
def test_period_roles_say_what_they_are():
    assert fc.FIELDS["pp1d"].kind == "peak" and not fc.FIELDS["pp1d"].alternatives
    assert fc.FIELDS["mp2"].kind == "tm02" and fc.FIELDS["mp1"].kind == "tm01"
    assert fc.FIELDS["perpw"].kind == "peak" and "tm01" in fc.FIELDS["perpw"].alternatives
    for k in ("mwp", "mpww", "mpts", "mwp1"):
        assert fc.FIELDS[k].alternatives and "moment" in fc.FIELDS[k].note


# ----------------------------------------------------------------------------------------------
# GRIB
@pytest.mark.independent
def test_ecmwf_grib2_fields_and_interpolation(gribs):
    sea, d, files = gribs
    before = set(os.listdir(d))
    f = fc.read_forecast(files["ecmwf2"])
    assert set(os.listdir(d)) == before, "no index file may be written beside the GRIB"
    assert f.centre == "ecmf" and f.run_time_s == RUN
    assert {"total", "wind_sea", "swell", "swell1", "swell2"} <= set(f.systems)
    assert f.systems["wind_sea"].variables == ("shww", "mdww", "mpww")
    assert f.systems["total"].variables == ("swh", "mwd", "pp1d")
    assert f.systems["swell2"].variables == ("swh2", "mwd2", "mwp2")
    assert f.systems["wind_sea"].period_kind == "tm01" and f.systems["wind_sea"].alternatives
    lat = np.array([41.3, 47.9, 44.0])
    lon = np.array([-37.1, -22.5, -30.0])
    h = np.array([1.5, 10.0, 6.0])
    got = f.at(lat, lon, RUN + 3600 * h)
    _, r1 = sy._ratios()
    for name in ("wind_sea", "swell1", "swell2"):
        # 16-bit packing: errors of a few mm, a few hundredths of a degree
        np.testing.assert_allclose(got[name]["hs_m"], exact(sea, name, "hs", lat, lon, h),
                                   atol=2e-3)
        np.testing.assert_allclose(got[name]["from_deg"], exact(sea, name, "dir", lat, lon, h),
                                   atol=0.02)
        np.testing.assert_allclose(got[name]["period_s"],
                                   r1 * exact(sea, name, "tp", lat, lon, h), atol=2e-3)


@pytest.mark.regression
def test_ecmwf_grib1(gribs):
    sea, _, files = gribs
    f = fc.read_forecast(files["ecmwf1"])
    assert "GRIB1" in f.variants[0] and f.centre == "ecmf"
    got = f.at(np.array([45.0]), np.array([-30.0]), np.array([RUN + 3 * 3600]))
    assert got["swell1"]["hs_m"][0] == pytest.approx(exact(sea, "swell1", "hs", 45, -30, 3),
                                                     abs=5e-3)


@pytest.mark.regression
def test_ww3_grib2_ordered_sequence_and_0_360_longitudes(gribs):
    sea, _, files = gribs
    f = fc.read_forecast(files["ww3"])
    assert f.centre == "kwbc"
    assert "orderedSequenceData" in f.variants[0]
    assert {"total", "wind_sea", "swell1", "swell2"} <= set(f.systems)
    assert f.systems["swell1"].variables == ("shts@seq1", "swdir@seq1", "mpts@seq1")
    assert f.systems["wind_sea"].variables == ("shww", "wvdir", "mpww")
    assert f.systems["total"].variables == ("swh", "dirpw", "perpw")
    assert f.systems["total"].alternatives == ("tm01",)
    assert any("PERPW" in n for n in f.notes)
    assert f.systems["swell1"].hs.lon_deg.max() > 180.0            # stored 0..360
    lat, lon, h = np.array([43.0]), np.array([-25.5]), np.array([4.0])
    got = f.at(lat, lon, RUN + 3600 * h)                            # asked in -180..180
    for name in ("swell1", "swell2"):
        assert got[name]["hs_m"][0] == pytest.approx(exact(sea, name, "hs", 43, -25.5, 4),
                                                     abs=3e-3)
    assert got["swell2"]["hs_m"][0] > got["swell1"]["hs_m"][0] + 0.5


@pytest.mark.regression
def test_several_hypercubes_with_different_steps(tmp_path):
    """Fields of one file on different level types and with different numbers of steps: cfgrib
    alone would skip some; every one is opened with filter_by_keys."""
    sea = linear_sea()
    short = sy.SyntheticSea(sea.time_s[:2], RUN, LAT, LON,
                            {k: {q: a[:2] for q, a in v.items()} for k, v in sea.systems.items()})
    a = sy.write_grib(sea, tmp_path / "a.grib2", "ww3", 2, fields=[
        "HTSGW", "DIRPW", "PERPW", "SWELL1", "SWDIR1", "SWPER1", "SWELL2", "SWDIR2", "SWPER2"])
    b = sy.write_grib(short, tmp_path / "b.grib2", "ww3", 2, fields=["WVHGT", "WVDIR", "WVPER"])
    both = tmp_path / "both.grib2"
    both.write_bytes(a.read_bytes() + b.read_bytes())
    f = fc.read_forecast(both)
    assert {"total", "wind_sea", "swell1", "swell2"} <= set(f.systems)
    assert f.systems["wind_sea"].hs.time_s.size == 2
    assert f.systems["total"].hs.time_s.size == 3
    assert f.systems["swell2"].hs.time_s.size == 3
    # beyond the wind sea's last step: no forecast for it
    got = f.at(np.array([45.0]), np.array([-30.0]), np.array([RUN + 9 * 3600]))
    assert np.isnan(got["wind_sea"]["hs_m"][0]) and np.isfinite(got["swell1"]["hs_m"][0])


@pytest.mark.regression
def test_read_only_folder_and_index_cache(tmp_path, monkeypatch):
    sea = linear_sea(("swell1",))
    ro = tmp_path / "ro"
    p = sy.write_grib(sea, ro / "f.grib2", "ecmwf", 2)
    ro.chmod(0o555)
    try:
        fc.read_forecast(p)
        assert os.listdir(ro) == ["f.grib2"]
        cache = tmp_path / "cache"
        monkeypatch.setenv("POLARGUIDE_GRIB_INDEX_DIR", str(cache))
        f = fc.read_forecast(p)
        assert os.listdir(ro) == ["f.grib2"]
        assert any(n.endswith(".idx") for n in os.listdir(cache))
        assert "swell1" in f.systems
    finally:
        ro.chmod(0o755)


@pytest.mark.regression
def test_files_merged_along_time(tmp_path):
    sea = linear_sea(("wind_sea",))
    parts = []
    for i in range(3):
        one = sy.SyntheticSea(sea.time_s[i:i + 1], RUN, LAT, LON,
                              {k: {q: a[i:i + 1] for q, a in v.items()}
                               for k, v in sea.systems.items()})
        parts.append(sy.write_grib(one, tmp_path / f"step{i}.grib2", "ecmwf", 2,
                                   fields=["shww", "mdww", "mpww"]))
    f = fc.read_forecasts(parts[::-1])
    assert f.systems["wind_sea"].hs.time_s.tolist() == list(sea.time_s)
    got = f.at(np.array([42.0]), np.array([-30.0]), np.array([RUN + 9 * 3600]))
    assert got["wind_sea"]["hs_m"][0] == pytest.approx(exact(sea, "wind_sea", "hs", 42, -30, 9),
                                                       abs=2e-3)


# ----------------------------------------------------------------------------------------------
# netCDF
@pytest.mark.regression
def test_cf_netcdf_by_standard_names(tmp_path):
    sea = linear_sea(("wind_sea", "swell1"))
    p = sy.write_netcdf(sea, tmp_path / "f.nc", institution="Test centre", period="tm02")
    f = fc.read_forecast(p)
    assert f.centre == "Test centre" and f.run_time_s == RUN
    assert f.systems["wind_sea"].period_kind == "tm02"
    assert f.systems["swell1"].period_kind == "peak"
    got = f.at(np.array([44.5]), np.array([-33.3]), np.array([RUN + 5 * 3600]))
    tz_over_tp = sy._ratios()[0]
    assert got["wind_sea"]["period_s"][0] == pytest.approx(
        tz_over_tp * exact(sea, "wind_sea", "tp", 44.5, -33.3, 5), rel=1e-5)
    tp = fc.tp_from_period(got["wind_sea"]["period_s"][0], "tm02")[0]
    assert tp == pytest.approx(exact(sea, "wind_sea", "tp", 44.5, -33.3, 5), rel=1e-4)


@pytest.mark.regression
def test_netcdf_errors_name_the_field(tmp_path):
    import xarray as xr

    sea = linear_sea(("swell1",))
    p = sy.write_netcdf(sea, tmp_path / "f.nc")
    ds = xr.open_dataset(p).load()
    bad = ds.drop_vars("dir_swell1")
    bad.to_netcdf(tmp_path / "nodir.nc")
    with pytest.raises(fc.ForecastFileError, match="nodir.nc.*swell 1 has no dir"):
        fc.read_forecast(tmp_path / "nodir.nc")
    ds["hs_swell1"].attrs["units"] = "ft"
    ds.to_netcdf(tmp_path / "ft.nc")
    with pytest.raises(fc.ForecastFileError, match=r"ft.nc: hs_swell1/units.*'ft'"):
        fc.read_forecast(tmp_path / "ft.nc")
    (tmp_path / "junk.grib").write_bytes(b"not a forecast at all")
    with pytest.raises(fc.ForecastFileError, match="junk.grib"):
        fc.read_forecast(tmp_path / "junk.grib")
    with pytest.raises(fc.ForecastFileError, match="not found"):
        fc.read_forecast(tmp_path / "missing.nc")


# ----------------------------------------------------------------------------------------------
# interpolation
def _grid(values, times=(0.0, 3600.0), lat=(0.0, 1.0), lon=(0.0, 1.0)):
    return fc.Grid(np.asarray(values, float), np.asarray(times), np.asarray(lat),
                   np.asarray(lon))


@pytest.mark.independent
def test_interpolation_trilinear_and_outside():
    v = np.array([[[0.0, 1.0], [2.0, 3.0]], [[4.0, 5.0], [6.0, 7.0]]])   # 4 t + 2 lat + lon
    g = _grid(v)
    got = fc.interp_field(g, [0.25, 0.5, 1.0], [0.5, 0.25, 1.0], [900.0, 1800.0, 3600.0])
    np.testing.assert_allclose(got, [4 * 0.25 + 2 * 0.25 + 0.5, 2.0 + 1.0 + 0.25, 7.0])
    # outside the area or the time: no forecast
    out = fc.interp_field(g, [1.01, 0.5, 0.5, np.nan], [0.5, -0.01, 0.5, 0.5],
                          [0.0, 0.0, 3601.0, 0.0])
    assert np.isnan(out).all()
    # next to a missing (land) value: no forecast; away from it: a value
    v2 = v.copy()
    v2[:, 1, 1] = np.nan
    g2 = _grid(v2)
    assert np.isnan(fc.interp_field(g2, 0.5, 0.5, 0.0))
    assert fc.interp_field(g2, 0.0, 0.0, 0.0) == 0.0


@pytest.mark.regression
def test_direction_interpolation_across_north():
    g = _grid(np.array([[[350.0, 10.0], [350.0, 10.0]]] * 2))
    d = fc.interp_field(g, 0.5, 0.5, 0.0, angle=True)
    assert min(d, 360 - d) < 1e-9
    # a quarter of the way: the mean of the unit vectors, atan(0.5 tan 10 deg) west of north
    d = fc.interp_field(g, 0.5, 0.25, 0.0, angle=True)
    assert d == pytest.approx(360.0 - math.degrees(math.atan(0.5 * math.tan(math.radians(10)))),
                              abs=1e-9)


@pytest.mark.regression
def test_global_grid_wraps_in_longitude():
    lon = np.arange(0.0, 360.0, 90.0)
    vals = np.broadcast_to(np.array([0.0, 1.0, 2.0, 3.0]), (2, 2, 4))
    g = _grid(vals, lon=lon)
    # between 270 and 360 (= 0): half way
    assert fc.interp_field(g, 0.5, -45.0, 0.0) == pytest.approx(1.5)


@pytest.mark.regression
def test_grib_missing_values_are_no_forecast(tmp_path):
    sea = linear_sea(("swell1",))
    mask = np.zeros((LAT.size, LON.size), bool)
    mask[2, 3] = True                                      # one "land" point
    p = sy.write_grib(sea, tmp_path / "land.grib2", "ecmwf", 2, fields=["swh1", "mwd1", "mwp1"],
                      missing_mask=mask)
    f = fc.read_forecast(p)
    g = f.systems["swell1"].hs
    assert np.isnan(g.values[:, 2, 3]).all() and np.isfinite(g.values[:, 0, 0]).all()
    lat0, lon0 = LAT[2], LON[3]
    near = f.at(np.array([lat0 + 0.5, lat0 - 2.5]), np.array([lon0 + 0.5, lon0 - 2.5]),
                np.array([RUN, RUN]))
    assert np.isnan(near["swell1"]["hs_m"][0])
    assert np.isfinite(near["swell1"]["hs_m"][1])


@pytest.mark.regression
def test_cf_direction_to_is_turned_to_from(tmp_path):
    import xarray as xr

    sea = linear_sea(("swell1",))
    p = sy.write_netcdf(sea, tmp_path / "from.nc")
    ds = xr.open_dataset(p).load()
    ds["dir_swell1"] = (ds["dir_swell1"] + 180.0) % 360.0
    ds["dir_swell1"].attrs.update(
        standard_name="sea_surface_primary_swell_wave_to_direction", units="degree")
    ds.to_netcdf(tmp_path / "to.nc")
    a = fc.read_forecast(p).at(np.array([45.0]), np.array([-30.0]), np.array([RUN]))
    b = fc.read_forecast(tmp_path / "to.nc").at(np.array([45.0]), np.array([-30.0]),
                                                np.array([RUN]))
    assert b["swell1"]["from_deg"][0] == pytest.approx(a["swell1"]["from_deg"][0], abs=1e-3)


@pytest.mark.regression
def test_fields_that_are_not_one_hypercube_are_read_one_by_one(tmp_path):
    """Surface fields of two runs in one file ("multiple values for unique key" for cfgrib as
    one hypercube): each field is opened with its own filter_by_keys."""
    sea = linear_sea(("swell1",))
    other = sy.SyntheticSea(sea.time_s, RUN - 12 * 3600, LAT, LON, sea.systems)
    a = sy.write_grib(sea, tmp_path / "a.grib2", "ecmwf", 2, fields=["swh1", "mwd1"])
    b = sy.write_grib(other, tmp_path / "b.grib2", "ecmwf", 2, fields=["mwp1"])
    both = tmp_path / "both.grib2"
    both.write_bytes(a.read_bytes() + b.read_bytes())
    f = fc.read_forecast(both)
    assert f.systems["swell1"].variables == ("swh1", "mwd1", "mwp1")
    assert np.isfinite(f.systems["swell1"].period.values).all()
    assert f.run_time_s == RUN
    assert any("different runs" in n and "mwp1 run 2027-01-09T12:00Z" in n for n in f.notes)


@pytest.mark.regression
@pytest.mark.parametrize("lon_0_360", [False, True])
def test_global_field_cropped_to_the_route(tmp_path, lon_0_360):
    """A global forecast is held only over the route, also where the route crosses 0 deg on a
    0..360 grid or 180 deg; the values at the ship are those of the whole field."""
    from polarguide.voyage import route as rt

    lat = np.arange(-80.0, 80.1, 4.0)
    lon = np.arange(-180.0, 179.9, 4.0)
    _, Y, X = np.meshgrid(HOURS, lat, lon, indexing="ij")
    hs = 2.0 + 0.03 * (Y + 80) + np.cos(np.radians(X))          # continuous round the globe
    sea = sy.SyntheticSea(RUN + 3600 * HOURS, RUN, lat, lon, {"swell1": {
        "hs": hs, "dir": np.full(hs.shape, 270.0), "tp": np.full(hs.shape, 11.0)}})
    p = sy.write_grib(sea, tmp_path / "g.grib2", "ecmwf", 2, fields=["swh1", "mwd1", "mwp1"],
                      lon_0_360=lon_0_360)
    whole = fc.read_forecast(p)
    for wps in ([(50.0, -10.0), (52.0, 6.0)], [(40.0, 170.0), (44.0, -165.0)]):
        csv = tmp_path / "r.csv"
        csv.write_text("lat,lon\n" + "\n".join(f"{a},{b}" for a, b in wps) + "\n")
        r = rt.read_route(csv)
        area = rt.route_area(r)
        part = fc.read_forecast(p, area=area)
        g = part.systems["swell1"].hs
        assert g.values.size < whole.systems["swell1"].hs.values.size / 20
        la, lo, _ = rt.leg_track(r, 0, np.linspace(0, 1, 9))
        a = part.at(la, lo, np.full(la.shape, RUN + 3600.0))["swell1"]["hs_m"]
        b = whole.at(la, lo, np.full(la.shape, RUN + 3600.0))["swell1"]["hs_m"]
        assert np.isfinite(a).all()
        np.testing.assert_allclose(a, b, atol=1e-9)
