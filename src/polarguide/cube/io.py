"""The cube's schema (interfaces section 4), CF attributes, atomic writing and checked opening.

A cube is an xarray Dataset of maximum roll statistics over
``loading x gm_m x hs_m x tp_s x speed_kn x heading_deg`` stored as compressed netCDF4.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import xarray as xr

from polarguide.errors import CubeFileError
from polarguide.ship.model import data_dir

DIMS = ("loading", "gm_m", "hs_m", "tp_s", "speed_kn", "heading_deg")

COORD_ATTRS = {
    "loading": {"long_name": "loading condition (name in the ship file)"},
    "gm_m": {"units": "m", "long_name": "metacentric height GM (free-surface corrected), "
                                         "varied by moving KG"},
    "hs_m": {"units": "m", "long_name": "significant wave height",
             "standard_name": "sea_surface_wave_significant_height"},
    "tp_s": {"units": "s", "long_name": "spectral peak period",
             "standard_name": "sea_surface_wave_period_at_variance_spectral_density_maximum"},
    "speed_kn": {"units": "knot", "long_name": "ship speed through the water"},
    "heading_deg": {"units": "degree", "long_name": "wave heading: angle between the ship's "
                    "course and the direction the waves travel (0 = following, 180 = head seas)"},
    "threshold_deg": {"units": "degree", "long_name": "roll angle threshold"},
}

VARIABLE_ATTRS = {
    "max_roll_deg": {"units": "degree", "long_name": "maximum roll angle, mean over realisations "
                     "of each realisation's maximum |roll|", "cell_methods": "time: maximum"},
    "max_roll_q90_deg": {"units": "degree", "long_name": "maximum roll angle, 90 % quantile over "
                         "realisations", "cell_methods": "time: maximum"},
    "p_exceed": {"units": "1", "long_name": "fraction of realisations whose maximum roll exceeds "
                 "the threshold"},
    "p_capsize": {"units": "1", "long_name": "fraction of realisations that capsized (roll past "
                  "the angle of vanishing stability)"},
    "encounter_period_s": {"units": "s", "long_name": "encounter period of the spectral peak "
                           "wave (deep water)"},
    "natural_roll_period_s": {"units": "s", "long_name": "natural roll period in calm water "
                              "(with added inertia)"},
}

REQUIRED_VARS = ("max_roll_deg", "p_exceed", "p_capsize", "natural_roll_period_s",
                 "encounter_period_s")

ENCODING = {"zlib": True, "complevel": 4, "shuffle": True}


def encoding_for(ds: xr.Dataset) -> dict[str, dict]:
    """netCDF4 encoding: compressed float32 for data variables."""
    enc = {}
    for name, var in ds.data_vars.items():
        if np.issubdtype(var.dtype, np.floating):
            enc[name] = {**ENCODING, "dtype": "float32"}
    return enc


def write_atomic_netcdf(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Write a Dataset to netCDF4 under a temporary name in the same folder, then rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".part")
    os.close(fd)
    try:
        ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4", encoding=encoding_for(ds))
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; a cube is meant to be shared
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


def resolve_cube_path(path_or_name: str | os.PathLike) -> Path:
    """A cube file path, or the name of a cube shipped under ``data/cubes/`` (``demo``)."""

    p = Path(path_or_name)
    if p.exists():
        return p
    for cand in (data_dir() / "cubes" / f"{path_or_name}.nc", data_dir() / "cubes" / str(p)):
        if cand.exists():
            return cand
    raise CubeFileError("cube file not found (and no shipped cube of that name)",
                        source=str(path_or_name))


def open_cube(path_or_name: str | os.PathLike) -> xr.Dataset:
    """Open and check a cube: readable netCDF, the schema's dimensions and variables.

    Returns
    -------
    xarray.Dataset
        Loaded into memory (the cube is small); ``attrs["source_path"]`` holds the path.

    Raises
    ------
    polarguide.errors.CubeFileError
        Missing or corrupt file, or a file that is not a polarguide cube.
    """

    path = resolve_cube_path(path_or_name)
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            ds = ds.load()
    except Exception as exc:  # netCDF4 raises OSError, ValueError, RuntimeError... on corruption
        raise CubeFileError(f"not a readable netCDF file ({type(exc).__name__}: {exc})",
                            source=str(path)) from None
    for d in DIMS:
        if d not in ds.dims:
            raise CubeFileError("not a polarguide cube: missing dimension", source=str(path),
                                field=d)
    for v in REQUIRED_VARS:
        if v not in ds.data_vars:
            raise CubeFileError("not a polarguide cube: missing variable", source=str(path),
                                field=v)
    for d in DIMS[1:]:
        vals = ds[d].values
        if vals.size > 1 and not np.all(np.diff(vals) > 0):
            raise CubeFileError("coordinate must be strictly increasing", source=str(path),
                                field=d, value=vals.tolist())
    ds.attrs["source_path"] = str(path)
    return ds


# ----------------------------------------------------------------------------------------------
# the method in words, from the cube's own attributes

MODEL_WORDS = {
    "1dof": "roll alone (one degree of freedom) simulated with the restoring moment varying in "
            "the waves as in the damped Mathieu equation",
    "1.5dof": "roll simulated in the time domain on righting levers computed from the hull lines "
              "on Grim's effective wave, heave and pitch balanced quasi-statically",
    "3dof": "coupled heave, roll and pitch simulated in the time domain",
    "hp": "roll simulated in the time domain on righting levers computed from the hull lines at "
          "the hull's position relative to the passing waves, heave and pitch following the "
          "waves dynamically (linear response with BEM added mass and damping)",
}
"""What each roll model of a cube's ``model`` attribute does, in words for the master."""


