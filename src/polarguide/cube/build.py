"""The cube: offline build of maximum roll over loading x GM x Hs x Tp x speed x heading.

A grid file (TOML, interfaces section 4) names the axes and the simulation; the build splits the
grid into one task per sea state (Hs, Tp) holding every loading, GM, speed, heading and
realisation of it (the irregular-sea series are shared by all loadings and GMs), runs the tasks on
Dask (a local cluster on all cores by default, or an existing scheduler), writes each finished
task to a parts folder so that an interrupted build resumes, and writes the final netCDF
atomically.
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
import os
import pickle
import shutil
import sys
import time
import tomllib
from concurrent.futures import CancelledError
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

import polarguide
from polarguide import __version__
from polarguide.constants import KNOT
from polarguide.cube.io import (
    COORD_ATTRS,
    VARIABLE_ATTRS,
    describe_cube,
    open_cube,
    portable_provenance,
    write_atomic_netcdf,
)
from polarguide.errors import GridFileError, InputError
from polarguide.risk import exposure
from polarguide.risk import exposure as X
from polarguide.risk.zones import DEFAULT_EXPOSURE_H, Thresholds, zone_definition_text
from polarguide.roll import hproll
from polarguide.roll.hproll import hproll_model, table_cache_path, table_input_hash
from polarguide.roll.simulate import (
    hp_drive,
    loading_model,
    peak_encounter_period,
    roll_parameters,
    run_irregular,
    run_irregular_hp_members,
    sea_drive,
)
from polarguide.sea.shortcrested import DEFAULT_SPREADING_S, WaveSystem
from polarguide.ship.model import data_dir, load_ship

if TYPE_CHECKING:
    from collections.abc import Sequence

    import xarray as xr
    from dask.distributed import Client, LocalCluster

    from polarguide.roll.hproll import HpRollModel
    from polarguide.ship.model import Ship

MODELS = ("1.5dof", "hp")
"""Roll models of a cube: "1.5dof" (roll on KN tables with heave and pitch balanced
quasi-statically on Grim's effective wave) and "hp" (roll on tables over the hull's position
relative to the surface, driven by linear dynamic heave and pitch with BEM coefficients,
:mod:`polarguide.roll.hproll`; needs the loadings' cached BEM coefficients)."""

_GRID_KEYS = {"loadings", "gm_m", "hs_m", "tp_s", "speed_kn", "heading_deg"}
_SIM_KEYS = {"model", "duration_s", "realizations", "seed", "thresholds_deg", "dt_s",
             "spectrum", "gamma", "quantile", "spreading_s", "long_crested", "exposure_h",
             "warmup_s", "confidence", "p_limit", "realizations_min", "realizations_max",
             "caution_deg", "danger_deg"}

DEFAULT_REALIZATIONS_MIN = 4
"""Fewest realisations of a cell (adaptive effort). [-]"""

DEFAULT_REALIZATIONS_MAX = 22
"""Most realisations of a cell: the fewest event-free ones whose 90 % upper bound falls below
10 % (:func:`polarguide.risk.zones.realizations_for_clear_safe`), so a cell can be shown safe. [-]"""


@dataclass(frozen=True)
class Grid:
    """A validated cube grid (axes in the units of their names)."""

    loadings: tuple
    gm_m: np.ndarray
    hs_m: np.ndarray
    tp_s: np.ndarray
    speed_kn: np.ndarray
    heading_deg: np.ndarray
    model: str = "1.5dof"
    duration_s: float = 1800.0
    realizations: int = 5
    seed: int = 1
    thresholds_deg: tuple = (15.0, 25.0, 40.0)
    dt_s: float = 0.25
    spectrum: str = "jonswap"
    gamma: float = 3.3
    quantile: float = 0.9
    spreading_s: float = 10.0
    exposure_s: float = 3600.0
    warmup_s: float = 600.0
    confidence: float = 0.9
    p_limit: float = 0.1
    realizations_min: int = 5
    realizations_max: int = 5
    caution_deg: float = 15.0
    danger_deg: float = 25.0
    text: str = ""
    source: str = ""

    @property
    def n_cells(self) -> int:
        return (len(self.loadings) * self.gm_m.size * self.hs_m.size * self.tp_s.size
                * self.speed_kn.size * self.heading_deg.size)

    @property
    def n_cases(self) -> int:
        """Realisations if every cell took the most. [-]"""
        return self.n_cells * self.realizations_max

    @property
    def n_steps(self) -> int:
        return int(round(self.duration_s / self.dt_s))

    @property
    def long_crested(self) -> bool:
        return math.isinf(self.spreading_s)

    @property
    def adaptive(self) -> bool:
        return self.realizations_max > self.realizations_min

    def schedule(self) -> list:
        """Realisation counts of the adaptive rounds, e.g. [4, 9, 22]. [-]"""
        lo, hi = self.realizations_min, self.realizations_max
        mid = int(round(math.sqrt(lo * hi)))
        return sorted({lo, mid, hi}) if hi > lo else [lo]

    def digest(self) -> str:
        """SHA-256 of what determines the results (axes and simulation settings)."""
        d = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in self.__dict__.items()
             if k not in ("text", "source")}
        return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()


def _axis(tab, key, src, lo, hi, lo_open=False):
    if key not in tab:
        raise GridFileError("missing axis", source=src, field=f"grid.{key}")
    v = tab[key]
    if not isinstance(v, list) or not v:
        raise GridFileError("must be a non-empty list of numbers", source=src,
                            field=f"grid.{key}", value=v)
    out = []
    for x in v:
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
            raise GridFileError(f"must be finite numbers, got {x!r}", source=src,
                                field=f"grid.{key}", value=x)
        if x < lo or x > hi or (lo_open and x <= lo):
            raise GridFileError(f"value {x} outside {lo}..{hi}", source=src, field=f"grid.{key}",
                                value=x)
        out.append(float(x))
    arr = np.array(out)
    if arr.size > 1 and not np.all(np.diff(arr) > 0):
        raise GridFileError("values must be strictly increasing", source=src,
                            field=f"grid.{key}", value=v)
    return arr


