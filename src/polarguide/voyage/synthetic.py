"""Synthetic wave forecasts and their writers: GRIB 1/2 by ecCodes from its own samples, and CF
netCDF. For the shipped demo, the tests and the benchmark; nothing here is a real forecast.

The fields are smooth analytic functions of position and time (:func:`storm_fields`): a wind sea
under a moving low and a long swell from a distant storm, over a regular latitude/longitude grid.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike

from polarguide.files import atomic_write
from polarguide.sea.spectra import spectral_period_ratios

__all__ = [
    "ECMWF_SET",
    "WW3_SET",
    "SyntheticSea",
    "grid_axes",
    "storm_fields",
    "uniform_fields",
    "write_grib",
    "write_netcdf",
]

ECMWF_SET = {
    # product name: (GRIB2 parameterNumber, GRIB1 table 140 parameter, system, quantity)
    "swh": (3, 229, "total", "hs"), "mwd": (14, 230, "total", "dir"),
    "pp1d": (34, 231, "total", "peak"), "mwp": (15, 232, "total", "mean"),
    "mp2": (28, 221, "total", "tm02"),
    "shww": (5, 234, "wind_sea", "hs"), "mdww": (75, 235, "wind_sea", "dir"),
    "mpww": (6, 236, "wind_sea", "mean"),
    "shts": (8, 237, "swell", "hs"), "mdts": (74, 238, "swell", "dir"),
    "mpts": (9, 239, "swell", "mean"),
    "swh1": (47, 121, "swell1", "hs"), "mwd1": (53, 122, "swell1", "dir"),
    "mwp1": (50, 123, "swell1", "mean"),
    "swh2": (48, 124, "swell2", "hs"), "mwd2": (54, 125, "swell2", "dir"),
    "mwp2": (51, 126, "swell2", "mean"),
}
"""ECMWF wave-model fields: GRIB2 discipline 10 category 0 numbers, GRIB1 table 140 numbers."""

WW3_SET = {
    # NCEP name: (parameterNumber, level, system, quantity); level k: orderedSequenceData k
    "HTSGW": (3, None, "total", "hs"), "DIRPW": (10, None, "total", "dir"),
    "PERPW": (11, None, "total", "peak"),
    "WVHGT": (5, None, "wind_sea", "hs"), "WVDIR": (4, None, "wind_sea", "dir"),
    "WVPER": (6, None, "wind_sea", "mean"),
    "SWELL1": (8, 1, "swell1", "hs"), "SWDIR1": (7, 1, "swell1", "dir"),
    "SWPER1": (9, 1, "swell1", "mean"),
    "SWELL2": (8, 2, "swell2", "hs"), "SWDIR2": (7, 2, "swell2", "dir"),
    "SWPER2": (9, 2, "swell2", "mean"),
}
"""NOAA WAVEWATCH III fields as NCEP writes them (GRIB2 discipline 10 category 0)."""


@dataclass
class SyntheticSea:
    """Fields of synthetic wave systems on a grid.

    Attributes
    ----------
    time_s : numpy.ndarray, shape (nt,)
        Valid times. [s since 1970 UTC]
    run_time_s : float
        The "run" (reference) time. [s since 1970 UTC]
    lat_deg, lon_deg : numpy.ndarray
        Ascending grid axes; longitudes -180..180. [deg]
    systems : dict of str -> dict of str -> numpy.ndarray (nt, ny, nx)
        Per system (``wind_sea``, ``swell1``, ...): ``hs`` [m], ``dir`` (from, true) [deg] and
        ``tp`` (peak period) [s].
    """

    time_s: np.ndarray
    run_time_s: float
    lat_deg: np.ndarray
    lon_deg: np.ndarray
    systems: dict


def grid_axes(lat_range: tuple[float, float] = (35.0, 60.0),
              lon_range: tuple[float, float] = (-75.0, 5.0),
              step_deg: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Ascending latitude and longitude axes. [deg]"""
    lat = np.round(np.arange(lat_range[0], lat_range[1] + 1e-9, step_deg), 6)
    lon = np.round(np.arange(lon_range[0], lon_range[1] + 1e-9, step_deg), 6)
    return lat, lon


