"""Writing an imported hull as a ship file, and the checks the hull importers share.

``polarguide ship import-grid`` (:mod:`polarguide.ship.gridimport`) and ``import-mesh``
(:mod:`polarguide.ship.meshimport`) read different geometry and end alike: the same options are
checked (:func:`check_name`, :func:`check_n_stations`, :func:`finite`,
:func:`loading_options`), the hull's x extent is held to the stations' overhang limits
(:func:`check_x_span`), the cut sections give the breadth (:func:`section_breadth`), and
:func:`write_ship_files` writes ``NAME_offsets.csv`` and ``NAME.toml`` atomically: into a
temporary folder beside them, validated there, then moved into place with ``os.replace``.
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from polarguide.errors import InputError, ShipFileError
from polarguide.ship.model import SCHEMA_VERSION, STATION_OVERHANG_FRACTION, load_ship, \
    read_offsets

__all__ = ["check_name", "check_n_stations", "check_x_span", "finite", "loading_options",
           "section_breadth", "write_ship_files"]

_NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")


def finite(v: Any, field: str, positive: bool = True, allow_none: bool = False) -> float | None:
    """``v`` as a float, or None for None when ``allow_none``.

    Raises
    ------
    polarguide.errors.InputError
        ``v`` is not a finite number (a positive one unless ``positive`` is False), naming
        ``field`` and the value.
    """
    if v is None and allow_none:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) \
            or (positive and v <= 0):
        raise InputError(f"must be a finite{' positive' if positive else ''} number",
                         field=field, value=v)
    return float(v)


def check_name(name: Any) -> str:
    """The ship's name, which becomes the file stem: letters, digits, ``.``, ``_``, ``-``."""
    if not isinstance(name, str) or not _NAME_RE.match(name):
        raise InputError("name must be letters, digits, '.', '_' or '-' (it becomes the file "
                         "name)", field="--name", value=name)
    return name


def check_n_stations(n_stations: Any) -> int:
    """The number of stations to cut: an integer in 5..1000."""
    if isinstance(n_stations, bool) or not isinstance(n_stations, int) or \
            not 5 <= n_stations <= 1000:
        raise InputError("must be an integer in 5..1000", field="--stations", value=n_stations)
    return n_stations


def loading_options(loading_name: str, draft_m: float | None, kg_m: float | None,
                    kxx_m: float | None, trim_m: float) -> dict[str, Any] | None:
    """One ``[[loading]]`` from the importer's options, or None when none of them is given.

    Parameters
    ----------
    loading_name : str
        Name of the loading.
    draft_m, kg_m, kxx_m : float or None
        Draft at midship, KG and roll radius of gyration: all three or none. [m]
    trim_m : float
        Trim, by the stern positive. [m]

    Returns
    -------
    dict or None
        ``name``, ``draft_m``, ``trim_m``, ``kg_m``, ``kxx_m`` for :func:`write_ship_files`.

    Raises
    ------
    polarguide.errors.InputError
        One or two of draft, KG and kxx only, or a value that is not a finite positive number
        (trim: not finite).
    """
    given = {"--draft": draft_m, "--kg": kg_m, "--kxx": kxx_m}
    if all(v is None for v in given.values()):
        return None
    missing = [k for k, v in given.items() if v is None]
    if missing:
        raise InputError(f"a loading needs --draft, --kg and --kxx together; missing "
                         f"{', '.join(missing)}", field=missing[0], value=None)
    draft_m, kg_m, kxx_m = (finite(v, k) for k, v in given.items())
    trim_m = finite(trim_m, "--trim", positive=False)
    return dict(name=loading_name, draft_m=draft_m, trim_m=trim_m, kg_m=kg_m, kxx_m=kxx_m)


def check_x_span(x_lo: float, x_hi: float, lpp_m: float, *, what: str, frame: str, hint: str,
                 source: str) -> None:
    """Refuse a hull reaching further aft of the AP or forward of the FP than the stations may.

    Parameters
    ----------
    x_lo, x_hi : float
        The hull's x extent in ship axes, from the AP. [m]
    lpp_m : float
        Length between perpendiculars. [m]
    what, frame, hint : str
        The input named in the message (``"grid"``), where its x is measured (``"in ship
        axes"``) and the options to check.
    source : str
        The input file(s), named in the error.

    Raises
    ------
    polarguide.errors.InputError
        ``x_lo`` or ``x_hi`` beyond :data:`polarguide.ship.model.STATION_OVERHANG_FRACTION` of
        Lpp outside the perpendiculars.
    """
    lim_lo, lim_hi = -STATION_OVERHANG_FRACTION * lpp_m, (1 + STATION_OVERHANG_FRACTION) * lpp_m
    if x_lo < lim_lo - 1e-6 or x_hi > lim_hi + 1e-6:
        raise InputError(f"the {what} spans x = {x_lo:.2f}..{x_hi:.2f} m {frame}, beyond "
                         f"{lim_lo:.2f}..{lim_hi:.2f} m (Lpp {lpp_m:g} m plus "
                         f"{STATION_OVERHANG_FRACTION:.0%} overhang): check {hint}",
                         source=source, field="x", value=(round(x_lo, 3), round(x_hi, 3)))