def load_grid(path_or_name: str | os.PathLike, ship: Ship | None = None) -> Grid:
    """Read and validate a grid TOML (or a shipped grid name under ``data/grids/``).

    Parameters
    ----------
    path_or_name : path-like or str
    ship : polarguide.ship.model.Ship, optional
        When given, loading names are checked against it and ``[]`` expands to all loadings.
    """

    p = Path(path_or_name)
    if not p.exists():
        cand = data_dir() / "grids" / f"{path_or_name}.toml"
        if not cand.exists():
            raise GridFileError("grid file not found", source=str(path_or_name))
        p = cand
    src = str(p)
    text = p.read_text(encoding="utf-8")
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise GridFileError(f"not valid TOML ({exc})", source=src) from None
    for k in doc:
        if k not in ("grid", "simulation"):
            raise GridFileError("unknown table (allowed: grid, simulation)", source=src, field=k)
    g = doc.get("grid")
    if not isinstance(g, dict):
        raise GridFileError("missing table [grid]", source=src, field="grid")
    for k in g:
        if k not in _GRID_KEYS:
            raise GridFileError(f"unknown key (allowed: {', '.join(sorted(_GRID_KEYS))})",
                                source=src, field=f"grid.{k}", value=g[k])
    s = doc.get("simulation", {})
    for k in s:
        if k not in _SIM_KEYS:
            raise GridFileError(f"unknown key (allowed: {', '.join(sorted(_SIM_KEYS))})",
                                source=src, field=f"simulation.{k}", value=s[k])
    loadings = g.get("loadings", [])
    if not isinstance(loadings, list) or not all(isinstance(x, str) for x in loadings):
        raise GridFileError("must be a list of loading names", source=src, field="grid.loadings",
                            value=loadings)
    if ship is not None:
        known = [ld.name for ld in ship.loadings]
        for name in loadings:
            if name not in known:
                raise GridFileError(f"unknown loading {name!r}; the ship has "
                                    f"{', '.join(map(repr, known))}", source=src,
                                    field="grid.loadings", value=name)
        if not loadings:
            loadings = known
    vs_max = 1.3 * ship.service_speed_kn if ship is not None else 60.0
    gm = _axis(g, "gm_m", src, 0.0, 20.0, lo_open=True)
    hs = _axis(g, "hs_m", src, 0.0, 25.0, lo_open=True)
    tp = _axis(g, "tp_s", src, 2.0, 30.0)
    speed = _axis(g, "speed_kn", src, 0.0, vs_max)
    heading = _axis(g, "heading_deg", src, 0.0, 180.0)
    model = s.get("model", "1.5dof")
    if model not in MODELS:
        raise GridFileError(f"unknown model (available: {', '.join(MODELS)})", source=src,
                            field="simulation.model", value=model)

    def num(key, default, lo, integer=False):
        v = s.get(key, default)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) \
                or v < lo or (integer and int(v) != v):
            raise GridFileError(f"must be {'an integer' if integer else 'a number'} >= {lo}",
                                source=src, field=f"simulation.{key}", value=v)
        return int(v) if integer else float(v)


    dt = num("dt_s", 0.25, 0.01)
    # exposure and warm-up: exposure_h sets the exposure (duration = warm-up + exposure); an
    # older grid's duration_s alone sets the simulated time, its warm-up min(600 s, duration/3)
    if "exposure_h" in s:
        exposure_s = num("exposure_h", DEFAULT_EXPOSURE_H, 0.01) * 3600.0
        warm = num("warmup_s", X.WARMUP_S, 0.0)
        duration = warm + exposure_s
        if "duration_s" in s and abs(s["duration_s"] - duration) > 1e-6:
            raise GridFileError(f"duration_s must equal warmup_s + exposure ({duration:g} s) "
                                "when exposure_h is given; leave it out", source=src,
                                field="simulation.duration_s", value=s["duration_s"])
    else:
        duration = num("duration_s", X.WARMUP_S + DEFAULT_EXPOSURE_H * 3600.0, 10.0)
        warm = num("warmup_s", min(X.WARMUP_S, duration / 3.0), 0.0)
        if warm >= duration:
            raise GridFileError("warm-up must be shorter than the simulated time", source=src,
                                field="simulation.warmup_s", value=warm)
        exposure_s = duration - warm
    if "long_crested" in s and not isinstance(s["long_crested"], bool):
        raise GridFileError("must be true or false", source=src,
                            field="simulation.long_crested", value=s["long_crested"])
    if s.get("long_crested", False):
        if "spreading_s" in s:
            raise GridFileError("give spreading_s or long_crested = true, not both", source=src,
                                field="simulation.spreading_s", value=s["spreading_s"])
        spreading = math.inf
    else:
        spreading = num("spreading_s", DEFAULT_SPREADING_S, 0.0)
        if spreading <= 0:
            raise GridFileError("must be > 0", source=src, field="simulation.spreading_s",
                                value=spreading)
    if "realizations" in s:
        if "realizations_min" in s or "realizations_max" in s:
            raise GridFileError("give realizations (a fixed number) or realizations_min/max "
                                "(adaptive), not both", source=src,
                                field="simulation.realizations", value=s["realizations"])
        r_min = r_max = num("realizations", 5, 1, integer=True)
    else:
        r_min = num("realizations_min", DEFAULT_REALIZATIONS_MIN, 1, integer=True)
        r_max = num("realizations_max", max(DEFAULT_REALIZATIONS_MAX, r_min), 1, integer=True)
        if r_max < r_min:
            raise GridFileError(f"must be >= realizations_min ({r_min})", source=src,
                                field="simulation.realizations_max", value=r_max)
    conf = num("confidence", 0.9, 0.0)
    if not 0.5 <= conf < 1:
        raise GridFileError("must lie in 0.5..1", source=src, field="simulation.confidence",
                            value=conf)
    p_lim = num("p_limit", 0.1, 0.0)
    if not 0 < p_lim < 1:
        raise GridFileError("must lie in 0..1", source=src, field="simulation.p_limit",
                            value=p_lim)
    caution = num("caution_deg", 15.0, 0.0)
    danger = num("danger_deg", 25.0, 0.0)
    if not 0 < caution < danger < 90:
        raise GridFileError("need 0 < caution_deg < danger_deg < 90", source=src,
                            field="simulation.danger_deg", value=danger)
    if dt > 1.0:
        raise GridFileError("time step above 1 s is too coarse for roll", source=src,
                            field="simulation.dt_s", value=dt)
    thr = s.get("thresholds_deg", list(X.DEFAULT_THRESHOLDS_DEG))
    if not isinstance(thr, list) or not thr or not all(
            isinstance(x, (int, float)) and not isinstance(x, bool) and 0 < x < 90 for x in thr):
        raise GridFileError("must be a non-empty list of angles in 0..90", source=src,
                            field="simulation.thresholds_deg", value=thr)
    if sorted(set(thr)) != list(thr):
        raise GridFileError("must be strictly increasing", source=src,
                            field="simulation.thresholds_deg", value=thr)
    spectrum = s.get("spectrum", "jonswap")
    if spectrum not in ("jonswap", "bretschneider"):
        raise GridFileError("must be 'jonswap' or 'bretschneider'", source=src,
                            field="simulation.spectrum", value=spectrum)
    q = num("quantile", 0.9, 0.0)
    if q >= 1:
        raise GridFileError("must be below 1", source=src, field="simulation.quantile", value=q)
    return Grid(loadings=tuple(loadings), gm_m=gm, hs_m=hs, tp_s=tp, speed_kn=speed,
                heading_deg=heading, model=model, duration_s=duration,
                realizations=r_max,
                seed=num("seed", 1, 0, integer=True), thresholds_deg=tuple(float(x) for x in thr),
                dt_s=dt, spectrum=spectrum, gamma=num("gamma", 3.3, 1.0), quantile=q,
                spreading_s=spreading, exposure_s=exposure_s, warmup_s=warm, confidence=conf,
                p_limit=p_lim, realizations_min=r_min, realizations_max=r_max,
                caution_deg=caution, danger_deg=danger, text=text, source=src)