def _attr_number(attrs, key):
    v = attrs.get(key)
    try:
        v = float(v)
    except (TypeError, ValueError):
        return None
    return v if np.isfinite(v) else None


def _hours(seconds):
    h = seconds / 3600.0
    return f"{h:g} h" if abs(h - round(h, 2)) < 1e-9 and h >= 0.5 else f"{seconds:g} s"


def describe_cube(ds: xr.Dataset) -> str:
    """The method that made a cube, in words, from the cube's own attributes only.

    The printed manual's cover, the sheets, the dashboard header and ``polarguide cube info``
    all print this text, so that they say the same and say only what the cube records: the roll
    model, the seas (spectrum, long- or short-crested and the spreading), how many independent
    realisations per cell (fixed or adaptive), the exposure and the warm-up of each, the time
    step and the random seed. An attribute the cube lacks is named as not recorded, never
    guessed.

    Parameters
    ----------
    ds : xarray.Dataset
        A cube as returned by :func:`open_cube`.

    Returns
    -------
    str
        One paragraph, ending with a full stop.
    """
    a = ds.attrs
    model = str(a.get("model", "")).strip()
    if model:
        words = MODEL_WORDS.get(model, f"the roll model '{model}'")
        model_txt = f"Model {model}: {words}."
    else:
        model_txt = "Roll model not recorded in the cube."

    spectrum = str(a.get("spectrum", "")).strip()
    gamma = _attr_number(a, "gamma")
    if spectrum.lower() == "jonswap":
        spec_txt = "JONSWAP spectrum" + (f", peak enhancement {gamma:g}" if gamma else "")
    elif spectrum:
        spec_txt = f"{spectrum} spectrum"
    else:
        spec_txt = "spectrum not recorded"
    spreading = str(a.get("spreading", "")).strip()
    s = _attr_number(a, "spreading_s")
    if spreading == "long-crested" or (s is not None and s < 0):
        sea_txt = f"irregular, long-crested ({spec_txt})"
    elif s is not None and s > 0:
        sea_txt = (f"irregular, short-crested ({spec_txt}, cos-2s directional spreading about "
                   f"the mean direction with s = {s:g})")
    elif "exposure_s" not in a:
        # cubes made before directional spreading existed were long-crested
        sea_txt = f"irregular, long-crested ({spec_txt})"
    else:
        sea_txt = f"irregular ({spec_txt}; directional spreading not recorded)"

    exposure = _attr_number(a, "exposure_s")
    warmup = _attr_number(a, "warmup_s")
    r_min = _attr_number(a, "realizations_min")
    r_max = _attr_number(a, "realizations_max")
    total = _attr_number(a, "realizations_total")
    if r_min is not None and r_max is not None and r_max > r_min:
        n_txt = (f"{r_min:g} to {r_max:g} independent realisations per cell (adaptive: more "
                 f"where the verdict was still unclear")
        n_txt += f"; {total:,.0f} in all)" if total else ")"
    else:
        n = r_max if r_max is not None else _attr_number(a, "realizations")
        n_txt = (f"{n:g} independent realisation{'' if n == 1 else 's'} per cell"
                 if n is not None else "a number of realisations not recorded")
    if exposure is not None:
        run_txt = (f"each a {_hours(exposure)} exposure after a {warmup:g} s warm-up that is "
                   f"discarded" if warmup is not None else f"each a {_hours(exposure)} exposure")
    else:
        dur = _attr_number(a, "duration_s")
        run_txt = (f"each {dur:g} s long" if dur is not None else "of a duration not recorded")
    dt = _attr_number(a, "dt_s")
    seed = a.get("seed")
    tail = []
    if dt is not None:
        tail.append(f"time step {dt:g} s")
    if seed is not None:
        tail.append(f"random seed {seed}")
    text = (f"{model_txt} Seas: {sea_txt}. Runs: {n_txt}, {run_txt}"
            + (f"; {', '.join(tail)}" if tail else "") + ".")
    stat = ds["max_roll_deg"].attrs.get("statistic") if "max_roll_deg" in ds else None
    if stat:
        text += f" Maximum roll shown: the {str(stat).rstrip('.')}."
    return text


