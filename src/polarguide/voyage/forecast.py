"""Wave forecasts: GRIB 1/2 (cfgrib and ecCodes) and CF netCDF, per wave system, interpolated
to the ship.

A forecast is held as fields per wave system (``total``, ``wind_sea``, ``swell``, ``swell1``-
``swell3``), each with a significant height, the true direction the waves come FROM and a period
of a stated kind:

========  ==================================================  =========================
kind      meaning                                             converted to the cube's Tp
========  ==================================================  =========================
peak      1/f of the spectral peak (ECMWF pp1d, NCEP PERPW)   Tp = T
tm01      mean period from the first moment, 2 pi m0/m1       Tp = Tm01 / (T1/Tp)
tm02      zero-crossing period from the second moment         Tp = Tm02 / (Tz/Tp)
========  ==================================================  =========================

The ratios are those of the cube's spectrum (its ``spectrum`` and ``gamma`` attributes) through
:func:`polarguide.sea.periods.wave_period`, the conversion the bridge page applies to its inputs.
Where a product's period definition is uncertain, the field says so and names the other
meanings it may have: NCEP's PERPW is called "primary wave mean period" in the GRIB2 tables and
the peak period on NCEP's product pages (read as peak, may be Tm01); ECMWF's ``mwp``, ``mpww``,
``mpts`` and ``mwp1``-``mwp3`` and NCEP's WVPER and SWPER are "mean" periods whose moment is not
stated in the tables (read as Tm01, may be Tm02 or peak-like). The assessment reads the cube at
every meaning and keeps the worst zone.

GRIB files are scanned with ecCodes, and every (shortName, level type) is opened as its own
hypercube with cfgrib's ``filter_by_keys``, so that a file with several hypercubes loses no
variable (cfgrib skips variables that do not fit one hypercube). No index file is written beside
the GRIB (``indexpath=''``) unless an index folder is given (``$POLARGUIDE_GRIB_INDEX_DIR``): a
forecast in a read-only folder is read as well as any other.

Interpolation to the ship: linear in time, bilinear in latitude and longitude, directions as unit
vectors. A point outside the forecast's area or time, or next to a missing (land) value, has no
forecast: NaN, which the assessment reports as "no forecast", never as safe.
"""

from __future__ import annotations

import hashlib
import logging
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike

from polarguide.errors import InputError
from polarguide.sea import periods as periods_mod
from polarguide.voyage.route import format_time, parse_time

__all__ = [
    "CF_STANDARD_NAMES",
    "FIELDS",
    "PERIOD_KINDS",
    "SYSTEMS",
    "Forecast",
    "ForecastFileError",
    "SystemField",
    "interp_field",
    "read_forecast",
    "read_forecasts",
    "tp_from_period",
]

SYSTEMS = ("total", "wind_sea", "swell", "swell1", "swell2", "swell3")
SYSTEM_NAMES = {"total": "total sea", "wind_sea": "wind sea", "swell": "total swell",
                "swell1": "swell 1", "swell2": "swell 2", "swell3": "swell 3"}

PERIOD_KINDS = {"peak": "peak period Tp (1/f of the spectral peak)",
                "tm01": "mean period Tm01 (2 pi m0/m1)",
                "tm02": "mean zero-crossing period Tm02 (2 pi sqrt(m0/m2))"}
_GUIDANCE_KIND = {"peak": "tp", "tm01": "t1", "tm02": "tz"}

PERPW_NOTE = ("PERPW (NCEP): the GRIB2 tables call it the primary wave mean period, NCEP's "
              "product pages the peak period; read as peak, also assessed as Tm01")
MEAN_NOTE = ("mean period whose spectral moment the product does not state: read as Tm01, also "
             "assessed as Tm02 and as a peak period")


class ForecastFileError(InputError):
    """A forecast file is missing, unreadable or holds no usable wave fields."""


@dataclass(frozen=True)
class FieldRole:
    """What a product variable is: its system, quantity and (for periods) kind."""

    system: str
    quantity: str                     # "hs", "dir" or "period"
    kind: str | None = None
    alternatives: tuple = ()          # other meanings of an uncertain period
    note: str = ""
    rank: int = 0                     # lower: preferred among periods of one system


def _p(system, kind, rank, alternatives=(), note=""):
    return FieldRole(system, "period", kind, tuple(alternatives), note, rank)