def case_seed(base: int, hs: float, tp: float, speed_kn: float, heading_deg: float,
              r: int) -> list[int]:
    """Seed of one realisation, keyed by the cell's VALUES so grids that share a cell share it."""
    return [int(base), int(r), int(round(hs * 1000)), int(round(tp * 1000)),
            int(round(speed_kn * 1000)), int(round(heading_deg * 1000))]


# ----------------------------------------------------------------------------------------------
# one task: one sea state, all loadings, GMs, speeds, headings and realisations

SEA_CHUNK = 64
"""Sea realisations synthesised at once in a task. [-]

It bounds the arrays of a chunk (spectrum, series) to about 22 MB each, below glibc's largest
mmap threshold (32 MB), so that they are recycled from the heap instead of being mapped afresh at
every chunk: on this project's (virtual) 2-core machine first-touch page faults made the
192-sea chunks' FFT and copies 3-8 times slower (one standard-grid sea state: 74 s -> 50 s of
CPU). The results do not depend on it (every sea is synthesised and integrated on its own).
"""

#: Environment of the build's own Dask workers: heap allocations up to 32 MB and no trimming of
#: the heap's top below 1 GB, instead of Dask's default ``MALLOC_TRIM_THRESHOLD_=65536`` (which
#: hands freed memory back at once, so each chunk pays its page faults again). [bytes]
WORKER_MALLOC_ENV = {"MALLOC_MMAP_THRESHOLD_": 32 * 2**20, "MALLOC_TRIM_THRESHOLD_": 2**30}
#: Dask's periodic work that a build of a few dozen minute-long tasks on 2 cores does not need:
#: the workers' statistical profiler (a stack sample every 10 ms), work stealing, the event
#: loops' 20 ms tick and the 0.5 s system monitor. With the defaults the build's own process
#: (scheduler and client) took 7-14 % of a core throughout a build, taken from the workers.
QUIET_DASK_CONFIG = {"distributed.worker.profile.enabled": False,
                     "distributed.scheduler.work-stealing": False,
                     "distributed.admin.tick.interval": "1s",
                     "distributed.admin.system-monitor.interval": "5s"}


def _zone_angles(spec, il):
    """Angles whose verdict drives the adaptive effort of loading ``il``. [deg]"""
    danger = spec["danger_deg_by_loading"][il]
    return np.array([spec["caution_deg"], danger])


