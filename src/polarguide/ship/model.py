"""Ship files: TOML particulars and loadings plus an offsets CSV, strictly validated.

A typo in a key, a missing field, NaN, a negative or impossible value, a station outside the hull's
extent, points out of order or a bad CSV row each raise one :class:`~polarguide.errors.ShipFileError`
that names the file, the key or line, and the value.
"""

from __future__ import annotations

import csv
import hashlib
import math
import os
import tomllib
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from polarguide.errors import ShipFileError, StabilityWarning
from polarguide.ship.hull import Hull

SCHEMA_VERSION = 1

STATION_OVERHANG_FRACTION = 0.05
"""Stations may lie this fraction of Lpp aft of the AP or forward of the FP (transom overhang, bulb).
Stations further out are an error: they almost always mean a unit or origin mistake."""


def data_dir() -> Path:
    """Directory holding the shipped ships, grids, cubes and tables.

    ``$POLARGUIDE_DATA`` if set, else the repository's ``data/`` next to ``src/``.
    """
    env = os.environ.get("POLARGUIDE_DATA")
    if env:
        return Path(env)
    return Path(__file__).resolve().parents[3] / "data"


@dataclass(frozen=True)
class Loading:
    """One loading condition of a ship file (lengths in m, mass in t).

    Exactly one of ``draft_m`` / ``displacement_t`` and one of ``kg_m`` / ``gm_m`` is set.
    """

    name: str
    draft_m: float | None
    displacement_t: float | None
    trim_m: float
    kg_m: float | None
    gm_m: float | None
    free_surface_correction_m: float
    kxx_m: float
    kyy_m: float | None = None
    max_roll_deg: float | None = None
    """Roll limit of this loading (e.g. the cargo-securing manual's lashing limit): its default
    danger angle. [deg]"""


@dataclass(frozen=True)
class Appendages:
    """Bilge keels (each side)."""

    bilge_keel_length_m: float
    bilge_keel_breadth_m: float

    @property
    def bilge_keel_area_total_m2(self) -> float:
        """Projected area of both bilge keels. [m²]"""
        return 2.0 * self.bilge_keel_length_m * self.bilge_keel_breadth_m


@dataclass(frozen=True)
class Damping:
    """Roll damping given in the ship file: ``zeta`` or the coefficients ``b1, b2, b3``."""

    zeta: float | None = None
    b1_nms: float | None = None
    b2_nms2: float | None = None
    b3_nms3: float | None = None


@dataclass(frozen=True)
class Ship:
    """A validated ship: particulars, hull sections and loadings (SI lengths, t, kn at the edge)."""

    name: str
    lpp_m: float
    breadth_m: float
    depth_m: float
    service_speed_kn: float
    hull: Hull
    loadings: tuple[Loading, ...]
    appendages: Appendages | None = None
    damping: Damping | None = None
    sharp_bilge: bool = False
    density_t_m3: float = 1.025
    path: Path | None = None
    sha256: str = ""
    description: str = ""
    minimum_speed_kn: float = 0.0

    def loading(self, name: str) -> Loading:
        """The loading called ``name``; InputError naming the known loadings otherwise."""
        for ld in self.loadings:
            if ld.name == name:
                return ld
        known = ", ".join(repr(ld.name) for ld in self.loadings)
        raise ShipFileError(f"unknown loading {name!r}; the ship has {known}",
                            source=str(self.path or self.name), field="loading", value=name)


# ----------------------------------------------------------------------------------------------
# key tables: name -> (required, kind); kind in {"str", "pos", "nonneg", "real", "bool", "int"}
_SHIP_KEYS = {
    "name": (True, "str"), "lpp_m": (True, "pos"), "breadth_m": (True, "pos"),
    "depth_m": (True, "pos"), "service_speed_kn": (True, "pos"), "description": (False, "str"),
    "sharp_bilge": (False, "bool"), "water_density_t_m3": (False, "pos"),
    "minimum_speed_kn": (False, "nonneg"),
}
_HULL_KEYS = {"offsets": (True, "str")}
_APPENDAGE_KEYS = {"bilge_keel_length_m": (True, "nonneg"), "bilge_keel_breadth_m": (True, "nonneg")}
_DAMPING_KEYS = {"zeta": (False, "pos"), "b1_nms": (False, "nonneg"), "b2_nms2": (False, "nonneg"),
                 "b3_nms3": (False, "nonneg")}
