"""IMO second generation intact stability criteria (MSC.1/Circ.1627), parametric roll: Level 1
(GM variation in the standard wave against R_PR) and Level 2, checks C1 (16 regular-wave cases,
resonance speed) and C2 (roll simulated in effective waves over the Rec.34 scatter table).

Several constants are recalled or found only in a third-party implementation; their status
stands in :data:`polarguide.constants.REGISTRY` and in every report.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from polarguide.constants import KNOT, G
from polarguide.errors import InputError
from polarguide.roll import simulate_15dof
from polarguide.rules.stability import (
    C1_CREST_STEPS,
    C2_CREST_NODES,
    C2_DURATION_ROLL_PERIODS,
    C2_EFFECTIVE_WAVE_FACTOR,
    C2_HEEL_MAX_DEG,
    C2_HEEL_STEP_DEG,
    C2_HEIGHT_STEP_M,
    C2_INITIAL_ROLL_DEG,
    C2_ROLL_THRESHOLD_DEG,
    C2_SPEED_FACTORS,
    C2_STEPS_PER_PERIOD,
    DECK_LEVEL_OFFSET_M,
    LEVEL1_LIGHT_DRAFT_FRACTION,
    LEVEL1_MAX_CREST_SPACING,
    LEVEL1_VALIDITY_LIMIT,
    R_PR1,
    R_PR2,
    R_PR_BASE,
    R_PR_BILGE_KEEL_CAP,
    R_PR_CM_HIGH,
    R_PR_CM_LOW,
    R_PR_FACTOR_HIGH_CM,
    R_PR_FACTOR_LOW_CM,
    R_PR_INTERP_OFFSET,
    R_PR_INTERP_SLOPE,
    R_PR_SHARP_BILGE,
    S_W,
    WALL_SIDED_TOL,
    _state,
    bilge_keel_area,
    full_load_draft,
    gm_on_waves,
    midship_coefficient,
    natural_roll_period,
    roll_properties,
)
from polarguide.rules.tables import c1_wave_cases, rec34_table
from polarguide.sea import effective as effective_mod
from polarguide.ship import hydrostatics as H

if TYPE_CHECKING:
    from polarguide.ship.model import Ship

__all__ = []


def r_pr(lpp_m: float, breadth_m: float, cm: float, bilge_keel_area_m2: float,
         sharp_bilge: bool = False) -> float:
    """SGISC Level 1 standard R_PR (methods-reference section 4.2).

    Parameters
    ----------
    lpp_m, breadth_m : float
        Ship length and breadth. [m]
    cm : float
        Midship-section coefficient at the loading's draft. [-]
    bilge_keel_area_m2 : float
        Total projected bilge-keel area A_k, both sides. [m²]
    sharp_bilge : bool
        Ship with a sharp bilge: R_PR = 1.87.

    Returns
    -------
    float
        ``0.17 + f(C_m) min(100 A_k / (L B), 4)``; f = 0.425 for C_m >= 0.96, 0.2125 for
        C_m <= 0.94 and linear between. [-]

    Examples
    --------
    >>> round(r_pr(262.0, 40.0, 0.98, 48.0), 4)
    0.3647
    """
    if sharp_bilge:
        return R_PR_SHARP_BILGE
    term = min(100.0 * bilge_keel_area_m2 / (lpp_m * breadth_m), R_PR_BILGE_KEEL_CAP)
    if cm >= R_PR_CM_HIGH:
        factor = R_PR_FACTOR_HIGH_CM
    elif cm <= R_PR_CM_LOW:
        factor = R_PR_FACTOR_LOW_CM
    else:
        factor = R_PR_INTERP_SLOPE * cm - R_PR_INTERP_OFFSET
    return R_PR_BASE + factor * term


def ship_r_pr(ship: Ship, draft_m: float) -> tuple[float, float]:
    """(R_PR, C_m) of a ship at a midship draft. [-]"""
    cm = midship_coefficient(ship, draft_m)
    return r_pr(ship.lpp_m, ship.breadth_m, cm, bilge_keel_area(ship), ship.sharp_bilge), cm


# ----------------------------------------------------------------------------------------------
# Level 1

@dataclass(frozen=True)
class Level1Result:
    """SGISC parametric-roll Level 1 of one loading (SI lengths)."""

    delta_gm_m: float
    gm_m: float
    ratio: float
    r_pr: float
    vulnerable: bool
    method: str
    validity_ratio: float
    draft_m: float
    d_high_m: float
    d_low_m: float
    d_full_m: float
    i_high_m4: float
    i_low_m4: float
    volume_m3: float
    cm: float
    bilge_keel_area_m2: float
    wave_length_m: float
    wave_height_m: float
    gm_wave_m: list = field(default_factory=list)
    """GM at each crest position of the GM-in-waves route (empty on the formula route). [m]"""

    def to_dict(self) -> dict:
        """Plain dict of all fields (the ``level1`` object of ``polarguide check --json``)."""
        return asdict(self)


def level1(ship: Ship, loading: str, *, gm_m: float | None = None, d_full_m: float | None = None,
           method: str = "auto") -> Level1Result:
    """SGISC Level 1 vulnerability to parametric roll of one loading.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading : str
        Loading name in the ship file.
    gm_m : float, optional
        GM to use instead of the loading's (KG moved). [m]
    d_full_m : float, optional
        Full-load draft for the low draft d_L; the deepest loading of the ship by default. [m]
    method : {"auto", "formula", "waves"}
        "auto" applies the validity switch (V_D - V)/(A_W (D - d)) >= 1; the others force a
        route (for tests and comparison).

    Returns
    -------
    Level1Result
        ``delta_gm_m`` [m], calm-water ``gm_m`` [m], ``ratio = delta_gm / gm``, ``r_pr``,
        ``vulnerable = ratio > r_pr`` (also when GM <= 0), the route taken and its inputs.
    """
    if method not in ("auto", "formula", "waves"):
        raise InputError("must be 'auto', 'formula' or 'waves'", field="method", value=method)
    st = _state(ship, loading, gm_m)
    hull = ship.hull
    L, D = ship.lpp_m, ship.depth_m
    up = st.upright
    d, trim = up.draft_m, up.trim_m
    d_full = full_load_draft(ship) if d_full_m is None else float(d_full_m)
    if not math.isfinite(d_full) or d_full <= 0:
        raise InputError("must be a positive draft", field="d_full_m", value=d_full_m)
    half_wave = L * S_W / 2.0
    dd_h = min(D - d, half_wave)
    dd_l = max(min(d - LEVEL1_LIGHT_DRAFT_FRACTION * d_full, half_wave), 0.0)
    d_h, d_l = d + dd_h, d - dd_l
    # at d_H = D the waterplane is the deck itself: take the waterplane just below it
    up_h = H.upright_particulars(hull, min(d_h, D - DECK_LEVEL_OFFSET_M), trim, L)
    up_l = H.upright_particulars(hull, d_l, trim, L) if d_l > 0 else None
    i_h = up_h.i_t_m4
    i_l = up_l.i_t_m4 if up_l is not None else 0.0
    vol_d = float(H.hull_integrals(hull, 0.0, D, trim / L).volume)
    validity = (vol_d - up.volume_m3) / (up.waterplane_area_m2 * (D - d))
    use_formula = (validity >= LEVEL1_VALIDITY_LIMIT - WALL_SIDED_TOL) if method == "auto" \
        else method == "formula"
    n_crest = int(math.ceil(1.0 / LEVEL1_MAX_CREST_SPACING - 1e-9))
    hw = L * S_W
    gm_wave: list = []
    if use_formula:
        dgm = (i_h - i_l) / (2.0 * up.volume_m3)
    else:
        gmw = gm_on_waves(ship, st, L, hw, n_crest)[0]
        gm_wave = gmw.tolist()
        dgm = 0.5 * float(gmw.max() - gmw.min())
    rpr, cm = ship_r_pr(ship, d)
    gm = st.gm_m
    ratio = dgm / gm if gm > 0 else math.inf
    return Level1Result(delta_gm_m=float(dgm), gm_m=float(gm), ratio=float(ratio),
                        r_pr=float(rpr), vulnerable=bool(gm <= 0 or ratio > rpr),
                        method="formula" if use_formula else "gm_in_waves",
                        validity_ratio=float(validity), draft_m=d, d_high_m=d_h, d_low_m=d_l,
                        d_full_m=d_full, i_high_m4=i_h, i_low_m4=i_l, volume_m3=up.volume_m3,
                        cm=float(cm), bilge_keel_area_m2=bilge_keel_area(ship),
                        wave_length_m=L, wave_height_m=hw, gm_wave_m=gm_wave)


# ----------------------------------------------------------------------------------------------
# Level 2, C1

@dataclass(frozen=True)
class C1Result:
    """SGISC Level 2 check C1 of one loading: per wave case and the weighted sum."""

    c1: float
    c1_limit: float
    r_pr: float
    gm_m: float
    natural_period_s: float
    service_speed_m_s: float
    weight: np.ndarray
    wave_length_m: np.ndarray
    wave_height_m: np.ndarray
    gm_mean_m: np.ndarray
    delta_gm_m: np.ndarray
    v_pr_m_s: np.ndarray
    c_i: np.ndarray

    def to_dict(self) -> dict:
        """Plain dict of all fields, arrays as lists."""
        d = {}
        for k, v in asdict(self).items():
            d[k] = v.tolist() if isinstance(v, np.ndarray) else v
        return d


def resonance_speed(wave_length_m: ArrayLike, gm_wave_m: ArrayLike, gm_m: float,
                    natural_period_s: float) -> np.ndarray:
    """Speed of principal parametric resonance in a regular wave, V_PR. [m s⁻¹]

    ``V_PR = |(2 lambda / T_phi) sqrt(GM(H, lambda) / GM) - sqrt(g lambda / (2 pi))|``: the
    encounter speed that makes the encounter period half the roll period in waves, less the
    wave celerity (methods-reference section 4.3). NaN where GM in waves is not positive.

    Parameters
    ----------
    wave_length_m : array_like
        [m]
    gm_wave_m : array_like
        Mean GM on the wave. [m]
    gm_m : float
        Calm-water GM. [m]
    natural_period_s : float
        Calm-water natural roll period. [s]
    """
    lam = np.asarray(wave_length_m, float)
    gw = np.asarray(gm_wave_m, float)
    with np.errstate(invalid="ignore"):
        ratio = np.where((gw > 0) & (gm_m > 0), gw / gm_m, np.nan)
        return np.abs(2.0 * lam / natural_period_s * np.sqrt(ratio)
                      - np.sqrt(G * lam / (2.0 * np.pi)))


def level2_c1(ship: Ship, loading: str, *, gm_m: float | None = None,
              r_pr_value: float | None = None,
              natural_period_s: float | None = None) -> C1Result:
    """SGISC Level 2 check C1: weighted share of the 16 wave cases with parametric roll.

    ``C_i = 0`` when GM on the wave is positive and ``dGM / GM_wave < R_PR``, or when the
    resonance speed exceeds the service speed; otherwise ``C_i = 1``. ``C1 = sum W_i C_i``.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading : str
    gm_m : float, optional
        GM instead of the loading's. [m]
    r_pr_value : float, optional
        R_PR to use; that of Level 1 (bilge keels, C_m) by default. [-]
    natural_period_s : float, optional
        Calm-water natural roll period; from :func:`natural_roll_period` by default. [s]

    Returns
    -------
    C1Result
    """
    st = _state(ship, loading, gm_m)
    cases = c1_wave_cases()
    rpr = ship_r_pr(ship, st.upright.draft_m)[0] if r_pr_value is None else float(r_pr_value)
    t_phi = natural_roll_period(ship, st) if natural_period_s is None \
        else float(natural_period_s)
    if not (math.isfinite(t_phi) and t_phi > 0):
        raise InputError("natural roll period must be positive", field="natural_period_s",
                         value=t_phi)
    gmw = gm_on_waves(ship, st, cases.wave_length_m, cases.wave_height_m, C1_CREST_STEPS)
    gm_mean = gmw.mean(axis=1)
    dgm = 0.5 * (gmw.max(axis=1) - gmw.min(axis=1))
    v_pr = resonance_speed(cases.wave_length_m, gm_mean, st.gm_m, t_phi)
    v_s = ship.service_speed_kn * KNOT
    with np.errstate(invalid="ignore", divide="ignore"):
        small = (gm_mean > 0) & (dgm / np.where(gm_mean > 0, gm_mean, 1.0) < rpr)
    too_fast = np.where(np.isfinite(v_pr), v_pr > v_s, False)
    c_i = np.where(small | too_fast, 0.0, 1.0)
    c1 = float(np.sum(cases.weight * c_i))
    return C1Result(c1=c1, c1_limit=R_PR1, r_pr=rpr, gm_m=st.gm_m, natural_period_s=t_phi,
                    service_speed_m_s=v_s, weight=cases.weight, wave_length_m=cases.wave_length_m,
                    wave_height_m=cases.wave_height_m, gm_mean_m=gm_mean, delta_gm_m=dgm,
                    v_pr_m_s=v_pr, c_i=c_i)


# ----------------------------------------------------------------------------------------------
# Level 2, C2

def effective_wave_heights(lpp_m: float, hs_m: ArrayLike, tz_s: ArrayLike) -> np.ndarray:
    """Regular-wave height of Grim's effective wave for sea states (Bretschneider in Hs, Tz). [m]

    ``C2_EFFECTIVE_WAVE_FACTOR * 4 sigma_eff``, sigma_eff from
    :func:`polarguide.sea.effective.effective_wave_std` (length L, head or following seas).
    """
    sig = effective_mod.effective_wave_std(lpp_m, hs_m, tz_s=tz_s, spectrum="bretschneider",
                               heading_rad=np.pi)
    return C2_EFFECTIVE_WAVE_FACTOR * 4.0 * np.asarray(sig, float)


@dataclass(frozen=True)
class C2Result:
    """SGISC Level 2 check C2 of one loading."""

    c2: float
    c2_limit: float
    threshold_deg: float
    conditions: list
    """One dict per speed/heading: label, speed_kn, heading_deg, c2 (weighted sum)."""
    hs_m: np.ndarray
    tz_s: np.ndarray
    weight: np.ndarray
    effective_wave_height_m: np.ndarray
    max_roll_deg: np.ndarray
    """Shape (7, n_hs, n_tz), NaN for cells of zero weight."""

    def to_dict(self, cells: bool = False) -> dict:
        """Summary dict; with ``cells`` also the per-sea-state heights and roll angles."""
        d = {"c2": self.c2, "c2_limit": self.c2_limit, "threshold_deg": self.threshold_deg,
             "conditions": self.conditions}
        if cells:
            d.update(hs_m=self.hs_m.tolist(), tz_s=self.tz_s.tolist(),
                     weight=self.weight.tolist(),
                     effective_wave_height_m=self.effective_wave_height_m.tolist(),
                     max_roll_deg=self.max_roll_deg.tolist())
        return d


def c2_conditions(service_speed_kn: float) -> list[tuple[str, float, float]]:
    """The seven C2 conditions: (label, speed [m s⁻¹], heading [rad]), heading pi = head seas."""
    vs = service_speed_kn * KNOT
    out = [(f"head {k:g} V_S", k * vs, math.pi) for k in C2_SPEED_FACTORS]
    out.append(("zero speed", 0.0, math.pi))
    out += [(f"following {k:g} V_S", k * vs, 0.0) for k in C2_SPEED_FACTORS]
    return out


def crest_phase_rate(lpp_m: float, speed_m_s: ArrayLike, heading_rad: ArrayLike) -> np.ndarray:
    """Rate of the crest phase s = x_crest / L on a wave of length L, s per second. [s⁻¹]

    Head seas: crests run aft at c + V (negative rate); following seas: forward at c - V.
    """
    k = 2.0 * np.pi / lpp_m
    omega = np.sqrt(G * k)
    cos_mu = np.cos(heading_rad)
    return np.sign(cos_mu) * (omega - k * np.asarray(speed_m_s, float) * cos_mu) / (2.0 * np.pi)


def kn_wave_tables(ship: Ship, state: H.LoadingState, heel_rad: ArrayLike,
                   wave_height_m: ArrayLike, crest: ArrayLike) -> np.ndarray:
    """KN over heel x wave height x crest phase on waves of length L, balanced in sinkage and trim.

    The same quantity as :func:`polarguide.ship.hydrostatics.kn_wave_table`, balanced heel by heel
    with the previous heel's sinkage and trim as the starting point (a continuation that needs a
    few Newton steps per heel instead of many for the large heels and waves).

    Parameters
    ----------
    heel_rad : array_like
        Increasing heels from 0. [rad]
    wave_height_m : array_like
        Wave heights. [m]
    crest : array_like
        Crest positions as fractions of Lpp from the AP. [-]

    Returns
    -------
    numpy.ndarray
        KN of shape (n_heel, n_height, n_crest). [m]
    """
    L = ship.lpp_m
    hw = np.asarray(wave_height_m, float)
    xc = np.asarray(crest, float) * L
    zeta = H.wave_profile(ship.hull.x, hw[:, None], L, xc[None, :])
    heel = np.asarray(heel_rad, float)
    kn = np.empty((heel.size,) + zeta.shape[:-1])
    level = trim = None
    for i, h in enumerate(heel):
        eq = H.balance(ship.hull, state.volume_m3, state.lcg_m, h, zeta, level_guess_m=level,
                       tan_trim_guess=trim)
        if not eq.converged.all():
            j = int(np.nonzero(~eq.converged)[0].min())
            raise InputError(f"no equilibrium at heel {math.degrees(h):.1f} deg in a wave of "
                             f"height {hw[j]:.2f} m (length {L} m)", source=ship.name,
                             field="wave_height_m", value=float(hw[j]))
        level, trim = eq.level_m, eq.tan_trim
        kn[i] = H.kn_from_integrals(eq.integrals)
    return kn


def level2_c2(ship: Ship, loading: str, *, gm_m: float | None = None,
              cells: ArrayLike | None = None, conditions: Sequence[int] | None = None,
              duration_roll_periods: float = C2_DURATION_ROLL_PERIODS,
              parallel: bool = True) -> C2Result:
    """SGISC Level 2 check C2: probability-weighted share of sea states with roll above 25 deg.

    For each non-empty cell of IACS Rec.34 (Hs, Tz), Grim's effective wave of length L gives a
    regular-wave height; the 1.5-DOF roll model (KN tables over heel x crest position, balanced
    in sinkage and trim) runs from a 5 deg initial roll for ``duration_roll_periods`` natural
    periods at each condition of :func:`c2_conditions`; a cell counts when the largest roll in
    the second half exceeds ``min(25 deg, angle of vanishing stability)``.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading : str
    gm_m : float, optional
        GM instead of the loading's. [m]
    cells : array_like of bool, optional
        Mask (17, 18) of the cells to simulate (tests); all non-zero cells by default. Cells
        left out count as C_j = 0.
    conditions : sequence of int, optional
        Indices into :func:`c2_conditions` to run (tests); all seven by default. C2 is then
        the mean over those run.
    duration_roll_periods : float
        Simulated time in natural roll periods. [-]
    parallel : bool
        numba threads over cases.

    Returns
    -------
    C2Result
    """

    st = _state(ship, loading, gm_m)
    L = ship.lpp_m
    tab = rec34_table()
    w = tab.weight
    mask = tab.occurrence > 0
    if cells is not None:
        mask = mask & np.asarray(cells, bool)
    conds = c2_conditions(ship.service_speed_kn)
    if conditions is not None:
        conds = [conds[i] for i in conditions]
    hs_grid, tz_grid = np.meshgrid(tab.hs_m, tab.tz_s, indexing="ij")
    h_eff = np.full(w.shape, np.nan)
    h_eff[mask] = effective_wave_heights(L, hs_grid[mask], tz_grid[mask])
    # threshold: 25 deg, or the angle of vanishing stability if smaller
    curve = H.full_stability_curve(ship.hull, st.volume_m3, st.lcg_m, st.kg_eff_m, 1.0)
    thr = math.radians(C2_ROLL_THRESHOLD_DEG)
    if math.isfinite(curve.vanishing_rad):
        thr = min(thr, curve.vanishing_rad)
    # KN tables on a height grid, interpolated to each cell's height
    heel_deg = np.arange(0.0, C2_HEEL_MAX_DEG + C2_HEEL_STEP_DEG / 2, C2_HEEL_STEP_DEG)
    crest = np.arange(C2_CREST_NODES) / C2_CREST_NODES
    hj = h_eff[mask]
    n_h = int(math.ceil((hj.max() if hj.size else 0.0) / C2_HEIGHT_STEP_M)) + 2
    h_grid = np.arange(n_h) * C2_HEIGHT_STEP_M
    kn = kn_wave_tables(ship, st, np.radians(heel_deg), h_grid, crest)
    pos = hj / C2_HEIGHT_STEP_M
    i0 = np.clip(np.floor(pos).astype(int), 0, n_h - 2)
    fw = (pos - i0)[:, None, None]
    kn_h = np.moveaxis(kn, 1, 0)                                      # (n_h, n_heel, n_crest)
    tables = (1.0 - fw) * kn_h[i0] + fw * kn_h[i0 + 1]               # (n_cells, n_heel, n_crest)
    tables[:, 0, :] = 0.0

    n_cell = hj.size
    mass = st.displacement_t * 1000.0
    speeds = sorted({round(v, 12) for _, v, _ in conds})
    props = {v: roll_properties(ship, st, v) for v in speeds}
    t_phi = props[speeds[0]].natural_period_s
    cols = {k: [] for k in ("ti", "inertia", "b1", "b2", "b3", "dt", "rate")}
    for _, v, mu in conds:
        p = props[round(v, 12)]
        rate = float(crest_phase_rate(L, v, mu))
        t_e = 1.0 / abs(rate) if rate != 0 else math.inf
        dt = min(p.natural_period_s, t_e) / C2_STEPS_PER_PERIOD
        cols["ti"].append(np.arange(n_cell))
        for k, val in (("inertia", p.inertia_kg_m2), ("b1", p.b1), ("b2", p.b2), ("b3", p.b3),
                       ("dt", dt), ("rate", rate)):
            cols[k].append(np.full(n_cell, val))
    cat = {k: np.concatenate(v) if v else np.zeros(0) for k, v in cols.items()}
    duration = duration_roll_periods * t_phi
    heel_max = math.radians(heel_deg[-1])
    if n_cell and conds:
        res = simulate_15dof(
            tables, np.radians(heel_deg), crest, inertia=cat["inertia"], mass=mass,
            kg_eff=st.kg_eff_m, capsize_angle=heel_max, dt=cat["dt"], duration=duration,
            table_index=cat["ti"].astype(np.int64), b1=cat["b1"], b2=cat["b2"], b3=cat["b3"],
            phi_0=math.radians(C2_INITIAL_ROLL_DEG), skip=0.5 * duration,
            crest_phase_rate=cat["rate"], parallel=parallel)
        max_roll = res.max_roll.reshape(len(conds), n_cell)
    else:
        max_roll = np.zeros((len(conds), n_cell))
    roll_grid = np.full((len(conds),) + w.shape, np.nan)
    out_conds = []
    sums = []
    for ci, (label, v, mu) in enumerate(conds):
        roll_grid[ci][mask] = np.degrees(max_roll[ci])
        c_j = (max_roll[ci] > thr).astype(float)
        s = float(np.sum(w[mask] * c_j))
        sums.append(s)
        out_conds.append({"label": label, "speed_kn": v / KNOT,
                          "heading_deg": math.degrees(mu), "c2": s,
                          "cells_exceeding": int(c_j.sum())})
    c2 = float(np.mean(sums)) if sums else 0.0
    return C2Result(c2=c2, c2_limit=R_PR2, threshold_deg=math.degrees(thr), conditions=out_conds,
                    hs_m=tab.hs_m, tz_s=tab.tz_s, weight=w, effective_wave_height_m=h_eff,
                    max_roll_deg=roll_grid)