def run_sea_state(spec: dict, hp_models: Sequence[HpRollModel] | None = None) -> dict:
    """Simulate every cell of one (Hs, Tp) with adaptive effort (runs on Dask workers).

    Each pass adds realisations to the cells whose verdict is still unclear (the confidence
    interval of the exceedance probability of a zone angle straddles the zone limit) until the
    grid's most; the first pass runs the fewest on every cell. The sea of a (speed, heading,
    realisation) is synthesised once and shared by every loading and GM that needs it.

    Parameters
    ----------
    spec : dict
        ``models`` (LoadingModel list), ``params`` (nested list ``[loading][gm][speed]`` of
        RollParameters), ``hs``, ``tp``, axes, simulation settings, ``parallel``.

    hp_models : list of polarguide.roll.hproll.HpRollModel, optional
        The "hp" model's tables, when not in ``spec`` (Dask sends them once per worker).

    Returns
    -------
    dict
        ``max_roll_rad`` (NaN where not simulated) and ``capsized`` of shape
        (n_loading, n_gm, n_speed, n_heading, n_max).
    """

    cpu0 = time.process_time()
    mine = worker_polarguide_version()
    if spec.get("polarguide_version", mine) != mine:
        # a worker that joined after the check at connect
        raise ClusterError(f"worker {_worker_address()} runs polarguide {mine}, this build runs "
                           f"polarguide {spec['polarguide_version']}: install the same version "
                           "on every worker")
    models, params = spec["models"], spec["params"]
    hp_models = hp_models if hp_models is not None else spec.get("hp_models")
    tables = _attach_cached_tables(hp_models, spec.get("hp_cache")) if hp_models else None
    speeds, headings = spec["speed_kn"], spec["heading_deg"]
    n_ld, n_gm, n_sp, n_hd = len(models), len(params[0]), speeds.size, headings.size
    schedule = spec["schedule"]
    n_max = schedule[-1]
    roll = np.full((n_ld, n_gm, n_sp, n_hd, n_max), np.nan)
    cap = np.zeros((n_ld, n_gm, n_sp, n_hd, n_max), bool)
    need = np.ones((n_ld, n_gm, n_sp, n_hd), bool)
    n_done = 0
    m = models[0]
    duration, dt, warm = spec["duration_s"], spec["dt_s"], spec["warmup_s"]
    for n_to in schedule:
        # sea cases of this pass: (speed, heading, r) wanted by some loading/GM
        want = need.any(axis=(0, 1))
        sp, hd = np.nonzero(want)
        rs = np.arange(n_done, n_to)
        cases = [(i, j, r) for i, j in zip(sp, hd) for r in rs]
        for c0 in range(0, len(cases), SEA_CHUNK):
            chunk = cases[c0:c0 + SEA_CHUNK]
            seeds = [case_seed(spec["seed"], spec["hs"], spec["tp"], speeds[i], headings[j], r)
                     for i, j, r in chunk]
            systems = [[WaveSystem(spec["hs"], spec["tp"], float(headings[j]),
                                   spreading_s=spec["spreading_s"], gamma=spec["gamma"])]
                       for i, j, r in chunk]
            speed_ms = np.array([speeds[i] for i, j, r in chunk]) * KNOT
            if hp_models:
                rel, slope = hp_drive(hp_models, m.lpp_m, m.breadth_m, systems, speed_ms, seeds,
                                      duration, dt, spec["spectrum"])
                zeta = None
            else:
                zeta, slope = sea_drive(m.lpp_m, m.breadth_m, systems, speed_ms, seeds,
                                        duration, dt, spec["spectrum"])
            ci = np.array([c[0] for c in chunk])
            cj = np.array([c[1] for c in chunk])
            cr = np.array([c[2] for c in chunk])
            for il in range(n_ld):
                if hp_models:
                    # the GMs of a sea run in lockstep on its series (one simplex per time node)
                    act = need[il][:, ci, cj].T  # (n_chunk, n_gm)
                    sel = np.nonzero(act.any(axis=1))[0]
                    if sel.size == 0:
                        continue
                    whole = sel.size == len(chunk)
                    plist = [[params[il][ig][ci[k]] for ig in range(n_gm)] for k in sel]
                    r, c, _ = run_irregular_hp_members(
                        hp_models[il], models[il], plist, act[sel],
                        rel[il] if whole else rel[il][sel], slope if whole else slope[sel],
                        duration, dt, parallel=spec.get("parallel", False),
                        initial_roll_deg=0.0, warmup_s=warm)
                    ks, gs = np.nonzero(act[sel])
                    roll[il, gs, ci[sel][ks], cj[sel][ks], cr[sel][ks]] = r[ks, gs]
                    cap[il, gs, ci[sel][ks], cj[sel][ks], cr[sel][ks]] = c[ks, gs]
                    continue
                for ig in range(n_gm):
                    sel = np.nonzero(need[il, ig, ci, cj])[0]
                    if sel.size == 0:
                        continue
                    plist = [params[il][ig][ci[k]] for k in sel]
                    # every sea of the chunk wanted: no copy of the series
                    whole = sel.size == len(chunk)
                    res = run_irregular([models[il]], plist, np.zeros(sel.size, np.int64),
                                        zeta if whole else zeta[sel],
                                        slope if whole else slope[sel], duration, dt,
                                        parallel=spec.get("parallel", False),
                                        initial_roll_deg=0.0, warmup_s=warm)
                    roll[il, ig, ci[sel], cj[sel], cr[sel]] = res.max_roll
                    cap[il, ig, ci[sel], cj[sel], cr[sel]] = res.capsized
            del zeta, slope
            rel = None
        n_done = n_to
        if n_to == n_max:
            break
        # verdicts after this pass: more realisations only where a zone angle is unclear
        for il in range(n_ld):
            k, n, _ = exposure.exceedance_counts(np.rad2deg(roll[il, ..., :n_done]),
                                                 cap[il, ..., :n_done],
                                                 _zone_angles(spec, il))
            unclear = exposure.verdict_unclear(k, n[..., None], spec["p_limit"],
                                               spec["confidence"]).any(axis=-1)
            need[il] = unclear
        if not need.any():
            break
    return {"i_hs": spec["i_hs"], "i_tp": spec["i_tp"], "max_roll_rad": roll, "capsized": cap,
            "cpu_s": time.process_time() - cpu0, "tables": tables}