_UNC = ("tm02", "peak")
FIELDS = {
    # ECMWF WAM (GRIB2 discipline 10, category 0; ecCodes short names)
    "swh": FieldRole("total", "hs"), "mwd": FieldRole("total", "dir"),
    "pp1d": _p("total", "peak", 0), "mp1": _p("total", "tm01", 1), "mp2": _p("total", "tm02", 2),
    "mwp": _p("total", "tm01", 5, _UNC, MEAN_NOTE),
    "shww": FieldRole("wind_sea", "hs"), "mdww": FieldRole("wind_sea", "dir"),
    "pp1dw": _p("wind_sea", "peak", 0), "p1ww": _p("wind_sea", "tm01", 1),
    "p2ww": _p("wind_sea", "tm02", 2), "mpww": _p("wind_sea", "tm01", 5, _UNC, MEAN_NOTE),
    "shts": FieldRole("swell", "hs"), "mdts": FieldRole("swell", "dir"),
    "pp1ds": _p("swell", "peak", 0), "p1ps": _p("swell", "tm01", 1),
    "p2ps": _p("swell", "tm02", 2), "mpts": _p("swell", "tm01", 5, _UNC, MEAN_NOTE),
    # NCEP WAVEWATCH III names (ecCodes short names of the WMO numbers NCEP uses)
    "dirpw": FieldRole("total", "dir"),
    "perpw": _p("total", "peak", 3, ("tm01",), PERPW_NOTE),
    "wvdir": FieldRole("wind_sea", "dir"),
    "swdir": FieldRole("swell", "dir"),
}
for _k in (1, 2, 3):
    FIELDS[f"swh{_k}"] = FieldRole(f"swell{_k}", "hs")
    FIELDS[f"mwd{_k}"] = FieldRole(f"swell{_k}", "dir")
    FIELDS[f"mwp{_k}"] = _p(f"swell{_k}", "tm01", 5, _UNC, MEAN_NOTE)
    FIELDS[f"pp1d{_k}"] = _p(f"swell{_k}", "peak", 0)
NCEP_ALIASES = {"htsgw": "swh", "perpw": "perpw", "wvhgt": "shww", "wvper": "mpww",
                "swell": "shts", "swper": "mpts", "dirpw": "dirpw", "wvdir": "wvdir",
                "swdir": "swdir"}
"""NCEP's GRIB2 abbreviations (as in netCDF made from NCEP GRIB) to the ecCodes names."""
WMO_WAVE_NUMBERS = {3: "swh", 4: "wvdir", 5: "shww", 6: "mpww", 7: "swdir", 8: "shts", 9: "mpts",
                    10: "dirpw", 11: "perpw", 14: "mwd", 15: "mwp", 25: "mp1", 28: "mp2",
                    34: "pp1d", 35: "pp1dw", 36: "pp1ds", 47: "swh1", 48: "swh2", 49: "swh3",
                    50: "mwp1", 51: "mwp2", 52: "mwp3", 53: "mwd1", 54: "mwd2", 55: "mwd3",
                    65: "pp1d1", 66: "pp1d2", 67: "pp1d3", 74: "mdts", 75: "mdww"}
"""GRIB2 discipline 10, category 0 parameter numbers, for fields a local table leaves unnamed
(cfgrib's ``paramId_0``)."""