def section_breadth(stations: Sequence[tuple[float, ArrayLike, ArrayLike]], *, what: str,
                    hint: str = "", source: str) -> float:
    """Moulded breadth of the cut sections: twice the largest half-breadth, rounded up to
    0.1 mm. [m]

    Raises
    ------
    polarguide.errors.InputError
        Fewer than three stations, or no breadth (``what`` names the input, ``hint`` is added
        to the second message).
    """
    if len(stations) < 3:
        raise InputError(f"the {what} yields fewer than three stations", source=source)
    breadth = 2.0 * max(float(np.max(s[1])) for s in stations)
    if breadth <= 0:
        raise InputError(f"the {what} has no breadth (all y = 0){hint}", source=source,
                         field="y", value=0)
    return math.ceil(breadth * 1e4) / 1e4


def _toml_str(s: str) -> str:
    return json.dumps(s, ensure_ascii=False)


def _fmt(v: float, nd: int = 4) -> str:
    s = f"{v:.{nd}f}".rstrip("0")
    return s + "0" if s.endswith(".") else s


def write_ship_files(out_dir: str | os.PathLike, name: str,
                     stations: Sequence[tuple[float, ArrayLike, ArrayLike]], *, tool: str,
                     description: str, lpp_m: float,
                     breadth_m: float, deck_m: float, service_speed_kn: float | None,
                     loading: dict | None, overwrite: bool, source: str) -> Path:
    """Write a ship TOML and its offsets CSV atomically (shared by the hull importers).

    Both files are written into a temporary folder in ``out_dir`` and validated there with
    :func:`polarguide.ship.model.load_ship` (a file without speed or loading, which does not
    load yet: its offsets with :func:`polarguide.ship.model.read_offsets`), then moved into
    place with ``os.replace``.

    Parameters
    ----------
    out_dir : path-like
        Folder for ``NAME.toml`` and ``NAME_offsets.csv``.
    stations : sequence of (x, y, z)
        Station position [m] and its half-breadth and height points [m].
    tool : str
        The command that wrote the files (named in the file's header).
    loading : dict or None
        ``name``, ``draft_m``, ``trim_m``, ``kg_m``, ``kxx_m`` of one loading, or None for a
        commented template.
    """
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"cannot create the output folder ({exc.strerror})", field="--out",
                         value=str(out)) from None
    toml_path = out / f"{name}.toml"
    csv_name = f"{name}_offsets.csv"
    if toml_path.exists() and not overwrite:
        raise InputError("exists already (use --force to replace it)", source=str(toml_path))
    csv_lines = ["x,y,z"]
    for xs, y, z in stations:
        xt = f"{xs:.4f}"
        csv_lines.extend(f"{xt},{yy:.5f},{zz:.5f}" for yy, zz in zip(y, z))
    t = [f"# Ship file written by `polarguide ship {tool}`; edit the particulars and",
         "# loadings as needed (see docs/reference/interfaces.md, section 2).",
         f"schema_version = {SCHEMA_VERSION}", "", "[ship]",
         f"name = {_toml_str(name)}", f"description = {_toml_str(description)}",
         f"lpp_m = {_fmt(lpp_m)}", f"breadth_m = {_fmt(breadth_m)}", f"depth_m = {_fmt(deck_m)}"]
    t.append(f"service_speed_kn = {_fmt(service_speed_kn)}" if service_speed_kn is not None
             else "# service_speed_kn = ...   # required: fill in before use")
    t += ["", "[hull]", f"offsets = {_toml_str(csv_name)}", ""]
    if loading is not None:
        ld = loading
        t += ["[[loading]]", f"name = {_toml_str(ld['name'])}", f"draft_m = {_fmt(ld['draft_m'])}",
              f"trim_m = {_fmt(ld['trim_m'])}", f"kg_m = {_fmt(ld['kg_m'])}",
              f"kxx_m = {_fmt(ld['kxx_m'])}", ""]
    else:
        t += ["# [[loading]]   # at least one is required; for example", '# name = "design"',
              "# draft_m = ...", "# kg_m = ...", "# kxx_m = ...", ""]
    tmp = Path(tempfile.mkdtemp(prefix=f".{name}-import-", dir=out))
    try:
        (tmp / csv_name).write_text("\n".join(csv_lines) + "\n", encoding="utf-8")
        (tmp / toml_path.name).write_text("\n".join(t), encoding="utf-8")
        try:
            if loading is not None and service_speed_kn is not None:
                load_ship(tmp / toml_path.name)
            else:
                read_offsets(tmp / csv_name, lpp_m, deck_m, breadth_m)
        except ShipFileError as exc:
            raise InputError(f"the imported ship does not validate: {exc}",
                             source=source) from None
        os.replace(tmp / csv_name, out / csv_name)
        os.replace(tmp / toml_path.name, toml_path)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return toml_path