def _attach_cached_tables(hp_models, refs):
    """Where this process (a worker) finds a loading's tables in the machine's disk cache
    (:func:`polarguide.roll.hproll.table_cache_path`: the build's own path, else the same file
    name in this machine's :func:`~polarguide.roll.hproll.default_cache_dir`) with the build's
    input hash and the same M, V values as the model it was sent, the model reads its M, V and
    second differences memory-mapped from there: the pages are shared by every worker of the
    machine and only those the seas reach are read, instead of a private copy of the M, V
    tables and 1 GB of second differences made per worker. Else the model keeps its tables and
    makes the differences on first use, as before (the same values either way).

    Returns
    -------
    dict
        ``pid``, ``ids`` (of the model objects: one set per worker when the tables come once per
        worker, not with each task) and ``source`` per loading ("cache", "memory" or
        "computed"), for the benchmark's account of what was sent.
    """

    source = []
    for k, model in enumerate(hp_models):
        ref = refs[k] if refs else None
        if "curv_table" in model.__dict__:
            source.append("cache" if getattr(model, "_from_cache", False) else "memory")
            continue
        got = None
        if ref is not None:
            stem = Path(ref["stem"])
            for cand in dict.fromkeys((stem, hproll.default_cache_dir() / stem.name)):
                try:
                    got = hproll._read_tables(cand, ref["digest"], model.mv_table.shape)
                except Exception:  # noqa: BLE001 - an unusable cache only costs the fallback
                    got = None
                if got is not None and got[1] is not None and np.array_equal(got[0],
                                                                              model.mv_table):
                    break
                got = None
        if got is None:
            source.append("computed")
            continue
        # the cached_property's slot and the frozen field, as hproll_model itself does
        object.__setattr__(model, "mv_table", got[0])
        object.__setattr__(model, "curv_table", got[1])
        object.__setattr__(model, "_from_cache", True)
        source.append("cache")
    return {"pid": os.getpid(), "ids": [id(m) for m in hp_models], "source": source}


def _specs(ship, grid: Grid, parallel: bool, with_hp: bool = True):

    models = [loading_model(ship, name) for name in grid.loadings]
    params = [[[roll_parameters(ship, m, gm, v * KNOT) for v in grid.speed_kn]
               for gm in grid.gm_m] for m in models]
    danger = [danger_angle(ship, name, grid) for name in grid.loadings]
    hp_models = hp_cache = None
    if grid.model == "hp" and with_hp:


        hp_models = [hproll_model(ship, name) for name in grid.loadings]
        # where the workers may find the same tables on disk (small: sent with each task)
        hp_cache = [{"stem": str(table_cache_path(ship, name)),
                     "digest": table_input_hash(ship, name)} for name in grid.loadings]
    specs = []
    for i, hs in enumerate(grid.hs_m):
        for j, tp in enumerate(grid.tp_s):
            specs.append({"i_hs": i, "i_tp": j, "hs": float(hs), "tp": float(tp),
                          "models": models, "params": params, "speed_kn": grid.speed_kn,
                          "hp_models": hp_models, "hp_cache": hp_cache,
                          "heading_deg": grid.heading_deg, "schedule": grid.schedule(),
                          "seed": grid.seed, "duration_s": grid.duration_s, "dt_s": grid.dt_s,
                          "warmup_s": grid.warmup_s, "spreading_s": grid.spreading_s,
                          "spectrum": grid.spectrum, "gamma": grid.gamma, "parallel": parallel,
                          "caution_deg": grid.caution_deg, "danger_deg_by_loading": danger,
                          "p_limit": grid.p_limit, "confidence": grid.confidence,
                          "polarguide_version": __version__})
    return models, params, specs


def danger_angle(ship: Ship, loading_name: str, grid: Grid) -> float:
    """Danger angle of a loading: its ``max_roll_deg`` (roll limit) if set, else the grid's. [deg]"""
    ld = ship.loading(loading_name)
    return float(ld.max_roll_deg) if ld.max_roll_deg is not None else grid.danger_deg


def _part_name(i_hs, i_tp):
    return f"seastate_{i_hs:03d}_{i_tp:03d}.npz"


def _save_part(folder: Path, res: dict):
    path = folder / _part_name(res["i_hs"], res["i_tp"])
    tmp = folder / (path.name + ".part")
    with open(tmp, "wb") as f:
        np.savez(f, max_roll_rad=res["max_roll_rad"], capsized=res["capsized"],
                 cpu_s=res.get("cpu_s", np.nan))
    os.replace(tmp, path)


def local_cluster(n_workers: int) -> LocalCluster:
    """A local Dask cluster of single-threaded worker processes for cube builds, with
    :data:`WORKER_MALLOC_ENV` in their environment."""
    import dask  # imported on use: only cube builds need it
    from dask.distributed import (
        LocalCluster,  # imported on use: only cube builds need it
    )

    env = dict(dask.config.get("distributed.nanny.pre-spawn-environ", {}))
    env.update(WORKER_MALLOC_ENV)
    with dask.config.set({"distributed.nanny.pre-spawn-environ": env, **QUIET_DASK_CONFIG}):
        return LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                            dashboard_address=None)


class ClusterError(InputError):
    """The Dask cluster of a build cannot be used: the scheduler is unreachable or was lost,
    no worker joined, or a worker runs another polarguide version."""


#: How long a build waits for the scheduler to answer and for its first worker. [s]
CONNECT_TIMEOUT_S = 30.0
WORKER_WAIT_S = 60.0


def worker_polarguide_version() -> str:
    """The polarguide version of the process that runs this (a Dask worker)."""

    return polarguide.__version__


def _worker_address() -> str:
    try:
        from dask.distributed import (
            get_worker,  # imported on use: only cube builds need it
        )

        return get_worker().address
    except (ImportError, ValueError):
        return f"pid {os.getpid()}"


def check_worker_versions(client: Client) -> dict:
    """Each worker's polarguide version; raises :class:`ClusterError` naming the first worker
    (by address) whose version differs from this process's, or that cannot import polarguide.

    Returns
    -------
    dict
        Worker address -> version.
    """

    mine = polarguide.__version__
    found = client.run(worker_polarguide_version, on_error="return")
    for addr, v in sorted(found.items()):
        if isinstance(v, BaseException):
            raise ClusterError(f"worker {addr} cannot report its polarguide version "
                               f"({type(v).__name__}: {v}); install polarguide {mine} there")
        if v != mine:
            raise ClusterError(f"worker {addr} runs polarguide {v}, this build runs polarguide "
                               f"{mine}: install the same version on every worker")
    return found