CF_STANDARD_NAMES = {
    "sea_surface_wave_significant_height": "swh",
    "sea_surface_wave_from_direction": "mwd",
    "sea_surface_wave_period_at_variance_spectral_density_maximum": "pp1d",
    "sea_surface_wave_mean_period_from_variance_spectral_density_first_frequency_moment": "mp1",
    "sea_surface_wave_mean_period_from_variance_spectral_density_second_frequency_moment": "mp2",
    "sea_surface_wind_wave_significant_height": "shww",
    "sea_surface_wind_wave_from_direction": "mdww",
    "sea_surface_wind_wave_period_at_variance_spectral_density_maximum": "pp1dw",
    "sea_surface_wind_wave_mean_period_from_variance_spectral_density_first_frequency_moment":
        "p1ww",
    "sea_surface_wind_wave_mean_period_from_variance_spectral_density_second_frequency_moment":
        "p2ww",
    "sea_surface_swell_wave_significant_height": "shts",
    "sea_surface_swell_wave_from_direction": "mdts",
    "sea_surface_swell_wave_period_at_variance_spectral_density_maximum": "pp1ds",
    "sea_surface_swell_wave_mean_period_from_variance_spectral_density_first_frequency_moment":
        "p1ps",
    "sea_surface_swell_wave_mean_period_from_variance_spectral_density_second_frequency_moment":
        "p2ps",
    "sea_surface_primary_swell_wave_significant_height": "swh1",
    "sea_surface_primary_swell_wave_from_direction": "mwd1",
    "sea_surface_primary_swell_wave_period_at_variance_spectral_density_maximum": "pp1d1",
    "sea_surface_secondary_swell_wave_significant_height": "swh2",
    "sea_surface_secondary_swell_wave_from_direction": "mwd2",
    "sea_surface_secondary_swell_wave_period_at_variance_spectral_density_maximum": "pp1d2",
}
"""CF standard names (table v8x) of the wave fields, to the ecCodes names used inside."""
CF_TO_DIRECTION = {k.replace("from_direction", "to_direction"): v
                   for k, v in CF_STANDARD_NAMES.items() if k.endswith("from_direction")}
"""Directions the waves travel TO: turned by 180 deg on reading."""


def tp_from_period(period_s: float, kind: str, spectrum: str = "jonswap",
                   gamma: float = 3.3) -> tuple[float, str]:
    """A forecast period of a kind (:data:`PERIOD_KINDS`) as the cube's peak period Tp, through
    :func:`polarguide.sea.periods.wave_period` (the bridge page's conversion). [s]

    Returns
    -------
    tuple
        ``(tp_s, text)``; NaN where the period is missing.
    """
    wp = periods_mod.wave_period(period_s, _GUIDANCE_KIND[kind], spectrum, gamma)
    return wp.tp_s, wp.text


# ----------------------------------------------------------------------------------------------
@dataclass
class Grid:
    """A field on a regular grid: values (time, lat, lon), ascending coordinates."""

    values: np.ndarray               # (nt, ny, nx)
    time_s: np.ndarray               # (nt,) [s since 1970 UTC]
    lat_deg: np.ndarray              # (ny,)
    lon_deg: np.ndarray              # (nx,), as in the file (may be 0..360)
    name: str = ""
    source: str = ""


@dataclass
class SystemField:
    """The fields of one wave system.

    Attributes
    ----------
    system : str
        Key of :data:`SYSTEMS`.
    hs, direction, period : Grid
        Significant height [m], true direction the waves come from [deg], period [s].
    period_kind : str
        Key of :data:`PERIOD_KINDS`.
    alternatives : tuple of str
        Other kinds an uncertain period may be (empty when the product is clear).
    note : str
        Why the period is uncertain.
    variables : tuple of str
        Product names used (height, direction, period).
    """

    system: str
    hs: Grid
    direction: Grid
    period: Grid
    period_kind: str
    alternatives: tuple = ()
    note: str = ""
    variables: tuple = ()


@dataclass
class Forecast:
    """A wave forecast: its systems, where it came from and what it covers.

    Attributes
    ----------
    systems : dict of str -> SystemField
    centre : str
        Producing centre (GRIB ``centre`` or netCDF ``institution``).
    run_time_s : float
        Analysis (run) time. [s since 1970 UTC]
    sources : list of str
    variants : list of str
        How each file was read (edition, product names, level types), for the record.
    notes : list of str
    """

    systems: dict
    centre: str = "unknown"
    run_time_s: float = float("nan")
    sources: list = field(default_factory=list)
    variants: list = field(default_factory=list)
    notes: list = field(default_factory=list)

    def describe(self) -> str:

        return (f"{self.centre} run {format_time(self.run_time_s)} ("
                + ", ".join(Path(s).name for s in self.sources) + ")")

    def time_range_s(self) -> tuple[float, float]:
        ts = [g.time_s for s in self.systems.values() for g in (s.hs, s.direction, s.period)]
        return float(min(t.min() for t in ts)), float(max(t.max() for t in ts))

    def at(self, lat_deg: ArrayLike, lon_deg: ArrayLike,
           time_s: ArrayLike) -> dict[str, dict[str, np.ndarray]]:
        """Every system at points (:func:`interp_field`).

        Returns
        -------
        dict of str -> dict
            Per system ``hs_m``, ``from_deg``, ``period_s`` arrays (NaN: no forecast).
        """
        out = {}
        for name, s in self.systems.items():
            out[name] = {"hs_m": interp_field(s.hs, lat_deg, lon_deg, time_s),
                         "from_deg": interp_field(s.direction, lat_deg, lon_deg, time_s,
                                                  angle=True),
                         "period_s": interp_field(s.period, lat_deg, lon_deg, time_s)}
        return out