def uniform_fields(times_s: ArrayLike, lat_deg: ArrayLike, lon_deg: ArrayLike,
                   systems: Mapping[str, tuple[float, float, float]],
                   run_time_s: float | None = None) -> SyntheticSea:
    """Fields that are the same everywhere and always: ``systems`` maps a system name to
    ``(hs_m, from_deg, tp_s)``."""
    t = np.asarray(times_s, float)
    shape = (t.size, np.size(lat_deg), np.size(lon_deg))
    out = {k: {"hs": np.full(shape, float(h)), "dir": np.full(shape, float(d) % 360.0),
               "tp": np.full(shape, float(p))} for k, (h, d, p) in systems.items()}
    return SyntheticSea(t, float(t[0] if run_time_s is None else run_time_s),
                        np.asarray(lat_deg, float), np.asarray(lon_deg, float), out)


def storm_fields(run_time_s: float, hours: ArrayLike, lat_deg: ArrayLike,
                 lon_deg: ArrayLike) -> SyntheticSea:
    """A North Atlantic winter scene: a long westerly swell from a storm, highest over the
    mid-ocean around the fifth day, under a wind sea that turns with a passing low.

    Parameters
    ----------
    run_time_s : float
        Run time; the fields start there. [s since 1970 UTC]
    hours : array_like
        Forecast steps. [h]
    lat_deg, lon_deg : array_like
        Grid axes. [deg]

    Returns
    -------
    SyntheticSea
        Systems ``wind_sea`` and ``swell1`` with peak periods.
    """
    h = np.asarray(hours, float)
    t = run_time_s + 3600.0 * h
    T, Y, X = np.meshgrid(h, np.asarray(lat_deg, float), np.asarray(lon_deg, float),
                          indexing="ij")
    # swell: a band of high swell drifting east over the mid-ocean, peaking near T = 115 h
    xc = -60.0 + 0.16 * T
    band = np.exp(-((X - xc) / 10.0) ** 2 - ((Y - 45.5) / 6.0) ** 2)
    amp = 5.5 * np.exp(-((T - 115.0) / 40.0) ** 2)
    sw_hs = 2.0 + amp * band
    sw_tp = 10.0 + 0.8 * band + 0.01 * (X + 40.0)
    sw_dir = 295.0 + 8.0 * np.sin(np.deg2rad(12.0 * (Y - 45.0))) + 0.02 * (T - 100.0)
    # wind sea: a low passing north of the route
    lx = -70.0 + 0.25 * T
    ly = 50.0 + 0.01 * T
    d2 = ((X - lx) / 12.0) ** 2 + ((Y - ly) / 7.0) ** 2
    ws_hs = 1.0 + 2.5 * np.exp(-d2)
    ws_tp = 8.2 + 1.5 * np.exp(-d2)
    bearing = np.rad2deg(np.arctan2(X - lx, Y - ly))         # from the low to the point
    ws_dir = (bearing + 90.0 + 20.0 + 180.0) % 360.0           # cyclonic: from the left of the wind
    systems = {"wind_sea": {"hs": ws_hs, "dir": ws_dir, "tp": ws_tp},
               "swell1": {"hs": sw_hs, "dir": sw_dir % 360.0, "tp": sw_tp}}
    return SyntheticSea(t, float(run_time_s), np.asarray(lat_deg, float),
                        np.asarray(lon_deg, float), systems)


def _total(sea: SyntheticSea):
    """Total sea of the systems: Hs by energy, direction and Tp of the most energetic one."""
    hs2 = sum(s["hs"] ** 2 for s in sea.systems.values())
    names = list(sea.systems)
    e = np.stack([sea.systems[k]["hs"] ** 2 for k in names])
    top = np.argmax(e, axis=0)
    pick = lambda q: np.choose(top, [sea.systems[k][q] for k in names])
    return {"hs": np.sqrt(hs2), "dir": pick("dir"), "tp": pick("tp")}


def _ratios(spectrum="jonswap", gamma=3.3):

    rz, r1 = spectral_period_ratios(spectrum, gamma)
    return float(rz), float(r1)


def _period_as(tp, quantity, spectrum="jonswap", gamma=3.3):
    """A peak period written as the product's period of that kind (mean: as Tm01)."""
    rz, r1 = _ratios(spectrum, gamma)
    return {"peak": tp, "mean": r1 * tp, "tm01": r1 * tp, "tm02": rz * tp}[quantity]


def _field_arrays(sea: SyntheticSea, product):
    """(name, level, array (nt, ny, nx)) of each field of a product set."""
    tot = _total(sea)
    rows = []
    if product == "ecmwf":
        for name, (_n, _n1, system, q) in ECMWF_SET.items():
            src = tot if system == "total" else sea.systems.get(system)
            if src is None and system == "swell":
                src = sea.systems.get("swell1")
            if src is None:
                continue
            a = src["hs"] if q == "hs" else src["dir"] if q == "dir" else _period_as(src["tp"], q)
            rows.append((name, None, a))
    else:
        for name, (_n, lv, system, q) in WW3_SET.items():
            src = tot if system == "total" else sea.systems.get(system)
            if src is None:
                continue
            a = src["hs"] if q == "hs" else src["dir"] if q == "dir" else _period_as(src["tp"], q)
            rows.append((name, lv, a))
    return rows


