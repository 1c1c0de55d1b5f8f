"""The cube's schema (interfaces section 4), CF attributes, atomic writing and checked opening.

A cube is an xarray Dataset of maximum roll statistics over
``loading x gm_m x hs_m x tp_s x speed_kn x heading_deg`` stored as compressed netCDF4.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np

from polarguide.errors import CubeFileError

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


def encoding_for(ds):
    """netCDF4 encoding: compressed float32 for data variables."""
    enc = {}
    for name, var in ds.data_vars.items():
        if np.issubdtype(var.dtype, np.floating):
            enc[name] = {**ENCODING, "dtype": "float32"}
    return enc


def write_atomic_netcdf(ds, path) -> Path:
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


def resolve_cube_path(path_or_name) -> Path:
    """A cube file path, or the name of a cube shipped under ``data/cubes/`` (``demo``)."""
    from polarguide.ship.model import data_dir

    p = Path(path_or_name)
    if p.exists():
        return p
    for cand in (data_dir() / "cubes" / f"{path_or_name}.nc", data_dir() / "cubes" / str(p)):
        if cand.exists():
            return cand
    raise CubeFileError("cube file not found (and no shipped cube of that name)",
                        source=str(path_or_name))


def open_cube(path_or_name):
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
    import xarray as xr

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