# ----------------------------------------------------------------------------------------------
# interpolation
def _weights(grid, x, periodic=False):
    """Lower index and weight of x in an ascending grid; NaN weight outside."""
    g = np.asarray(grid, float)
    x = np.asarray(x, float)
    n = g.size
    if periodic:
        period = 360.0
        x = g[0] + (x - g[0]) % period
        ge = np.append(g, g[0] + period)
        i = np.clip(np.searchsorted(ge, x, side="right") - 1, 0, n - 1)
        w = (x - ge[i]) / (ge[i + 1] - ge[i])
        return i, (i + 1) % n, w
    if n == 1:
        ok = np.isclose(x, g[0])
        return np.zeros(x.shape, int), np.zeros(x.shape, int), np.where(ok, 0.0, np.nan)
    i = np.clip(np.searchsorted(g, x, side="right") - 1, 0, n - 2)
    w = (x - g[i]) / (g[i + 1] - g[i])
    tol = 1e-9
    w = np.where((w < -tol) | (w > 1 + tol) | ~np.isfinite(x), np.nan, np.clip(w, 0.0, 1.0))
    return i, i + 1, w


def interp_field(grid: Grid, lat_deg: ArrayLike, lon_deg: ArrayLike, time_s: ArrayLike,
                 angle: bool = False) -> np.ndarray:
    """A field at points: linear in time, bilinear in space.

    Parameters
    ----------
    grid : Grid
    lat_deg, lon_deg : array_like
        Points, longitudes in -180..180 or 0..360 (matched to the grid's convention). [deg]
    time_s : array_like
        [s since 1970 UTC]
    angle : bool
        Directions: interpolated as unit vectors, returned in 0..360. [deg]

    Returns
    -------
    numpy.ndarray
        NaN outside the grid's area or times, or where a corner with weight is missing.
    """
    lat, lon, t = np.broadcast_arrays(np.asarray(lat_deg, float), np.asarray(lon_deg, float),
                                      np.asarray(time_s, float))
    lons = grid.lon_deg
    if lons.max() > 180.0:          # grid in 0..360
        lon = lon % 360.0
    else:
        lon = (lon + 180.0) % 360.0 - 180.0
    step = np.median(np.diff(lons)) if lons.size > 1 else 0.0
    periodic = lons.size > 2 and abs(lons[-1] + step - lons[0] - 360.0) < 1e-6 * 360
    it0, it1, wt = _weights(grid.time_s, t)
    iy0, iy1, wy = _weights(grid.lat_deg, lat)
    ix0, ix1, wx = _weights(lons, lon, periodic)
    v = grid.values
    if angle:
        r = np.deg2rad(v)
        comps = [np.cos(r), np.sin(r)]
    else:
        comps = [v]
    res = []
    for a in comps:
        acc = np.zeros(lat.shape)
        bad = ~(np.isfinite(wt) & np.isfinite(wy) & np.isfinite(wx))
        wt_, wy_, wx_ = (np.nan_to_num(w) for w in (wt, wy, wx))
        for ti, tw in ((it0, 1 - wt_), (it1, wt_)):
            for yi, yw in ((iy0, 1 - wy_), (iy1, wy_)):
                for xi, xw in ((ix0, 1 - wx_), (ix1, wx_)):
                    w = tw * yw * xw
                    val = a[ti, yi, xi]
                    bad |= (w > 1e-12) & ~np.isfinite(val)
                    acc += np.where(w > 1e-12, w * np.nan_to_num(val), 0.0)
        res.append(np.where(bad, np.nan, acc))
    if angle:
        return np.rad2deg(np.arctan2(res[1], res[0])) % 360.0
    return res[0]


