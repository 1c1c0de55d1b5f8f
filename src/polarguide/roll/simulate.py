"""Roll simulation of a ship: from a ship file, loading, GM and sea to the batched roll solvers.

This module joins the physics modules for one purpose: build the per-case arrays (inertia,
displacement, KG, damping, KN tables in waves, driving series) and call the compiled solvers.
The cube builder, ``polarguide simulate``, the regulatory C2 check and the dashboard's live time
history all use it.

1.5-DOF driving:

* regular waves: the KN table spans heel x crest position over one apparent wave length
  (wave length / |cos mu| along the hull) and the crest moves along the hull at the encounter
  rate;
* irregular seas: Grim's effective wave (a wave of length Lpp, crest or trough amidships) gives a
  KN table over heel x signed effective amplitude, built once per loading, and the effective-wave
  time series of each realisation drives it; at oblique headings the beam-sea roll moment of the
  effective wave slope is added.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from polarguide.constants import KNOT, G, const
from polarguide.errors import InputError
from polarguide.hydro import damping as D
from polarguide.risk import exposure
from polarguide.roll import threedof
from polarguide.roll.heavepitch import (
    regular_relative_series,
    regular_transverse_slope,
    relative_series,
)
from polarguide.roll.hproll import (
    hproll_model,
    simulate_hproll,
    simulate_hproll_members,
)
from polarguide.roll.onedof import simulate_1dof
from polarguide.roll.onehalfdof import simulate_15dof
from polarguide.sea import encounter as encounter_mod
from polarguide.sea import realisation as realisation_mod
from polarguide.sea import regular as regular_mod
from polarguide.sea import shortcrested as seas
from polarguide.ship import hydrostatics as H
from polarguide.ship.sections import midship_coefficient
from polarguide.ship.model import Ship, load_ship

if TYPE_CHECKING:
    import os

    from polarguide.roll.common import RollResult
    from polarguide.roll.hproll import HpRollModel
    from polarguide.sea.shortcrested import WaveSystem
    from polarguide.ship.model import Ship

HEEL_STEP_DEG = 2.0
"""Heel spacing of the KN tables (uniform from 0; cubic Hermite interpolation in the solver)."""

HEEL_MAX_DEG = 90.0
"""Largest heel of the KN tables; capsize is declared at min(vanishing angle, this)."""

EFFECTIVE_AMPLITUDE_MAX_LPP = 0.035
"""Effective-wave table span, +/- this fraction of Lpp (H_eff up to 7 % of Lpp). [-]"""

N_EFFECTIVE_AMPLITUDES = 29
"""Nodes of the signed effective-amplitude axis."""

N_CREST_PHASES = 24
"""Crest positions over one apparent wave length in regular-wave KN tables."""

DT_S = 0.25
"""Time step of the roll solvers as the cube uses it (about T_phi/100 for T_phi of 20-30 s). [s]"""

INITIAL_ROLL_REGULAR_DEG = 5.0
"""Initial roll disturbance in regular waves (as SGISC Level 2 C2 practice recalls). [deg]"""

INITIAL_ROLL_IRREGULAR_DEG = 1.0
"""Initial roll in irregular seas: a small seed; the sea itself keeps exciting roll. [deg]"""

SERIES_DTYPE_HP = "float32"
"""Precision of the heave-pitch model's series (:func:`hp_drive`, the cube's "hp" path). [-]

