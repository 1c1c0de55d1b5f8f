"""Bias of the cube's roll model "hp" from its GZ tables, against direct strip sums at its levels.

The cube's model (:mod:`polarguide.roll.hproll`) takes its restoring arm from float32 GZ tables
over the four relative-position coefficients c0..c3 (Kuhn-simplex interpolation) and heel (2 deg
steps, linear). The tables are sums of the 3-DOF's sectional table over the stations
(``kernels_hproll.relative_sums``); this script does that sum directly, at every time step and
RK4 stage, with nothing else changed (same c(t) series, same equation, same RK4 and damping), and
compares:

(a) the mean GM and its modulation over one encounter cycle (regular head wave of length Lpp,
    H 4.367 m, Te 12.5 s), GM = GZ(2 deg) / sin(2 deg) (a node of the heel axis, so only the
    interpolation in c counts), with the share of each coefficient axis in the bias;
(b) the steady roll and the band edges (steady roll = 10 deg) over the Te scans of
    ``xdyn_compare.py`` (head seas, H 4.367 m and 8 m, the same speeds), at the cube's dt 0.5 s and
    at the validation's 0.1 s, beside xdyn's figures read from ``results/xdyn_compare.csv``
    (xdyn is never run here);
(c) the growth of roll from a small heel (0.01 deg): log amplitude growth per roll cycle (2 Te);
(d) the steady roll over 8 crest positions at t = 0 (Te 12.5 s, H 4.367 m): its sensitivity to
    the wave phase near the threshold.

The direct-sum reference ("direct" below)::

    GZ(phi, c) = [sum_s w_s S_xi,s - KG sin(phi) sum_s w_s A_s] / V0 - FSC sin(phi)
    lev_s = h_eq,s(|phi|) + c0 + c1 xi_s + c2 cos(2 pi xi_s / Lpp) + c3 sin(2 pi xi_s / Lpp)

with ``A_s, S_xi,s`` bilinear in heel (the sectional table's 1 deg step) and level (its 0.5 m
step), ``h_eq,s`` the calm-water free-floating levels (``hydrostatics.balance``) on the tables'
2 deg heel nodes, linear in |phi| between them (as the tables). The tables hold exactly these sums
at their nodes (checked below at c = 0 and at a node off zero): the difference is the
interpolation between the nodes.

Ship: the xdyn comparison's demo ship, ``results/demo_fair.toml`` (loading "fair": T 12 m,
GM 1.50 m, no free-surface correction; offsets from ``data/ships/demo``, BEM coefficients cached
in ``results/hydro_fair.nc``), with the 3-DOF's roll inertia and damping of each case
(``xdyn_compare.model_values``) and an initial roll of 3 deg, as ``xdyn_compare.hp_run``.

Usage::

    NUMBA_NUM_THREADS=1 python validation/hp_table_bias.py     # about 25 s on one core

Outputs: ``results/hp_table_bias.md`` (tables and conclusions) and ``results/hp_table_bias.json``
(every figure).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numba import njit

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

import xdyn_compare as X  # noqa: E402  (cases, speeds, band edges, steady amplitude, 3-DOF values)
import sys as _sys
from pathlib import Path as _Path

# test-only references (scipy kernels, synthetic monitor records) live in tests/support
_sys.path.insert(0, str(_Path(__file__).resolve().parents[1] / "tests"))

RESULTS = HERE / "results"
SHIP_FILE = RESULTS / "demo_fair.toml"
#: Heel at which GM is read (a node of the tables' heel axis). [deg]
GM_HEEL_DEG = 2.0
#: Phases per encounter cycle for the GM statistics. [-]
N_PHASE = 48
#: Encounter period of the cycle, phase and growth checks. [s]
TE_CHECK_S = 12.5
#: Simulated time of every roll run (as xdyn_compare). [s]
DURATION_S = 900.0
#: The cube's time step and the validation's. [s]
DT_CUBE_S, DT_VALIDATION_S = 0.5, 0.1
#: Initial roll of the growth runs [deg]; their peaks fitted after GROWTH_T0_S within the band.
GROWTH_PHI0_DEG = 0.01
GROWTH_T0_S = 150.0
GROWTH_BAND_DEG = (1e-4, 1.0)
#: Crest positions at t = 0 of the phase check. [-]
N_CREST = 8


# ---------------------------------------------------------------------------------------------
# the direct-sum reference


@dataclass(frozen=True)
class DirectSums:
    """What the hp tables are built from, for summing at run time.

    Attributes
    ----------
    sections : numpy.ndarray
        float64[n_st, n_heel, n_lev, 3]: the 3-DOF's sectional table (area [m2], S_xi [m3], ...).
    sec_heel_step : float
        Heel step of ``sections``. [rad]
    lev_first, lev_step : float
        First level node and level step of ``sections``. [m]
    weights : numpy.ndarray
        Station weights (trapezoid). [m]
    xi : numpy.ndarray
        Station positions from x_ref. [m]
    cos_shape, sin_shape : numpy.ndarray
        cos and sin of 2 pi xi / Lpp at the stations. [-]
    h_eq : numpy.ndarray
        float64[n_eq, n_st]: calm-water free-floating levels on heel nodes ``i * eq_step``. [m]
    eq_step : float
        Heel step of ``h_eq`` (the tables'). [rad]
    volume : float
        Rest volume V0. [m3]
    """

    sections: np.ndarray
    sec_heel_step: float
    lev_first: float
    lev_step: float
    weights: np.ndarray
    xi: np.ndarray
    cos_shape: np.ndarray
    sin_shape: np.ndarray
    h_eq: np.ndarray
    eq_step: float
    volume: float

    def args(self):
        """Positional arguments of :func:`_gz_direct` after (phi, c0, c1, c2, c3)."""
        return (self.sections, 1.0 / self.sec_heel_step, self.lev_first, 1.0 / self.lev_step,
                self.weights, self.xi, self.cos_shape, self.sin_shape, self.h_eq,
                1.0 / self.eq_step, 1.0 / self.volume)

    def gz(self, phi, c, kg_m, fsc_m=0.0) -> np.ndarray:
        """GZ [m] at heels ``phi`` [rad] (n,) and coefficients ``c`` (n, 4) [m, -, m, m]."""
        phi = np.broadcast_to(np.asarray(phi, float), (len(c),))
        c = np.asarray(c, float)
        a = self.args()
        return np.array([_gz_direct(p, *ci, *a, kg_m, fsc_m) for p, ci in zip(phi, c)])


def direct_sums(ship, st) -> DirectSums:
    """The reference of a loading, from the package's public functions.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    st : polarguide.ship.hydrostatics.LoadingState

    Returns
    -------
    DirectSums
    """
    from polarguide.ship import hydrostatics as H
    from polarguide.roll.heavepitch import fit_shapes
    from polarguide.roll import hproll
    from polarguide.ship.sections import section_tables

    tabs = section_tables(ship.hull)
    heel = np.radians(hproll.HEEL_STEP_DEG) * np.arange(
        int(round(hproll.HEEL_MAX_DEG / hproll.HEEL_STEP_DEG)) + 1)
    eq = H.balance(ship.hull, st.volume_m3, st.lcg_m, heel, x_ref_m=tabs.x_ref_m)
    if not np.all(eq.converged):
        raise SystemExit("calm-water equilibrium not found at every heel")
    xi = np.asarray(tabs.x_m - tabs.x_ref_m, float)
    shapes = fit_shapes(xi, ship.lpp_m)
    return DirectSums(sections=np.ascontiguousarray(tabs.table, dtype=float),
                      sec_heel_step=float(tabs.heel_step_rad), lev_first=float(tabs.level_first_m),
                      lev_step=float(tabs.level_step_m),
                      weights=np.ascontiguousarray(tabs.weights_m, dtype=float), xi=xi,
                      cos_shape=np.ascontiguousarray(shapes[:, 2]),
                      sin_shape=np.ascontiguousarray(shapes[:, 3]),
                      h_eq=np.ascontiguousarray(eq.level_m[:, None] - xi[None, :]
                                                * eq.tan_trim[:, None]),
                      eq_step=float(np.radians(hproll.HEEL_STEP_DEG)), volume=float(st.volume_m3))


@njit(cache=False)
def _node(x, n):
    """Lower node and weight of x (in steps from the first node) on an axis of n nodes,
    clipped to its ends."""
    if x <= 0.0:
        return 0, 0.0
    if x >= n - 1:
        return n - 2, 1.0
    j = int(x)
    return j, x - j


@njit(cache=False)
def _gz_direct(phi, c0, c1, c2, c3, sections, inv_sec_heel, lev_first, inv_lev, weights, xi,
               cos_shape, sin_shape, h_eq, inv_eq, inv_volume, kg, fsc):
    """GZ [m] from the sectional table summed over the stations at the relative levels (odd in
    phi). Arguments as :class:`DirectSums` (inverse steps) and KG, FSC [m]."""
    a = abs(phi)
    k, f = _node(a * inv_eq, h_eq.shape[0])
    i, u = _node(a * inv_sec_heel, sections.shape[1])
    n_lev = sections.shape[2]
    s_area = 0.0
    s_xi = 0.0
    for s in range(xi.shape[0]):
        lev = (h_eq[k, s] + f * (h_eq[k + 1, s] - h_eq[k, s]) + c0 + c1 * xi[s]
               + c2 * cos_shape[s] + c3 * sin_shape[s])
        j, v = _node((lev - lev_first) * inv_lev, n_lev)
        area_0 = sections[s, i, j, 0] + v * (sections[s, i, j + 1, 0] - sections[s, i, j, 0])
        area_1 = (sections[s, i + 1, j, 0]
                  + v * (sections[s, i + 1, j + 1, 0] - sections[s, i + 1, j, 0]))
        mom_0 = sections[s, i, j, 1] + v * (sections[s, i, j + 1, 1] - sections[s, i, j, 1])
        mom_1 = (sections[s, i + 1, j, 1]
                 + v * (sections[s, i + 1, j + 1, 1] - sections[s, i + 1, j, 1]))
        s_area += weights[s] * (area_0 + u * (area_1 - area_0))
        s_xi += weights[s] * (mom_0 + u * (mom_1 - mom_0))
    sn = math.sin(a)
    gz = (s_xi - kg * sn * s_area) * inv_volume - fsc * sn
    return gz if phi >= 0.0 else -gz


@njit(cache=False)
def _roll_direct(rel, dt, n_steps, inertia, weight, b1, b2, b3, phi0, capsize, kg, fsc,
                 sections, inv_sec_heel, lev_first, inv_lev, weights, xi, cos_shape, sin_shape,
                 h_eq, inv_eq, inv_volume):
    """RK4 of (I44 + A44) phi'' + (b1 + b2 |phi'| + b3 phi'^2) phi' + m g GZ = 0 with GZ from
    :func:`_gz_direct`, as the hp kernel (``rel`` sampled at dt, mid-step = mean of two
    samples): roll history [rad], NaN after a capsize."""
    out = np.full(n_steps + 1, np.nan)
    phi = phi0
    p = 0.0
    out[0] = phi
    inv_i = 1.0 / inertia
    mid = np.empty(4)
    for n in range(n_steps):
        for d in range(4):
            mid[d] = 0.5 * (rel[n, d] + rel[n + 1, d])
        ph = phi
        a1 = -((b1 + b2 * abs(p) + b3 * p * p) * p + weight * _gz_direct(
            ph, rel[n, 0], rel[n, 1], rel[n, 2], rel[n, 3], sections, inv_sec_heel, lev_first,
            inv_lev, weights, xi, cos_shape, sin_shape, h_eq, inv_eq, inv_volume, kg,
            fsc)) * inv_i
        phi_b = ph + 0.5 * dt * p
        p_b = p + 0.5 * dt * a1
        a2 = -((b1 + b2 * abs(p_b) + b3 * p_b * p_b) * p_b + weight * _gz_direct(
            phi_b, mid[0], mid[1], mid[2], mid[3], sections, inv_sec_heel, lev_first, inv_lev,
            weights, xi, cos_shape, sin_shape, h_eq, inv_eq, inv_volume, kg, fsc)) * inv_i
        phi_c = ph + 0.5 * dt * p_b
        p_c = p + 0.5 * dt * a2
        a3 = -((b1 + b2 * abs(p_c) + b3 * p_c * p_c) * p_c + weight * _gz_direct(
            phi_c, mid[0], mid[1], mid[2], mid[3], sections, inv_sec_heel, lev_first, inv_lev,
            weights, xi, cos_shape, sin_shape, h_eq, inv_eq, inv_volume, kg, fsc)) * inv_i
        phi_d = ph + dt * p_c
        p_d = p + dt * a3
        a4 = -((b1 + b2 * abs(p_d) + b3 * p_d * p_d) * p_d + weight * _gz_direct(
            phi_d, rel[n + 1, 0], rel[n + 1, 1], rel[n + 1, 2], rel[n + 1, 3], sections,
            inv_sec_heel, lev_first, inv_lev, weights, xi, cos_shape, sin_shape, h_eq, inv_eq,
            inv_volume, kg, fsc)) * inv_i
        phi = ph + dt / 6.0 * (p + 2.0 * p_b + 2.0 * p_c + p_d)
        p = p + dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        out[n + 1] = phi
        if abs(phi) > capsize:
            break
    return out


# ---------------------------------------------------------------------------------------------
# set-up and runs


@dataclass
class Setup:
    """The ship, its hp tables and the direct-sum reference."""

    ship: object
    st: object
    rc: object
    model: object
    direct: DirectSums


def setup() -> Setup:
    """Load the xdyn comparison's demo ship and build the hp tables and the reference."""
    from polarguide.hydro import bem as HD
    from polarguide.ship.hydrostatics import resolve_loading
    from polarguide.roll.hproll import hproll_model
    from polarguide.ship.model import load_ship

    ship = load_ship(SHIP_FILE)
    st = resolve_loading(ship, X.LOADING)
    rc = HD.ensure_coefficients(ship, X.LOADING, write=False)  # the cache beside the ship file
    return Setup(ship, st, rc, hproll_model(ship, X.LOADING, rc), direct_sums(ship, st))


def head_case(s: Setup, te_s: float, height_m: float) -> dict:
    """A regular head-sea case of length Lpp at encounter period ``te_s`` [s], height [m]."""
    lpp = s.ship.lpp_m
    return {"case": f"head_H{height_m:g}_Te{te_s:g}", "H_m": height_m, "heading_deg": 180.0,
            "U_m_s": max(X.speed_for_te(te_s, lpp, 180.0), 0.0), "Te_s": te_s, "length_m": lpp}


def series(s: Setup, case: dict, dt_s: float, duration_s: float = DURATION_S,
           crest_x0_m: float | None = None) -> np.ndarray:
    """(c0, c1, c2, c3) at ``dt_s * n`` from t = 0, n_t = duration / dt + 2 ([m, -, m, m])."""
    from polarguide.roll.heavepitch import regular_relative_series

    t = dt_s * np.arange(int(round(duration_s / dt_s)) + 2)
    return regular_relative_series(s.model.heave_pitch, case["H_m"], case["length_m"],
                                   case["U_m_s"], math.radians(case["heading_deg"]), t,
                                   crest_x0_m=crest_x0_m)[:, 2:]


def run_table(s: Setup, m3, rel: np.ndarray, dt_s: float, phi0_deg: float,
              duration_s: float = DURATION_S):
    """The hp model as the cube runs it (``simulate_hproll``): (time [s], roll [rad])."""
    from polarguide.roll.hproll import simulate_hproll

    res = simulate_hproll(s.model.gz_table(m3.kg_m, m3.free_surface_correction_m), s.model,
                          inertia=m3.i44_kg_m2 + m3.a44_kg_m2, mass=m3.mass_kg,
                          capsize_angle=m3.capsize_angle_rad, dt=dt_s, duration=duration_s,
                          rel=rel[None], b1=m3.b1, b2=m3.b2, b3=m3.b3,
                          phi_0=math.radians(phi0_deg), record=[0], parallel=False)
    return res.history_time[0], res.history[0]


def run_direct(s: Setup, m3, rel: np.ndarray, dt_s: float, phi0_deg: float,
               duration_s: float = DURATION_S):
    """The same roll on the direct sums: (time [s], roll [rad])."""
    from polarguide.constants import G

    n = int(round(duration_s / dt_s))
    roll = _roll_direct(np.ascontiguousarray(rel), dt_s, n, m3.i44_kg_m2 + m3.a44_kg_m2,
                        m3.mass_kg * G, m3.b1, m3.b2, m3.b3, math.radians(phi0_deg),
                        m3.capsize_angle_rad, m3.kg_m, m3.free_surface_correction_m,
                        *s.direct.args())
    return dt_s * np.arange(n + 1), roll


RUNNERS = {"table": run_table, "direct": run_direct}


def growth_per_cycle(t, roll, roll_period_s: float) -> float:
    """Log growth of the |roll| peaks per roll cycle (slope of ln peak against time times the
    roll period), peaks after GROWTH_T0_S within GROWTH_BAND_DEG. [-] (NaN: fewer than 4)"""
    a = np.abs(np.degrees(np.asarray(roll)))
    t = np.asarray(t)
    ok = np.isfinite(a)
    a, t = a[ok], t[ok]
    pk = np.flatnonzero((a[1:-1] >= a[:-2]) & (a[1:-1] > a[2:])) + 1
    pk = pk[(t[pk] >= GROWTH_T0_S) & (a[pk] > GROWTH_BAND_DEG[0]) & (a[pk] < GROWTH_BAND_DEG[1])]
    if pk.size < 4:
        return float("nan")
    return float(np.polyfit(t[pk], np.log(a[pk]), 1)[0] * roll_period_s)


# ---------------------------------------------------------------------------------------------
# (a) GM over one encounter cycle


def gm_cycle(s: Setup) -> dict:
    """Mean GM, its first-harmonic amplitude and extremes over one encounter cycle, from the
    table (the kernel's interpolation, ``reference_hproll.simplex_gz``) and from the direct sums,
    with the bias of linear interpolation along each coefficient axis alone."""
    from polarguide.roll.heavepitch import regular_relative_series
    from support.roll_reference_hproll import simplex_gz

    case = head_case(s, TE_CHECK_S, round(s.ship.lpp_m / 60, 3))
    m3 = X.model_values(s.ship, s.st, s.rc, case)
    kg, fsc = m3.kg_m, m3.free_surface_correction_m
    t = TE_CHECK_S * np.arange(N_PHASE) / N_PHASE
    c = regular_relative_series(s.model.heave_pitch, case["H_m"], case["length_m"], case["U_m_s"],
                                math.pi, t)[:, 2:]
    tab = s.model.gz_table(kg, fsc).values()
    out = {"case": case, "kg_m": kg, "fsc_m": fsc, "c_range": [[float(c[:, d].min()),
                                                               float(c[:, d].max())]
                                                              for d in range(4)]}

    def stats(gm):
        ph = 2 * math.pi * t / TE_CHECK_S
        cos1, sin1 = 2 * np.mean(gm * np.cos(ph)), 2 * np.mean(gm * np.sin(ph))
        return {"mean_m": float(gm.mean()), "first_harmonic_m": float(math.hypot(cos1, sin1)),
                "min_m": float(gm.min()), "max_m": float(gm.max())}

    heels = (GM_HEEL_DEG, 1.0, 5.0, 10.0, 20.0)
    per_heel = {}
    plain = {}
    for hdeg in heels:
        h = math.radians(hdeg)
        g_tab = simplex_gz(tab, s.model.first, s.model.step, s.model.heel_step_rad, c,
                           np.full(N_PHASE, h))
        g_plain = simplex_gz(tab, s.model.first, s.model.step, s.model.heel_step_rad, c,
                             np.full(N_PHASE, h), second_order=False)
        plain[hdeg] = g_plain
        g_dir = s.direct.gz(h, c, kg, fsc)
        per_heel[hdeg] = (g_tab, g_dir)
    sn = math.sin(math.radians(GM_HEEL_DEG))
    g_tab, g_dir = per_heel[GM_HEEL_DEG]
    out["table"], out["direct"] = stats(g_tab / sn), stats(g_dir / sn)
    out["plain_simplex"] = stats(plain[GM_HEEL_DEG] / sn)
    out["plain_bias_m"] = out["plain_simplex"]["mean_m"] - out["direct"]["mean_m"]
    out["bias_m"] = out["table"]["mean_m"] - out["direct"]["mean_m"]
    out["bias_rel"] = out["bias_m"] / out["direct"]["mean_m"]
    out["mean_gz_by_heel"] = {f"{hd:g}": {"table_m": float(a.mean()), "direct_m": float(b.mean()),
                                          "bias_m": float((a - b).mean())}
                              for hd, (a, b) in per_heel.items()}
    # nodes: the table holds the direct sums (at c = 0 and at one node off zero)
    h = math.radians(GM_HEEL_DEG)
    nodes = np.array([[0.0, 0.0, 0.0, 0.0],
                      [s.model.axis(d)[j] for d, j in enumerate((17, 7, 13, 11))]])
    out["node_check_m"] = [float(v) for v in
                           simplex_gz(tab, s.model.first, s.model.step, s.model.heel_step_rad,
                                      nodes, np.full(2, h)) - s.direct.gz(h, nodes, kg, fsc)]
    # linear interpolation along one axis between its bracketing nodes, exact on the others
    shares = {}
    for d, name in enumerate(("c0", "c1", "c2", "c3")):
        x = np.clip((c[:, d] - s.model.first[d]) / s.model.step[d], 0.0,
                    s.model.axis(d).size - 1.0)
        j = np.minimum(np.floor(x), s.model.axis(d).size - 2)
        u = x - j
        lo, hi = c.copy(), c.copy()
        lo[:, d] = s.model.first[d] + j * s.model.step[d]
        hi[:, d] = lo[:, d] + s.model.step[d]
        err = ((1 - u) * s.direct.gz(h, lo, kg, fsc) + u * s.direct.gz(h, hi, kg, fsc)
               - g_dir) / sn
        shares[name] = {"bias_m": float(err.mean()),
                        "share": float(err.mean() / out["plain_bias_m"])}
    # the heel step alone, between nodes (c exact): GZ linear between 0/2 and 4/6 deg
    for hdeg in (1.0, 5.0):
        lo_h, hi_h = (math.radians(hdeg - 1.0), math.radians(hdeg + 1.0))
        lin = 0.5 * (s.direct.gz(lo_h, c, kg, fsc) + s.direct.gz(hi_h, c, kg, fsc))
        err = (lin - per_heel[hdeg][1]) / math.sin(math.radians(hdeg))
        shares[f"heel at {hdeg:g} deg"] = {"bias_m": float(err.mean())}
    out["axis_bias"] = shares
    # the c1 axis's convexity through the cycle's mean point: GM at c1 = -0.04, 0, +0.04
    cm = c.mean(0)
    pts = np.array([[cm[0], v, cm[2], cm[3]] for v in (-0.04, 0.0, 0.04)])
    out["gm_direct_c1_m"] = [float(v) for v in s.direct.gz(h, pts, kg, fsc) / sn]
    return out


# ---------------------------------------------------------------------------------------------
# (b)-(d) roll runs


def xdyn_rows() -> dict:
    """xdyn's cached figures (``results/xdyn_compare.csv``) by case name."""
    with open(RESULTS / "xdyn_compare.csv") as fh:
        return {r["case"]: r for r in csv.DictReader(fh)}


def scans(s: Setup, dts=(DT_CUBE_S, DT_VALIDATION_S)) -> dict:
    """Steady roll (from 3 deg) and growth (from 0.01 deg) over the head-sea Te scans of
    ``xdyn_compare.py``, table and direct, at each dt; xdyn from its cached results."""
    rows_x = xdyn_rows()
    out = {}
    for set_name in ("head44", "head8"):
        rows = []
        for case in X.cases(s.ship, [set_name]):
            m3 = X.model_values(s.ship, s.st, s.rc, case)
            xr = rows_x.get(case["case"], {})
            row = {"case": case["case"], "Te_s": case["Te_s"], "H_m": case["H_m"],
                   "U_m_s": case["U_m_s"],
                   "xdyn_steady_deg": float(xr.get("xdyn_steady_deg", "nan") or "nan"),
                   "xdyn_compare_hp_steady_deg": float(xr.get("hp_steady_deg", "nan") or "nan")}
            for dt in dts:
                rel = series(s, case, dt)
                for name, run in RUNNERS.items():
                    row[f"{name}_dt{dt:g}_steady_deg"] = X.steady_amplitude(
                        *run(s, m3, rel, dt, X.INITIAL_ROLL_DEG))
                    row[f"{name}_dt{dt:g}_growth"] = growth_per_cycle(
                        *run(s, m3, rel, dt, GROWTH_PHI0_DEG), 2 * case["Te_s"])
            rows.append(row)
            print(f"  {case['case']}: " + ", ".join(
                f"{k.replace('_steady_deg', '')} {v:.2f}" for k, v in row.items()
                if k.endswith("steady_deg")), flush=True)
        te = [r["Te_s"] for r in rows]
        keys = ["xdyn_steady_deg", "xdyn_compare_hp_steady_deg"] + [
            f"{n}_dt{dt:g}_steady_deg" for dt in dts for n in RUNNERS]
        out[set_name] = {"rows": rows, "band_edges_s": {
            k.replace("_steady_deg", ""): X.band_edges(te, [r[k] for r in rows]) for k in keys}}
    return out


def phases(s: Setup, dts=(DT_CUBE_S, DT_VALIDATION_S)) -> dict:
    """Steady roll (from 3 deg) at Te 12.5 s, H 4.367 m for N_CREST crest positions at t = 0."""
    case = head_case(s, TE_CHECK_S, round(s.ship.lpp_m / 60, 3))
    m3 = X.model_values(s.ship, s.st, s.rc, case)
    x0 = np.linspace(0.0, s.ship.lpp_m, N_CREST, endpoint=False)
    out = {"crest_x0_m": [float(v) for v in x0]}
    for dt in dts:
        for name, run in RUNNERS.items():
            out[f"{name}_dt{dt:g}_steady_deg"] = [
                X.steady_amplitude(*run(s, m3, series(s, case, dt, crest_x0_m=x), dt,
                                        X.INITIAL_ROLL_DEG)) for x in x0]
    return out


# ---------------------------------------------------------------------------------------------
# report


def _f(v, fmt=".2f"):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, fmt)