# ----------------------------------------------------------------------------------------------
# readers
def _index_kwargs(path):
    """cfgrib backend arguments that write no index beside the GRIB."""
    cache = os.environ.get("POLARGUIDE_GRIB_INDEX_DIR")
    if cache:
        Path(cache).mkdir(parents=True, exist_ok=True)
        h = hashlib.sha256(str(Path(path).resolve()).encode()).hexdigest()[:16]
        return {"indexpath": str(Path(cache) / f"{h}.{{short_hash}}.idx")}
    return {"indexpath": ""}


def _scan_grib(path):
    """(edition, centre, shortName, typeOfLevel, discipline, category, number) of each message."""
    import eccodes as ec  # imported on use: only GRIB forecasts need it

    keys = []
    with open(path, "rb") as f:
        while True:
            g = ec.codes_grib_new_from_file(f)
            if g is None:
                break
            try:
                ed = int(ec.codes_get(g, "edition"))
                row = {"edition": ed, "centre": str(ec.codes_get(g, "centre")),
                       "shortName": str(ec.codes_get(g, "shortName")),
                       "typeOfLevel": str(ec.codes_get(g, "typeOfLevel"))}
                if ed == 2:
                    row.update({k: int(ec.codes_get(g, k)) for k in
                                ("discipline", "parameterCategory", "parameterNumber")})
                keys.append(row)
            finally:
                ec.codes_release(g)
    return keys


def _crop(da, lat_name, lon_name, area):
    """The part of a field over an area ``(lat_min, lat_max, lon_min, lon_max)`` [deg] (the
    longitudes an interval eastward from ``lon_min`` to ``lon_max``, which may cross 180), with
    two grid steps around it; the whole field when the area misses it."""
    lat = np.asarray(da[lat_name].values, float)
    lon = np.asarray(da[lon_name].values, float)
    if area is None or lat.ndim != 1 or lon.ndim != 1 or lat.size < 2 or lon.size < 2:
        return da
    la0, la1, lo0, lo1 = (float(x) for x in area)
    pad_y = 2 * float(np.median(np.abs(np.diff(lat))))
    pad_x = 2 * float(np.median(np.abs(np.diff(lon))))
    iy = np.flatnonzero((lat >= la0 - pad_y) & (lat <= la1 + pad_y))
    width = (lo1 - lo0) % 360.0 + 2 * pad_x
    ix = (np.arange(lon.size) if width >= 360.0 else
          np.flatnonzero((lon - (lo0 - pad_x)) % 360.0 <= width))
    if iy.size < 2 or ix.size < 2:
        return da
    return da.isel({lat_name: iy, lon_name: ix})


def _to_grid(da, name, src, area=None):
    """An xarray DataArray (time/step, latitude, longitude) to a Grid (cropped to an area)."""
    lat_name = next((c for c in ("latitude", "lat") if c in da.coords), None)
    lon_name = next((c for c in ("longitude", "lon") if c in da.coords), None)
    if lat_name is None or lon_name is None:
        raise ForecastFileError("no latitude/longitude coordinates (a regular lat/lon grid is "
                                "needed)", source=src, field=name)
    da = _crop(da, lat_name, lon_name, area)
    tdims = [d for d in da.dims if d not in (lat_name, lon_name)]
    if "valid_time" in da.coords:
        vt = da["valid_time"]
    elif "time" in da.coords:
        vt = da["time"]
    else:
        raise ForecastFileError("no time coordinate", source=src, field=name)
    if len(tdims) > 1:
        if "time" in tdims and "step" in tdims:       # several runs: the latest
            da = da.isel(time=-1)
            vt = da["valid_time"]
            tdims = ["step"]
        else:
            raise ForecastFileError("unexpected dimensions", source=src, field=name,
                                    value=list(da.dims))
    if tdims:
        da = da.transpose(tdims[0], lat_name, lon_name)
        vals = np.asarray(da.values, float)
        times = np.asarray(vt.values).astype("datetime64[ns]").astype("int64") / 1e9
        times = np.atleast_1d(times)
    else:
        da = da.transpose(lat_name, lon_name)
        vals = np.asarray(da.values, float)[None]
        times = np.atleast_1d(np.asarray(vt.values).astype("datetime64[ns]").astype("int64") / 1e9)
    lat = np.asarray(da[lat_name].values, float)
    lon = np.asarray(da[lon_name].values, float)
    if lat.ndim != 1 or lon.ndim != 1:
        raise ForecastFileError("the grid is not a regular latitude/longitude grid", source=src,
                                field=name)
    if lat.size > 1 and lat[0] > lat[-1]:
        lat, vals = lat[::-1], vals[:, ::-1]
    if lon.size > 1 and not np.all(np.diff(lon) > 0):
        lon2 = (lon + 180.0) % 360.0 - 180.0      # a crop across 0 of a 0..360 grid
        o = np.argsort(lon2)
        if not np.all(np.diff(lon2[o]) > 0):
            raise ForecastFileError("the longitudes are not a regular grid", source=src,
                                    field=name)
        lon, vals = lon2[o], vals[:, :, o]
    order = np.argsort(times)
    fill = da.attrs.get("GRIB_missingValue")
    if fill is not None:
        vals = np.where(vals == float(fill), np.nan, vals)
    return Grid(vals[order], times[order], lat, lon, name, src)


