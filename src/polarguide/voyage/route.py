"""Planned routes: IEC 61174 RTZ 1.0-1.2 and CSV waypoints, legs, schedules, positions in time.

RTZ (the ECDIS route exchange format) is read with lxml (entities and network access off). A
waypoint's ``leg`` describes the leg that ends at that waypoint (the first waypoint's leg is not
used); attributes missing from a leg come from the ``defaultWaypoint``'s leg, and the geometry
defaults to Loxodrome (rhumb line). A schedule's ``calculated`` list is used when it gives a time
at every waypoint, else the first schedule's list (ETD of the first waypoint plus leg speeds; an
ETA fixes the arrival where no speed is given for the leg, an ETD or a stay the departure).

Geodesy on a sphere of radius :data:`EARTH_RADIUS_M` (an ECDIS draws legs on the WGS84 ellipsoid;
the difference in position along a 1000 NM ocean leg is of the order of a few NM at most, far
below the spacing of a wave forecast grid). Times are seconds since 1970-01-01T00:00Z (UTC).
"""

from __future__ import annotations

import csv
import math
import os
import re
from dataclasses import dataclass, field, replace
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from polarguide.errors import InputError

__all__ = [
    "EARTH_RADIUS_M",
    "NM",
    "Leg",
    "Plan",
    "Route",
    "RouteFileError",
    "Schedule",
    "Waypoint",
    "format_time",
    "gc_course_deg",
    "gc_distance_m",
    "gc_point",
    "leg_track",
    "parse_time",
    "plan_voyage",
    "positions_at",
    "read_csv_route",
    "read_route",
    "read_rtz",
    "rhumb_course_deg",
    "rhumb_distance_m",
    "rhumb_point",
]

EARTH_RADIUS_M = 6371008.8
"""Mean radius of the earth (IUGG). [m]"""
NM = 1852.0
"""One nautical mile. [m]"""
KNOT = NM / 3600.0
RTZ_NAMESPACES = {"http://www.cirm.org/RTZ/1/0": "1.0", "http://www.cirm.org/RTZ/1/1": "1.1",
                  "http://www.cirm.org/RTZ/1/2": "1.2"}
GEOMETRIES = {"loxodrome": "loxodrome", "orthodrome": "orthodrome"}


class RouteFileError(InputError):
    """A route file (RTZ or CSV) is missing, malformed or inconsistent."""


# ----------------------------------------------------------------------------------------------
# time
def parse_time(text: str, *, source: str | None = None, field: str | None = None) -> float:
    """An ISO 8601 date-time (``Z`` or an offset; none = UTC) to seconds since 1970 UTC. [s]"""

    s = str(text).strip()
    try:
        d = datetime.fromisoformat(s.replace("Z", "+00:00").replace("z", "+00:00"))
    except ValueError:
        raise RouteFileError("not an ISO 8601 date-time (e.g. 2027-01-10T06:00:00Z)",
                             source=source, field=field, value=s) from None
    if d.tzinfo is None:
        d = d.replace(tzinfo=UTC)
    return d.timestamp()


def format_time(t_s: float) -> str:
    """Seconds since 1970 UTC as ``YYYY-MM-DDTHH:MMZ`` (``-`` when not finite)."""

    if t_s is None or not np.isfinite(t_s):
        return "-"
    return datetime.fromtimestamp(float(t_s), tz=UTC).strftime("%Y-%m-%dT%H:%MZ")


def _duration_s(text, *, source, field) -> float:
    """An xs:duration such as ``PT2H30M`` or ``P1DT6H``. [s]"""

    m = re.fullmatch(r"P(?:(\d+(?:\.\d*)?)D)?(?:T(?:(\d+(?:\.\d*)?)H)?(?:(\d+(?:\.\d*)?)M)?"
                     r"(?:(\d+(?:\.\d*)?)S)?)?", str(text).strip())
    if not m or not any(m.groups()):
        raise RouteFileError("not an xs:duration (e.g. PT2H)", source=source, field=field,
                             value=text)
    d, h, mi, s = (float(g) if g else 0.0 for g in m.groups())
    return ((d * 24 + h) * 60 + mi) * 60 + s


# ----------------------------------------------------------------------------------------------
# geodesy (sphere)
def _rad(*a):
    return [np.deg2rad(np.asarray(x, float)) for x in a]


