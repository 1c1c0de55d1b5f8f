"""The forecast along the planned route, step by step, against the cube; and the smallest changes
that clear each step in caution or danger.

At every time step the ship's position, course and speed come from the plan
(:func:`polarguide.voyage.route.positions_at`), the wave systems at the ship from the forecast
(:meth:`polarguide.voyage.forecast.Forecast.at`), each period converted to the cube's Tp as the
bridge page converts its inputs (:func:`polarguide.voyage.forecast.tp_from_period`). Each wave
system that matters (Hs at least :data:`MATTER_HS_M`) is read from the cube as the bridge page
reads its one system: :meth:`polarguide.cube.query.CubeGuide.query` at the loading, GM, Hs and Tp
(the cube's own interpolation), the zone of the polar cell holding the own speed and wave heading
(:meth:`polarguide.cube.query.PolarSlice.zone_at`, the cube's cell rule). The step's zone is the
worst over those systems; the dominant system is the highest. A period whose definition is
uncertain is also read at its other meanings, and a worse zone there counts.

Where two systems both matter (the second's Hs at least :data:`BOTH_MATTER_RATIO` of the
first's), the live two-system assessment of the bridge page (:func:`polarguide.guidance.live.assess_now`,
the cube's roll model and zone rule) may be run on up to ``live_points`` steps within a wall-clock
budget; its zone then stands for that step, and the cube's is kept beside it.

For every step in caution, danger or capsize risk the changes that clear it at that time are
searched: a course offset or another speed on that leg (the search and the ranking of
:func:`polarguide.guidance.advice.recommend`, the bridge page's advice: the smallest move of the tip of
the speed vector first, a target safe only with its margin box safe, for every system that
matters), and a later departure (the first multiple of the time step up to ``max_delay_h``
at which the ship would meet a safe sea at the same point of the route). A later departure is
listed after the changes at sea: its size is hours, not knots.

No forecast (outside the forecast's area or time, or a missing value), a sea outside the cube or
a speed outside the cube's range is "no data", never safe.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from polarguide import units
from polarguide.cube import query as query_mod
from polarguide.errors import InputError
from polarguide.guidance import advice as advice_mod
from polarguide.guidance import live as live_mod
from polarguide.risk.zones import (
    CAPSIZE,
    CAUTION,
    DANGER,
    NO_DATA,
    SAFE,
    ZONE_NAMES,
    Thresholds,
)
from polarguide.voyage.forecast import (
    PERIOD_KINDS,
    SYSTEM_NAMES,
    Forecast,
    interp_field,
    tp_from_period,
)
from polarguide.voyage.route import Plan, format_time, positions_at, with_leg_speed

if TYPE_CHECKING:
    from polarguide.ship.model import Ship

__all__ = [
    "BOTH_MATTER_RATIO",
    "MATTER_HS_M",
    "Change",
    "SeaAtShip",
    "Voyage",
    "VoyageStep",
    "assess_voyage",
    "clear_options",
    "step_times",
    "voyage_thresholds",
]

MATTER_HS_M = 1.0
"""A wave system lower than this is not assessed on its own (a parametric-roll hazard needs
waves of some height; the cube's lowest Hs is typically 2 m). [m]"""
BOTH_MATTER_RATIO = 0.5
"""Two systems both matter when the lower's Hs is at least this fraction of the higher's (a
quarter of its energy). [-]"""
DEFAULT_MAX_DELAY_H = 48.0
"""Longest later departure searched. [h]"""
NOT_SAFE = (CAUTION, DANGER, CAPSIZE)


@dataclass
class SeaAtShip:
    """One wave system at the ship at one step.

    Attributes
    ----------
    system : str
    hs_m, from_deg : float
        [m], true direction the waves come from [deg]
    period_s : float
        As forecast. [s]
    period_kind : str
    tp_s : float
        The cube's peak period it converts to. [s]
    tp_alt_s : tuple of float
        Peak periods of the other meanings of an uncertain period. [s]
    heading_deg : float
        Wave heading mu, 0 = following, 180 = head seas. [deg]
    relative_deg : float
        Bearing of the waves' origin from the bow, clockwise. [deg]
    zone : int
        Cube zone of this system alone (NO_DATA when not assessed).
    p_caution, p_danger : float
        Upper bounds of P(roll > caution / danger angle within the exposure), cube. [-]
    max_roll_deg : float
        The cube's maximum-roll statistic in the cell. [deg]
    matters : bool
    text : str
    """

    system: str
    hs_m: float
    from_deg: float
    period_s: float
    period_kind: str
    tp_s: float
    tp_alt_s: tuple = ()
    heading_deg: float = float("nan")
    relative_deg: float = float("nan")
    zone: int = NO_DATA
    p_caution: float = float("nan")
    p_danger: float = float("nan")
    max_roll_deg: float = float("nan")
    matters: bool = False
    text: str = ""


@dataclass
class Change:
    """One change that clears a step.

    Attributes
    ----------
    kind : str
        ``"slower"``, ``"faster"`` (speed on that leg), ``"port"``, ``"starboard"`` (course
        offset), ``"later departure"``.
    course_deg, speed_kn : float
        Course and speed of the change. [deg], [kn]
    change : float
        Its size: degrees, knots or hours. [deg], [kn], [h]
    distance_kn : float
        The bridge page's ranking key (NaN for a later departure). [kn]
    delay_h : float
        [h]
    text : str
    """

    kind: str
    course_deg: float
    speed_kn: float
    change: float
    distance_kn: float = float("nan")
    delay_h: float = 0.0
    text: str = ""


@dataclass
class LegChange:
    """Another speed for a whole leg, checked by screening the voyage again with it.

    Attributes
    ----------
    leg : int
        Leg index (leg ``i`` ends at waypoint ``i + 1``).
    planned_kn, speed_kn : float
        Planned and changed speed on the leg. [kn]
    before, after : int
        Steps of that leg in caution, danger, capsize risk or without forecast, before and
        after the change.
    worst_after : int
        Worst zone of the whole voyage after the change (later legs are sailed later).
    arrival_s : float
        Arrival after the change. [s since 1970 UTC]
    text : str
    """

    leg: int
    planned_kn: float
    speed_kn: float
    before: int
    after: int
    worst_after: int
    arrival_s: float
    text: str = ""

    @property
    def clears(self) -> bool:
        return self.after == 0


@dataclass
class VoyageStep:
    """The voyage at one time step."""

    time_s: float
    lat_deg: float
    lon_deg: float
    course_deg: float
    speed_kn: float
    leg: int
    sailing: bool
    seas: list = field(default_factory=list)
    forecast: bool = True
    dominant: str = ""
    zone_cube: int = NO_DATA
    zone: int = NO_DATA
    zone_source: str = "cube"
    live_text: str = ""
    changes: list = field(default_factory=list)
    text: str = ""

    @property
    def zone_name(self) -> str:
        return ZONE_NAMES[self.zone]

    @property
    def advice_text(self) -> str:
        if self.zone == SAFE:
            return ""
        if not self.changes:
            return "no change found" if self.zone != NO_DATA else ""
        return self.changes[0].text


@dataclass
class Voyage:
    """A screened voyage: steps, what it was made from, and how long it took."""

    steps: list
    plan: Plan
    forecast: Forecast
    cube: str
    loading: str
    gm_m: float
    thresholds: Thresholds
    notes: list = field(default_factory=list)
    elapsed_s: float = 0.0
    live_elapsed_s: float = 0.0
    live_points: int = 0
    leg_changes: list = field(default_factory=list)

    @property
    def zones(self) -> np.ndarray:
        return np.array([s.zone for s in self.steps], int)

    def worst(self) -> int:
        return int(query_mod.worst_zone(*self.zones)) if self.steps else NO_DATA

    def provenance(self) -> dict:
        return {"route": self.plan.route.name, "route_file": self.plan.route.source,
                "route_format": ("RTZ " + self.plan.route.version
                                 if self.plan.route.version != "csv" else "CSV"),
                "schedule": self.plan.schedule, "forecast": self.forecast.describe(),
                "forecast_centre": self.forecast.centre,
                "forecast_run": format_time(self.forecast.run_time_s),
                "forecast_files": list(self.forecast.sources),
                "forecast_variants": list(self.forecast.variants), "cube": self.cube,
                "loading": self.loading, "gm_m": self.gm_m,
                "caution_deg": self.thresholds.caution_deg,
                "danger_deg": self.thresholds.danger_deg,
                "exposure_h": self.thresholds.exposure_h,
                "confidence": self.thresholds.confidence, "p_limit": self.thresholds.p_limit}


# ----------------------------------------------------------------------------------------------
def step_times(plan: Plan, step_h: float = 3.0) -> np.ndarray:
    """Times from departure to arrival every ``step_h`` hours (arrival included). [s]"""
    if not (np.isfinite(step_h) and step_h > 0):
        raise InputError("must be > 0", field="--step-h", value=step_h)
    t0, t1 = plan.departure_s, plan.arrival_s
    n = math.floor((t1 - t0) / (3600.0 * step_h) + 1e-9)
    t = t0 + 3600.0 * step_h * np.arange(n + 1)
    if t1 - t[-1] > 1.0:
        t = np.append(t, t1)
    return t


def voyage_thresholds(guide: query_mod.CubeGuide, loading: str, max_roll_deg: float | None = None,
                      source: str | None = None) -> Thresholds:
    """The cube's zone rule with the danger angle: the given roll limit (RTZ ``vesselMaxRoll``),
    else the loading's ``max_roll_deg`` (the cube's record of it), else the cube's default."""
    if max_roll_deg is None or not np.isfinite(max_roll_deg):
        return guide.thresholds(loading)
    t = guide.thresholds(loading)
    if not max_roll_deg > t.caution_deg:
        raise InputError(f"the roll limit {max_roll_deg:g} deg is not above the caution angle "
                         f"{t.caution_deg:g} deg", source=source,
                         field="routeInfo/@vesselMaxRoll", value=max_roll_deg)
    return guide.thresholds(loading, danger_deg=float(max_roll_deg))


def _pick_systems(forecast: Forecast):
    names = list(forecast.systems)
    parts = [n for n in ("swell1", "swell2", "swell3") if n in names]
    chosen = []
    if "wind_sea" in names:
        chosen.append("wind_sea")
    if parts:
        chosen += parts
    elif "swell" in names:
        chosen.append("swell")
    if not chosen:
        chosen = ["total"] if "total" in names else names[:1]
    return chosen


def _cube_spectrum(guide):
    a = guide.attrs
    try:
        gamma = float(a.get("gamma", 3.3))
    except (TypeError, ValueError):
        gamma = 3.3
    return str(a.get("spectrum", "jonswap")), gamma


def _slice_zone(pslice, speed_kn, mu, thr):
    z = int(pslice.zone_at(speed_kn, mu))
    pc = pslice.p_upper_at(speed_kn, mu, thr.caution_deg)
    pd = pslice.p_upper_at(speed_kn, mu, thr.danger_deg)
    r = float(pslice.value_at(speed_kn, mu))
    return z, pc, pd, r


def clear_options(slices: Sequence[tuple[query_mod.PolarSlice, float]], course_deg: float,
                  speed_kn: float, *, min_speed_kn: float, max_speed_kn: float,
                  course_step_deg: float = 1.0, speed_step_kn: float = 0.5,
                  course_margin_deg: float | None = None,
                  speed_margin_kn: float | None = None) -> list[advice_mod.Option]:
    """Course and speed changes safe for every wave system, found and ranked as
    :func:`polarguide.guidance.advice.recommend` finds and ranks its options.

    Parameters
    ----------
    slices : sequence of (PolarSlice, float)
        The polar of each system that matters and the true direction its waves come from [deg].
    course_deg, speed_kn : float
        Own course [deg] and speed [kn].
    min_speed_kn, max_speed_kn : float
        Speeds a change may use. [kn]
    course_step_deg, speed_step_kn, course_margin_deg, speed_margin_kn : float
        As :func:`polarguide.guidance.advice.recommend`. [deg], [kn]

    Returns
    -------
    list of polarguide.guidance.advice.Option
        Smallest move of the speed vector's tip first; with one system the options of
        :func:`polarguide.guidance.advice.recommend` (no screening).
    """
    safe_box = advice_mod._safe_box
    # the bridge page's margins: the course a helmsman holds and one speed step of the cube;
    # changes the ship could not hold apart from the present ones are not offered
    if course_margin_deg is None:
        course_margin_deg = advice_mod.HELM_TOLERANCE_DEG
    if speed_margin_kn is None:
        speed_margin_kn = advice_mod.speed_tolerance_kn(slices[0][0])
    min_course_change, min_speed_change = 2.0 * course_margin_deg, 2.0 * speed_margin_kn

    def ok(courses, speeds):
        res = None
        for ps, frm in slices:
            r = safe_box(ps, courses, speeds, frm, course_margin_deg, speed_margin_kn,
                         min_speed_kn, max_speed_kn)
            res = r if res is None else (res & r)
        return res

    ps0, frm0 = slices[0]
    options = []
    deltas = np.arange(course_step_deg, 180.0 + 1e-9, course_step_deg)
    deltas = deltas[deltas >= min_course_change - 1e-9]
    for kind, sign in (("starboard", +1), ("port", -1)):
        courses = units.wrap360(course_deg + sign * deltas)
        hit = np.flatnonzero(ok(courses, speed_kn))
        if hit.size:
            i = hit[0]
            d, c = float(deltas[i]), float(courses[i])
            mu = float(units.wave_heading_from_true(c, frm0))
            options.append(advice_mod.Option(kind, c, float(speed_kn), d, mu,
                                           float(ps0.value_at(speed_kn, mu)),
                                           2 * speed_kn * math.sin(math.radians(d) / 2)))
    mu0 = float(units.wave_heading_from_true(course_deg, frm0))
    for kind in ("slower", "faster"):
        cands = advice_mod._speed_candidates(float(speed_kn), min_speed_kn, max_speed_kn,
                                           speed_step_kn, kind == "slower")
        cands = cands[np.abs(cands - float(speed_kn)) >= min_speed_change - 1e-9]
        if cands.size == 0:
            continue
        hit = np.flatnonzero(ok(np.full(cands.shape, float(course_deg)), cands))
        if hit.size:
            v = float(cands[hit[0]])
            options.append(advice_mod.Option(kind, float(units.wrap360(course_deg)), v,
                                           abs(v - speed_kn), mu0, float(ps0.value_at(v, mu0)),
                                           abs(v - speed_kn)))
    options.sort(key=lambda o: (o.distance_kn, o.change))
    return options


def _systems_at(forecast, chosen, lat, lon, t, spectrum, gamma):
    """Per system: (hs, from, period, kind, tp, tp_alts) arrays at the points."""
    fields = {}
    for name in chosen:
        s = forecast.systems[name]
        hs = interp_field(s.hs, lat, lon, t)
        frm = interp_field(s.direction, lat, lon, t, angle=True)
        per = interp_field(s.period, lat, lon, t)
        conv = np.vectorize(lambda p, k=s.period_kind: tp_from_period(p, k, spectrum, gamma)[0])
        tp = conv(per) if per.size else per
        alts = tuple(np.vectorize(lambda p, k=k: tp_from_period(p, k, spectrum, gamma)[0])(per)
                     for k in s.alternatives) if per.size else ()
        fields[name] = (hs, frm, per, s.period_kind, tp, alts)
    return fields


def _assess_point(guide, loading, gm_m, thr, chosen, fields, j, course, speed):
    """Seas and cube zone at point j of ``fields``; returns (seas, forecast_ok, slices)."""
    seas, ok, slices = [], True, []
    for name in chosen:
        hs, frm, per, kind, tp, alts = fields[name]
        sea = SeaAtShip(name, float(hs[j]), float(frm[j]), float(per[j]), kind, float(tp[j]),
                        tuple(float(a[j]) for a in alts))
        if not all(np.isfinite(x) for x in (sea.hs_m, sea.from_deg, sea.period_s)):
            ok = False
            sea.text = "no forecast"
        seas.append(sea)
    if not ok:
        return seas, False, []
    top = max(s.hs_m for s in seas)
    for s in seas:
        s.matters = s.hs_m >= MATTER_HS_M or s.hs_m >= top - 1e-12
    for s in seas:
        s.heading_deg = float(units.wave_heading_from_true(course, s.from_deg))
        s.relative_deg = float(units.relative_wave_bearing(course, s.from_deg))
        if not s.matters:
            s.text = f"below {MATTER_HS_M:g} m: not assessed alone"
            continue
        ps = guide.query(loading, gm_m, s.hs_m, s.tp_s, thr)
        s.zone, s.p_caution, s.p_danger, s.max_roll_deg = _slice_zone(ps, speed, s.heading_deg,
                                                                      thr)
        slices.append((ps, s.from_deg))
        if not ps.in_range:
            s.text = "; ".join(n.text for n in ps.notes if n.level in ("warning", "error"))
        for tpa in s.tp_alt_s:
            if not np.isfinite(tpa) or abs(tpa - s.tp_s) < 1e-9:
                continue
            pa = guide.query(loading, gm_m, s.hs_m, tpa, thr)
            za = int(pa.zone_at(speed, s.heading_deg))
            if pa.in_range and za != NO_DATA and s.zone != NO_DATA and int(
                    query_mod.worst_zone(za, s.zone)) != s.zone:
                s.text = (f"worse if the period is read otherwise (Tp {tpa:.1f} s: "
                          f"{ZONE_NAMES[za]})")
                s.zone = za
            if pa.in_range:
                slices.append((pa, s.from_deg))
    return seas, True, slices


def assess_voyage(plan: Plan, forecast: Forecast, guide: query_mod.CubeGuide, loading: str,
                  gm_m: float, *, step_h: float = 3.0, thresholds: Thresholds | None = None,
                  max_delay_h: float = DEFAULT_MAX_DELAY_H, live: bool = False,
                  live_points: int = 10, live_budget_s: float = 120.0,
                  ship: Ship | str | None = None, live_realizations: int | None = None,
                  simulate: Callable[..., Any] | None = None,
                  progress: Callable[..., Any] | None = None, advise: bool = True,
                  window_s: tuple[float, float] | None = None) -> Voyage:
    """Screen a planned voyage against the forecast and the cube.

    Parameters
    ----------
    plan : Plan
    forecast : Forecast
    guide : polarguide.cube.query.CubeGuide
    loading : str
    gm_m : float
        GM, free-surface corrected. [m]
    step_h : float
        Time step. [h]
    thresholds : Thresholds, optional
        Zone rule; default the cube's for the loading (:func:`voyage_thresholds`).
    max_delay_h : float
        Longest later departure searched. [h]
    live : bool
        Run the live two-system assessment where two systems both matter.
    live_points : int
        At most this many steps assessed live (worst cube zone first).
    live_budget_s : float
        Wall-clock budget of the live assessment. [s]
    ship : str or Ship, optional
        Ship for the live assessment; default the cube's ``ship_path`` / ``ship_key``.
    live_realizations : int, optional
    simulate : callable, optional
        Stand-in for the live simulation (tests).
    progress : callable, optional
        ``progress(n)`` after each step.
    advise : bool
        Search the changes that clear each step.
    window_s : tuple of float, optional
        Only the steps in ``[start, end]`` (the plan's time grid kept). [s since 1970 UTC]

    Returns
    -------
    Voyage
    """
    t_start = time.perf_counter()
    if loading not in guide.loadings:
        raise InputError(f"not in the cube (it has {', '.join(guide.loadings)})",
                         field="--loading", value=loading)
    if gm_m is None or not np.isfinite(gm_m):
        raise InputError("no GM: give --gm or vesselGM in the route's routeInfo", field="--gm")
    thr = thresholds or voyage_thresholds(guide, loading)
    spectrum, gamma = _cube_spectrum(guide)
    chosen = _pick_systems(forecast)
    times = step_times(plan, step_h)
    if window_s is not None:
        times = times[(times >= window_s[0] - 1e-6) & (times <= window_s[1] + 1e-6)]
    pos = positions_at(plan, times)
    fields = _systems_at(forecast, chosen, pos["lat_deg"], pos["lon_deg"], times, spectrum,
                         gamma)
    glo, ghi = guide.speed_limits()
    notes = list(forecast.notes)
    notes.append(f"systems assessed: {', '.join(SYSTEM_NAMES[c] for c in chosen)}")
    for c in chosen:
        sf = forecast.systems[c]
        notes.append(f"{SYSTEM_NAMES[c]}: fields {', '.join(sf.variables)}; period read as "
                     f"{PERIOD_KINDS[sf.period_kind]}"
                     + (f" (also as {', '.join(sf.alternatives)})" if sf.alternatives else "")
                     + f", converted to Tp for the cube's {spectrum} spectrum")
    steps = []
    for j, t in enumerate(times):
        course, speed = float(pos["course_deg"][j]), float(pos["speed_kn"][j])
        st = VoyageStep(float(t), float(pos["lat_deg"][j]), float(pos["lon_deg"][j]), course,
                        speed, int(pos["leg"][j]), bool(pos["sailing"][j]))
        seas, ok, slices = _assess_point(guide, loading, gm_m, thr, chosen, fields, j, course,
                                         speed)
        st.seas, st.forecast = seas, ok
        if not ok:
            st.zone_cube = st.zone = NO_DATA
            st.text = "NO FORECAST at this time and place: not assessed (never safe)"
        else:
            mat = [s for s in seas if s.matters]
            st.dominant = max(mat, key=lambda s: s.hs_m).system
            st.zone_cube = st.zone = int(query_mod.worst_zone(*[s.zone for s in mat]))
            drv = max(mat, key=lambda s: query_mod._RANK[s.zone])
            st.text = (f"{ZONE_NAMES[st.zone].upper()} ({SYSTEM_NAMES[drv.system]}: Hs "
                       f"{drv.hs_m:.1f} m, Tp {drv.tp_s:.1f} s, "
                       f"{advice_mod.sea_description(course, drv.from_deg)})")
            if st.zone == NO_DATA:
                st.text = "NOT ASSESSED: " + (drv.text or "outside the cube")
            if advise and st.zone in NOT_SAFE:
                st.changes = _changes(plan, forecast, guide, loading, gm_m, thr, chosen, st,
                                      slices, glo, ghi, step_h, max_delay_h, spectrum, gamma)
        steps.append(st)
        if progress is not None:
            progress(1)
    voy = Voyage(steps, plan, forecast, guide.source_path, loading, float(gm_m), thr, notes)
    if advise:
        voy.leg_changes = leg_speed_changes(voy, guide, step_h=step_h)
    if live:
        _live(voy, guide, ship, live_points, live_budget_s, live_realizations, simulate)
    voy.elapsed_s = time.perf_counter() - t_start
    return voy


def _leg_limits(plan, leg, glo, ghi):
    lo, hi = glo, ghi
    if 0 <= leg < len(plan.route.waypoints) - 1:
        lg = plan.route.waypoints[leg + 1].leg
        if np.isfinite(lg.speed_min_kn):
            lo = max(lo, lg.speed_min_kn)
        if np.isfinite(lg.speed_max_kn):
            hi = min(hi, lg.speed_max_kn)
    return lo, hi


def _changes(plan, forecast, guide, loading, gm_m, thr, chosen, st, slices, glo, ghi, step_h,
             max_delay_h, spectrum, gamma):
    out = []
    lo, hi = _leg_limits(plan, st.leg, glo, ghi)
    legname = ""
    if st.leg >= 0:
        a, b = plan.route.waypoints[st.leg], plan.route.waypoints[st.leg + 1]
        legname = f"leg {st.leg + 1} ({a.name} - {b.name})"
    if st.sailing and slices and lo <= hi:
        for o in clear_options(slices, st.course_deg, st.speed_kn, min_speed_kn=lo,
                               max_speed_kn=hi):
            if o.kind in ("slower", "faster"):
                txt = (f"{'reduce' if o.kind == 'slower' else 'increase'} speed to "
                       f"{o.speed_kn:.1f} kn on {legname} (planned {st.speed_kn:.1f} kn)")
            else:
                txt = (f"offset course {o.change:.0f} deg to {o.kind}, to "
                       f"{advice_mod._deg(o.course_deg)} (keep {o.speed_kn:.1f} kn)")
            out.append(Change(o.kind, o.course_deg, o.speed_kn, o.change, o.distance_kn, 0.0,
                              txt))
    # later departure: same point of the route, later time
    delays = step_h * np.arange(1, math.floor(max_delay_h / step_h + 1e-9) + 1)
    if delays.size:
        n = delays.size
        lat = np.full(n, st.lat_deg)
        lon = np.full(n, st.lon_deg)
        tt = st.time_s + 3600.0 * delays
        f2 = _systems_at(forecast, chosen, lat, lon, tt, spectrum, gamma)
        order = sorted(chosen, key=lambda c: -int(query_mod._RANK[next(
            (x.zone for x in st.seas if x.system == c and x.matters), SAFE)]))
        for k in range(n):
            ok, z = _safe_later(guide, loading, gm_m, thr, order, f2, k, st.course_deg,
                                st.speed_kn)
            if not ok:
                break                        # beyond the forecast: nothing known
            if z == SAFE:
                d = float(delays[k])
                out.append(Change("later departure", st.course_deg, st.speed_kn, d,
                                  float("nan"), d,
                                  f"depart {d:g} h later (here at {format_time(tt[k])})"))
                break
    return out


def _not_clear(steps, leg):
    return sum(1 for s in steps if s.leg == leg and s.sailing and s.zone != SAFE)


def leg_speed_changes(voy: Voyage, guide: query_mod.CubeGuide, *, step_h: float = 3.0,
                      max_candidates: int = 6) -> list[LegChange]:
    """For every leg with steps not safe: the speed on that leg, nearest the planned one first,
    that clears every step of the leg when the voyage is screened again with it.

    The candidates are the speeds the steps' own changes name (:func:`clear_options`). The
    later legs are then sailed at other times, so the whole voyage is screened again and its
    worst zone reported. Where no candidate clears the leg, the one that leaves the fewest steps
    not safe is given, and says so.

    Returns
    -------
    list of LegChange
    """

    out = []
    plan = voy.plan
    for leg in sorted({s.leg for s in voy.steps if s.leg >= 0 and s.sailing
                       and s.zone in NOT_SAFE}):
        planned = float(plan.leg_speed_kn[leg])
        named = sorted({round(c.speed_kn, 3) for s in voy.steps if s.leg == leg
                        for c in s.changes if c.kind in ("slower", "faster")},
                       key=lambda v: abs(v - planned))
        lo, hi = _leg_limits(plan, leg, *guide.speed_limits())
        beyond = []                   # further the same way, a knot at a time, to the limits
        for v in named[-1:]:
            sign = 1.0 if v > planned else -1.0
            beyond = [float(x) for x in np.arange(v + sign, hi + 1e-9 if sign > 0 else
                                                  lo - 1e-9, sign)]
        cands = (named + beyond)[:max_candidates]
        before = _not_clear(voy.steps, leg)
        best = None
        for v in cands:                     # the leg alone first
            p2 = with_leg_speed(plan, leg, v)
            alt = assess_voyage(p2, voy.forecast, guide, voy.loading, voy.gm_m,
                                step_h=step_h, thresholds=voy.thresholds, advise=False,
                                window_s=(p2.depart_s[leg], p2.arrive_s[leg + 1]))
            after = _not_clear(alt.steps, leg)
            if best is None or after < best[1]:
                best = (p2, after)
            if after == 0:
                break
        if best is None:
            continue
        p2, after = best                    # then the whole voyage at that speed
        whole = assess_voyage(p2, voy.forecast, guide, voy.loading, voy.gm_m, step_h=step_h,
                              thresholds=voy.thresholds, advise=False)
        best = LegChange(leg, planned, float(p2.leg_speed_kn[leg]), before,
                         _not_clear(whole.steps, leg), whole.worst(), p2.arrival_s)
        a, b = plan.route.waypoints[leg], plan.route.waypoints[leg + 1]
        shift_h = (best.arrival_s - plan.arrival_s) / 3600.0
        what = ("every step of the leg safe" if best.clears else
                f"{best.after} of its {best.before} steps still not safe")
        best.text = (f"leg {leg + 1} ({a.name} - {b.name}) at {best.speed_kn:.1f} kn instead "
                     f"of {planned:.1f} kn: {what}; arrival {format_time(best.arrival_s)} "
                     f"({shift_h:+.1f} h), worst on the voyage then "
                     f"{ZONE_NAMES[best.worst_after]}")
        out.append(best)
    return out


def _safe_later(guide, loading, gm_m, thr, order, fields, j, course, speed):
    """(forecast known, SAFE or the first zone found not safe) at point j, the systems read
    in ``order`` (the step's worst first) and the reading stopped at the first not safe; the
    rule of :func:`_assess_point`."""
    vals = []
    for name in order:
        hs, frm, per, _, tp, alts = fields[name]
        v = (float(hs[j]), float(frm[j]), float(per[j]))
        if not all(np.isfinite(x) for x in v):
            return False, NO_DATA
        vals.append((name, v, float(tp[j]), tuple(float(a[j]) for a in alts)))
    top = max(v[1][0] for v in vals)
    for name, (h, frm, _), tp, alts in vals:
        if not (h >= MATTER_HS_M or h >= top - 1e-12):
            continue
        mu = float(units.wave_heading_from_true(course, frm))
        for t in (tp,) + alts:
            if t != tp and not np.isfinite(t):
                continue
            ps = guide.query(loading, gm_m, h, t, thr)
            if t != tp and not ps.in_range:
                continue
            z = int(ps.zone_at(speed, mu))
            if z != SAFE:
                return True, z
    return True, SAFE


def _live(voy, guide, ship, live_points, budget_s, realizations, simulate):
    cand = [s for s in voy.steps if s.forecast and s.sailing and s.zone != NO_DATA]
    both = []
    for s in cand:
        mat = sorted([x for x in s.seas if x.matters], key=lambda x: -x.hs_m)
        if len(mat) >= 2 and mat[1].hs_m >= BOTH_MATTER_RATIO * mat[0].hs_m:
            both.append((s, mat[:2]))
    both.sort(key=lambda p: (-int(query_mod._RANK[p[0].zone_cube]), p[0].time_s))
    both = both[:max(0, int(live_points))]
    if not both:
        voy.notes.append("live two-system assessment: no step where two systems both matter")
        return
    if ship is None:
        a = guide.attrs
        p = a.get("ship_path")
        ship = str(p) if p and Path(str(p)).exists() else a.get("ship_key")
    if ship is None:
        voy.notes.append("live two-system assessment not available: the cube names no ship")
        return
    t0 = time.perf_counter()
    done = 0
    for s, mat in both:
        left = budget_s - (time.perf_counter() - t0)
        if left <= 0:
            s.live_text = f"live: not assessed (the {budget_s:g} s budget was used up)"
            continue
        res = live_mod.assess_now(
            ship, voy.loading, voy.gm_m, [(x.hs_m, x.tp_s, x.from_deg) for x in mat],
            [("own ship", s.course_deg, s.speed_kn)], voy.thresholds,
            realizations=realizations or live_mod.DEFAULT_REALIZATIONS,
            spreading_s=live_mod.cube_spreading_s(guide.attrs), budget_s=left,
            simulate=simulate, model=str(guide.attrs.get("model", "1.5dof")))
        p = res.points[0] if res.points else None
        if p is None or p.zone == NO_DATA or not res.ok:
            s.live_text = "live: not assessed" + (f" ({res.message})" if not res.ok else "")
            continue
        done += 1
        s.zone = int(p.zone)
        s.zone_source = "live"
        s.live_text = (f"live two-system: {ZONE_NAMES[p.zone]} (P(roll > "
                       f"{voy.thresholds.caution_deg:g} deg) <= {p.p_upper_caution:.0%}, "
                       f"> {voy.thresholds.danger_deg:g} deg <= {p.p_upper_danger:.0%}; cube "
                       f"{ZONE_NAMES[s.zone_cube]}; {p.elapsed_s:.0f} s)")
        if s.zone == SAFE:
            s.changes = []
    voy.live_elapsed_s = time.perf_counter() - t0
    voy.live_points = done
    voy.notes.append(f"live two-system assessment on {done} of {len(both)} steps in "
                     f"{voy.live_elapsed_s:.0f} s (budget {budget_s:g} s)")