def _read_grib(path, area=None):
    """Product variables of a GRIB file: {product name: (Grid, attrs)}, the centre, run time
    and a description of the variant."""

    src = str(path)
    try:
        import cfgrib  # noqa: F401
    except ImportError as exc:   # pragma: no cover - a dependency
        raise ForecastFileError(f"GRIB needs cfgrib and eccodes ({exc})", source=src) from None
    try:
        msgs = _scan_grib(path)
    except Exception as exc:  # noqa: BLE001 - any ecCodes failure is a bad file
        raise ForecastFileError(f"not a readable GRIB file ({type(exc).__name__}: {exc})",
                                source=src) from None
    if not msgs:
        raise ForecastFileError("no GRIB messages in the file", source=src)
    combos = []
    for m in msgs:
        sn = m["shortName"]
        if sn in ("unknown", "") and m.get("discipline") == 10 and m.get(
                "parameterCategory") == 0:
            sn = WMO_WAVE_NUMBERS.get(m["parameterNumber"], sn)
            filt = {"discipline": 10, "parameterCategory": 0,
                    "parameterNumber": m["parameterNumber"], "typeOfLevel": m["typeOfLevel"]}
        else:
            filt = {"shortName": m["shortName"], "typeOfLevel": m["typeOfLevel"]}
        key = (sn, m["typeOfLevel"])
        if key not in [c[0] for c in combos]:
            combos.append((key, filt))
    out, run, centre = {}, float("nan"), msgs[0]["centre"]
    runs, warnings_ = {}, []
    wanted = [(key, filt) for key, filt in combos if key[0] in FIELDS]

    def open_cube(filt, what):
        try:
            return xr.open_dataset(path, engine="cfgrib", backend_kwargs={
                "filter_by_keys": filt, **_index_kwargs(path)})
        except Exception as exc:  # noqa: BLE001 - any cfgrib failure is a bad file
            raise ForecastFileError(f"cfgrib could not open the hypercube "
                                    f"({type(exc).__name__}: {exc})", source=src,
                                    field=what) from None

    def take(ds, sn, tol):
        nonlocal run
        da = ds[sn] if sn in ds.data_vars else next(iter(ds.data_vars.values()))
        if "time" in ds.coords:
            rt = np.asarray(ds["time"].values).astype("datetime64[ns]").astype("int64") / 1e9
            run = float(np.max(rt)) if not np.isfinite(run) else max(run, float(np.max(rt)))
            runs[sn] = float(np.max(rt))
        if tol == "orderedSequenceData" and tol in da.dims:
            for lv in da[tol].values:
                k = int(lv)
                name = f"{sn}@seq{k}"
                out[name] = (_to_grid(da.sel({tol: lv}).drop_vars(tol), name, src, area), tol,
                             k)
        elif tol == "orderedSequenceData" and tol in da.coords:
            k = int(da[tol].values)
            name = f"{sn}@seq{k}"
            out[name] = (_to_grid(da.drop_vars(tol), name, src, area), tol, k)
        else:
            out[sn] = (_to_grid(da, sn, src, area), tol, None)

    # one hypercube per level type where it holds every field of that level type (cfgrib
    # skips a field whose steps differ from the others'); the fields it skipped, one by one
    named = [(k, f) for k, f in wanted if "shortName" in f]
    for tol in sorted({k[1] for k, _ in named}):
        group = [k[0] for k, _ in named if k[1] == tol]
        if len(group) < 2:
            continue
        quiet = logging.getLogger("cfgrib")    # its "skipping variable": read one by one below
        was = quiet.disabled
        quiet.disabled = True
        try:
            ds = open_cube({"typeOfLevel": tol}, tol)
        except ForecastFileError:         # not one hypercube: every field on its own below
            continue
        finally:
            quiet.disabled = was
        try:
            for sn in group:
                if sn in ds.data_vars:
                    take(ds, sn, tol)
        finally:
            ds.close()
    for (sn, tol), filt in wanted:
        if sn in out or f"{sn}@seq1" in out:
            continue
        ds = open_cube(filt, f"{sn} on {tol}")
        try:
            if not ds.data_vars:
                raise ForecastFileError("cfgrib found no variable for these messages",
                                        source=src, field=f"{sn} on {tol}")
            take(ds, sn, tol)
        finally:
            ds.close()
    if len(set(runs.values())) > 1:
        variant_runs = "; ".join(f"{k} run {format_time(v)}" for k, v in sorted(runs.items()))
        warnings_.append(f"{Path(src).name}: fields from different runs ({variant_runs})")
    eds = sorted({m["edition"] for m in msgs})
    variant = (f"{Path(src).name}: GRIB{'/'.join(map(str, eds))}, centre {centre}, "
               f"{len(msgs)} messages, {len(combos)} hypercubes ("
               + ", ".join(f"{sn}/{tol}" for (sn, tol), _ in combos) + ")")
    return out, centre, run, variant + "".join(f"; WARNING: {w}" for w in warnings_)