def gc_distance_m(lat1_deg: ArrayLike, lon1_deg: ArrayLike, lat2_deg: ArrayLike,
                  lon2_deg: ArrayLike) -> np.ndarray:
    """Great-circle distance (haversine). [m]"""
    p1, l1, p2, l2 = _rad(lat1_deg, lon1_deg, lat2_deg, lon2_deg)
    h = np.sin((p2 - p1) / 2) ** 2 + np.cos(p1) * np.cos(p2) * np.sin((l2 - l1) / 2) ** 2
    return 2 * EARTH_RADIUS_M * np.arcsin(np.sqrt(np.clip(h, 0.0, 1.0)))


def gc_course_deg(lat1_deg: ArrayLike, lon1_deg: ArrayLike, lat2_deg: ArrayLike,
                  lon2_deg: ArrayLike) -> np.ndarray:
    """Initial true course of the great circle from point 1 to point 2, 0..360. [deg]"""
    p1, l1, p2, l2 = _rad(lat1_deg, lon1_deg, lat2_deg, lon2_deg)
    y = np.sin(l2 - l1) * np.cos(p2)
    x = np.cos(p1) * np.sin(p2) - np.sin(p1) * np.cos(p2) * np.cos(l2 - l1)
    return np.rad2deg(np.arctan2(y, x)) % 360.0