_LOADING_KEYS = {
    "name": (True, "str"), "draft_m": (False, "pos"), "displacement_t": (False, "pos"),
    "trim_m": (False, "real"), "kg_m": (False, "pos"), "gm_m": (False, "real"),
    "free_surface_correction_m": (False, "nonneg"), "kxx_m": (True, "pos"), "kyy_m": (False, "pos"),
    "max_roll_deg": (False, "pos"),
}
_TOP_KEYS = {"schema_version", "ship", "hull", "appendages", "damping", "loading"}


def _check_table(table, keys, src, where):
    if not isinstance(table, dict):
        raise ShipFileError("must be a table", source=src, field=where, value=table)
    for k in table:
        if k not in keys:
            raise ShipFileError(f"unknown key (allowed: {', '.join(sorted(keys))})",
                                source=src, field=f"{where}.{k}", value=table[k])
    out = {}
    for k, (required, kind) in keys.items():
        if k not in table:
            if required:
                raise ShipFileError("missing required key", source=src, field=f"{where}.{k}",
                                    value=None)
            continue
        out[k] = _check_value(table[k], kind, src, f"{where}.{k}")
    return out


def _check_value(v, kind, src, where):
    if kind == "str":
        if not isinstance(v, str) or not v.strip():
            raise ShipFileError(f"must be a non-empty string, got {v!r}", source=src, field=where,
                                value=v)
        return v
    if kind == "bool":
        if not isinstance(v, bool):
            raise ShipFileError(f"must be true or false, got {v!r}", source=src, field=where,
                                value=v)
        return v
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ShipFileError(f"must be a number, got {v!r}", source=src, field=where, value=v)
    v = float(v)
    if not math.isfinite(v):
        raise ShipFileError(f"must be finite, got {v!r}", source=src, field=where, value=v)
    if kind == "pos" and v <= 0:
        raise ShipFileError(f"must be > 0, got {v!r}", source=src, field=where, value=v)
    if kind == "nonneg" and v < 0:
        raise ShipFileError(f"must be >= 0, got {v!r}", source=src, field=where, value=v)
    return v


def resolve_ship_path(path_or_name: str | os.PathLike) -> Path:
    """Path of a ship TOML, or of a shipped ship ``data/ships/NAME/``."""
    p = Path(path_or_name)
    if p.suffix.lower() == ".toml" or p.exists():
        if p.is_dir():
            cands = sorted(p.glob("*.toml"))
            if len(cands) == 1:
                return cands[0]
            raise ShipFileError("folder holds no single ship .toml", source=str(p))
        if not p.exists():
            raise ShipFileError("ship file not found", source=str(p))
        return p
    shipped = data_dir() / "ships" / str(path_or_name)
    if shipped.is_dir():
        for cand in (shipped / f"{path_or_name}.toml", shipped / "ship.toml"):
            if cand.exists():
                return cand
    known = sorted(d.name for d in (data_dir() / "ships").glob("*") if d.is_dir()) \
        if (data_dir() / "ships").is_dir() else []
    raise ShipFileError(f"no ship file and no shipped ship of that name (shipped: {', '.join(known)})",
                        source=str(path_or_name))


