"""Live assessment of the sea as it is: a swell plus a wind sea, simulated now.

The cube holds one wave system per sea state. Accident reports of container losses name a long
swell under a modest wind sea, so the bridge can enter a second system and ask for an
assessment *now*: :func:`assess_now` runs :func:`polarguide.roll.simulate.simulate_statistics` (the
cube's own roll model, named by its ``model`` attribute, its exposure, its spreading and its
confidence bounds) at the current course and speed and at the recommended alternatives, and
classifies each point with the cube's zone rule (:func:`polarguide.risk.zones.classify_probability` on the upper confidence bounds).

Every result says that it is a live simulation, how many realisations of how long, when it was
made and for which inputs; the dashboard marks it out of date as soon as any input changes.
Points run one after the other within a time budget; points the budget leaves out are reported
as not assessed, never as safe.
"""

from __future__ import annotations

import logging
import math
import threading
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from polarguide import units
from polarguide.errors import InputError
from polarguide.risk.zones import NO_DATA, ZONE_NAMES, Thresholds, classify_probability

if TYPE_CHECKING:
    from collections.abc import Callable, Mapping, Sequence
    from os import PathLike
    from typing import Any

    from polarguide.ship.model import Ship

log = logging.getLogger(__name__)

__all__ = ["LivePoint", "LiveResult", "assess_now", "signed_wave_heading_deg",
           "DEFAULT_REALIZATIONS", "DEFAULT_BUDGET_S", "cube_spreading_s", "prepare",
           "prepare_in_background", "readiness"]

DEFAULT_REALIZATIONS = 22
"""Realisations per point: the fewest with which a point without any exceedance can be shown
safe at 90 % confidence and a 10 % limit (:func:`polarguide.risk.zones.realizations_for_clear_safe`),
the cube's largest adaptive effort. [-]"""

MIN_OPTION_REALIZATIONS = 6
"""Fewest realisations an option is assessed with when the budget is short. [-]"""

DEFAULT_BUDGET_S = 30.0
"""Wall-clock budget of one assessment on the bridge computer; points beyond it are reported
not assessed. [s]"""


_READY = {}          # (ship key, loading, model) -> seconds it took; absent while building
_BUILDING = {}       # key -> (start time (perf_counter), threading.Event set when done)
_LOCK = threading.Lock()


def _key(ship, loading, model):
    return (str(getattr(ship, "path", ship)), str(loading), str(model))


def prepare(ship: Ship | str | PathLike[str], loading: str, model: str = "1.5dof") -> float:
    """Make the live model ready: the ship, the hp tables (from the disk cache, else built and
    cached) and the compiled kernels, by one tiny run. Returns the seconds it took."""
    from polarguide.roll.simulate import simulate_statistics
    from polarguide.sea.shortcrested import WaveSystem
    from polarguide.ship.model import Ship, load_ship

    key = _key(ship, loading, model)
    if key in _READY:
        return 0.0
    t0 = time.perf_counter()
    with _LOCK:
        other = _BUILDING.get(key)
        if other is None:
            _BUILDING[key] = (t0, threading.Event())
    if other is not None:                 # another thread prepares it: wait for that one
        other[1].wait()
        return time.perf_counter() - t0
    try:
        sh = ship if isinstance(ship, Ship) else load_ship(ship)
        extra = {} if model == "1.5dof" else {"model": model}
        simulate_statistics(sh, loading, None, [WaveSystem(2.0, 10.0, 180.0)], 5.0,
                            realizations=1, exposure_h=60.0 / 3600.0, warmup_s=10.0,
                            thresholds_deg=(15.0, 25.0), **extra)
        took = time.perf_counter() - t0
        _READY[key] = took
        return took
    finally:
        with _LOCK:
            _, done = _BUILDING.pop(key)
        done.set()


def prepare_in_background(ship: Ship | str | PathLike[str], loadings: Sequence[str],
                          model: str = "1.5dof") -> threading.Thread:
    """:func:`prepare` every loading in a daemon thread (the server calls it at start)."""
    def run():
        for ld in loadings:
            try:
                prepare(ship, ld, model)
            except Exception:  # the press itself reports any failure
                log.exception("live model preparation failed")
    t = threading.Thread(target=run, name="polarguide-live-prepare", daemon=True)
    t.start()
    return t


def readiness(ship: Ship | str | PathLike[str], loading: str,
              model: str = "1.5dof") -> tuple[str, float]:
    """``("ready", seconds it took)``, ``("preparing", seconds so far)`` or
    ``("cold", 0)``."""
    key = _key(ship, loading, model)
    if key in _READY:
        return "ready", _READY[key]
    with _LOCK:
        b = _BUILDING.get(key)
    if b is not None:
        return "preparing", time.perf_counter() - b[0]
    return "cold", 0.0