def gc_point(lat1_deg: ArrayLike, lon1_deg: ArrayLike, lat2_deg: ArrayLike, lon2_deg: ArrayLike,
             fraction: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Point at a fraction of the great-circle arc (spherical interpolation), and the true
    course there. Returns ``(lat_deg, lon_deg, course_deg)``; longitudes in -180..180."""
    p1, l1, p2, l2 = _rad(lat1_deg, lon1_deg, lat2_deg, lon2_deg)
    p1, l1, p2, l2, f = np.broadcast_arrays(p1, l1, p2, l2, np.asarray(fraction, float))
    v1 = np.stack([np.cos(p1) * np.cos(l1), np.cos(p1) * np.sin(l1), np.sin(p1)])
    v2 = np.stack([np.cos(p2) * np.cos(l2), np.cos(p2) * np.sin(l2), np.sin(p2)])
    d = np.arccos(np.clip(np.sum(v1 * v2, axis=0), -1.0, 1.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        sd = np.sin(d)
        a = np.where(sd > 1e-12, np.sin((1 - f) * d) / sd, 1 - f)
        b = np.where(sd > 1e-12, np.sin(f * d) / sd, f)
    v = a * v1 + b * v2
    lat = np.rad2deg(np.arctan2(v[2], np.hypot(v[0], v[1])))
    lon = np.rad2deg(np.arctan2(v[1], v[0]))
    course = gc_course_deg(lat, lon, lat2_deg, lon2_deg)
    end = f >= 1 - 1e-12
    if np.any(end):      # at the end point: the course of arrival
        back = (gc_course_deg(lat2_deg, lon2_deg, lat1_deg, lon1_deg) + 180.0) % 360.0
        course = np.where(end, back, course)
    return lat, lon, course


def _mercator_y(lat_rad):
    return np.log(np.tan(np.pi / 4 + lat_rad / 2))


def _rhumb_parts(lat1_deg, lon1_deg, lat2_deg, lon2_deg):
    p1, l1, p2, l2 = _rad(lat1_deg, lon1_deg, lat2_deg, lon2_deg)
    dl = (l2 - l1 + np.pi) % (2 * np.pi) - np.pi          # shorter way round
    dpsi = _mercator_y(p2) - _mercator_y(p1)
    dp = p2 - p1
    with np.errstate(invalid="ignore", divide="ignore"):
        q = np.where(np.abs(dpsi) > 1e-12, dp / np.where(dpsi == 0, 1, dpsi), np.cos(p1))
    return p1, l1, dp, dl, dpsi, q


def rhumb_distance_m(lat1_deg: ArrayLike, lon1_deg: ArrayLike, lat2_deg: ArrayLike,
                     lon2_deg: ArrayLike) -> np.ndarray:
    """Rhumb-line (loxodrome) distance. [m]"""
    _, _, dp, dl, _, q = _rhumb_parts(lat1_deg, lon1_deg, lat2_deg, lon2_deg)
    return EARTH_RADIUS_M * np.hypot(dp, q * dl)


def rhumb_course_deg(lat1_deg: ArrayLike, lon1_deg: ArrayLike, lat2_deg: ArrayLike,
                     lon2_deg: ArrayLike) -> np.ndarray:
    """Constant true course of the rhumb line from point 1 to point 2, 0..360. [deg]"""
    _, _, _, dl, dpsi, _ = _rhumb_parts(lat1_deg, lon1_deg, lat2_deg, lon2_deg)
    return np.rad2deg(np.arctan2(dl, dpsi)) % 360.0


def rhumb_point(lat1_deg: ArrayLike, lon1_deg: ArrayLike, lat2_deg: ArrayLike,
                lon2_deg: ArrayLike,
                fraction: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Point at a fraction of the rhumb line's length, and its (constant) course.
    Returns ``(lat_deg, lon_deg, course_deg)``; longitudes in -180..180."""
    p1, l1, dp, dl, dpsi, _ = _rhumb_parts(lat1_deg, lon1_deg, lat2_deg, lon2_deg)
    f = np.asarray(fraction, float)
    p = p1 + f * dp
    with np.errstate(invalid="ignore", divide="ignore"):
        dpsi_f = _mercator_y(p) - _mercator_y(p1)
        qf = np.where(np.abs(dpsi) > 1e-12, dl * dpsi_f / np.where(dpsi == 0, 1, dpsi),
                      f * dl)
    lon = np.rad2deg((l1 + qf + np.pi) % (2 * np.pi) - np.pi)
    course = np.broadcast_to(rhumb_course_deg(lat1_deg, lon1_deg, lat2_deg, lon2_deg),
                             np.shape(lon)).copy()
    return np.rad2deg(p), lon, course


# ----------------------------------------------------------------------------------------------
# route objects
@dataclass(frozen=True)
class Leg:
    """The leg that ends at a waypoint.

    Attributes
    ----------
    geometry : {"loxodrome", "orthodrome"}
        Rhumb line or great circle.
    speed_min_kn, speed_max_kn : float
        Planned speed limits of the leg (NaN: none given). [kn]
    """

    geometry: str = "loxodrome"
    speed_min_kn: float = float("nan")
    speed_max_kn: float = float("nan")


@dataclass(frozen=True)
class Waypoint:
    """A waypoint and the leg that ends at it.

    Attributes
    ----------
    id : str
    name : str
    lat_deg, lon_deg : float
        Position (WGS84, north and east positive). [deg]
    leg : Leg
    """

    id: str
    name: str
    lat_deg: float
    lon_deg: float
    leg: Leg = field(default_factory=Leg)


@dataclass(frozen=True)
class Schedule:
    """Times and speeds at each waypoint (NaN where not given).

    Attributes
    ----------
    name : str
    kind : {"calculated", "manual", "csv"}
    eta_s, etd_s : numpy.ndarray, shape (n_waypoint,)
        Arrival and departure times. [s since 1970 UTC]
    speed_kn : numpy.ndarray, shape (n_waypoint,)
        Speed on the leg that ends at each waypoint. [kn]
    stay_s : numpy.ndarray, shape (n_waypoint,)
        Stay at each waypoint. [s]
    """

    name: str
    kind: str
    eta_s: np.ndarray
    etd_s: np.ndarray
    speed_kn: np.ndarray
    stay_s: np.ndarray


@dataclass(frozen=True)
class Route:
    """A planned route.

    Attributes
    ----------
    name : str
    version : str
        ``"1.0"``, ``"1.1"``, ``"1.2"`` (RTZ) or ``"csv"``.
    source : str
        The file it came from.
    waypoints : tuple of Waypoint
    vessel_gm_m : float
        ``routeInfo/@vesselGM`` (NaN: not given). [m]
    vessel_max_roll_deg : float
        ``routeInfo/@vesselMaxRoll`` (NaN: not given). [deg]
    schedules : tuple of Schedule
    """

    name: str
    version: str
    source: str
    waypoints: tuple
    vessel_gm_m: float = float("nan")
    vessel_max_roll_deg: float = float("nan")
    schedules: tuple = ()

    @property
    def lat_deg(self) -> np.ndarray:
        return np.array([w.lat_deg for w in self.waypoints])

    @property
    def lon_deg(self) -> np.ndarray:
        return np.array([w.lon_deg for w in self.waypoints])

    def leg_lengths_m(self) -> np.ndarray:
        """Length of each leg (n_waypoint - 1) along its geometry. [m]"""
        out = []
        for a, b in zip(self.waypoints[:-1], self.waypoints[1:]):
            f = gc_distance_m if b.leg.geometry == "orthodrome" else rhumb_distance_m
            out.append(float(f(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg)))
        return np.array(out)


def leg_track(route: Route, leg: int,
              fraction: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Positions and courses at fractions of a leg's length (leg ``i`` ends at waypoint
    ``i + 1``). Returns ``(lat_deg, lon_deg, course_deg)``."""
    a, b = route.waypoints[leg], route.waypoints[leg + 1]
    f = gc_point if b.leg.geometry == "orthodrome" else rhumb_point
    return f(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg, fraction)


def route_area(route: Route, pad_deg: float = 2.0,
               n_per_leg: int = 64) -> tuple[float, float, float, float]:
    """The latitudes and longitudes a route covers, along its legs' geometry (a great circle
    bulges poleward of its waypoints), with a margin.

    Returns
    -------
    tuple of float
        ``(lat_min, lat_max, lon_min, lon_max)`` [deg]; the longitudes run eastward from
        ``lon_min`` to ``lon_max`` (``lon_min > lon_max`` when the route crosses 180).
    """
    lats, lons = [], []
    f = np.linspace(0.0, 1.0, n_per_leg)
    for i in range(len(route.waypoints) - 1):
        la, lo, _ = leg_track(route, i, f)
        lats.append(la)
        lons.append(lo)
    lat = np.concatenate(lats)
    lon = np.sort(np.concatenate(lons) % 360.0)
    gaps = np.diff(np.append(lon, lon[0] + 360.0))
    k = int(np.argmax(gaps))                    # the covering arc leaves out the widest gap
    lo0, lo1 = lon[(k + 1) % lon.size], lon[k]
    wrap = lambda x: float((x + 180.0) % 360.0 - 180.0)
    return (max(-90.0, float(lat.min()) - pad_deg), min(90.0, float(lat.max()) + pad_deg),
            wrap(lo0 - pad_deg), wrap(lo1 + pad_deg))


# ----------------------------------------------------------------------------------------------
# RTZ
def _num_attr(el, name, *, source, where, lo=-math.inf, hi=math.inf, default=float("nan")):
    v = el.get(name)
    if v is None:
        return default
    try:
        x = float(v)
    except ValueError:
        x = float("nan")
    if not (np.isfinite(x) and lo <= x <= hi):
        rng = "" if (lo == -math.inf and hi == math.inf) else f" in {lo:g}..{hi:g}"
        raise RouteFileError(f"must be a number{rng}", source=source,
                             field=f"{where}/@{name}", value=v)
    return x


def _line(el):
    n = getattr(el, "sourceline", None)
    return f" (line {n})" if n else ""


def read_rtz(path: str | os.PathLike) -> Route:
    """Read an RTZ 1.0, 1.1 or 1.2 route file.

    Parameters
    ----------
    path : str or path

    Returns
    -------
    Route

    Raises
    ------
    RouteFileError
        Unreadable or malformed XML, an unknown namespace or version, a waypoint without id or
        position, a latitude or longitude out of range, a bad geometry type, duplicate ids, a
        schedule naming an unknown waypoint or giving a bad time or speed. The message names
        the file, the element (with its line) and the value.
    """
    from lxml import etree  # imported on use: only route files need it

    src = str(path)
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise RouteFileError(f"cannot read the route file ({exc.strerror})", source=src) from None
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False,
                             huge_tree=False, remove_comments=True)
    try:
        root = etree.fromstring(data, parser)
    except etree.XMLSyntaxError as exc:
        raise RouteFileError(f"not well-formed XML: {exc.msg}", source=src,
                             field=f"line {exc.lineno}") from None
    qn = etree.QName(root)
    if qn.localname != "route":
        raise RouteFileError("the root element must be <route>", source=src, field="root",
                             value=qn.localname)
    ns = qn.namespace or ""
    if ns not in RTZ_NAMESPACES:
        raise RouteFileError("unknown RTZ namespace (expected http://www.cirm.org/RTZ/1/0, "
                             "1/1 or 1/2)", source=src, field="route/@xmlns", value=ns)
    version = root.get("version", RTZ_NAMESPACES[ns])
    if version not in RTZ_NAMESPACES.values():
        raise RouteFileError("unsupported RTZ version (1.0, 1.1, 1.2)", source=src,
                             field="route/@version", value=version)

    def q(tag):
        return f"{{{ns}}}{tag}"

    info = root.find(q("routeInfo"))
    if info is None:
        raise RouteFileError("missing <routeInfo>", source=src, field="route")
    name = info.get("routeName")
    if not name:
        raise RouteFileError("missing routeName", source=src, field="routeInfo/@routeName")
    gm = _num_attr(info, "vesselGM", source=src, where="routeInfo", lo=-50, hi=50)
    max_roll = _num_attr(info, "vesselMaxRoll", source=src, where="routeInfo", lo=0.0, hi=90.0)
    if np.isfinite(max_roll) and max_roll <= 0:
        raise RouteFileError("must be > 0", source=src, field="routeInfo/@vesselMaxRoll",
                             value=info.get("vesselMaxRoll"))
    wps_el = root.find(q("waypoints"))
    if wps_el is None:
        raise RouteFileError("missing <waypoints>", source=src, field="route")
    default_leg = {}
    dwp = wps_el.find(q("defaultWaypoint"))
    if dwp is not None and dwp.find(q("leg")) is not None:
        default_leg = dict(dwp.find(q("leg")).attrib)
    wps, seen = [], {}
    for el in wps_el.findall(q("waypoint")):
        wid = el.get("id")
        where = f"waypoint{_line(el)}"
        if wid is None or not wid.strip():
            raise RouteFileError("waypoint without an id", source=src, field=where + "/@id")
        where = f"waypoint id={wid}{_line(el)}"
        if wid in seen:
            raise RouteFileError(f"duplicate waypoint id (first at waypoint {seen[wid] + 1})",
                                 source=src, field=where + "/@id", value=wid)
        seen[wid] = len(wps)
        pos = el.find(q("position"))
        if pos is None:
            raise RouteFileError("waypoint without a <position>", source=src, field=where)
        for a in ("lat", "lon"):
            if pos.get(a) is None:
                raise RouteFileError(f"position without @{a}", source=src,
                                     field=f"{where}/position/@{a}")
        lat = _num_attr(pos, "lat", source=src, where=f"{where}/position", lo=-90, hi=90)
        lon = _num_attr(pos, "lon", source=src, where=f"{where}/position", lo=-180, hi=180)
        leg_el = el.find(q("leg"))
        attrs = dict(default_leg)
        if leg_el is not None:
            attrs.update(leg_el.attrib)
        g = attrs.get("geometryType", "Loxodrome")
        if g.lower() not in GEOMETRIES:
            raise RouteFileError("geometryType must be Loxodrome or Orthodrome", source=src,
                                 field=f"{where}/leg/@geometryType", value=g)
        probe = leg_el if leg_el is not None else el

        def sp(nm, attrs=attrs, probe=probe, where=where):
            if nm not in attrs:
                return float("nan")
            tmp = probe.makeelement("leg", {nm: attrs[nm]})
            return _num_attr(tmp, nm, source=src, where=f"{where}/leg", lo=0, hi=60)
        leg = Leg(GEOMETRIES[g.lower()], sp("speedMin"), sp("speedMax"))
        if leg.speed_min_kn > leg.speed_max_kn:
            raise RouteFileError("speedMin is above speedMax", source=src,
                                 field=f"{where}/leg/@speedMin", value=attrs.get("speedMin"))
        wps.append(Waypoint(str(wid), el.get("name", str(wid)), lat, lon, leg))
    if len(wps) < 2:
        raise RouteFileError("a route needs at least two waypoints", source=src,
                             field="waypoints", value=len(wps))
    schedules = []
    sch_root = root.find(q("schedules"))
    if sch_root is not None:
        for sch in sch_root.findall(q("schedule")):
            sname = sch.get("name") or sch.get("id") or "schedule"
            for kind in ("calculated", "manual"):
                lst = sch.find(q(kind))
                if lst is None:
                    continue
                n = len(wps)
                eta, etd = np.full(n, np.nan), np.full(n, np.nan)
                spd, stay = np.full(n, np.nan), np.zeros(n)
                for se in lst.findall(q("scheduleElement")):
                    wid = se.get("waypointId")
                    where = f"schedule {sname!r}/{kind}/scheduleElement{_line(se)}"
                    if wid not in seen:
                        raise RouteFileError("names a waypoint that the route does not have",
                                             source=src, field=where + "/@waypointId", value=wid)
                    i = seen[wid]
                    for a, arr in (("eta", eta), ("etd", etd)):
                        if se.get(a) is not None:
                            arr[i] = parse_time(se.get(a), source=src, field=f"{where}/@{a}")
                    spd[i] = _num_attr(se, "speed", source=src, where=where, lo=0, hi=60)
                    if se.get("speed") is not None and spd[i] <= 0:
                        raise RouteFileError("speed must be > 0", source=src,
                                             field=where + "/@speed", value=se.get("speed"))
                    if se.get("stay") is not None:
                        stay[i] = _duration_s(se.get("stay"), source=src, field=where + "/@stay")
                schedules.append(Schedule(sname, kind, eta, etd, spd, stay))
    return Route(str(name), version, src, tuple(wps), gm, max_roll, tuple(schedules))


# ----------------------------------------------------------------------------------------------
# CSV
_CSV_COLUMNS = {"lat": ("lat", "lat_deg", "latitude"), "lon": ("lon", "lon_deg", "longitude"),
                "speed": ("speed_kn", "speed"), "eta": ("eta",), "etd": ("etd",),
                "name": ("name",), "geometry": ("geometry", "geometrytype")}


def read_csv_route(path: str | os.PathLike) -> Route:
    """Read a CSV of waypoints: header with ``lat``, ``lon`` [deg] and optionally ``name``,
    ``speed_kn`` (on the leg ending at the row), ``eta``/``etd`` (ISO 8601) and ``geometry``
    (``loxodrome``/``orthodrome``, default loxodrome).

    Raises
    ------
    RouteFileError
        Missing columns, non-numeric or out-of-range values (naming the row and column).
    """
    src = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise RouteFileError(f"cannot read the route file ({exc})", source=src) from None
    rows = list(csv.reader([ln for ln in text.splitlines() if ln.strip()
                            and not ln.lstrip().startswith("#")]))
    if not rows:
        raise RouteFileError("empty file", source=src)
    header = [h.strip().lower() for h in rows[0]]
    col = {}
    for key, names in _CSV_COLUMNS.items():
        for nm in names:
            if nm in header:
                col[key] = header.index(nm)
                break
    for key in ("lat", "lon"):
        if key not in col:
            raise RouteFileError(f"the header needs a {key!r} column", source=src,
                                 field="header", value=",".join(rows[0]))
    n = len(rows) - 1
    wps = []
    eta, etd, spd = np.full(n, np.nan), np.full(n, np.nan), np.full(n, np.nan)
    for i, r in enumerate(rows[1:]):
        line = f"row {i + 2}"

        def cell(key, r=r):
            j = col.get(key)
            return r[j].strip() if j is not None and j < len(r) else ""

        vals = {}
        for key, lo, hi in (("lat", -90, 90), ("lon", -180, 180)):
            try:
                vals[key] = float(cell(key))
            except ValueError:
                vals[key] = float("nan")
            if not (np.isfinite(vals[key]) and lo <= vals[key] <= hi):
                raise RouteFileError(f"must be a number in {lo}..{hi}", source=src,
                                     field=f"{line}, column {rows[0][col[key]].strip()}",
                                     value=cell(key))
        if cell("speed"):
            try:
                spd[i] = float(cell("speed"))
            except ValueError:
                spd[i] = float("nan")
            if not (np.isfinite(spd[i]) and 0 < spd[i] <= 60):
                raise RouteFileError("speed must be a number in (0, 60] kn", source=src,
                                     field=f"{line}, column speed", value=cell("speed"))
        for key, arr in (("eta", eta), ("etd", etd)):
            if cell(key):
                arr[i] = parse_time(cell(key), source=src, field=f"{line}, column {key}")
        g = cell("geometry").lower() or "loxodrome"
        if g not in GEOMETRIES:
            raise RouteFileError("geometry must be loxodrome or orthodrome", source=src,
                                 field=f"{line}, column geometry", value=cell("geometry"))
        wps.append(Waypoint(str(i + 1), cell("name") or f"WP{i + 1}", vals["lat"], vals["lon"],
                            Leg(g)))
    if len(wps) < 2:
        raise RouteFileError("a route needs at least two waypoints", source=src,
                             field="rows", value=len(wps))
    sched = ()
    if np.isfinite(eta).any() or np.isfinite(etd).any() or np.isfinite(spd).any():
        sched = (Schedule("csv", "csv", eta, etd, spd, np.zeros(n)),)
    return Route(Path(src).stem, "csv", src, tuple(wps), schedules=sched)


def read_route(path: str | os.PathLike) -> Route:
    """Read a route: ``.rtz`` (or XML content) as RTZ, ``.csv`` as CSV waypoints."""
    p = Path(path)
    if not p.exists():
        raise RouteFileError("route file not found", source=str(path))
    if p.suffix.lower() == ".csv":
        return read_csv_route(p)
    return read_rtz(p)


# ----------------------------------------------------------------------------------------------
# the voyage plan: times at the waypoints
@dataclass(frozen=True)
class Plan:
    """Times at every waypoint and the speed on every leg.

    Attributes
    ----------
    route : Route
    arrive_s, depart_s : numpy.ndarray, shape (n_waypoint,)
        Arrival and departure at each waypoint. [s since 1970 UTC]
    leg_speed_kn : numpy.ndarray, shape (n_waypoint - 1,)
        Speed over each leg (its length over its time). [kn]
    leg_length_m : numpy.ndarray, shape (n_waypoint - 1,)
        [m]
    schedule : str
        Where the times came from, in words.
    """

    route: Route
    arrive_s: np.ndarray
    depart_s: np.ndarray
    leg_speed_kn: np.ndarray
    leg_length_m: np.ndarray
    schedule: str

    @property
    def departure_s(self) -> float:
        return float(self.depart_s[0])

    @property
    def arrival_s(self) -> float:
        return float(self.arrive_s[-1])


def _times_from_speeds(lengths_m, speeds_kn, dep_s, eta=None, stay=None, etd=None):
    n = lengths_m.size + 1
    arrive, depart = np.full(n, np.nan), np.full(n, np.nan)
    arrive[0] = depart[0] = dep_s
    for i in range(1, n):
        t = depart[i - 1] + lengths_m[i - 1] / (speeds_kn[i - 1] * KNOT)
        if eta is not None and np.isfinite(eta[i]):
            t = eta[i]
        arrive[i] = t
        depart[i] = t + (0.0 if stay is None else stay[i])
        if etd is not None and np.isfinite(etd[i]) and etd[i] >= t:
            depart[i] = etd[i]
    return arrive, depart


def plan_voyage(route: Route, *, departure_s: float | None = None, speed_kn: float | None = None,
                schedule: str | int | None = None,
                leg_speeds_kn: ArrayLike | None = None) -> Plan:
    """Times at the waypoints from the route's schedule, or from a departure and speeds.

    Parameters
    ----------
    route : Route
    departure_s : float, optional
        Departure from the first waypoint; overrides the schedule's (all times shift with
        it when the schedule gives times, else the legs are sailed at their speeds).
        [s since 1970 UTC]
    speed_kn : float, optional
        One speed for every leg without a scheduled speed. [kn]
    schedule : str or int, optional
        Name or index of the schedule to use (default the first).
    leg_speeds_kn : array_like, shape (n_waypoint - 1,), optional
        Speed on each leg (NaN: keep the plan's); a given speed overrides the schedule on that
        leg, and the later legs keep their planned speeds. [kn]

    Returns
    -------
    Plan

    Raises
    ------
    RouteFileError
        No departure time, a leg without a speed, or times that run backwards.
    """
    lengths = route.leg_lengths_m()
    n = len(route.waypoints)
    sch = None
    if route.schedules:
        if schedule is None:
            cands = [s for s in route.schedules if s.kind == "calculated"
                     and np.isfinite(s.eta_s[1:]).all() and np.isfinite(s.etd_s[0])]
            sch = cands[0] if cands else route.schedules[0]
        else:
            pick = [s for i, s in enumerate(route.schedules) if s.name == schedule or i == schedule]
            if not pick:
                raise RouteFileError("no such schedule", source=route.source, field="schedule",
                                     value=schedule)
            sch = pick[0]
    eta = sch.eta_s if sch is not None else np.full(n, np.nan)
    etd = sch.etd_s if sch is not None else np.full(n, np.nan)
    stay = sch.stay_s if sch is not None else np.zeros(n)
    dep = etd[0] if np.isfinite(etd[0]) else eta[0]
    shift = 0.0
    if departure_s is not None:
        if np.isfinite(dep):
            shift = float(departure_s) - float(dep)
        dep = float(departure_s)
    if not np.isfinite(dep):
        raise RouteFileError("no departure time: the route has no schedule with an ETD at the "
                             "first waypoint; give a departure time", source=route.source,
                             field="schedule")
    # speed of each leg: from complete times, else from speeds
    spd = np.full(n - 1, np.nan)
    if sch is not None:
        spd = sch.speed_kn[1:].copy()
        for i in range(1, n):
            t0 = etd[i - 1] if np.isfinite(etd[i - 1]) else (
                eta[i - 1] + stay[i - 1] if np.isfinite(eta[i - 1]) else np.nan)
            if np.isfinite(t0) and np.isfinite(eta[i]) and not np.isfinite(spd[i - 1]):
                if eta[i] <= t0:
                    raise RouteFileError("ETA is not after the previous departure",
                                         source=route.source,
                                         field=f"schedule {sch.name!r}, waypoint "
                                               f"{route.waypoints[i].id}",
                                         value=format_time(eta[i]))
                spd[i - 1] = lengths[i - 1] / (eta[i] - t0) / KNOT
    if speed_kn is not None:
        spd = np.where(np.isfinite(spd), spd, float(speed_kn))
    # a leg without a speed between known times was filled above; others fall back on the
    # previous leg's speed
    for i in range(n - 1):
        if not np.isfinite(spd[i]) and i > 0 and np.isfinite(spd[i - 1]):
            spd[i] = spd[i - 1]
    over = None
    if leg_speeds_kn is not None:
        over = np.asarray(leg_speeds_kn, float)
        spd = np.where(np.isfinite(over), over, spd)
    bad = np.flatnonzero(~(np.isfinite(spd) & (spd > 0)))
    if bad.size:
        raise RouteFileError("no speed for this leg (give speeds in the schedule, or a speed)",
                             source=route.source,
                             field=f"leg to waypoint {route.waypoints[bad[0] + 1].id}",
                             value=spd[bad[0]])
    fixed_eta = fixed_etd = None
    if over is None and sch is not None:
        fixed_eta = np.where(np.isfinite(eta), eta + shift, np.nan)
        fixed_eta[0] = np.nan
        # an ETA that the later speeds would contradict is kept only where no speed was given
        given = np.isfinite(sch.speed_kn)
        fixed_eta[given] = np.nan
        fixed_etd = np.where(np.isfinite(etd), etd + shift, np.nan)
        fixed_etd[0] = np.nan
    arrive, depart = _times_from_speeds(lengths, spd, dep, fixed_eta, stay, fixed_etd)
    with np.errstate(invalid="ignore", divide="ignore"):
        real = lengths / np.maximum(arrive[1:] - depart[:-1], 1e-9) / KNOT
    what = (f"schedule {sch.name!r} ({sch.kind})" if sch is not None else "leg speeds")
    if departure_s is not None:
        what += f", departure {format_time(dep)}"
    if over is not None and np.isfinite(over).any():
        what += ", leg speeds changed on legs " + ", ".join(
            str(i + 1) for i in np.flatnonzero(np.isfinite(over)))
    return Plan(route, arrive, depart, real, lengths, what)


def positions_at(plan: Plan, times_s: ArrayLike) -> dict[str, np.ndarray]:
    """The ship's position, course and speed at given times.

    Parameters
    ----------
    plan : Plan
    times_s : array_like
        [s since 1970 UTC]

    Returns
    -------
    dict of numpy.ndarray
        ``lat_deg``, ``lon_deg``, ``course_deg`` (true, along the leg's geometry), ``speed_kn``
        (0 while staying at a waypoint), ``leg`` (index of the leg, leg ``i`` ends at waypoint
        ``i + 1``; -1 outside the voyage), ``fraction`` (of the leg's length) and ``sailing``
        (False before departure, after arrival and during a stay).
    """
    t = np.atleast_1d(np.asarray(times_s, float))
    route = plan.route
    nleg = len(route.waypoints) - 1
    lat, lon = np.full(t.shape, np.nan), np.full(t.shape, np.nan)
    course, speed = np.full(t.shape, np.nan), np.zeros(t.shape)
    leg = np.full(t.shape, -1, int)
    frac = np.full(t.shape, np.nan)
    sailing = np.zeros(t.shape, bool)
    for i in range(nleg):
        t0, t1 = plan.depart_s[i], plan.arrive_s[i + 1]
        m = (t >= t0) & (t <= t1) & (leg < 0)
        if not m.any():
            continue
        f = (t[m] - t0) / (t1 - t0)
        la, lo, co = leg_track(route, i, f)
        lat[m], lon[m], course[m] = la, lo, co
        speed[m] = plan.leg_speed_kn[i]
        leg[m], frac[m], sailing[m] = i, f, True
    for i in range(1, nleg):          # staying at an intermediate waypoint
        m = (t > plan.arrive_s[i]) & (t < plan.depart_s[i]) & (leg < 0)
        if m.any():
            w = route.waypoints[i]
            _, _, co = leg_track(route, i, np.zeros(m.sum()))
            lat[m], lon[m], course[m], leg[m], frac[m] = w.lat_deg, w.lon_deg, co, i, 0.0
    return {"lat_deg": lat, "lon_deg": lon, "course_deg": course, "speed_kn": speed,
            "leg": leg, "fraction": frac, "sailing": sailing}


def with_leg_speed(plan: Plan, leg: int, speed_kn: float) -> Plan:
    """The plan with one leg sailed at another speed (later legs keep their speeds)."""
    sp = np.full(plan.leg_speed_kn.size, np.nan)
    sp[:] = plan.leg_speed_kn
    sp[leg] = float(speed_kn)
    arrive, depart = _times_from_speeds(plan.leg_length_m, sp, plan.departure_s, None,
                                        plan.depart_s - plan.arrive_s)
    return replace(plan, arrive_s=arrive, depart_s=depart, leg_speed_kn=sp,
                   schedule=plan.schedule + f", leg {leg + 1} at {speed_kn:g} kn")


def delayed(plan: Plan, delay_s: float) -> Plan:
    """The plan with every time later by ``delay_s``. [s]"""
    return replace(plan, arrive_s=plan.arrive_s + delay_s, depart_s=plan.depart_s + delay_s,
                   schedule=plan.schedule + f", departure {delay_s / 3600:g} h later")