def _edges(e):
    return "none" if not e else "[" + ", ".join(f"{v:.2f}" for v in e) + "]"


def report(res: dict) -> str:
    """The Markdown report of the results."""
    g = res["gm_cycle"]
    ct, cd = g["table"], g["direct"]
    h44 = g["case"]["H_m"]
    lines = ["# hp (the cube's roll model): GZ-table bias against direct strip sums", "",
             "Generated by `validation/hp_table_bias.py` (demo ship `results/demo_fair.toml`, "
             "loading \"fair\", GM 1.50 m; regular head waves of length Lpp; the 3-DOF's roll "
             "inertia and damping of each case; steady = mean |roll| peak over the last quarter of "
             f"{DURATION_S:g} s from {X.INITIAL_ROLL_DEG:g} deg; band = steady roll above "
             f"{X.BAND_DEG:g} deg). *table* = hp as the cube runs it (`simulate_hproll`); "
             "*direct* = the same equation, series and RK4 with GZ summed over the 91 stations at "
             "the levels the tables are built from (no interpolation in c0..c3; heel: the "
             "sectional table's 1 deg step). xdyn figures are read from "
             "`results/xdyn_compare.csv` (xdyn dt 0.2 s).", "",
             f"## (a) GM over one encounter cycle (H {h44:g} m, Te {TE_CHECK_S:g} s, "
             f"U {g['case']['U_m_s']:.2f} m/s)", "",
             f"GM = GZ({GM_HEEL_DEG:g} deg) / sin({GM_HEEL_DEG:g} deg) at {N_PHASE} phases.", "",
             "| | mean GM [m] | 1st harmonic [m] | 1st harmonic / mean [-] | min [m] | max [m] |",
             "|---|---|---|---|---|---|"]
    for name, v in (("table (the model: simplex + second-order correction)", ct),
                    ("plain simplex (the model before the correction)", g["plain_simplex"]),
                    ("direct sums", cd)):
        lines.append(f"| {name} | {v['mean_m']:.4f} | {v['first_harmonic_m']:.4f} | "
                     f"{v['first_harmonic_m'] / v['mean_m']:.4f} | {v['min_m']:.3f} | "
                     f"{v['max_m']:.3f} |")
    lines += ["", f"Bias of the mean GM: {g['bias_m']:+.4f} m ({100 * g['bias_rel']:+.2f} %); "
              f"plain simplex {g['plain_bias_m']:+.4f} m "
              f"({100 * g['plain_bias_m'] / cd['mean_m']:+.2f} %). "
              "Bias of linear interpolation along one axis alone (the others exact), mean over the "
              "cycle, as GM [m] (share of the plain simplex's bias): " + "; ".join(
                  f"{k} {v['bias_m']:+.4f}" + (f" ({100 * v['share']:.0f} %)" if "share" in v
                                               else "")
                  for k, v in g["axis_bias"].items()) + " (the heel step's error at the "
              "mid-node heels 1 and 5 deg, where it is largest; nil at the nodes). "
              f"Direct GM at c1 = -0.04 / 0 / +0.04 through the cycle's mean point: "
              + " / ".join(f"{v:.3f}" for v in g["gm_direct_c1_m"]) + " m. "
              "Table minus direct at two table nodes (c = 0 and one off zero): "
              + ", ".join(f"{v:+.1e}" for v in g["node_check_m"]) + " m of GZ.", "",
              "Mean GZ over the cycle by heel [m] (table / direct / bias): " + "; ".join(
                  f"{k} deg {v['table_m']:.4f} / {v['direct_m']:.4f} / {v['bias_m']:+.4f}"
                  for k, v in g["mean_gz_by_heel"].items()) + ".", ""]
    sc = res["scans"]
    for set_name, title in (("head44", f"H {h44:g} m"), ("head8", "H 8 m")):
        dts = res["dts_s"]
        cols = (["Te [s]", "U [m/s]", "xdyn"]
                + [f"{n} dt {dt:g}" for dt in dts for n in RUNNERS]
                + ["xdyn_compare hp (dt 0.1)"]
                + [f"growth {n} dt {dt:g}" for dt in dts for n in RUNNERS])
        lines += [f"## (b, c) head seas, {title}: steady roll [deg], growth per roll cycle [-]",
                  "", "| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
        for r in sc[set_name]["rows"]:
            vals = ([f"{r['Te_s']:g}", f"{r['U_m_s']:.2f}", _f(r["xdyn_steady_deg"])]
                    + [_f(r[f"{n}_dt{dt:g}_steady_deg"]) for dt in dts for n in RUNNERS]
                    + [_f(r["xdyn_compare_hp_steady_deg"])]
                    + [_f(r[f"{n}_dt{dt:g}_growth"], "+.3f") for dt in dts for n in RUNNERS])
            lines.append("| " + " | ".join(vals) + " |")
        lines += ["", "Band edges, Te [s]: " + "; ".join(
            f"{k.replace('_', ' ')} {_edges(v)}" for k, v in sc[set_name]["band_edges_s"].items())
            + ".", ""]
    ph = res["phases"]
    lines += [f"## (d) phase: steady roll [deg] at Te {TE_CHECK_S:g} s, H {h44:g} m, by crest "
              "position at t = 0", "",
              "| crest x0 [m] | " + " | ".join(k.replace("_steady_deg", "").replace("_", " ")
                                             for k in ph if k != "crest_x0_m") + " |",
              "|" + "---|" * len(ph)]
    for i, x0 in enumerate(ph["crest_x0_m"]):
        lines.append(f"| {x0:.1f} | " + " | ".join(_f(v[i]) for k, v in ph.items()
                                                   if k != "crest_x0_m") + " |")
    lines += ["", "## Conclusions", ""] + conclusions(res) + [
        "", f"Run: {res['meta']['elapsed_s']:.0f} s, numba threads "
        f"{res['meta']['numba_threads']}, commit {res['meta']['commit']}."]
    return "\n".join(lines) + "\n"


def _side(growth: float, tol: float = 0.02) -> str:
    """Where a growth per roll cycle [-] puts a case against the threshold of parametric roll."""
    return "at" if abs(growth) <= tol else ("above" if growth > 0 else "below")


def conclusions(res: dict) -> list:
    """A few lines stating the measured figures."""
    g = res["gm_cycle"]
    ab = g["axis_bias"]
    axes = ("c0", "c1", "c2", "c3")
    big = max(axes, key=lambda k: abs(ab[k]["bias_m"]))
    h_tab = g["table"]["first_harmonic_m"] / g["table"]["mean_m"]
    h_dir = g["direct"]["first_harmonic_m"] / g["direct"]["mean_m"]
    sc = res["scans"]
    pl = g["plain_simplex"]
    out = [f"- **Mean GM over the cycle**: the model's table (Kuhn simplex with its second-order "
           f"error removed) {g['table']['mean_m']:.4f} m, direct sums "
           f"{g['direct']['mean_m']:.4f} m ({100 * g['bias_rel']:+.2f} %); the plain simplex "
           f"(the model before) {pl['mean_m']:.4f} m "
           f"({100 * g['plain_bias_m'] / g['direct']['mean_m']:+.2f} %). First harmonic: table "
           f"{g['table']['first_harmonic_m']:.4f}, plain {pl['first_harmonic_m']:.4f}, direct "
           f"{g['direct']['first_harmonic_m']:.4f} m ({h_tab:.3f} and {h_dir:.3f} of the mean "
           "for table and direct). The plain simplex's bias came from the GZ surface's convexity: "
           f"linear interpolation along {big} alone gives {ab[big]['bias_m']:+.4f} m "
           f"({100 * ab[big]['share']:.0f} % of it; the four axes alone "
           f"{100 * sum(ab[k]['share'] for k in axes):.0f} %, the rest is the simplex's cross "
           "terms, which the correction removes too); the tables equal the direct sums at their "
           f"nodes (within {max(abs(v) for v in g['node_check_m']):.0e} m)."]
    for set_name in ("head44", "head8"):
        e = sc[set_name]["band_edges_s"]
        h = sc[set_name]["rows"][0]["H_m"]
        out.append(f"- **Band, H {h:g} m** (Te [s]): xdyn {_edges(e['xdyn'])}; at dt 0.5 s table "
                   f"{_edges(e['table_dt0.5'])}, direct {_edges(e['direct_dt0.5'])}; at dt 0.1 s "
                   f"table {_edges(e['table_dt0.1'])}, direct {_edges(e['direct_dt0.1'])} "
                   f"(xdyn_compare's hp column, dt 0.1 s: {_edges(e['xdyn_compare_hp'])}).")
    rows8 = [r for r in sc["head8"]["rows"] if 9.75 <= r["Te_s"] <= 12.0]
    ratio = lambda k: [r[k] / r["xdyn_steady_deg"] - 1 for r in rows8]  # noqa: E731
    span = lambda v: f"{100 * min(v):+.0f} % to {100 * max(v):+.0f} %"  # noqa: E731
    at = {r["Te_s"]: r for r in sc["head8"]["rows"]}
    jump = lambda k: f"{at[9.5][k]:.2f} / {at[9.75][k]:.2f}"  # noqa: E731
    out.append(f"- **H 8 m amplitudes** at Te 9.75-12 s against xdyn's, dt 0.5 s: table "
               f"{span(ratio('table_dt0.5_steady_deg'))}, direct "
               f"{span(ratio('direct_dt0.5_steady_deg'))}. hp's lower edge falls between the "
               f"scan's Te 9.5 and 9.75 s, where its steady roll jumps (table "
               f"{jump('table_dt0.5_steady_deg')} deg, direct {jump('direct_dt0.5_steady_deg')} "
               "deg at dt 0.5 s): there the 0.25 s grid, not the tables, sets the interpolated "
               "edge.")
    r = next(r for r in sc["head44"]["rows"] if r["Te_s"] == TE_CHECK_S)
    out.append(f"- **Growth from {GROWTH_PHI0_DEG:g} deg at Te {TE_CHECK_S:g} s, H {r['H_m']:g} m**"
               f" (log amplitude per roll cycle of 2 Te): table {r['table_dt0.5_growth']:+.3f}, "
               f"direct {r['direct_dt0.5_growth']:+.3f} at dt 0.5 s; table "
               f"{r['table_dt0.1_growth']:+.3f}, direct {r['direct_dt0.1_growth']:+.3f} at dt "
               f"0.1 s. So this case is {_side(r['direct_dt0.5_growth'])} the threshold of "
               f"parametric roll with the direct sums and {_side(r['table_dt0.5_growth'])} it "
               "with the table (dt 0.5 s); steady roll from 3 deg: table "
               f"{r['table_dt0.5_steady_deg']:.2f}, direct {r['direct_dt0.5_steady_deg']:.2f}, "
               f"xdyn {r['xdyn_steady_deg']:.2f} deg.")
    ph = res["phases"]

    def spread(k):
        v = ph[k]
        return (f"{min(v):.2f}-{max(v):.2f} deg, {sum(x > X.BAND_DEG for x in v)} of {len(v)} "
                f"above {X.BAND_DEG:g}")

    out.append(f"- **Phase at Te {TE_CHECK_S:g} s**: over {N_CREST} crest positions at t = 0 the "
               f"steady roll from 3 deg spans, at dt 0.5 s, {spread('table_dt0.5_steady_deg')} "
               f"(table) and {spread('direct_dt0.5_steady_deg')} (direct); at dt 0.1 s "
               f"{spread('table_dt0.1_steady_deg')} and {spread('direct_dt0.1_steady_deg')}. "
               "Near the threshold one run from 3 deg with one wave phase does not decide "
               "whether a case is in the band; the growth rate (c) is the sharper measure.")
    out.append("- The script does not change the model; `tests/test_hproll_bias.py` bounds the "
               "table's bias against the direct sums (independent reference).")
    return out


def _commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=HERE, text=True,
                              capture_output=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "?"


def _plain(o):
    """``o`` with numpy scalars and arrays as Python values and NaN as None (strict JSON)."""
    if isinstance(o, dict):
        return {str(k): _plain(v) for k, v in o.items()}
    if isinstance(o, (list, tuple, np.ndarray)):
        return [_plain(v) for v in o]
    if isinstance(o, (np.floating, np.integer)):
        o = o.item()
    return None if isinstance(o, float) and math.isnan(o) else o


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.parse_args(argv)
    t0 = time.perf_counter()
    s = setup()
    print(f"tables {s.model.moment_table.shape} built ({time.perf_counter() - t0:.0f} s)",
          flush=True)
    res = {"dts_s": [DT_CUBE_S, DT_VALIDATION_S]}
    res["gm_cycle"] = gm_cycle(s)
    print(f"(a) mean GM table {res['gm_cycle']['table']['mean_m']:.4f} m, direct "
          f"{res['gm_cycle']['direct']['mean_m']:.4f} m ({time.perf_counter() - t0:.0f} s)",
          flush=True)
    res["scans"] = scans(s)
    res["phases"] = phases(s)
    res["meta"] = {"elapsed_s": time.perf_counter() - t0, "commit": _commit(),
                   "numba_threads": os.environ.get("NUMBA_NUM_THREADS", "default"),
                   "ship_file": str(SHIP_FILE.relative_to(HERE.parent)),
                   "duration_s": DURATION_S, "initial_roll_deg": X.INITIAL_ROLL_DEG,
                   "growth": {"phi0_deg": GROWTH_PHI0_DEG, "t0_s": GROWTH_T0_S,
                              "band_deg": GROWTH_BAND_DEG, "roll_period": "2 Te"}}
    (RESULTS / "hp_table_bias.json").write_text(json.dumps(_plain(res), indent=1, allow_nan=False)
                                                + "\n")
    (RESULTS / "hp_table_bias.md").write_text(report(res))
    print(f"wrote {RESULTS / 'hp_table_bias.md'} ({res['meta']['elapsed_s']:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