The single-precision FFT takes about half the time of the double one and the kernel reads half
the bytes. float32
resolves 6e-8 of a series' range, far finer than the tables' own float32 values; over one sea
state's 37,180 runs (Hs 4 m, Tp 11 s) max roll moved by at most 0.0013 deg (median 8e-8 deg)
from the float64 series.
"""

SLOPE_EFFECTIVENESS_INTERCEPT = const("SLOPE_EFFECTIVENESS_INTERCEPT")
SLOPE_EFFECTIVENESS_OG = const("SLOPE_EFFECTIVENESS_OG")
"""Effective wave slope coefficient r = 0.73 + 0.6 OG/d of the IMO weather criterion (IS Code
2008, 2.3.4; OG positive when G is above the waterline), applied to the hull-averaged slope;
recalled, not verified against the text (:data:`polarguide.constants.REGISTRY`)."""


@dataclass(frozen=True)
class LoadingModel:
    """What the roll solvers need of one loading, independent of GM (KG moves, KN stays).

    Attributes
    ----------
    name : str
    volume_m3, mass_kg : float
        Displaced volume [m³] and displacement mass [kg].
    lcg_m, draft_m : float
        LCG from the AP [m]; upright midship draft [m].
    km_m : float
        Transverse KM upright. [m]
    free_surface_correction_m : float
    kxx_m : float
        Roll radius of gyration of the ship's mass. [m]
    heel_axis_rad : numpy.ndarray
        Uniform heel nodes of the tables. [rad]
    amp_axis_m : numpy.ndarray
        Signed effective-wave amplitude nodes (negative = trough amidships). [m]
    kn_effective : numpy.ndarray
        KN over (heel, signed effective amplitude) for a wave of length Lpp. [m]
    gm_effective_rise_m : numpy.ndarray
        GM on the effective wave minus calm-water GM, over the amplitude axis. [m]
    """

    name: str
    volume_m3: float
    mass_kg: float
    lcg_m: float
    draft_m: float
    km_m: float
    free_surface_correction_m: float
    kxx_m: float
    heel_axis_rad: np.ndarray
    amp_axis_m: np.ndarray
    kn_effective: np.ndarray
    gm_effective_rise_m: np.ndarray
    cb: float = 0.0
    cm: float = 0.0
    breadth_m: float = 0.0
    lpp_m: float = 0.0
    waterline_length_m: float = 0.0

    def kg_eff(self, gm_m: ArrayLike) -> np.ndarray | float:
        """KG + free-surface correction that gives a GM. [m]"""
        return self.km_m - np.asarray(gm_m, float)

    def vanishing_angle_rad(self, gm_m: float) -> float:
        """Angle of vanishing stability in calm water at a GM (NaN if beyond the table). [rad]"""
        j = int(np.argmin(np.abs(self.amp_axis_m)))
        gz = self.kn_effective[:, j] - self.kg_eff(gm_m) * np.sin(self.heel_axis_rad)
        start = int(np.argmax(gz))
        for i in range(start + 1, gz.size):
            if gz[i - 1] > 0 >= gz[i]:
                h = self.heel_axis_rad
                return float(h[i - 1] + (h[i] - h[i - 1]) * gz[i - 1] / (gz[i - 1] - gz[i]))
        return float("nan")


def loading_model(ship: Ship, loading_name: str) -> LoadingModel:
    """Hydrostatic tables of a loading for the 1.5-DOF model (KN on Grim's effective wave)."""
    st = H.resolve_loading(ship, loading_name)
    ld = ship.loading(loading_name)
    heel = np.deg2rad(np.arange(0.0, HEEL_MAX_DEG + HEEL_STEP_DEG / 2, HEEL_STEP_DEG))
    a_max = EFFECTIVE_AMPLITUDE_MAX_LPP * ship.lpp_m
    amp = np.linspace(-a_max, a_max, N_EFFECTIVE_AMPLITUDES)
    x_mid = ship.lpp_m / 2
    # signed amplitude a: crest amidships for a > 0, trough amidships for a < 0
    zeta = amp[:, None] * np.cos(2 * np.pi * (ship.hull.x[None, :] - x_mid) / ship.lpp_m)
    zz = np.broadcast_to(zeta[None], (heel.size,) + zeta.shape)
    hh = np.broadcast_to(heel[:, None], zz.shape[:-1])
    eq = H.balance(ship.hull, st.volume_m3, st.lcg_m, hh, zz)
    if not eq.converged.all():
        raise InputError("effective-wave KN table: some positions found no equilibrium",
                         source=str(ship.path), field=f"loading {loading_name!r}")
    kn = H.kn_from_integrals(eq.integrals)
    km_wave = H.gm_from_integrals(H.balance(ship.hull, st.volume_m3, st.lcg_m, 0.0,
                                            zeta).integrals, 0.0)
    up = st.upright
    mid = ship.hull.half_breadth_at(up.draft_m)
    cm = midship_coefficient(ship.hull, ship.lpp_m, ship.breadth_m, up.draft_m)
    return LoadingModel(
        name=st.name, volume_m3=st.volume_m3, mass_kg=st.volume_m3 * ship.density_t_m3 * 1e3,
        lcg_m=st.lcg_m, draft_m=up.draft_m, km_m=up.km_m,
        free_surface_correction_m=st.free_surface_correction_m, kxx_m=ld.kxx_m,
        heel_axis_rad=heel, amp_axis_m=amp, kn_effective=kn, gm_effective_rise_m=km_wave - up.km_m,
        cb=st.volume_m3 / (ship.lpp_m * ship.breadth_m * up.draft_m), cm=cm,
        breadth_m=ship.breadth_m, lpp_m=ship.lpp_m, waterline_length_m=float(
            np.ptp(ship.hull.x[mid > 0])) if np.any(mid > 0) else ship.lpp_m)


@dataclass(frozen=True)
class RollParameters:
    """Per-case roll parameters of a loading at a GM and speed (SI)."""

    gm_m: float
    kg_eff_m: float
    inertia_kg_m2: float
    mass_kg: float
    b1: float
    b2: float
    b3: float
    natural_period_s: float
    capsize_angle_rad: float
    damping_source: str


def roll_parameters(ship: Ship, model: LoadingModel, gm_m: float,
                    speed_m_s: float = 0.0) -> RollParameters:
    """Inertia (with added inertia), damping and capsize angle of a loading at a GM and speed.

    Damping comes from the ship file's ``[damping]`` (``zeta`` at the natural frequency, or
    ``b1, b2, b3``), else from the simplified Ikeda method at this speed and GM. The added roll
    inertia and the wave part of Ikeda's damping come from the loading's cached BEM coefficients
    (:func:`polarguide.hydro.bem.ship_roll_radiation`, at the natural roll frequency) when
    they exist, else the assumed 20 % added inertia and Ikeda's B_W are kept.
    """
    from polarguide.hydro.bem import (
        ship_roll_radiation,  # imported on use: capytaine is optional
    )

    if not np.isfinite(gm_m) or gm_m <= 0:
        raise InputError("GM must be positive for a roll simulation", field="gm_m", value=gm_m)
    kg_eff = float(model.kg_eff(gm_m))
    kg_solid = kg_eff - model.free_surface_correction_m
    rad = ship_roll_radiation(ship, model.name, model.mass_kg, model.kxx_m, gm_m, kg_solid)
    d = D.ship_roll_damping(ship, mass_kg=model.mass_kg, kxx_m=model.kxx_m,
                            draft_m=model.draft_m, cb=model.cb, cm=model.cm, gm_m=gm_m,
                            kg_m=kg_solid, speed_m_s=speed_m_s,
                            a44_kgm2=None if rad is None else rad.a44_kg_m2,
                            wave_b44_nms=None if rad is None else rad.b44_nms)
    avs = model.vanishing_angle_rad(gm_m)
    cap = min(avs, np.deg2rad(HEEL_MAX_DEG)) if np.isfinite(avs) else np.deg2rad(HEEL_MAX_DEG)
    return RollParameters(gm_m=float(gm_m), kg_eff_m=kg_eff, inertia_kg_m2=d.inertia_kgm2,
                          mass_kg=model.mass_kg, b1=d.b1_nms, b2=d.b2_nms2, b3=d.b3_nms3,
                          natural_period_s=d.natural_period_s, capsize_angle_rad=float(cap),
                          damping_source=d.source)


def effective_slope(real: realisation_mod.SeaRealisation, lpp_m: float,
                    breadth_m: float) -> np.ndarray:
    """Hull-averaged wave slope driving beam-sea roll (before the OG-dependent coefficient). [rad]

    Each component's transverse slope ``k sin(mu) a`` is averaged over the hull length and beam:
    factors sinc(k cos(mu) L/2) and sinc(k sin(mu) B/2).
    """
    return realisation_mod.wave_slope_hull_averaged(real, lpp_m, breadth_m)


def irregular_drive(lpp_m: float, breadth_m: float, hs_m: ArrayLike, tp_s: ArrayLike,
                    speed_m_s: ArrayLike, heading_rad: ArrayLike,
                    seeds: Sequence[int | Sequence[int]], duration_s: float, dt_s: float = DT_S,
                    spectrum: str = "jonswap", gamma: float = 3.3) -> tuple[np.ndarray, np.ndarray]:
    """Effective-wave and effective-slope series for a batch of realisations.

    Returns
    -------
    zeta_eff : numpy.ndarray
        Grim effective wave amplitude, shape (n_case, n_t). [m]
    slope : numpy.ndarray
        Hull-averaged wave slope (before the OG-dependent coefficient), shape (n_case, n_t). [rad]
    """
    real = realisation_mod.irregular_sea_batch(hs_m, tp_s, speed_m_s, heading_rad, seeds, duration_s,
                                     dt_s, spectrum=spectrum, gamma=gamma)
    zeta_eff = realisation_mod.effective_wave(real, lpp_m)
    slope = effective_slope(real, lpp_m, breadth_m)
    return zeta_eff, slope


def sea_drive(lpp_m: float, breadth_m: float,
              systems: Sequence[WaveSystem] | Sequence[Sequence[WaveSystem]], speed_m_s: ArrayLike,
              seeds: Sequence[int | Sequence[int]], duration_s: float, dt_s: float = DT_S,
              spectrum: str = "jonswap") -> tuple[np.ndarray, np.ndarray]:
    """Effective-wave and slope series of short-crested, multi-system seas for a batch.

    Parameters
    ----------
    lpp_m, breadth_m : float
        Ship length and breadth. [m]
    systems : sequence of WaveSystem or sequence of sequences of WaveSystem
        The wave systems (one list for all cases, or one list per case); see
        :class:`polarguide.sea.shortcrested.WaveSystem`.
    speed_m_s : array_like
        Ship speed per case (or one). [m s⁻¹]
    seeds : sequence
        One seed per case.
    duration_s, dt_s : float
        Record length and step. [s]

    Returns
    -------
    zeta_eff, slope : numpy.ndarray, (n_case, n_t)
        As :func:`irregular_drive`. [m], [rad]
    """
    real = seas.short_crested_sea_batch(systems, speed_m_s, seeds, duration_s, dt_s,
                                        spectrum=spectrum)
    return realisation_mod.effective_wave(real, lpp_m), effective_slope(real, lpp_m, breadth_m)


def _slope_coefficient(model: LoadingModel, kg_eff_m: float) -> float:
    og_over_d = (kg_eff_m - model.draft_m) / model.draft_m
    return SLOPE_EFFECTIVENESS_INTERCEPT + SLOPE_EFFECTIVENESS_OG * og_over_d


def run_irregular(models: Sequence[LoadingModel], params: Sequence[RollParameters],
                  table_index: ArrayLike, zeta_eff: ArrayLike, slope: ArrayLike, duration_s: float,
                  dt_s: float = DT_S, record: ArrayLike = (), parallel: bool = True,
                  initial_roll_deg: float = INITIAL_ROLL_IRREGULAR_DEG,
                  warmup_s: float = 0.0) -> RollResult:
    """Run a batch of 1.5-DOF irregular-sea cases.

    Parameters
    ----------
    models : sequence of LoadingModel
        The loadings (their effective-wave KN tables are stacked).
    params : sequence of RollParameters
        One per case.
    table_index : array_like of int
        Loading of each case (index into ``models``).
    zeta_eff, slope : numpy.ndarray
        Driving series per case, shape (n_case, n_t), at ``dt_s``. [m], [rad]
    initial_roll_deg : float or array_like
        Initial heel (at rest). [deg]
    warmup_s : float
        Time excluded from ``max_roll`` (a capsize in it still counts). [s]

    Returns
    -------
    polarguide.roll.common.RollResult
    """

    amp = models[0].amp_axis_m
    for m in models:
        if m.amp_axis_m.shape != amp.shape or not np.allclose(m.amp_axis_m, amp):
            raise InputError("loadings of one batch need the same effective-amplitude axis",
                             field="loading", value=m.name)
    table = np.stack([m.kn_effective for m in models])
    ti = np.asarray(table_index, dtype=np.int64)
    get = lambda name: np.array([getattr(p, name) for p in params])  # noqa: E731
    kg = get("kg_eff_m")
    coef = np.array([_slope_coefficient(models[i], p.kg_eff_m) for i, p in zip(ti, params)])
    moment = (get("mass_kg") * G * get("gm_m") * coef)[:, None] * slope
    return simulate_15dof(table, models[0].heel_axis_rad, amp, inertia=get("inertia_kg_m2"),
                          mass=get("mass_kg"), kg_eff=kg, capsize_angle=get("capsize_angle_rad"),
                          dt=dt_s, duration=duration_s, table_index=ti, b1=get("b1"),
                          b2=get("b2"), b3=get("b3"), phi_0=np.deg2rad(initial_roll_deg),
                          skip=warmup_s, s_series=zeta_eff, moment=moment, series_dt=dt_s,
                          record=record, parallel=parallel)


def hp_drive(hp_models: Sequence[HpRollModel], lpp_m: float, breadth_m: float,
             systems: Sequence[WaveSystem] | Sequence[Sequence[WaveSystem]], speed_m_s: ArrayLike,
             seeds: Sequence[int | Sequence[int]], duration_s: float, dt_s: float = DT_S,
             spectrum: str = "jonswap",
             series_dtype: str = SERIES_DTYPE_HP) -> tuple[list[np.ndarray], np.ndarray]:
    """Relative-position series of each loading and the slope series, for a batch of seas.

    The sea of each case is synthesised once (:func:`polarguide.sea.shortcrested.short_crested_sea_batch`);
    every loading gets its own heave-pitch response to it (:func:`polarguide.roll.heavepitch.relative_series`).
    The series are single precision by default (:data:`SERIES_DTYPE_HP`).

    Parameters
    ----------
    hp_models : sequence of polarguide.roll.hproll.HpRollModel
    lpp_m, breadth_m : float
        Ship length and breadth (for the hull-averaged slope). [m]
    systems, speed_m_s, seeds, duration_s, dt_s, spectrum
        As :func:`sea_drive`.
    series_dtype : {"float32", "float64"}
        Precision of the series (the bin sums are float64 either way).

    Returns
    -------
    rel : list of numpy.ndarray
        Per loading, (n_case, n_t, 5): c0 [m], c1 [-], c2 [m], c3 [m] and the hull's
        transverse wave slope [-], at which the roll model reads its tables.
    slope : numpy.ndarray, (n_case, n_t)
        Hull-averaged wave slope. [rad]
    """

    real = seas.short_crested_sea_batch(systems, speed_m_s, seeds, duration_s, dt_s,
                                        spectrum=spectrum, series_dtype=series_dtype)
    return ([relative_series(m.heave_pitch, real, transverse_slope=True) for m in hp_models],
            effective_slope(real, lpp_m, breadth_m))


def run_irregular_hp(hp_model: HpRollModel, loading: LoadingModel, params: Sequence[RollParameters],
                     rel: ArrayLike, slope: ArrayLike, duration_s: float, dt_s: float = DT_S,
                     record: ArrayLike = (), parallel: bool = True,
                     initial_roll_deg: float = INITIAL_ROLL_IRREGULAR_DEG,
                     warmup_s: float = 0.0) -> RollResult:
    """Run a batch of heave-pitch-driven roll cases of one loading (the cube's "hp" model).

    Parameters
    ----------
    hp_model : polarguide.roll.hproll.HpRollModel
    loading : LoadingModel
        The same loading (its free-surface correction and draft for the slope coefficient).
    params : sequence of RollParameters
        One per case (GM, inertia, damping, capsize angle: as the 1.5-DOF).
    rel : numpy.ndarray, (n_case, n_t, 5)
        Relative-position series at ``dt_s``, from :func:`hp_drive`.
    slope : numpy.ndarray, (n_case, n_t)
        Hull-averaged slope at ``dt_s``. [rad]
    initial_roll_deg : float or array_like
        Initial heel (at rest). [deg]
    warmup_s : float
        Time excluded from ``max_roll``. [s]

    Returns
    -------
    polarguide.roll.common.RollResult
    """

    tab, ti, vals, scale = _hp_member_arrays(hp_model, loading, [[p] for p in params],
                                             np.ones((len(params), 1), bool))
    return simulate_hproll(tab, hp_model, inertia=vals["inertia_kg_m2"][:, 0],
                           mass=vals["mass_kg"][:, 0], capsize_angle=vals["capsize_angle_rad"][:, 0],
                           dt=dt_s, duration=duration_s, rel=rel, moment=scale[:, :1] * slope,
                           table_index=ti[:, 0], b1=vals["b1"][:, 0], b2=vals["b2"][:, 0],
                           b3=vals["b3"][:, 0], phi_0=np.deg2rad(initial_roll_deg), skip=warmup_s,
                           record=record, parallel=parallel)


def _hp_member_arrays(hp_model, loading: LoadingModel, params, active):
    """GZ tables (their KG and FSC; the loading's M and V tables are shared) and per-(case,
    member) arrays of the hp model for nested ``params[c][g]``.

    One table per KG of every member given (active or not). The moment scale is
    ``m g GM k_slope`` (the moment is that times the hull-averaged slope).
    """
    n, n_member = active.shape
    fsc = loading.free_surface_correction_m
    kgs = sorted({float(p.kg_eff_m) for row in params for p in row if p is not None})
    index = {kg: i for i, kg in enumerate(kgs)}
    coef = {kg: _slope_coefficient(loading, kg) for kg in kgs}
    fields = ("inertia_kg_m2", "mass_kg", "capsize_angle_rad", "b1", "b2", "b3")
    vals = {f: np.ones((n, n_member)) for f in fields}
    scale = np.zeros((n, n_member))
    ti = np.zeros((n, n_member), np.int64)
    for c in range(n):
        for g in range(n_member):
            if not active[c, g]:
                continue
            p = params[c][g]
            kg = float(p.kg_eff_m)
            ti[c, g] = index[kg]
            for f in fields:
                vals[f][c, g] = getattr(p, f)
            scale[c, g] = p.mass_kg * G * p.gm_m * coef[kg]
    return hp_model.gz_tables([kg - fsc for kg in kgs], fsc), ti, vals, scale


def run_irregular_hp_members(hp_model: HpRollModel, loading: LoadingModel,
                             params: Sequence[Sequence[RollParameters | None]], active: ArrayLike,
                             rel: ArrayLike, slope: ArrayLike, duration_s: float,
                             dt_s: float = DT_S, parallel: bool = True,
                             initial_roll_deg: float = INITIAL_ROLL_IRREGULAR_DEG,
                             warmup_s: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Run the members (GMs) of one loading on each sea in lockstep (the cube's "hp" path).

    Member g of sea c gives what :func:`run_irregular_hp` gives for ``params[c][g]`` on sea c
    alone (the same bits): the moment is ``m g GM k_slope * slope`` in both.

    Parameters
    ----------
    hp_model : polarguide.roll.hproll.HpRollModel
    loading : LoadingModel
    params : nested sequence [n_case][n_member] of RollParameters (or None where not active)
    active : array_like of bool, (n_case, n_member)
    rel, slope : numpy.ndarray
        (n_case, n_t, 4) and (n_case, n_t), from :func:`hp_drive`.
    duration_s, dt_s, warmup_s : float
        Simulated time, step, time excluded from the maxima. [s]
    initial_roll_deg : float
        Initial heel (at rest). [deg]

    Returns
    -------
    max_roll : numpy.ndarray, (n_case, n_member)
        [rad], NaN where not active.
    capsized : numpy.ndarray of bool, (n_case, n_member)
    time_to_capsize : numpy.ndarray, (n_case, n_member)
        [s], NaN where no capsize.
    """

    active = np.asarray(active, bool)
    tab, ti, vals, scale = _hp_member_arrays(hp_model, loading, params, active)
    return simulate_hproll_members(
        tab, hp_model, active=active, table_index=ti, inertia=vals["inertia_kg_m2"],
        mass=vals["mass_kg"], capsize_angle=vals["capsize_angle_rad"], b1=vals["b1"],
        b2=vals["b2"], b3=vals["b3"], dt=dt_s, duration=duration_s, rel=rel, moment=slope,
        moment_scale=scale, phi_0=np.deg2rad(initial_roll_deg), skip=warmup_s,
        parallel=parallel)


def peak_encounter_period(tp_s: ArrayLike, speed_m_s: ArrayLike,
                          heading_rad: ArrayLike) -> np.ndarray:
    """Encounter period of the spectral peak wave (deep water; inf when it is zero). [s]"""
    we = encounter_mod.encounter_frequency(2 * np.pi / np.asarray(tp_s, float), speed_m_s, heading_rad)
    with np.errstate(divide="ignore"):
        return np.where(we > 0, 2 * np.pi / np.maximum(we, 1e-300), np.inf)


# ----------------------------------------------------------------------------------------------
# single cases (CLI, dashboard)

def simulate_case(ship_or_path: Ship | str | os.PathLike, loading: str, gm_m: float | None,
                  hs_m: float, tp_s: float, speed_kn: float, heading_deg: float,
                  duration_s: float = 1800.0, seed: int = 1, dt_s: float = DT_S,
                  spectrum: str = "jonswap", gamma: float = 3.3) -> dict:
    """One irregular-sea realisation with the 1.5-DOF model, with its roll time history.

    Parameters
    ----------
    ship_or_path : Ship or str
        A loaded ship, a ship file path or a shipped ship name.
    loading : str
    gm_m : float or None
        GM (None: the loading's). [m]
    hs_m, tp_s : float
        Significant wave height [m] and peak period [s].
    speed_kn, heading_deg : float
        Ship speed [kn] and wave heading (180 = head seas) [deg].
    duration_s, dt_s : float
        Simulated time and step. [s]
    seed : int
        Seed of the random phases (one realisation).

    Returns
    -------
    dict
        ``time_s``, ``roll_deg`` arrays, ``max_roll_deg``, ``capsized``, ``time_to_capsize_s``,
        ``natural_roll_period_s``, ``encounter_period_s``, ``model``, ``damping``.
    """

    ship = ship_or_path if isinstance(ship_or_path, Ship) else load_ship(ship_or_path)
    _check_sea(hs_m, tp_s, speed_kn, heading_deg, duration_s)
    model = loading_model(ship, loading)
    gm = H.resolve_loading(ship, loading).gm_m if gm_m is None else float(gm_m)
    u = speed_kn * KNOT
    mu = np.deg2rad(heading_deg)
    p = roll_parameters(ship, model, gm, u)
    zeta_eff, slope = irregular_drive(ship.lpp_m, ship.breadth_m, hs_m, tp_s, u, mu, [seed],
                                      duration_s, dt_s, spectrum, gamma)
    res = run_irregular([model], [p], [0], zeta_eff, slope, duration_s, dt_s, record=[0])
    return {
        "model": "1.5dof", "realisations": 1, "seed": seed,
        "time_s": res.history_time[0], "roll_deg": np.rad2deg(res.history[0]),
        "wave_effective_m": zeta_eff[0],
        "max_roll_deg": float(np.rad2deg(res.max_roll[0])), "capsized": bool(res.capsized[0]),
        "time_to_capsize_s": float(res.time_to_capsize[0]),
        "natural_roll_period_s": p.natural_period_s,
        "encounter_period_s": float(peak_encounter_period(tp_s, u, mu)),
        "gm_m": gm, "damping": p.damping_source,
    }


def simulate_statistics(ship_or_path: Ship | str | os.PathLike, loading: str, gm_m: float | None,
                        systems: Sequence[WaveSystem] | Sequence[Sequence[WaveSystem]],
                        speed_kn: float, *, realizations: int = 10, exposure_h: float = 3.0,
                        warmup_s: float | None = None, initial_roll_deg: float = 0.0, seed: int = 1,
                        thresholds_deg: Sequence[float] = (15.0, 25.0, 40.0),
                        confidence: float = 0.90, dt_s: float = DT_S, spectrum: str = "jonswap",
                        record: int = 0, model: str = "1.5dof") -> dict:
    """Roll statistics over an exposure from independent realisations of a (multi-system) sea.

    Parameters
    ----------
    ship_or_path : Ship or str
    loading : str
    gm_m : float or None
        GM (None: the loading's). [m]
    systems : sequence of polarguide.sea.shortcrested.WaveSystem
        The wave systems, directions relative to the ship (180 = head seas).
    speed_kn : float
        Ship speed. [kn]
    realizations : int
        Independent realisations. [-]
    exposure_h : float
        Exposure time after the warm-up. [h]
    warmup_s : float, optional
        Discarded warm-up (default :data:`polarguide.risk.exposure.WARMUP_S`). [s]
    initial_roll_deg : float
        Heel at the start, at rest (0: the sea alone starts the roll). [deg]
    seed : int
        Base seed; realisation r uses ``[seed, r]``.
    thresholds_deg : sequence of float
        Angles of the exceedance probabilities. [deg]
    confidence : float
        One-sided confidence of the Clopper-Pearson bounds. [-]
    record : int
        Realisations whose roll histories are returned (from the first). [-]
    model : {"1.5dof", "hp"}
        Roll model: the 1.5-DOF, or the cube's heave-pitch-driven model
        (:mod:`polarguide.roll.hproll`; needs the loading's BEM coefficients).

    Returns
    -------
    dict
        ``realizations`` [{max_roll_deg, capsized, time_to_capsize_s}], ``p_exceed``
        [{threshold_deg, p, p_upper}], ``p_capsize``, ``p_capsize_upper``,
        ``most_probable_max_deg``, ``exposure_s``, ``warmup_s``, ``confidence``, ``statistic``,
        ``natural_roll_period_s``, ``gm_m``, ``damping``, and ``time_s``/``roll_deg`` of the
        recorded realisations.
    """

    ship = ship_or_path if isinstance(ship_or_path, Ship) else load_ship(ship_or_path)
    systems = list(systems)
    if not systems:
        raise InputError("at least one wave system is needed", field="systems", value=0)
    for name, v in (("realizations", realizations), ("exposure_h", exposure_h)):
        if not (np.isfinite(v) and v > 0):
            raise InputError("must be a positive number", field=name, value=v)
    if not np.isfinite(speed_kn) or speed_kn < 0:
        raise InputError("must be >= 0", field="speed_kn", value=speed_kn)
    if not (np.isfinite(initial_roll_deg) and abs(initial_roll_deg) < 60):
        raise InputError("must lie in -60..60", field="initial_roll_deg", value=initial_roll_deg)
    roll_model = str(model)
    if roll_model not in ("1.5dof", "hp"):
        raise InputError("unknown model (1.5dof, hp)", field="model", value=model)
    n = int(realizations)
    warm = exposure.WARMUP_S if warmup_s is None else float(warmup_s)
    exposure_s = float(exposure_h) * 3600.0
    duration = warm + exposure_s
    model = loading_model(ship, loading)
    gm = H.resolve_loading(ship, loading).gm_m if gm_m is None else float(gm_m)
    u = speed_kn * KNOT
    p = roll_parameters(ship, model, gm, u)
    seeds = [[int(seed), r] for r in range(n)]
    rec = list(range(min(int(record), n)))
    if roll_model == "hp":

        hp = hproll_model(ship, loading)
        rel, slope = hp_drive([hp], ship.lpp_m, ship.breadth_m, systems, u, seeds, duration,
                              dt_s, spectrum)
        res = run_irregular_hp(hp, model, [p] * n, rel[0], slope, duration, dt_s, record=rec,
                               initial_roll_deg=initial_roll_deg, warmup_s=warm)
    else:
        zeta_eff, slope = sea_drive(ship.lpp_m, ship.breadth_m, systems, u, seeds, duration,
                                    dt_s, spectrum)
        res = run_irregular([model], [p] * n, np.zeros(n, np.int64), zeta_eff, slope, duration,
                            dt_s, record=rec, initial_roll_deg=initial_roll_deg, warmup_s=warm)
    roll_deg = np.rad2deg(res.max_roll)
    cap_deg = np.rad2deg(p.capsize_angle_rad)
    st = exposure.summarise(roll_deg, res.capsized, thresholds_deg, confidence, cap_deg)
    out = {
        "model": roll_model, "realizations": [
            {"max_roll_deg": float(min(r, cap_deg) if c else r), "capsized": bool(c),
             "time_to_capsize_s": (float(t) if c else None)}
            for r, c, t in zip(roll_deg, res.capsized, res.time_to_capsize)],
        "p_exceed": [{"threshold_deg": float(t), "p": float(st["p"][i]),
                      "p_upper": float(st["p_upper"][i])}
                     for i, t in enumerate(thresholds_deg)],
        "p_capsize": float(st["p_capsize"]), "p_capsize_upper": float(st["p_capsize_upper"]),
        "most_probable_max_deg": float(st["mpm_deg"]),
        "exposure_s": exposure_s, "warmup_s": warm, "confidence": float(confidence),
        "statistic": (f"max_roll_deg of a realisation: largest |roll| within the "
                      f"{exposure_s / 3600:g} h exposure after a {warm:g} s warm-up that is "
                      f"discarded; p: fraction of the {n} realisations exceeding the angle "
                      f"(a capsize exceeds every angle); p_upper: one-sided "
                      f"{confidence:.0%} Clopper-Pearson upper bound; most probable maximum: "
                      f"exp(-1) quantile of the realisations' maxima"),
        "initial_roll_deg": float(initial_roll_deg), "seed": int(seed),
        "natural_roll_period_s": p.natural_period_s, "gm_m": gm, "damping": p.damping_source,
        "wave_systems": [{"hs_m": w.hs_m, "tp_s": w.tp_s, "heading_deg": w.heading_deg,
                          "spreading_s": w.spreading} for w in systems],
    }
    if rec:
        out["time_s"] = res.history_time[0]
        out["roll_deg"] = np.rad2deg(res.history)
    return out


def _regular_case(ship, loading, gm_m, wave_height_m, speed_kn, heading_deg, wave_length_m,
                  wave_period_s):
    """(loading model, GM [m], U [m/s], heading [rad], wave, roll parameters) of a regular case."""
    model = loading_model(ship, loading)
    gm = H.resolve_loading(ship, loading).gm_m if gm_m is None else float(gm_m)
    u = speed_kn * KNOT
    mu = np.deg2rad(heading_deg)
    wave = regular_mod.regular_wave(wave_height_m, u, mu, length_m=wave_length_m,
                              period_s=wave_period_s)
    return model, gm, u, mu, wave, roll_parameters(ship, model, gm, u)


def _regular_slope_moment(ship, model, p, gm, wave, mu, t, crest_offset_m=0.0):
    """Wave roll moment of a regular wave [N m] at times t [s]: the transverse slope of
    eta = (H/2) cos(k (x - d) cos mu - k y sin mu - w_e t) at the centre, averaged over the hull
    (d: the crest's offset at t = 0 [m])."""
    slope_amp = wave.k * 0.5 * wave.height_m * np.sin(mu) * _slope_coefficient(model, p.kg_eff_m)
    avg = np.sinc(wave.k * np.cos(mu) * ship.lpp_m / (2 * np.pi)) * np.sinc(
        wave.k * np.sin(mu) * ship.breadth_m / (2 * np.pi))
    phase = -wave.omega_e_signed * t - wave.k * np.cos(mu) * crest_offset_m
    return model.mass_kg * G * gm * slope_amp * avg * np.sin(phase)


def _regular_result(name, res, p, wave, gm):
    """The result dict shared by the regular-wave models (first recorded case of ``res``)."""
    return {
        "model": name, "time_s": res.history_time[0], "roll_deg": np.rad2deg(res.history[0]),
        "max_roll_deg": float(np.rad2deg(res.max_roll[0])), "capsized": bool(res.capsized[0]),
        "time_to_capsize_s": float(res.time_to_capsize[0]),
        "natural_roll_period_s": p.natural_period_s,
        "encounter_period_s": float(wave.encounter_period_s),
        "wave_length_m": wave.length_m, "wave_period_s": wave.period_s, "gm_m": gm,
        "damping": p.damping_source,
    }


def simulate_regular(ship: Ship, loading: str, gm_m: float | None, wave_height_m: float,
                     speed_kn: float, heading_deg: float, *, wave_period_s: float | None = None,
                     wave_length_m: float | None = None, duration_s: float = 1200.0,
                     dt_s: float = DT_S,
                     initial_roll_deg: float = INITIAL_ROLL_REGULAR_DEG) -> dict:
    """1.5-DOF roll in a regular wave: KN over heel x crest position, crest moving along the hull.

    Returns
    -------
    dict
        As :func:`simulate_case`, plus ``wave_length_m``, ``wave_period_s``.
    """

    model, gm, u, mu, wave, p = _regular_case(ship, loading, gm_m, wave_height_m, speed_kn,
                                              heading_deg, wave_length_m, wave_period_s)
    n_t = int(round(duration_s / dt_s)) + 1
    t = np.arange(n_t) * dt_s
    lam_hull = wave.apparent_length_m
    moment = _regular_slope_moment(ship, model, p, gm, wave, mu, t)
    if np.isfinite(wave.apparent_length_m):
        phases = np.arange(N_CREST_PHASES) / N_CREST_PHASES
        kn, conv, _ = H.kn_wave_table(ship.hull, model.volume_m3, model.lcg_m,
                                      np.rad2deg(model.heel_axis_rad), [wave.height_m],
                                      phases * lam_hull / ship.lpp_m, wave.length_m,
                                      ship.lpp_m, heading_deg)
        table = kn[:, 0, :]
        rate = wave.crest_speed_m_s / lam_hull
        kw = dict(crest_phase_0=0.0, crest_phase_rate=rate)
        s_axis = phases
    else:  # beam seas: no variation of the waterplane along the hull
        j = int(np.argmin(np.abs(model.amp_axis_m)))
        table = np.repeat(model.kn_effective[:, j:j + 1], 2, axis=1)
        s_axis = np.array([0.0, 1.0])
        kw = dict(s_series=np.zeros(n_t), series_dt=dt_s)
    res = simulate_15dof(table, model.heel_axis_rad, s_axis, inertia=p.inertia_kg_m2,
                         mass=p.mass_kg, kg_eff=p.kg_eff_m, capsize_angle=p.capsize_angle_rad,
                         dt=dt_s, duration=duration_s, b1=p.b1, b2=p.b2, b3=p.b3,
                         phi_0=np.deg2rad(initial_roll_deg), moment=moment, record=[0], **kw)
    return _regular_result("1.5dof", res, p, wave, gm)


def simulate_regular_hp(ship: Ship, loading: str, gm_m: float | None, wave_height_m: float,
                        speed_kn: float, heading_deg: float, *, wave_length_m: float | None = None,
                        wave_period_s: float | None = None, duration_s: float = 1800.0,
                        dt_s: float = 0.1, initial_roll_deg: float = INITIAL_ROLL_REGULAR_DEG,
                        crest_offset_m: float = 0.0) -> dict:
    """The cube's "hp" model in a regular wave (steady linear heave and pitch from t = 0).

    Same inputs and outputs as :func:`simulate_regular`, plus ``heave_m``, ``pitch_deg`` (the
    linear response) and ``radiation`` (where the heave/pitch coefficients came from).
    ``crest_offset_m`` puts the wave crest at t = 0 that far ahead of the heave-pitch reference
    point (default: on it) [m]: the start's wave phase, on which the build-up of parametric
    roll from a small angle depends (its steady amplitude does not).
    """

    model, gm, u, mu, wave, p = _regular_case(ship, loading, gm_m, wave_height_m, speed_kn,
                                              heading_deg, wave_length_m, wave_period_s)
    hp = hproll_model(ship, loading)
    t = np.arange(int(round(duration_s / dt_s)) + 2) * dt_s
    series = regular_relative_series(hp.heave_pitch, wave.height_m, wave.length_m, u, mu, t,
                                     crest_x0_m=hp.heave_pitch.x_ref_m + crest_offset_m)
    slope = regular_transverse_slope(hp.heave_pitch, wave.height_m, wave.length_m, u, mu, t,
                                     crest_x0_m=hp.heave_pitch.x_ref_m + crest_offset_m)
    moment = _regular_slope_moment(ship, model, p, gm, wave, mu, t, crest_offset_m)
    fsc = model.free_surface_correction_m
    res = simulate_hproll(hp.gz_table(p.kg_eff_m - fsc, fsc), hp, inertia=p.inertia_kg_m2,
                          mass=p.mass_kg, capsize_angle=p.capsize_angle_rad, dt=dt_s,
                          duration=duration_s,
                          rel=np.concatenate([series[:, 2:], slope[:, None]], axis=1)[None],
                          moment=moment[None],
                          b1=p.b1, b2=p.b2, b3=p.b3, phi_0=np.deg2rad(initial_roll_deg),
                          record=[0], parallel=False)
    n = res.history.shape[1]
    return dict(_regular_result("hp", res, p, wave, gm), radiation=hp.heave_pitch.source,
                heave_m=series[:n, 0], pitch_deg=np.rad2deg(series[:n, 1]))


def simulate_regular_1dof(ship: Ship, loading: str, gm_m: float | None, wave_height_m: float,
                          speed_kn: float, heading_deg: float, *, wave_period_s: float,
                          duration_s: float = 1200.0, dt_s: float = DT_S,
                          initial_roll_deg: float = INITIAL_ROLL_REGULAR_DEG) -> dict:
    """1-DOF Mathieu-type roll in a regular wave (the ITTC/ABS linearised model).

    ``phi'' + 2 zeta w0 phi' + (b2/I) phi'|phi'| + w_m^2 (1 + h cos(w_e t)) phi (1 - phi^2/phi_v^2)
    = 0`` with the mean GM and the GM amplitude over the crest positions of the wave (balanced in
    sinkage and trim), w_m from the mean GM in waves and phi_v the angle of vanishing stability.
    """

    model = loading_model(ship, loading)
    gm = H.resolve_loading(ship, loading).gm_m if gm_m is None else float(gm_m)
    u = speed_kn * KNOT
    mu = np.deg2rad(heading_deg)
    wave = regular_mod.regular_wave(wave_height_m, u, mu, period_s=wave_period_s)
    p = roll_parameters(ship, model, gm, u)
    crest = np.arange(N_CREST_PHASES) / N_CREST_PHASES
    lam_hull = wave.apparent_length_m if np.isfinite(wave.apparent_length_m) else ship.lpp_m
    gms = H.gm_in_waves(ship.hull, model.volume_m3, model.lcg_m, p.kg_eff_m, wave.height_m,
                        wave.length_m, crest * lam_hull, heading_deg) if np.isfinite(
        wave.apparent_length_m) else np.full(2, gm)
    gm_mean, gm_amp = float(gms.mean()), float(0.5 * (gms.max() - gms.min()))
    if gm_mean <= 0:
        raise InputError("mean GM on this wave is not positive; the 1-DOF model does not apply",
                         field="--wave-height", value=wave_height_m)
    w_m = np.sqrt(p.mass_kg * G * gm_mean / p.inertia_kg_m2)
    zeta = p.b1 / (2 * p.inertia_kg_m2 * w_m)
    res = simulate_1dof(w_m, zeta, gm_amp / gm_mean, max(wave.omega_e, 1e-9), dt=dt_s,
                        duration=duration_s, phi_v=p.capsize_angle_rad,
                        quadratic_damping=p.b2 / p.inertia_kg_m2,
                        phi_0=np.deg2rad(initial_roll_deg), record=[0])
    return {
        "model": "1dof", "time_s": res.history_time[0], "roll_deg": np.rad2deg(res.history[0]),
        "max_roll_deg": float(np.rad2deg(res.max_roll[0])), "capsized": bool(res.capsized[0]),
        "time_to_capsize_s": float(res.time_to_capsize[0]),
        "natural_roll_period_s": p.natural_period_s,
        "encounter_period_s": float(wave.encounter_period_s), "gm_m": gm,
        "gm_mean_wave_m": gm_mean, "gm_amplitude_wave_m": gm_amp, "damping": p.damping_source,
    }


#: Roll models of :func:`calm_decay_period` and ``polarguide simulate``.
ROLL_MODELS = ("1dof", "1.5dof", "3dof", "hp")

#: Start of the calm decay that gives a model's own small-amplitude roll period. [deg]
DECAY_START_DEG = 1.0

#: Roll cycles over which the decay period is averaged. [-]
DECAY_CYCLES = 4


def default_model(ship: Ship, loading: str) -> tuple[str, str]:
    """The roll model a cube of this ship would use, and why.

    The shipped grids build their cubes with "hp", which rests on the loading's BEM heave and
    pitch coefficients: with a valid BEM cache beside the ship file the answer is "hp", else the
    1.5-DOF (hp would run on assumed coefficients).

    Returns
    -------
    model : str
        "hp" or "1.5dof".
    reason : str
        One line for the user.
    """
    from polarguide.hydro.bem import (  # imported on use: capytaine is optional
        cache_path,
        cached_coefficients,
    )

    if cached_coefficients(ship, loading) is not None:
        return "hp", (f"hp, the cube's model (BEM coefficients of loading {loading!r} in "
                      f"{cache_path(ship, loading)}); --model chooses another")
    return "1.5dof", (f"1.5dof: no valid BEM coefficients for loading {loading!r} "
                      f"(polarguide ship bem SHIP makes them; the cube's model hp "
                      f"needs them); --model chooses another")


def _period_from_crossings(t, roll, cycles: int) -> float:
    """Mean roll period [s] over the first ``cycles`` cycles: twice the mean interval of the
    zero crossings (linearly interpolated) of ``roll`` [any unit] at times ``t`` [s]."""
    t = np.asarray(t, float)
    r = np.asarray(roll, float)
    k = np.flatnonzero(np.signbit(r[:-1]) != np.signbit(r[1:]))
    tc = t[k] - r[k] * (t[k + 1] - t[k]) / (r[k + 1] - r[k])
    if tc.size < 3:
        raise InputError("the calm decay crossed zero fewer than 3 times", field="roll",
                         value=int(tc.size))
    tc = tc[:2 * cycles + 1]
    return float(2.0 * (tc[-1] - tc[0]) / (tc.size - 1))


def calm_decay_period(ship: Ship, loading: str, gm_m: float | None = None, model: str = "hp", *,
                      speed_kn: float = 0.0, initial_roll_deg: float = DECAY_START_DEG,
                      cycles: int = DECAY_CYCLES, dt_s: float = 0.05) -> float:
    """A roll model's own small-amplitude roll period from a calm-water decay. [s]

    The model is released at rest from ``initial_roll_deg`` in calm water, with its own
    restoring (the hp tables and the 1.5-DOF's KN table with their heel interpolation, the
    1-DOF's GM, the 3-DOF's strips) and damping, and the period is the mean over the first
    ``cycles`` cycles of the roll's zero crossings: what a decay test of the ship measures
    (the damped period; with 3 % of critical 0.05 % above the undamped one).

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading : str
    gm_m : float, optional
        GM instead of the loading's. [m]
    model : {"1dof", "1.5dof", "3dof", "hp"}
    speed_kn : float
        Ship speed of the damping. [kn]
    initial_roll_deg : float
        Start of the decay. [deg]
    cycles : int
        Cycles averaged. [-]
    dt_s : float
        Time step. [s]

    Returns
    -------
    float
        Period. [s]
    """
    if model not in ROLL_MODELS:
        raise InputError(f"unknown model ({', '.join(ROLL_MODELS)})", field="model", value=model)
    lm = loading_model(ship, loading)
    gm = H.resolve_loading(ship, loading).gm_m if gm_m is None else float(gm_m)
    u = speed_kn * KNOT
    p = roll_parameters(ship, lm, gm, u)
    duration = (cycles + 1.5) * 1.4 * p.natural_period_s
    n_t = int(round(duration / dt_s)) + 2
    phi0 = np.deg2rad(initial_roll_deg)
    if model == "3dof":

        out = threedof.simulate_3dof(ship, loading, gm_m, wave_height_m=0.0, speed_m_s=u,
                                     duration_s=duration, dt_s=dt_s, initial_roll_rad=phi0)
        return _period_from_crossings(out["time_s"], out["roll_rad"], cycles)
    if model == "hp":

        hp = hproll_model(ship, loading)
        fsc = lm.free_surface_correction_m
        res = simulate_hproll(hp.gz_table(p.kg_eff_m - fsc, fsc), hp, inertia=p.inertia_kg_m2,
                              mass=p.mass_kg, capsize_angle=p.capsize_angle_rad, dt=dt_s,
                              duration=duration, rel=np.zeros((1, n_t, 4)), b1=p.b1, b2=p.b2,
                              b3=p.b3, phi_0=phi0, record=[0], parallel=False)
    elif model == "1.5dof":

        j = int(np.argmin(np.abs(lm.amp_axis_m)))
        table = np.repeat(lm.kn_effective[:, j:j + 1], 2, axis=1)
        res = simulate_15dof(table, lm.heel_axis_rad, np.array([0.0, 1.0]),
                             inertia=p.inertia_kg_m2, mass=p.mass_kg, kg_eff=p.kg_eff_m,
                             capsize_angle=p.capsize_angle_rad, dt=dt_s, duration=duration,
                             b1=p.b1, b2=p.b2, b3=p.b3, phi_0=phi0, s_series=np.zeros(n_t),
                             series_dt=dt_s, record=[0])
    else:

        w0 = np.sqrt(p.mass_kg * G * gm / p.inertia_kg_m2)
        res = simulate_1dof(w0, p.b1 / (2 * p.inertia_kg_m2 * w0), 0.0, 1.0, dt=dt_s,
                            duration=duration, phi_v=p.capsize_angle_rad,
                            quadratic_damping=p.b2 / p.inertia_kg_m2, phi_0=phi0, record=[0])
    return _period_from_crossings(res.history_time[0], res.history[0], cycles)


def add_model_periods(out: dict, ship: Ship, loading: str, gm_m: float | None, model: str,
                      speed_kn: float) -> dict:
    """A result with ``natural_roll_period_s`` the model's own calm-decay period
    (:func:`calm_decay_period`) and the linear estimate ``2 pi sqrt((I44 + A44) / (m g GM))``
    (the result's former ``natural_roll_period_s``) beside it as
    ``natural_roll_period_linear_s``. [s]"""
    out = dict(out)
    linear = out.get("natural_roll_period_s")
    out["natural_roll_period_s"] = calm_decay_period(ship, loading, gm_m, model,
                                                     speed_kn=speed_kn)
    out["natural_roll_period_linear_s"] = linear
    out["natural_roll_period_method"] = (
        f"{model} model's calm-water decay from {DECAY_START_DEG:g} deg (mean of "
        f"{DECAY_CYCLES} cycles); linear: 2 pi sqrt((I44 + A44) / (m g GM))")
    return out


def simulate_regular_3dof(ship: Ship, loading: str, gm_m: float | None, wave_height_m: float,
                          speed_kn: float, heading_deg: float, *,
                          wave_period_s: float | None = None, wave_length_m: float | None = None,
                          duration_s: float = 1200.0, dt_s: float = 0.1,
                          initial_roll_deg: float = INITIAL_ROLL_REGULAR_DEG) -> dict:
    """The 3-DOF model (:func:`polarguide.roll.threedof.simulate_3dof`) in a regular wave, in
    the units of the other ``simulate_regular*`` front ends (degrees, knots).

    Returns
    -------
    dict
        As :func:`polarguide.roll.threedof.simulate_3dof`, with its ``*_rad`` fields in degrees
        (``*_deg``).
    """

    out = threedof.simulate_3dof(ship, loading, gm_m, wave_height_m=wave_height_m,
                                 wave_period_s=wave_period_s, wave_length_m=wave_length_m,
                                 speed_m_s=speed_kn * KNOT, heading_rad=np.deg2rad(heading_deg),
                                 duration_s=duration_s, dt_s=dt_s,
                                 initial_roll_rad=np.deg2rad(initial_roll_deg))
    for k in [k for k in out if k.endswith("_rad")]:
        out[k[:-4] + "_deg"] = np.rad2deg(out.pop(k))
    out["initial_roll_deg"] = float(initial_roll_deg)
    return out


def _check_sea(hs_m, tp_s, speed_kn, heading_deg, duration_s):
    for name, v, lo in (("hs_m", hs_m, 0.0), ("tp_s", tp_s, 0.0), ("duration_s", duration_s, 0.0)):
        if not np.isfinite(v) or v <= lo:
            raise InputError("must be a positive number", field=name, value=v)
    if not np.isfinite(speed_kn) or speed_kn < 0:
        raise InputError("must be >= 0", field="speed_kn", value=speed_kn)
    if not np.isfinite(heading_deg) or not 0 <= heading_deg <= 180:
        raise InputError("must lie in 0..180 (0 = following, 180 = head seas)",
                         field="heading_deg", value=heading_deg)


__all__ = ["ROLL_MODELS", "add_model_periods", "calm_decay_period", "default_model", "simulate_regular_3dof",
           "LoadingModel", "RollParameters", "loading_model", "roll_parameters",
           "irregular_drive", "sea_drive", "simulate_statistics", "run_irregular", "simulate_case", "simulate_regular",
           "peak_encounter_period", "effective_slope", "simulate_regular_1dof"]