def write_grib(sea: SyntheticSea, path: str | os.PathLike, product: str = "ecmwf",
               edition: int = 2, *, fields: Sequence[str] | None = None,
               missing_mask: np.ndarray | None = None, lon_0_360: bool = False) -> Path:
    """Write synthetic fields as GRIB with ecCodes, from its own ``GRIB2`` / ``GRIB1`` samples.

    Parameters
    ----------
    sea : SyntheticSea
    path : str or path
    product : {"ecmwf", "ww3"}
        Parameter set: ECMWF WAM names (centre ecmf) or NCEP WAVEWATCH III (centre kwbc,
        swell on ``orderedSequenceData`` levels 1 and 2). GRIB1 only for ``ecmwf`` (table 140).
    edition : {1, 2}
    fields : sequence of str, optional
        Only these product names.
    missing_mask : numpy.ndarray of bool, shape (ny, nx), optional
        Points written as missing (land).
    lon_0_360 : bool
        Write longitudes as 0..360 (the grid is rolled so that they ascend).

    Returns
    -------
    pathlib.Path
    """
    import eccodes as ec  # imported on use: only GRIB forecasts need it

    if edition == 1 and product != "ecmwf":
        raise ValueError("GRIB1 is written for the ECMWF parameter set only")
    lat, lon = sea.lat_deg, sea.lon_deg
    roll = 0
    if lon_0_360:
        lon360 = lon % 360.0
        roll = -int(np.argmin(lon360))
        lon = np.roll(lon360, roll)
    dlon = float(np.round(lon[1] - lon[0], 6)) if lon.size > 1 else 1.0
    dlat = float(np.round(lat[1] - lat[0], 6)) if lat.size > 1 else 1.0
    rows = [r for r in _field_arrays(sea, product) if fields is None or r[0] in fields]
    run = np.datetime64(int(sea.run_time_s), "s").astype(object)

    def write(tmp):
        with open(tmp, "wb") as f:
            for name, lv, arr in rows:
                for it, t in enumerate(sea.time_s):
                    step_h = round((t - sea.run_time_s) / 3600.0)
                    g = ec.codes_grib_new_from_samples("GRIB2" if edition == 2 else "GRIB1")
                    try:
                        if edition == 2:
                            ec.codes_set(g, "centre", "ecmf" if product == "ecmwf" else "kwbc")
                            ec.codes_set(g, "discipline", 10)
                            ec.codes_set(g, "parameterCategory", 0)
                            num = (ECMWF_SET[name][0] if product == "ecmwf" else WW3_SET[name][0])
                            ec.codes_set(g, "parameterNumber", num)
                            if lv is None:
                                ec.codes_set(g, "typeOfFirstFixedSurface", 1)
                            else:
                                ec.codes_set(g, "typeOfFirstFixedSurface", 241)
                                ec.codes_set(g, "scaleFactorOfFirstFixedSurface", 0)
                                ec.codes_set(g, "scaledValueOfFirstFixedSurface", int(lv))
                            ec.codes_set(g, "typeOfSecondFixedSurface", 255)
                        else:
                            ec.codes_set(g, "centre", 98)
                            ec.codes_set(g, "table2Version", 140)
                            ec.codes_set(g, "indicatorOfParameter", ECMWF_SET[name][1])
                            ec.codes_set(g, "indicatorOfTypeOfLevel", 1)
                            ec.codes_set(g, "level", 0)
                        ec.codes_set(g, "dataDate", int(run.strftime("%Y%m%d")))
                        ec.codes_set(g, "dataTime", int(run.strftime("%H%M")))
                        ec.codes_set(g, "stepUnits", 1)
                        if edition == 2:
                            ec.codes_set(g, "forecastTime", step_h)
                        else:
                            ec.codes_set(g, "P1", step_h)
                        ec.codes_set(g, "Ni", lon.size)
                        ec.codes_set(g, "Nj", lat.size)
                        ec.codes_set(g, "latitudeOfFirstGridPointInDegrees", float(lat[-1]))
                        ec.codes_set(g, "latitudeOfLastGridPointInDegrees", float(lat[0]))
                        ec.codes_set(g, "longitudeOfFirstGridPointInDegrees", float(lon[0]))
                        ec.codes_set(g, "longitudeOfLastGridPointInDegrees", float(lon[-1]))
                        ec.codes_set(g, "iDirectionIncrementInDegrees", dlon)
                        ec.codes_set(g, "jDirectionIncrementInDegrees", dlat)
                        vals = np.roll(arr[it], roll, axis=1)[::-1].astype(float)  # N to S
                        if missing_mask is not None:
                            m = np.roll(missing_mask, roll, axis=1)[::-1]
                            vals = np.where(m, 9999.0, vals)
                            ec.codes_set(g, "bitmapPresent", 1)
                            ec.codes_set(g, "missingValue", 9999.0)
                        if edition == 2:
                            ec.codes_set(g, "bitsPerValue", 16)
                        ec.codes_set_values(g, vals.ravel())
                        ec.codes_write(g, f)
                    finally:
                        ec.codes_release(g)
    return atomic_write(path, write)