def signed_wave_heading_deg(course_deg: float, wave_from_deg: float) -> float:
    """Wave heading relative to the ship, signed: 180 = head seas, 0 = following, positive
    when the waves come from the starboard side (the convention of
    :class:`polarguide.sea.shortcrested.WaveSystem`). [deg]"""
    rel = float(units.relative_wave_bearing(course_deg, wave_from_deg))   # 0 ahead, 90 stbd
    return 180.0 - rel if rel <= 180.0 else -(rel - 180.0)


def cube_spreading_s(attrs: Mapping[str, Any]) -> float:
    """The cube's wave spreading: its ``spreading_s`` (-1 or absent in a long-crested cube:
    ``math.inf``). [-]"""
    try:
        s = float(attrs.get("spreading_s", -1.0))
    except (TypeError, ValueError):
        return math.inf
    return s if s > 0 else math.inf


@dataclass
class LivePoint:
    """One assessed course and speed.

    Attributes
    ----------
    label : str
        ``"own ship"`` or ``"option N"``.
    course_deg, speed_kn : float
        True course [deg] and speed [kn].
    zone : int
        Zone by the cube's rule; NO_DATA when not assessed.
    p_upper_caution, p_upper_danger : float
        Upper confidence bounds of P(roll > caution / danger angle within the exposure). [-]
    most_probable_max_deg : float
        Most probable maximum roll in the exposure. [deg]
    capsizes : int
        Realisations that capsized. [-]
    elapsed_s : float
        Wall time of this point. [s]
    note : str
    """

    label: str
    course_deg: float
    speed_kn: float
    zone: int = NO_DATA
    p_upper_caution: float = float("nan")
    p_upper_danger: float = float("nan")
    most_probable_max_deg: float = float("nan")
    capsizes: int = 0
    elapsed_s: float = 0.0
    note: str = ""
    realizations: int = 0


@dataclass
class LiveResult:
    """An assessment: its points, its effort and its inputs.

    Attributes
    ----------
    points : list of LivePoint
    realizations : int
    exposure_h : float
        [h]
    elapsed_s : float
        Wall time of the whole assessment. [s]
    budget_s : float
        [s]
    signature : tuple
        The inputs it was made for (the dashboard compares it with the current ones).
    systems_text : str
        The wave systems in words.
    ok : bool
    message : str
    """

    points: list = field(default_factory=list)
    realizations: int = 0
    exposure_h: float = 0.0
    elapsed_s: float = 0.0
    budget_s: float = DEFAULT_BUDGET_S
    signature: tuple = ()
    systems_text: str = ""
    ok: bool = True
    message: str = ""
    angles_deg: tuple = ()