def connect(scheduler: str) -> Client:
    """A client of the scheduler at ``scheduler`` with at least one worker, every worker
    running this polarguide version (:func:`check_worker_versions`)."""
    from dask.distributed import Client  # imported on use: only cube builds need it

    try:
        client = Client(scheduler, timeout=CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError, ValueError) as exc:
        raise ClusterError(f"cannot reach the Dask scheduler within {CONNECT_TIMEOUT_S:g} s "
                           f"({type(exc).__name__}: {exc})", field="--scheduler",
                           value=scheduler) from None
    try:
        try:
            client.wait_for_workers(1, timeout=WORKER_WAIT_S)
        except TimeoutError:
            raise ClusterError(f"no Dask worker joined within {WORKER_WAIT_S:g} s",
                               field="--scheduler", value=scheduler) from None
        check_worker_versions(client)
    except BaseException:
        client.close(timeout=10)
        raise
    return client


def build_cube(ship_path_or_name: str | os.PathLike | Ship, grid_path: str | os.PathLike,
               out_path: str | os.PathLike, scheduler: str | None = None,
               workers: int | None = None, progress: bool = True, in_process: bool = False,
               stop_after: int | None = None, task_log: list | None = None) -> Path | None:
    """Build a cube and write it to ``out_path`` (netCDF4, atomically).

    Parameters
    ----------
    ship_path_or_name : str or path-like
        Ship file or shipped ship name.
    grid_path : str or path-like
        Grid TOML (or a shipped grid name).
    out_path : path-like
        The cube to write; finished sea states go to ``OUT.parts/`` until the end, so an
        interrupted build resumes there.
    scheduler : str, optional
        Address of an existing Dask scheduler (``tcp://HOST:8786``). Its workers must run this
        polarguide version (checked before any task runs).
    workers : int, optional
        Local cluster workers (all cores by default).
    in_process : bool
        Run the tasks in this process (numba threads) instead of on Dask.
    stop_after : int, optional
        Stop after this many new sea states (used to test interruption and resume).
    task_log : list, optional
        Receives one dict per sea state run on Dask: ``i_hs``, ``i_tp``, ``cpu_s``,
        ``task_bytes`` (the pickled task without the tables) and ``tables`` (the worker's
        process id, the ids of its table objects and where their tables came from).

    Returns
    -------
    pathlib.Path or None
        The cube path, or None when stopped early.

    Raises
    ------
    ClusterError
        The scheduler is unreachable or lost, no worker joins, or a worker runs another
        polarguide version (before any task runs). The finished sea states stay in the parts
        folder: the same command resumes there.
    """


    ship = load_ship(ship_path_or_name)
    grid = load_grid(grid_path, ship)
    out = Path(out_path)
    parts = out.with_name(out.name + ".parts")
    manifest = {"grid_sha256": grid.digest(), "ship_sha256": ship.sha256,
                "polarguide_version": __version__}
    mpath = parts / "manifest.json"
    if mpath.exists():
        old = json.loads(mpath.read_text())
        if old != manifest:
            raise GridFileError(f"{parts} holds parts of a different build (grid, ship or "
                                "version changed); remove it to start again", source=str(parts))
    n_sea = grid.hs_m.size * grid.tp_s.size
    todo_ij = [(i, j) for i in range(grid.hs_m.size) for j in range(grid.tp_s.size)
               if not (parts / _part_name(i, j)).exists()]
    client = cluster = None
    quiet = _QuietDistributed().__enter__()
    try:
        if todo_ij and not in_process:
            # the workers are checked before anything is computed or written
            if scheduler:
                client = connect(scheduler)
            else:
                cluster = local_cluster(workers or os.cpu_count() or 1)
                client = connect(cluster.scheduler_address)
        parts.mkdir(parents=True, exist_ok=True)
        if not mpath.exists():
            mpath.write_text(json.dumps(manifest))
        if todo_ij and n_sea > len(todo_ij):
            print(f"resuming: {n_sea - len(todo_ij)} of {n_sea} sea states already in {parts}",
                  file=sys.stderr)
        models, params, specs = _specs(ship, grid, parallel=in_process,
                                       with_hp=bool(todo_ij))
        todo = [s for s in specs if (s["i_hs"], s["i_tp"]) in set(todo_ij)]
        # the highest seas first: their rolls reach more heel nodes and cost up to 1.7 times the
        # calmest ones, so the workers' last tasks are short and finish close together (each sea
        # state is seeded by its own values: the order changes no result)
        todo.sort(key=lambda s: -s["hs"])
        t0 = time.perf_counter()
        bar = _progress(n_sea, n_sea - len(todo), progress)
        if client is None:
            for n_new, s in enumerate(todo, 1):
                _save_part(parts, run_sea_state(s))
                bar.update(1)
                if stop_after is not None and n_new >= stop_after:
                    bar.close()
                    return None
        elif not _run_on_cluster(client, todo, parts, bar, stop_after,
                                 scheduler or "the local cluster", task_log):
            return None
    except BaseException:
        quiet.failed = True
        raise
    finally:
        # after a failure the scheduler may be gone: do not wait long to say goodbye to it
        wait = 2 if quiet.failed else 10
        if client is not None:
            client.close(timeout=wait)
        if cluster is not None:
            cluster.close(timeout=wait)
        quiet.__exit__(None, None, None)
    bar.close()
    ds = assemble(ship, grid, models, params, parts)
    ds.attrs["build_wall_time_s"] = round(time.perf_counter() - t0, 3)
    # no absolute path of the building machine in the file: the shipped ship's name, or paths
    # relative to the cube's folder
    where = portable_provenance(ship.path, ds.attrs.get("ship_key", ""), grid.source, out)
    ds.attrs["ship_path"] = where["ship_path"]
    ds.attrs["history"] = f"{ds.attrs['created']} {where['history_command']}"
    write_atomic_netcdf(ds, out)
    shutil.rmtree(parts, ignore_errors=True)
    return out