_CF = {
    "total": ("sea_surface_wave_significant_height", "sea_surface_wave_from_direction",
              "sea_surface_wave_period_at_variance_spectral_density_maximum"),
    "wind_sea": ("sea_surface_wind_wave_significant_height",
                 "sea_surface_wind_wave_from_direction",
                 "sea_surface_wind_wave_period_at_variance_spectral_density_maximum"),
    "swell1": ("sea_surface_primary_swell_wave_significant_height",
               "sea_surface_primary_swell_wave_from_direction",
               "sea_surface_primary_swell_wave_period_at_variance_spectral_density_maximum"),
    "swell2": ("sea_surface_secondary_swell_wave_significant_height",
               "sea_surface_secondary_swell_wave_from_direction",
               "sea_surface_secondary_swell_wave_period_at_variance_spectral_density_maximum"),
}
_CF_TM02 = {"total": "sea_surface_wave_mean_period_from_variance_spectral_density_second_"
                     "frequency_moment",
            "wind_sea": "sea_surface_wind_wave_mean_period_from_variance_spectral_density_"
                        "second_frequency_moment"}


def write_netcdf(sea: SyntheticSea, path: str | os.PathLike, *,
                 institution: str = "polarguide synthetic forecast", period: str = "peak",
                 title: str = "synthetic wave forecast (not a real forecast)") -> Path:
    """Write the systems as a CF-1.8 netCDF forecast (peak periods, or ``period="tm02"`` for
    zero-crossing periods where CF names them).

    Returns
    -------
    pathlib.Path
    """

    times = (np.asarray(sea.time_s) * 1e9).astype("datetime64[ns]")
    data = {}
    short = {"total": "", "wind_sea": "_wind", "swell1": "_swell1", "swell2": "_swell2"}
    for k, s in sea.systems.items():
        if k not in _CF:
            continue
        hs_n, dir_n, tp_n = _CF[k]
        sfx = short[k]
        dims = ("time", "latitude", "longitude")
        data[f"hs{sfx}"] = (dims, s["hs"].astype("float32"),
                            {"standard_name": hs_n, "units": "m"})
        data[f"dir{sfx}"] = (dims, s["dir"].astype("float32"),
                             {"standard_name": dir_n, "units": "degree",
                              "comment": "direction the waves come from, clockwise from true "
                                         "north"})
        if period == "tm02" and k in _CF_TM02:
            rz, _ = _ratios()
            data[f"tm02{sfx}"] = (dims, (rz * s["tp"]).astype("float32"),
                                  {"standard_name": _CF_TM02[k], "units": "s"})
        else:
            data[f"tp{sfx}"] = (dims, s["tp"].astype("float32"),
                                {"standard_name": tp_n, "units": "s"})
    ds = xr.Dataset(data, coords={
        "time": ("time", times, {"standard_name": "time"}),
        "latitude": ("latitude", sea.lat_deg, {"standard_name": "latitude",
                                               "units": "degrees_north"}),
        "longitude": ("longitude", sea.lon_deg, {"standard_name": "longitude",
                                                 "units": "degrees_east"})})
    ds.attrs.update({"Conventions": "CF-1.8", "title": title, "institution": institution,
                     "forecast_reference_time": np.datetime_as_string(
                         np.datetime64(int(sea.run_time_s), "s"), unit="s") + "Z"})
    enc = {k: {"zlib": True, "complevel": 4} for k in data}
    return atomic_write(path, lambda tmp: ds.to_netcdf(tmp, encoding=enc, engine="netcdf4"))