def assess_now(ship: Ship | str | PathLike[str], loading: str, gm_m: float | None,
               systems_true: Sequence[tuple[float, float, float]],
               points: Sequence[tuple[str, float, float]], thresholds: Thresholds, *,
               realizations: int = DEFAULT_REALIZATIONS, exposure_h: float | None = None,
               spreading_s: float = math.inf, budget_s: float = DEFAULT_BUDGET_S,
               seed: int = 1, signature: Sequence[Any] = (),
               simulate: Callable[..., Mapping[str, Any]] | None = None,
               clock: Callable[[], float] = time.perf_counter, model: str = "1.5dof",
               progress: Callable[[int, int, float], object] | None = None,
               min_realizations: int = MIN_OPTION_REALIZATIONS) -> LiveResult:
    """Simulate the sea now at several courses and speeds and classify each by the zone rule.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship or str
        The ship (file or shipped name).
    loading : str
    gm_m : float
        GM. [m]
    systems_true : sequence of (float, float, float)
        ``(hs_m, tp_s, from_deg)``: significant height [m], peak period [s] and the true
        direction the waves come from [deg] of each system (wind sea, swell).
    points : sequence of (str, float, float)
        ``(label, course_deg, speed_kn)``; the first is the own ship, assessed first.
    thresholds : Thresholds
        Angles, exposure, confidence and probability limit of the zone rule.
    realizations : int
        Realisations per point. [-]
    exposure_h : float, optional
        Exposure; default ``thresholds.exposure_h``. [h]
    spreading_s : float
        cos-2s spreading of every system (``math.inf``: long-crested), as the cube. [-]
    budget_s : float
        Points are started only while the elapsed time is below this. [s]
    seed : int
        Base seed of the realisations.
    signature : tuple
        Stored in the result.
    simulate : callable, optional
        Stand-in for :func:`polarguide.roll.simulate.simulate_statistics` (tests).
    model : {"1.5dof", "hp"}
        Roll model: the cube's own (its ``model`` attribute), so that the live zones and the
        cube's come from the same physics.
    clock : callable
        Time source. [s]
    progress : callable, optional
        ``progress(done, total, elapsed_s)`` after each point (and once before the first).
    min_realizations : int
        Fewest realisations an option is run with when the budget is short: the own ship runs
        ``realizations``; the options share what the budget leaves, each with as many
        realisations as fit (never fewer than this), so that every option is assessed. Fewer
        realisations give wider confidence bounds, never a safer zone. [-]

    Returns
    -------
    LiveResult
        Never raises for bad sea input: ``ok`` False with the message naming the field.
    """
    from polarguide.sea.shortcrested import WaveSystem

    t0 = clock()
    exp_h = float(thresholds.exposure_h if exposure_h is None else exposure_h)
    res = LiveResult(realizations=int(realizations), exposure_h=exp_h, budget_s=float(budget_s),
                     signature=tuple(signature))
    res.systems_text = "; ".join(
        f"Hs {h:g} m, Tp {t:g} s from {units.wrap360(d):03.0f}° true" for h, t, d in systems_true)
    if simulate is None:
        try:
            from polarguide.roll.simulate import simulate_statistics as simulate
        except ImportError as exc:
            res.ok = False
            res.message = f"live assessment not available: {exc}"
            return res
    angles = (float(thresholds.caution_deg), float(thresholds.danger_deg))
    res.angles_deg = angles
    points = list(points)
    per_real = None                       # seconds per realisation, from the own ship's run
    if progress is not None:
        progress(0, len(points), 0.0)
    for k, (label, course, speed) in enumerate(points):
        p = LivePoint(label, float(course), float(speed))
        res.points.append(p)
        left = budget_s - (clock() - t0)
        n_real = int(realizations)
        if k > 0 and per_real is not None:
            n_left = len(points) - k
            fit = int(left / (n_left * per_real)) if per_real > 0 else n_real
            n_real = max(int(min_realizations), min(n_real, fit))
        if left <= 0 or (k > 0 and per_real is not None and n_real * per_real > left * 1.5):
            p.note = f"not assessed: the {budget_s:g} s budget was used up"
            continue
        p.realizations = n_real
        t1 = clock()
        try:
            systems = [WaveSystem(float(h), float(t), signed_wave_heading_deg(course, d),
                                  spreading_s=spreading_s) for h, t, d in systems_true]
            extra = {} if model == "1.5dof" else {"model": model}
            out = simulate(ship, loading, gm_m, systems, float(speed), realizations=n_real,
                           exposure_h=exp_h, seed=seed, thresholds_deg=angles,
                           confidence=thresholds.confidence, **extra)
        except InputError as exc:
            res.ok = False
            res.message = f"live assessment: {exc}"
            p.note = "not assessed: " + str(exc)
            break
        pe = {float(e["threshold_deg"]): float(e["p_upper"]) for e in out["p_exceed"]}
        p.p_upper_caution, p.p_upper_danger = pe[angles[0]], pe[angles[1]]
        p.most_probable_max_deg = float(out.get("most_probable_max_deg", float("nan")))
        p.capsizes = int(sum(bool(r.get("capsized")) for r in out.get("realizations", [])))
        p.zone = int(classify_probability(p.p_upper_caution, p.p_upper_danger,
                                          float(out["p_capsize"]), thresholds))
        p.elapsed_s = clock() - t1
        if k == 0:
            per_real = p.elapsed_s / max(n_real, 1)
        if progress is not None:
            progress(k + 1, len(points), clock() - t0)
    res.elapsed_s = clock() - t0
    done = sum(1 for p in res.points if p.zone != NO_DATA)
    if res.ok:
        res.message = (f"LIVE ASSESSMENT (simulated now, not from the cube): {done} of "
                       f"{len(res.points)} points, {res.realizations} realisations of "
                       f"{exp_h:g} h each, in {res.elapsed_s:.0f} s (budget {budget_s:g} s)")
    return res


def result_rows(res: LiveResult) -> list[tuple[str, float, float, str, str]]:
    """(label, course, speed, zone name, texts) rows for a table. Zone words, never colour
    alone; not-assessed points say so."""
    rows = []
    for p in res.points:
        if p.zone == NO_DATA:
            rows.append((p.label, p.course_deg, p.speed_kn, "NOT ASSESSED", p.note))
            continue
        c, d = res.angles_deg
        txt = (f"chance of roll > {c:g}° at most {p.p_upper_caution:.0%}, > {d:g}° at most "
               f"{p.p_upper_danger:.0%} ({res.exposure_h:g} h, upper bounds), most probable "
               f"max {p.most_probable_max_deg:.1f}°"
               + (f", {p.capsizes} capsized" if p.capsizes else "")
               + (f", {p.realizations} realisations" if p.realizations
                  and p.realizations != res.realizations else "")
               + f" ({p.elapsed_s:.0f} s)")
        rows.append((p.label, p.course_deg, p.speed_kn, ZONE_NAMES[p.zone].upper(), txt))
    return rows


ZONE_CODES = {name.upper(): z for z, name in ZONE_NAMES.items()}


def worst(res: LiveResult) -> int:
    """Zone of the own-ship point (NO_DATA when not assessed)."""
    return res.points[0].zone if res.points else NO_DATA