def load_ship(path_or_name: str | os.PathLike) -> Ship:
    """Load and validate a ship file.

    Parameters
    ----------
    path_or_name : str or os.PathLike
        Path of a ship TOML file, or the name of a ship shipped under ``data/ships/`` (``"demo"``).

    Returns
    -------
    Ship
        The validated ship with its hull sections and loadings.

    Raises
    ------
    polarguide.errors.ShipFileError
        Naming the file, key or line and the value at fault.
    """
    path = resolve_ship_path(path_or_name)
    src = str(path)
    raw = path.read_bytes()
    try:
        doc = tomllib.loads(raw.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ShipFileError(f"not valid TOML ({exc})", source=src) from None
    for k in doc:
        if k not in _TOP_KEYS:
            raise ShipFileError(f"unknown top-level key (allowed: {', '.join(sorted(_TOP_KEYS))})",
                                source=src, field=k, value=doc[k])
    sv = doc.get("schema_version")
    if sv != SCHEMA_VERSION:
        raise ShipFileError(f"must be {SCHEMA_VERSION}, got {sv!r}", source=src,
                            field="schema_version", value=sv)
    if "ship" not in doc:
        raise ShipFileError("missing table [ship]", source=src, field="ship")
    s = _check_table(doc["ship"], _SHIP_KEYS, src, "ship")
    if "hull" not in doc:
        raise ShipFileError("missing table [hull]", source=src, field="hull")
    h = _check_table(doc["hull"], _HULL_KEYS, src, "hull")
    app = None
    if "appendages" in doc:
        a = _check_table(doc["appendages"], _APPENDAGE_KEYS, src, "appendages")
        if a["bilge_keel_length_m"] > s["lpp_m"]:
            raise ShipFileError(f"bilge keel longer than Lpp ({s['lpp_m']} m)", source=src,
                                field="appendages.bilge_keel_length_m",
                                value=a["bilge_keel_length_m"])
        if a["bilge_keel_breadth_m"] > 0.25 * s["breadth_m"]:
            raise ShipFileError("bilge keel breadth above a quarter of the breadth", source=src,
                                field="appendages.bilge_keel_breadth_m",
                                value=a["bilge_keel_breadth_m"])
        app = Appendages(**a)
    damp = None
    if "damping" in doc:
        d = _check_table(doc["damping"], _DAMPING_KEYS, src, "damping")
        if not d:
            raise ShipFileError("[damping] needs zeta or b1_nms/b2_nms2/b3_nms3", source=src,
                                field="damping")
        if "zeta" in d and len(d) > 1:
            raise ShipFileError("give either zeta or the coefficients b1/b2/b3, not both",
                                source=src, field="damping", value=sorted(d))
        if "zeta" in d and d["zeta"] >= 1.0:
            raise ShipFileError("zeta must be below 1 (critical damping)", source=src,
                                field="damping.zeta", value=d["zeta"])
        damp = Damping(**d)

    offsets_path = (path.parent / h["offsets"]).resolve()
    if not offsets_path.exists():
        raise ShipFileError("offsets file not found", source=src, field="hull.offsets",
                            value=str(offsets_path))
    off_raw = offsets_path.read_bytes()
    hull = read_offsets(offsets_path, s["lpp_m"], s["depth_m"], s["breadth_m"])

    lds = doc.get("loading")
    if not lds:
        raise ShipFileError("at least one [[loading]] is needed", source=src, field="loading")
    if not isinstance(lds, list):
        raise ShipFileError("must be an array of tables [[loading]]", source=src, field="loading")
    loadings = []
    names = set()
    for i, tab in enumerate(lds):
        where = f"loading[{i}]"
        ld = _check_table(tab, _LOADING_KEYS, src, where)
        where = f"loading[{i}] ({ld['name']!r})"
        if ld["name"] in names:
            raise ShipFileError("duplicate loading name", source=src, field=f"{where}.name",
                                value=ld["name"])
        names.add(ld["name"])
        if ("draft_m" in ld) == ("displacement_t" in ld):
            raise ShipFileError("give exactly one of draft_m or displacement_t", source=src,
                                field=where, value=None)
        if ("kg_m" in ld) == ("gm_m" in ld):
            raise ShipFileError("give exactly one of kg_m or gm_m", source=src, field=where)
        if "draft_m" in ld and ld["draft_m"] >= s["depth_m"]:
            raise ShipFileError(f"draft above the depth ({s['depth_m']} m)", source=src,
                                field=f"{where}.draft_m", value=ld["draft_m"])
        trim = ld.get("trim_m", 0.0)
        if abs(trim) > 0.1 * s["lpp_m"]:
            raise ShipFileError("trim larger than 10 % of Lpp", source=src,
                                field=f"{where}.trim_m", value=trim)
        if "kg_m" in ld and ld["kg_m"] > 2.0 * s["depth_m"]:
            raise ShipFileError(f"KG above twice the depth ({s['depth_m']} m)", source=src,
                                field=f"{where}.kg_m", value=ld["kg_m"])
        if ld["kxx_m"] > s["breadth_m"]:
            raise ShipFileError(f"roll radius of gyration larger than the breadth "
                                f"({s['breadth_m']} m)", source=src, field=f"{where}.kxx_m",
                                value=ld["kxx_m"])
        if "max_roll_deg" in ld and not 0 < ld["max_roll_deg"] < 90:
            raise ShipFileError("roll limit must lie in 0..90 deg", source=src,
                                field=f"{where}.max_roll_deg", value=ld["max_roll_deg"])
        if "gm_m" in ld and ld["gm_m"] <= 0:
            warnings.warn(f"{src}: {where}.gm_m = {ld['gm_m']}: GM <= 0, the ship is unstable "
                          "upright", StabilityWarning, stacklevel=2)
        loadings.append(Loading(
            name=ld["name"], draft_m=ld.get("draft_m"), displacement_t=ld.get("displacement_t"),
            trim_m=trim, kg_m=ld.get("kg_m"), gm_m=ld.get("gm_m"),
            free_surface_correction_m=ld.get("free_surface_correction_m", 0.0),
            kxx_m=ld["kxx_m"], kyy_m=ld.get("kyy_m"), max_roll_deg=ld.get("max_roll_deg")))
    digest = hashlib.sha256(raw + b"\0" + off_raw).hexdigest()
    return Ship(name=s["name"], lpp_m=s["lpp_m"], breadth_m=s["breadth_m"], depth_m=s["depth_m"],
                service_speed_kn=s["service_speed_kn"], hull=hull, loadings=tuple(loadings),
                appendages=app, damping=damp, sharp_bilge=s.get("sharp_bilge", False),
                density_t_m3=s.get("water_density_t_m3", 1.025), path=path, sha256=digest,
                description=s.get("description", ""),
                minimum_speed_kn=s.get("minimum_speed_kn", 0.0))


def read_offsets(path: str | os.PathLike, lpp_m: float, depth_m: float,
                 breadth_m: float) -> Hull:
    """Read and validate an offsets CSV (header ``x,y,z``, metres) into a :class:`Hull`.

    Parameters
    ----------
    path : path-like
        The CSV file.
    lpp_m, depth_m, breadth_m : float
        Particulars the offsets are checked against. [m]
    """
    src = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise ShipFileError("not a UTF-8 text file", source=src) from None
    rows = list(csv.reader(text.splitlines()))
    if not rows or [c.strip().lower() for c in rows[0]] != ["x", "y", "z"]:
        raise ShipFileError("line 1: header must be 'x,y,z'", source=src,
                            value=",".join(rows[0]) if rows else "")
    pts = []
    lines = []
    for ln, row in enumerate(rows[1:], start=2):
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) != 3:
            raise ShipFileError(f"line {ln}: expected 3 values x,y,z, got {len(row)}", source=src,
                                value=",".join(row))
        try:
            vals = [float(c) for c in row]
        except ValueError:
            raise ShipFileError(f"line {ln}: not a number", source=src,
                                value=",".join(row)) from None
        if not all(math.isfinite(v) for v in vals):
            raise ShipFileError(f"line {ln}: non-finite value", source=src, value=",".join(row))
        x, y, z = vals
        lo, hi = -STATION_OVERHANG_FRACTION * lpp_m, (1 + STATION_OVERHANG_FRACTION) * lpp_m
        if not lo <= x <= hi:
            raise ShipFileError(f"line {ln}: station x = {x} m outside the hull's extent "
                                f"{lo:.2f}..{hi:.2f} m (0..Lpp = {lpp_m} m plus "
                                f"{STATION_OVERHANG_FRACTION:.0%} overhang)", source=src, value=x)
        if y < 0:
            raise ShipFileError(f"line {ln}: half-breadth y = {y} m is negative", source=src,
                                value=y)
        if y > 0.5 * breadth_m * 1.02:
            raise ShipFileError(f"line {ln}: half-breadth y = {y} m exceeds B/2 = "
                                f"{0.5 * breadth_m} m", source=src, value=y)
        if z < -1e-9 or z > depth_m * 1.5:
            raise ShipFileError(f"line {ln}: z = {z} m outside 0..1.5 D", source=src, value=z)
        pts.append(vals)
        lines.append(ln)
    if len(pts) < 6:
        raise ShipFileError("fewer than two stations of three points", source=src)
    arr = np.asarray(pts)
    stations = []
    start = 0
    seen_x = []
    for i in range(1, len(arr) + 1):
        if i == len(arr) or arr[i, 0] != arr[start, 0]:
            xs = arr[start, 0]
            if seen_x and xs <= seen_x[-1]:
                raise ShipFileError(f"line {lines[start]}: station x = {xs} m is not aft-to-fore "
                                    f"after x = {seen_x[-1]} m (stations must be contiguous and "
                                    "increasing)", source=src, value=xs)
            seen_x.append(xs)
            y, z = arr[start:i, 1], arr[start:i, 2]
            if len(y) < 2:
                raise ShipFileError(f"line {lines[start]}: station x = {xs} m has a single point",
                                    source=src, value=xs)
            dz = np.diff(z)
            if np.any(dz < -1e-9):
                j = int(np.argmax(dz < -1e-9)) + 1
                raise ShipFileError(f"line {lines[start + j]}: point out of order, z = {z[j]} m "
                                    f"below the previous z = {z[j - 1]} m (points run keel to deck)",
                                    source=src, value=z[j])
            stations.append((xs, y.copy(), z.copy()))
            start = i
    if len(stations) < 2:
        raise ShipFileError("at least two stations are needed", source=src)
    return Hull.from_stations(stations, depth_m=depth_m, x_mid_m=lpp_m / 2)