def _run_on_cluster(client, todo, parts, bar, stop_after, where, task_log=None) -> bool:
    """The sea states ``todo`` on the client's workers, each written to ``parts`` as it
    finishes; False when stopped by ``stop_after``. A worker lost mid-task costs only its
    task, which Dask runs again on another worker; a lost scheduler stops the build with a
    :class:`ClusterError` (the parts written so far stay)."""

    from dask.distributed import (
        as_completed,  # imported on use: only cube builds need it
    )
    from distributed import KilledWorker  # imported on use: only cube builds need it

    hp = todo[0].get("hp_models")
    if hp:
        # the M, V tables (about 100 MB per loading) go to each worker once, not with every
        # task; a worker makes their second differences (1 GB) itself on first use
        hp = client.scatter(hp, broadcast=True)
        todo = [dict(s, hp_models=None) for s in todo]
    futs = client.map(run_sea_state, todo, pure=False, hp_models=hp)
    n_new = 0
    try:
        for fut in as_completed(futs):
            try:
                res = fut.result()
            except KilledWorker as exc:
                raise ClusterError(f"a sea state's task ended its workers more than the "
                                   f"scheduler allows ({exc}); {_kept(parts)}") from None
            except (CancelledError, OSError, TimeoutError) as exc:
                raise ClusterError(f"lost the Dask scheduler at {where} ({type(exc).__name__}"
                                   f"); {_kept(parts)}") from None
            _save_part(parts, res)
            if task_log is not None:

                spec = next(s for s in todo if (s["i_hs"], s["i_tp"]) == (res["i_hs"],
                                                                          res["i_tp"]))
                task_log.append({"i_hs": res["i_hs"], "i_tp": res["i_tp"],
                                 "cpu_s": res["cpu_s"], "tables": res.get("tables"),
                                 "task_bytes": len(pickle.dumps(spec, protocol=5))})
            n_new += 1
            bar.update(1)
            if stop_after is not None and n_new >= stop_after:
                bar.close()
                return False
    finally:
        for f in futs:
            if not f.done():
                f.cancel()
    return True


def _kept(parts: Path) -> str:
    n = len(list(parts.glob("seastate_*.npz")))
    return (f"{n} finished sea state{'' if n == 1 else 's'} kept in {parts}: run the same "
            "command to resume")


class _QuietDistributed:
    """The client's own log records off while a build talks to a cluster: a lost scheduler
    is reported by one :class:`ClusterError` instead of the client's reconnect tracebacks
    (which its event loop may still log after the build has stopped, so after a failure
    the records stay off)."""

    failed = False

    NAMES = ("distributed", "distributed.client", "distributed.core", "distributed.comm",
             "distributed.batched")

    def __enter__(self):

        try:
            import distributed  # noqa: F401 - its import sets these loggers' levels
        except ImportError:
            pass
        self._levels = {n: logging.getLogger(n).level for n in self.NAMES}
        for n in self.NAMES:
            logging.getLogger(n).setLevel(logging.CRITICAL + 1)
        return self

    def __exit__(self, *exc):

        if self.failed:
            return False
        for n, level in self._levels.items():
            logging.getLogger(n).setLevel(level)
        return False


class _NoBar:
    def update(self, n):
        pass

    def close(self):
        pass


def _progress(total, done, enabled):
    if not enabled:
        return _NoBar()
    from tqdm import tqdm  # imported on use: only progress bars need it

    return tqdm(total=total, initial=done, unit="sea state", desc="cube", smoothing=0.1)