def _read_netcdf(path, area=None):

    src = str(path)
    try:
        ds = xr.open_dataset(path)
    except Exception as exc:  # noqa: BLE001 - any netCDF failure is a bad file
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
        raise ForecastFileError(f"not a readable GRIB or netCDF file ({type(exc).__name__}: "
                                f"{first})", source=src) from None
    out = {}
    for name, da in ds.data_vars.items():
        sn = str(da.attrs.get("standard_name", ""))
        key = CF_STANDARD_NAMES.get(sn)
        to_dir = sn in CF_TO_DIRECTION
        if to_dir:
            key = CF_TO_DIRECTION[sn]
        if key is None:
            low = name.lower()
            key = low if low in FIELDS else NCEP_ALIASES.get(low)
        if key is None:
            continue
        if key in out:
            raise ForecastFileError(f"two variables are the same field {key!r}", source=src,
                                    field=name)
        units = str(da.attrs.get("units", ""))
        g = _to_grid(da, name, src, area)
        role = FIELDS[key]
        if role.quantity == "dir" and units and units.lower() not in (
                "degree", "degrees", "deg", "degree_true", "degrees_true", "degrees true"):
            raise ForecastFileError("direction must be in degrees", source=src,
                                    field=f"{name}/units", value=units)
        if role.quantity in ("hs",) and units and units.lower() not in ("m", "meter", "metre",
                                                                         "meters", "metres"):
            raise ForecastFileError("height must be in metres", source=src,
                                    field=f"{name}/units", value=units)
        if role.quantity == "period" and units and units.lower() not in ("s", "second",
                                                                          "seconds", "sec"):
            raise ForecastFileError("period must be in seconds", source=src,
                                    field=f"{name}/units", value=units)
        if to_dir:
            g.values = (g.values + 180.0) % 360.0
        out[key] = (g, "surface", None)
    centre = str(ds.attrs.get("institution", ds.attrs.get("centre", "unknown")))
    run = float("nan")
    for k in ("forecast_reference_time", "run_time"):
        v = ds.coords.get(k, ds.data_vars.get(k)) if k in ds.variables else None
        txt = ds.attrs.get(k)
        if v is not None:
            run = float(np.asarray(v.values).astype("datetime64[ns]").astype("int64").max() / 1e9)
            break
        if txt:
            run = parse_time(txt, source=src, field=k)
            break
    variant = (f"{Path(src).name}: netCDF, {centre}, fields "
               + ", ".join(sorted(out)) if out else f"{Path(src).name}: netCDF, no wave fields")
    ds.close()
    return out, centre, run, variant


def _is_grib(path):
    with open(path, "rb") as f:
        head = f.read(4)
    return head == b"GRIB"


