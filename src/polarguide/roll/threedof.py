"""3-DOF heave-pitch-roll: one run from a ship file, and the calm-water forced-heave experiment.

The front ends of the 3-DOF model (``polarguide simulate --model 3dof``): :func:`simulate_3dof`
in a regular wave, an irregular sea or calm water, :func:`simulate_forced_heave` with the heave
of G prescribed, and :func:`forced_heave_mathieu`, the Mathieu parameters that experiment tunes
to. The model set-up (:func:`~polarguide.roll.threedof_model.build_model`, rest state, added
masses, damping) is in :mod:`polarguide.roll.threedof_model`; the batched time-domain runs
(:func:`~polarguide.roll.threedof_run.run_3dof`, the equations of motion, signs and axes) in
:mod:`polarguide.roll.threedof_run`. Their public names are importable from here too, as the
3-DOF model's one entry point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from polarguide.constants import G
from polarguide.errors import InputError
# the public names of the set-up and the runs, importable from here (the module docstring)
from polarguide.roll.threedof_model import (
    ADDED_MASS_COEFFICIENT,
    ADDED_ROLL_INERTIA_FRACTION,
    CAPSIZE_ANGLE_MAX_RAD,
    DEFAULT_ROLL_DAMPING_RATIO,
    HEAVE_DAMPING_RATIO,
    PITCH_DAMPING_RATIO,
    PITCH_GYRADIUS_FRACTION_LPP,
    ThreeDofModel,
    build_model,
    resolve_radiation,
    rest_levels,
)
from polarguide.roll.threedof_run import (
    DEFAULT_INITIAL_ROLL_RAD,
    INITIAL_ROLL_IRREGULAR_DEG,
    IRREGULAR_DT_S,
    ThreeDofResult,
    prepare_3dof,
    run_3dof,
    run_irregular,
    station_elevation,
)
from polarguide.sea import realisation as realisation_mod
from polarguide.sea import regular as regular_mod
from polarguide.ship.hydrostatics import hull_integrals

if TYPE_CHECKING:
    from polarguide.ship.model import Ship


@dataclass(frozen=True)
class ForcedHeaveMathieu:
    """Linear roll stiffness over a prescribed heave cycle, as a Mathieu equation.

    ``(I44 + A44) phi'' + C44(t) phi = 0`` with ``C44(t) ~ c0 (1 + h cos(W t))``.

    Attributes
    ----------
    c44_mean_nm_rad : float
        Mean roll stiffness over the cycle, c0. [N m rad-1]
    h : float
        First-harmonic amplitude of C44 over c0 (negative: stiffest when the ship is lowest). [-]
    omega_mean_rad_s : float
        sqrt(c0 / (I44 + A44)): the roll frequency the forcing tunes to (W = 2 omega_mean);
        NaN if c0 <= 0. [rad s-1]
    """

    c44_mean_nm_rad: float
    h: float
    omega_mean_rad_s: float


def forced_heave_mathieu(model: ThreeDofModel, amplitude_m: float,
                         n_phase: int = 72) -> ForcedHeaveMathieu:
    """Mathieu parameters of the forced-heave experiment at a heave amplitude.

    Upright roll stiffness with G held ``z`` above its rest height (pitch at the rest trim):
    ``C44(z) = rho g (V KM)(T0 - z) - rho g V(T0 - z) KG - m g FSC`` from the exact hydrostatics,
    sampled over ``z = A cos(psi)``. The buoyancy changes with the draft as well as KM, so the
    variation is not just that of GM; and since C44(z) is curved, the mean stiffness (hence the
    tuning 2 omega_mean) moves with the amplitude.

    Parameters
    ----------
    model : ThreeDofModel
    amplitude_m : float
        Heave amplitude. [m]
    n_phase : int
        Samples over the cycle.

    Returns
    -------
    ForcedHeaveMathieu
    """

    psi = 2 * np.pi * np.arange(n_phase) / n_phase
    z = float(amplitude_m) * np.cos(psi)
    it = hull_integrals(model.tables.hull, 0.0, model.level0_m - z, model.tan_trim0,
                        x_ref_m=model.tables.x_ref_m)
    rho_g = model.rho_kg_m3 * G
    c44 = rho_g * (it.mom_w + it.wl_xixi - it.volume * model.kg_m) \
        - model.mass_kg * G * model.free_surface_correction_m
    c0 = float(np.mean(c44))
    c1 = float(2 * np.mean(c44 * np.cos(psi)))
    m44 = model.i44_kg_m2 + model.a44_kg_m2
    return ForcedHeaveMathieu(c44_mean_nm_rad=c0, h=c1 / c0 if c0 != 0 else math.nan,
                              omega_mean_rad_s=math.sqrt(c0 / m44) if c0 > 0 else math.nan)


# ----------------------------------------------------------------------------------------------
# front ends for the command line


def _series_dict(res: ThreeDofResult, model: ThreeDofModel) -> dict:
    valid = np.isfinite(res.history[0])
    n = int(np.count_nonzero(valid))
    capsized = bool(res.capsized[0])
    return {
        "time_s": res.history_time[0, :n].copy(),
        "roll_rad": res.history[0, :n].copy(),
        "heave_m": res.heave_history[0, :n].copy(),
        "pitch_rad": res.pitch_history[0, :n].copy(),
        "max_roll_rad": float(res.max_roll[0]),
        "max_heave_m": float(res.max_heave[0]),
        "max_pitch_rad": float(res.max_pitch[0]),
        "capsized": capsized,
        "time_to_capsize_s": float(res.time_to_capsize[0]) if capsized else None,
        "natural_roll_period_s": model.roll_period_s,
        "natural_heave_period_s": model.heave_period_s,
        "natural_pitch_period_s": model.pitch_period_s,
        "gm_m": model.gm_m,
        "capsize_angle_rad": model.capsize_angle_rad,
        "damping_source": model.damping_source,
        "model": "3dof",
    }


def simulate_3dof(ship: Ship, loading_name: str, gm_m: float | None = None, *,
                  wave_height_m: float = 0.0, wave_length_m: float | None = None,
                  wave_period_s: float | None = None, hs_m: float | None = None,
                  tp_s: float | None = None, seed: int = 1, speed_m_s: float = 0.0,
                  heading_rad: float = math.pi, duration_s: float = 1200.0, dt_s: float = 0.1,
                  initial_roll_rad: float = DEFAULT_INITIAL_ROLL_RAD, skip_s: float = 0.0,
                  ramp_s: float = 0.0, crest_x0_m: float = 0.0, model_kwargs: dict | None = None,
                  smith: bool = True, speed_coupling: bool = True) -> dict:
    """One 3-DOF run in a regular wave, an irregular sea or calm water.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading_name : str
    gm_m : float, optional
        GM instead of the loading's. [m]
    wave_height_m : float
        Regular wave height, crest to trough (0 = calm water). [m]
    wave_length_m, wave_period_s : float, optional
        Regular wave length [m] or period [s] (one of them with a wave height > 0).
    hs_m, tp_s : float, optional
        Irregular long-crested JONSWAP sea instead: significant height [m], peak period [s].
    seed : int
        Seed of the irregular realisation.
    speed_m_s : float
        Ship speed. [m s-1]
    heading_rad : float
        Wave heading, 0 = following, pi = head seas. The model sees only the profile along the
        centreline (no beam-sea roll moment): meant for head and following seas. [rad]
    duration_s, dt_s : float
        Simulated time and time step. [s]
    initial_roll_rad : float
        Initial heel disturbance. [rad]
    skip_s : float
        Transient excluded from the maxima. [s]
    ramp_s : float
        Smooth ramp-up of the waves. [s]
    crest_x0_m : float
        Regular wave crest position at t = 0, from the AP. [m]
    model_kwargs : dict, optional
        Passed to :func:`build_model` (damping, added inertia, capsize angle, radiation);
        ``speed_m_s`` is passed as well unless given here, and in a regular wave
        ``radiation_omega_rad_s`` = |encounter frequency| (heave and pitch coefficients there).
    smith : bool
        Smith correction of the heave force and pitch moment (:func:`run_3dof`), on by default
        here (the front end of ``polarguide simulate --model 3dof``: with it the 3-DOF finds
        xdyn's parametric-roll band, README "Validation against xdyn"); in an irregular sea at
        the wave number of the peak period.
    speed_coupling : bool
        The forward-speed term ``b33 U th`` of the heave damping at ``speed_m_s``
        (:func:`run_3dof`), on by default.

    Returns
    -------
    dict
        ``time_s``, ``roll_rad``, ``heave_m``, ``pitch_rad`` (arrays, up to the capsize),
        ``max_roll_rad``, ``max_heave_m``, ``max_pitch_rad``, ``capsized``,
        ``time_to_capsize_s`` (None if not capsized), ``natural_roll_period_s``,
        ``natural_heave_period_s``, ``natural_pitch_period_s``, ``encounter_period_s``
        (None in calm water), ``gm_m``, ``capsize_angle_rad``, ``damping_source``, ``model``,
        ``smith``, ``speed_coupling``.
    """
    mkw = {"speed_m_s": speed_m_s, **(model_kwargs or {})}
    kw = dict(dt=dt_s, duration=duration_s, roll_0=initial_roll_rad, skip=skip_s, ramp=ramp_s)
    te = None
    rw = None
    if hs_m is None and wave_height_m > 0:
        rw = regular_mod.regular_wave(wave_height_m, speed_m_s, heading_rad, length_m=wave_length_m,
                                period_s=wave_period_s, crest_x0_m=crest_x0_m)
        # linear heave and pitch respond at the encounter frequency of a regular wave
        mkw.setdefault("radiation_omega_rad_s", abs(rw.omega_e_signed))
    model = build_model(ship, loading_name, gm_m, **mkw)
    if hs_m is not None:
        if tp_s is None:
            raise InputError("an irregular sea needs tp_s", field="tp_s")
        real = realisation_mod.irregular_sea(hs_m, tp_s, speed_m_s, heading_rad, duration_s, dt_s, seed)
        kw.update(elevation=station_elevation(real, model.tables), elevation_dt=dt_s)
        if smith:
            kw.update(wave_number=(2 * math.pi / tp_s) ** 2 / G)
    elif rw is not None:
        kw.update(wave_amplitude=rw.height_m / 2, wave_number_along=rw.k * math.cos(heading_rad),
                  omega_e=rw.omega_e_signed, crest_x0=crest_x0_m)
        te = rw.encounter_period_s
    res = run_3dof(model, record=[0], smith=smith, speed=speed_m_s,
                   speed_coupling=speed_coupling, **kw)
    out = _series_dict(res, model)
    out["encounter_period_s"] = te
    out["smith"] = bool(smith)
    out["speed_coupling"] = bool(speed_coupling)
    return out


def simulate_forced_heave(ship: Ship, loading_name: str, gm_m: float | None = None, *,
                          amplitude_m: float, omega_rad_s: float, duration_s: float = 1200.0,
                          dt_s: float = 0.1, initial_roll_rad: float = DEFAULT_INITIAL_ROLL_RAD,
                          pitch_free: bool = False, skip_s: float = 0.0,
                          model_kwargs: dict | None = None) -> dict:
    """The calm-water forced-heave experiment (interfaces section 3).

    The ship is held at zero speed in calm water, its heave (of G) prescribed as
    ``amplitude_m * cos(omega_rad_s * t)``, pitch held at the rest trim (unless
    ``pitch_free``) and roll free: at ``omega ~ 2 omega_phi`` the draft-dependent GM excites
    parametric roll.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading_name : str
    gm_m : float, optional
        GM instead of the loading's. [m]
    amplitude_m : float
        Heave amplitude (up at t = 0). [m]
    omega_rad_s : float
        Heave frequency. [rad s-1]
    duration_s, dt_s : float
        Simulated time and time step. [s]
    initial_roll_rad : float
        Initial heel disturbance. [rad]
    pitch_free : bool
        Let pitch respond instead of holding it.
    skip_s : float
        Transient excluded from the maxima. [s]
    model_kwargs : dict, optional
        Passed to :func:`build_model`.

    Returns
    -------
    dict
        As :func:`simulate_3dof`, with ``encounter_period_s`` = the forcing period.
    """
    if not (math.isfinite(amplitude_m) and math.isfinite(omega_rad_s) and omega_rad_s >= 0):
        raise InputError("needs a finite amplitude and a finite frequency >= 0",
                         field="forced_heave", value=(amplitude_m, omega_rad_s))
    model = build_model(ship, loading_name, gm_m, **(model_kwargs or {}))
    res = run_3dof(model, dt=dt_s, duration=duration_s, forced_heave_amplitude=amplitude_m,
                   forced_heave_omega=omega_rad_s, pitch_fixed=not pitch_free,
                   roll_0=initial_roll_rad, skip=skip_s, record=[0], speed=0.0)
    out = _series_dict(res, model)
    out["encounter_period_s"] = 2 * math.pi / omega_rad_s if omega_rad_s > 0 else None
    return out