def assemble(ship: Ship, grid: Grid, models: dict, params: dict, parts: Path) -> xr.Dataset:
    """Statistics over realisations and the cube Dataset with CF attributes and provenance."""


    n_ld, n_gm = len(models), grid.gm_m.size
    n_max = grid.schedule()[-1]
    shape = (n_ld, n_gm, grid.hs_m.size, grid.tp_s.size, grid.speed_kn.size,
             grid.heading_deg.size, n_max)
    roll = np.empty(shape)
    cap = np.empty(shape, bool)
    cpu = 0.0
    for i in range(grid.hs_m.size):
        for j in range(grid.tp_s.size):
            with np.load(parts / _part_name(i, j)) as z:
                roll[:, :, i, j] = np.rad2deg(z["max_roll_rad"])
                cap[:, :, i, j] = z["capsized"]
                cpu += float(z["cpu_s"]) if "cpu_s" in z.files else math.nan
    thr = np.array(grid.thresholds_deg)
    cap_deg = np.array([[np.rad2deg(params[il][ig][0].capsize_angle_rad) for ig in range(n_gm)]
                        for il in range(n_ld)])
    cap_b = np.broadcast_to(cap_deg[:, :, None, None, None, None], roll.shape[:-1])
    st = exposure.summarise(roll, cap, thr, grid.confidence, cap_b, quantile=grid.quantile)
    dims = ("loading", "gm_m", "hs_m", "tp_s", "speed_kn", "heading_deg")
    te = peak_encounter_period(grid.tp_s[:, None, None], grid.speed_kn[None, :, None] * KNOT,
                               np.deg2rad(grid.heading_deg)[None, None, :])
    tphi = np.array([[params[il][ig][0].natural_period_s for ig in range(n_gm)]
                     for il in range(n_ld)])
    q_attrs = dict(VARIABLE_ATTRS["max_roll_q90_deg"])
    q_attrs["long_name"] = (f"maximum roll angle within the exposure, {grid.quantile:.0%} "
                            "quantile over realisations")
    exp_h = grid.exposure_s / 3600.0
    conf = f"{grid.confidence:.0%}"
    danger = {name: danger_angle(ship, name, grid) for name in grid.loadings}
    ds = xr.Dataset(
        {
            "max_roll_deg": (dims, st["mpm_deg"], {
                **VARIABLE_ATTRS["max_roll_deg"],
                "long_name": f"most probable maximum roll angle within {exp_h:g} h",
                "statistic": f"most probable maximum within the {exp_h:g} h exposure: the "
                "exp(-1) quantile (the Gumbel mode) of the realisations' maxima |roll| after "
                f"a {grid.warmup_s:g} s warm-up; capsized realisations at the capsize angle"}),
            "max_roll_q90_deg": (dims, st["q_deg"], {
                **q_attrs, "statistic": f"quantile {grid.quantile} over realisations"}),
            "p_exceed": (dims + ("threshold_deg",), st["p"], {
                **VARIABLE_ATTRS["p_exceed"],
                "long_name": f"probability that roll exceeds the threshold within {exp_h:g} h",
                "statistic": "fraction of realisations whose maximum |roll| within the exposure "
                "exceeds the threshold (a capsize exceeds every threshold)"}),
            "p_exceed_upper": (dims + ("threshold_deg",), st["p_upper"], {
                "units": "1", "long_name": f"one-sided {conf} upper confidence bound of p_exceed",
                "method": "Clopper-Pearson (beta quantile), independent realisations"}),
            "p_capsize": (dims, st["p_capsize"], {
                **VARIABLE_ATTRS["p_capsize"],
                "long_name": f"probability of capsize within the run ({grid.warmup_s:g} s "
                f"warm-up and {exp_h:g} h)"}),
            "p_capsize_upper": (dims, st["p_capsize_upper"], {
                "units": "1", "long_name": f"one-sided {conf} upper confidence bound of "
                "p_capsize", "method": "Clopper-Pearson"}),
            "n_realizations": (dims, st["n"].astype(np.int16), {
                "units": "1", "long_name": "independent realisations simulated for the cell "
                f"(adaptive, {grid.realizations_min}..{grid.realizations_max})"}),
            "encounter_period_s": (("tp_s", "speed_kn", "heading_deg"), te,
                                   VARIABLE_ATTRS["encounter_period_s"]),
            "natural_roll_period_s": (("loading", "gm_m"), tphi,
                                      VARIABLE_ATTRS["natural_roll_period_s"]),
        },
        coords={
            "loading": ("loading", np.array(grid.loadings, dtype=object), COORD_ATTRS["loading"]),
            "gm_m": ("gm_m", grid.gm_m, COORD_ATTRS["gm_m"]),
            "hs_m": ("hs_m", grid.hs_m, COORD_ATTRS["hs_m"]),
            "tp_s": ("tp_s", grid.tp_s, COORD_ATTRS["tp_s"]),
            "speed_kn": ("speed_kn", grid.speed_kn, COORD_ATTRS["speed_kn"]),
            "heading_deg": ("heading_deg", grid.heading_deg, COORD_ATTRS["heading_deg"]),
            "threshold_deg": ("threshold_deg", thr, COORD_ATTRS["threshold_deg"]),
        })
    ds.attrs = provenance(ship, grid)
    rule = Thresholds(caution_deg=grid.caution_deg, danger_deg=grid.danger_deg,
                      exposure_h=exp_h, confidence=grid.confidence, p_limit=grid.p_limit)
    ds.attrs.update({
        "exposure_s": grid.exposure_s, "warmup_s": grid.warmup_s,
        "confidence": grid.confidence, "p_limit": grid.p_limit,
        "caution_deg": grid.caution_deg, "danger_deg": grid.danger_deg,
        "zone_definition": zone_definition_text(rule),
        "max_roll_deg_by_loading": json.dumps(danger),
        "spreading": ("long-crested" if grid.long_crested else
                      f"cos-2s, s = {grid.spreading_s:g}"),
        "spreading_s": grid.spreading_s if not grid.long_crested else -1.0,
        "realizations_min": grid.realizations_min, "realizations_max": grid.realizations_max,
        "realizations_total": int(st["n"].sum()),
        "build_cpu_time_s": round(cpu, 3),
    })
    return ds


def provenance(ship: Ship, grid: Grid) -> dict:
    """Dataset attributes: CF/ACDD provenance plus what the dashboard and sheets need."""

    ship_key = ""
    try:
        rel = Path(ship.path).resolve().relative_to((data_dir() / "ships").resolve())
        ship_key = rel.parts[0]
    except (ValueError, TypeError):
        pass
    return {
        "Conventions": "CF-1.11", "title": f"polarguide roll cube: {ship.name}",
        "source": f"polarguide {__version__}, model {grid.model}",
        "history": f"{datetime.now(timezone.utc).isoformat(timespec='seconds')} polarguide cube "
                   f"build {ship.path} --grid {grid.source}",
        "references": "IMO MSC.1/Circ.1228; MSC.1/Circ.1627; Kawahara et al. (STAB 2009)",
        "ship_name": ship.name, "ship_sha256": ship.sha256, "ship_path": str(ship.path),
        "ship_key": ship_key, "lpp_m": ship.lpp_m, "breadth_m": ship.breadth_m,
        "depth_m": ship.depth_m, "service_speed_kn": ship.service_speed_kn,
        "minimum_speed_kn": ship.minimum_speed_kn, "polarguide_version": __version__,
        "model": grid.model, "duration_s": grid.duration_s, "dt_s": grid.dt_s,
        "realizations": grid.realizations, "seed": grid.seed, "spectrum": grid.spectrum,
        "gamma": grid.gamma, "grid": grid.text, "grid_sha256": grid.digest(),
        "created": datetime.now(timezone.utc).isoformat(timespec="seconds"),
    }


def cube_info(path_or_name: str | os.PathLike) -> dict:
    """Summary of a cube: axes, statistics, provenance."""

    ds = open_cube(path_or_name)
    axes = {d: (ds[d].values.tolist() if ds[d].dtype.kind in "OUS" else
                [float(v) for v in ds[d].values]) for d in
            ("loading", "gm_m", "hs_m", "tp_s", "speed_kn", "heading_deg", "threshold_deg")}
    mr = ds["max_roll_deg"].values
    return {
        "path": ds.attrs.get("source_path"), "ship_name": ds.attrs.get("ship_name"),
        "cells": int(mr.size), "axes": axes,
        "max_roll_deg": {"min": float(np.nanmin(mr)), "max": float(np.nanmax(mr)),
                         "mean": float(np.nanmean(mr))},
        "p_capsize_max": float(np.nanmax(ds["p_capsize"].values)),
        "method": describe_cube(ds),
        "attrs": {k: (v.item() if hasattr(v, "item") else v) for k, v in ds.attrs.items()
                  if k != "grid"},
    }