def read_forecasts(paths: Sequence[str | os.PathLike],
                   area: tuple[float, float, float, float] | None = None) -> Forecast:
    """Read and merge forecast files (GRIB 1/2 or CF netCDF) into one :class:`Forecast`.

    ``area`` = ``(lat_min, lat_max, lon_min, lon_max)`` [deg] keeps only the part of each field
    over it (:func:`polarguide.voyage.route.route_area`): a global forecast is not held whole.

    Files may hold different variables or different times of the same variables (one file per
    forecast step): fields of one name are joined along time (a time in two files: the later
    file's). NCEP WAVEWATCH III swell at ``orderedSequenceData`` levels 1 and 2 becomes
    ``swell1`` and ``swell2``.

    Raises
    ------
    ForecastFileError
        Missing or unreadable files, no wave fields, a system with a height but no direction or
        period, fields of one name on different grids. The message names the file and field.
    """
    paths = [Path(p) for p in (paths if isinstance(paths, (list, tuple)) else [paths])]
    if not paths:
        raise ForecastFileError("no forecast file given", field="--forecast")
    fields, centres, runs, variants, notes_in = {}, [], [], [], []
    for p in paths:
        if not p.exists():
            raise ForecastFileError("forecast file not found", source=str(p))
        try:
            grib = _is_grib(p)
        except OSError as exc:
            raise ForecastFileError(f"cannot read the file ({exc.strerror})",
                                    source=str(p)) from None
        out, centre, run, variant = (_read_grib if grib else _read_netcdf)(p, area)
        centres.append(centre)
        runs.append(run)
        variants.append(variant)
        if "; WARNING: " in variant:
            notes_in.append(variant.split("; WARNING: ", 1)[1])
        for name, (g, tol, lv) in out.items():
            if name in fields:
                old = fields[name][0]
                if (old.lat_deg.shape != g.lat_deg.shape or old.lon_deg.shape != g.lon_deg.shape
                        or not np.allclose(old.lat_deg, g.lat_deg)
                        or not np.allclose(old.lon_deg, g.lon_deg)):
                    raise ForecastFileError("the same field on another grid than in "
                                            f"{Path(old.source).name}", source=str(p), field=name)
                keep = ~np.isin(old.time_s, g.time_s)
                t = np.concatenate([old.time_s[keep], g.time_s])
                v = np.concatenate([old.values[keep], g.values])
                o = np.argsort(t)
                g = Grid(v[o], t[o], g.lat_deg, g.lon_deg, name, old.source)
            fields[name] = (g, tol, lv)
    systems, notes = {}, list(notes_in)
    by_system = {}
    for name, (g, tol, lv) in fields.items():
        base = name.split("@")[0]
        role = FIELDS[base]
        system = role.system
        if lv is not None:
            system = f"swell{lv}"
            if base not in ("shts", "swdir", "mpts"):
                continue
        by_system.setdefault(system, {}).setdefault(role.quantity, []).append((role, name, g))
    for system in SYSTEMS:
        q = by_system.get(system)
        if not q:
            continue
        missing = [k for k in ("hs", "dir", "period") if k not in q]
        if missing:
            have = ", ".join(n for v in q.values() for _, n, _ in v)
            raise ForecastFileError(f"{SYSTEM_NAMES[system]} has no {' or '.join(missing)} "
                                    f"field (it has {have})",
                                    source=", ".join(str(p) for p in paths), field=system)
        per = min(q["period"], key=lambda x: x[0].rank)
        role, pname, pg = per
        alts = role.alternatives
        systems[system] = SystemField(system, q["hs"][0][2], q["dir"][0][2], pg, role.kind,
                                      alts, role.note, (q["hs"][0][1], q["dir"][0][1], pname))
        if role.note:
            notes.append(f"{SYSTEM_NAMES[system]} period {pname}: {role.note}")
    if not systems:
        raise ForecastFileError("no wave fields found (height, direction and period of a wave "
                                "system)", source=", ".join(str(p) for p in paths))
    known = [c for c in centres if c and c != "unknown"]
    fin = [r for r in runs if np.isfinite(r)]
    return Forecast(systems, centre=(known[0] if known else "unknown"),
                    run_time_s=(max(fin) if fin else float("nan")),
                    sources=[str(p) for p in paths], variants=variants, notes=notes)


def read_forecast(path: str | os.PathLike,
                  area: tuple[float, float, float, float] | None = None) -> Forecast:
    """One forecast file (:func:`read_forecasts`)."""
    return read_forecasts([path], area)