def cube_ship_reference(attrs: Mapping) -> str | None:
    """The ship a cube was built for, as a ship file path or a shipped ship's name.

    Cubes store the ship without the building machine's absolute paths: a shipped ship by its
    name (``ship_key``), another ship by its path relative to the cube's folder
    (``ship_path``). Older cubes may hold an absolute ``ship_path``; it is used if it exists.

    Parameters
    ----------
    attrs : dict
        The cube's attributes (``source_path`` is where :func:`open_cube` read it).

    Returns
    -------
    str or None
        Something :func:`polarguide.ship.model.load_ship` accepts, or None when the ship file
        cannot be found.
    """

    key = str(attrs.get("ship_key") or "")
    if key and (data_dir() / "ships" / key).is_dir():
        return key
    p = attrs.get("ship_path")
    if not p:
        return None
    p = Path(str(p))
    if not p.is_absolute() and attrs.get("source_path"):
        p = Path(str(attrs["source_path"])).resolve().parent / p
    return str(p) if p.exists() else None


def portable_provenance(ship_path: str | os.PathLike, ship_key: str,
                        grid_source: str | os.PathLike, cube_path: str | os.PathLike) -> dict:
    """``ship_path`` and the history's command line without absolute paths of this machine.

    Parameters
    ----------
    ship_path : path-like
        The ship file the cube was built from.
    ship_key : str
        The shipped ship's name, or "" for another ship.
    grid_source : path-like
        The grid file as named on the command line.
    cube_path : path-like
        Where the cube is written.

    Returns
    -------
    dict
        ``ship_path`` (the ship's name, or its path relative to the cube's folder) and
        ``history_command`` (``polarguide cube build SHIP --grid GRID``).
    """
    folder = Path(cube_path).resolve().parent

    def rel(p):
        p = Path(str(p))
        if not p.is_absolute():
            return p.as_posix()
        try:
            return Path(os.path.relpath(p.resolve(), folder)).as_posix()
        except ValueError:  # another drive
            return p.name
    ship_ref = ship_key or rel(ship_path)
    return {"ship_path": ship_ref,
            "history_command": f"polarguide cube build {ship_ref} --grid {rel(grid_source)}"}
