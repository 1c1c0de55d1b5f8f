"""Time-domain runs of the 3-DOF heave-pitch-roll model: batches of regular-wave, irregular-sea,
calm-water and forced-heave cases with fixed-step RK4 in the compiled kernel
(:mod:`polarguide.roll.kernels3dof`), for models of :mod:`polarguide.roll.threedof_model`.

Model
-----
Buoyancy and Froude-Krylov forces (hydrostatic pressure on the instantaneous undisturbed wave
profile, no Smith effect, as :mod:`polarguide.ship.hydrostatics`) are integrated station by station
(trapezoid weights) by interpolating a PRECOMPUTED sectional table over heel x local water level x
station, as the classic US Coast Guard following-sea capsize simulation did. Radiation is reduced
to constant added masses and linear damping (+ quadratic/cubic in roll) at one frequency per
run; diffraction is neglected.
Surge, sway and yaw are held. Equations (SI)::

    (m + A33) z''    = rho g sum_s w_s A_s - m g - b33 (z' - U th)
    (I55 + A55) th'' = rho g sum_s w_s [A_s (x_s - x_G) - th (S_w,s - A_s KG cos phi)] - b55 th'
    (I44 + A44) phi'' = -rho g sum_s w_s (S_xi,s - A_s KG sin phi) + m g FSC sin phi
                        - (b1 + b2 |phi'| + b3 phi'^2) phi'

    lev_s(t) = h0_s + zeta(x_s, t) - z + (x_G - x_s) th - KG (1 - cos phi)
    h0_s     = T0 + (x_ref - x_s) tan(trim0)

Smith correction (``run_3dof(smith=True)``, off by default): the incident-wave pressure decays
with depth, ``rho g a e^(k z)``, so the linear Froude-Krylov heave force of a section is
``rho g a kappa_s b_s`` with ``kappa_s`` the mean of ``exp(-k d(y))`` over its rest waterline
breadth ``b_s`` (``d(y)``: depth of the hull bottom under y; ``exp(-k T)`` for a box). The
hydrostatic-profile force above over-counts ``rho g sum_s w_s (1 - kappa_s) b_s zeta_s``, which
is taken off the heave force (and its moment about G off the pitch moment). The roll moment is
left on the instantaneous wave profile: the waterline geometry at the flare drives the GM
variation.

Forward-speed term of the heave damping (``run_3dof(speed_coupling=True)``, on by default): the
linear heave damping acts on the hull's vertical velocity relative to the water *in the ship's
axes*. Advancing at U with pitch th (bow up), the hull moves relative to the water with
(U, 0, z') in earth axes; along its deck normal n = (-sin th, 0, cos th) that is
``w = z' cos th - U sin th ~ z' - U th``, and the damping force is
``-b33 w = -b33 z' + b33 U th``: a heave-pitch stiffness coupling ``-b33 U`` proportional to the
speed. It is the ``U th`` part of the strip-theory relative vertical velocity of an advancing
section (Salvesen, Tuck & Faltinsen 1970: the forward-speed part ``-U B33 / omega^2`` of A35),
and what a 6-DOF code does when it applies its damping matrix to the body-frame velocities with
surge held at U (xdyn, the peer of ``validation/xdyn_compare.py``). It is physics of the advancing
pitched hull, not a tuning, hence on by default; ``speed_coupling=False`` removes it for
comparisons. U is the speed each model was built for (``build_model(speed_m_s=...)``) unless
given per case; at U = 0 the force is bit-for-bit the one without the term. Not modelled: the
added-mass counterpart ``+A33 U th'`` (B35's ``U A33``, which a body-frame code also produces),
the speed terms of the pitch equation, and the roll's cos phi in the body-frame heave velocity.

Signs and axes (interfaces section 1): x forward from the AP, z up from the keel.

* ``z`` heave: vertical displacement of G from its rest position, **up positive**. [m]
* ``th`` pitch: rotation about the transverse axis through G, **by the stern (bow up)
  positive**, the same sense as the ship file's ``trim_m``; an increment on the rest trim. [rad]
* ``phi`` roll: about the longitudinal axis through G, **starboard down positive**. [rad]
* ``A_s, S_xi,s, S_w,s``: immersed area, its horizontal moment about the section's keel point in
  the heeled frame and its earth-vertical moment, from
  :func:`polarguide.ship.sections.sectional_table` at heel ``|phi|`` and level ``lev_s``
  (``A(-phi) = A(phi)``, ``S_xi(-phi) = -S_xi(phi)``, ``S_w(-phi) = S_w(phi)``).
* ``lev_s``: height of the local surface above the keel point of station s on the earth
  vertical. The keel point rises with heave, with pitch forward of G, and by ``KG (1 - cos phi)``
  when the ship rolls about G. Pitch is small-angle (``tan th ~ th``); the moment arms in pitch
  include the vertical offset of each section's centre of buoyancy from G, so that the pitch
  stiffness is ``rho g V GML`` once heave has adjusted (heave-pitch coupling
  ``C35 = rho g Awp (x_F - x_G)`` comes out of the strips by itself).
* Roll moment about G: the buoyancy ``rho g A_s`` acts at ``xi = S_xi / A`` in the heeled
  waterline frame, G at ``KG sin phi``; with buoyancy = weight this is ``-m g GZ``,
  ``GZ = KN - KG_eff sin phi`` as in the hydrostatics module (the free-surface correction enters as
  the heeling moment ``m g FSC sin phi``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from polarguide.errors import InputError
from polarguide.roll import kernels3dof as K
from polarguide.roll.common import (
    RollResult,
    case_count,
    history_rows,
    per_case,
    step_counts,
)
from polarguide.roll.threedof_model import ThreeDofModel
from polarguide.sea import realisation as realisation_mod

if TYPE_CHECKING:
    from polarguide.roll.simulate import RollParameters
    from polarguide.sea.realisation import SeaRealisation
    from polarguide.ship.sections import SectionTables

#: Default initial heel disturbance (methods-reference section 4.4: 5 deg). [rad]
DEFAULT_INITIAL_ROLL_RAD = math.radians(5.0)


@dataclass(frozen=True)
class ThreeDofResult(RollResult):
    """Outcome of a batch of 3-DOF runs: :class:`~polarguide.roll.common.RollResult` plus heave
    and pitch.

    Attributes
    ----------
    max_heave : ndarray of float, shape (n_case,)
        Largest |heave of G| at or after ``skip``. [m]
    max_pitch : ndarray of float, shape (n_case,)
        Largest |pitch increment| at or after ``skip``. [rad]
    heave_history, pitch_history : ndarray of float, shape (n_record, n_max + 1)
        Heave [m] and pitch [rad] of the recorded cases, NaN after the run stopped; ``history``
        holds the roll [rad].
    """

    max_heave: np.ndarray = None
    max_pitch: np.ndarray = None
    heave_history: np.ndarray = None
    pitch_history: np.ndarray = None


def station_elevation(realisation: SeaRealisation, tables: SectionTables) -> np.ndarray:
    """Elevation of an irregular sea at the stations, laid out for :func:`run_3dof`. [m]

    Parameters
    ----------
    realisation : polarguide.sea.realisation.SeaRealisation
        One realisation or a batch (n_case,).
    tables : SectionTables

    Returns
    -------
    numpy.ndarray
        (n_case, n_t, n_stations), samples at ``k * realisation.dt_s``.
    """
    eta = realisation_mod.elevation(realisation, tables.x_m - tables.x_ref_m)  # (..., n_st, n_t)
    eta = eta.reshape((-1,) + eta.shape[-2:])
    return np.ascontiguousarray(np.swapaxes(eta, 1, 2))


def prepare_3dof(models: ThreeDofModel | Sequence[ThreeDofModel], *, dt: ArrayLike,
                 duration: ArrayLike, wave_amplitude: ArrayLike = 0.0,
                 wave_number_along: ArrayLike = 0.0, omega_e: ArrayLike = 0.0,
                 crest_x0: ArrayLike = 0.0, elevation: ArrayLike | None = None,
                 elevation_dt: ArrayLike | None = None, ramp: ArrayLike = 0.0,
                 forced_heave_amplitude: ArrayLike | None = None,
                 forced_heave_omega: ArrayLike | None = None, pitch_fixed: ArrayLike = False,
                 heave_0: ArrayLike = 0.0, heave_rate_0: ArrayLike = 0.0, pitch_0: ArrayLike = 0.0,
                 pitch_rate_0: ArrayLike = 0.0, roll_0: ArrayLike = DEFAULT_INITIAL_ROLL_RAD,
                 roll_rate_0: ArrayLike = 0.0, skip: ArrayLike = 0.0,
                 capsize_angle: ArrayLike | None = None, smith: ArrayLike = False,
                 wave_number: ArrayLike | None = None, speed: ArrayLike | None = None,
                 speed_coupling: ArrayLike = True) -> dict:
    """Checked flat arrays for the 3-DOF kernel (shared with the scipy reference).

    Arguments as :func:`run_3dof`. Returns a dict with ``tables``, ``params``
    (float64[n_case, N_PARAM]), ``n_steps``, ``elevation`` and ``n_case``.
    """
    if isinstance(models, ThreeDofModel):
        models = [models]
    models = list(models)
    if not models:
        raise InputError("at least one model is needed", field="models")
    tables = models[0].tables
    if any(m.tables is not tables for m in models):
        raise InputError("all models of a batch must share one hull's tables", field="models")
    forced = forced_heave_omega is not None
    if forced != (forced_heave_amplitude is not None):
        raise InputError("give both forced_heave_amplitude and forced_heave_omega",
                         field="forced_heave_omega")
    if elevation is not None and np.any(np.asarray(wave_amplitude) != 0):
        raise InputError("give a regular wave or an elevation series, not both",
                         field="wave_amplitude", value=wave_amplitude)
    per = dict(dt=dt, duration=duration, wave_amplitude=wave_amplitude,
               wave_number_along=wave_number_along, omega_e=omega_e, crest_x0=crest_x0,
               ramp=ramp, pitch_fixed=np.asarray(pitch_fixed, float), heave_0=heave_0,
               heave_rate_0=heave_rate_0, pitch_0=pitch_0, pitch_rate_0=pitch_rate_0,
               roll_0=roll_0, roll_rate_0=roll_rate_0, skip=skip,
               elevation_dt=0.0 if elevation_dt is None else elevation_dt)
    if forced:
        per.update(forced_heave_amplitude=forced_heave_amplitude,
                   forced_heave_omega=forced_heave_omega)
    if capsize_angle is not None:
        per["capsize_angle"] = capsize_angle
    per["smith"] = np.asarray(smith, float)
    if wave_number is not None:
        per["wave_number"] = wave_number
    per["speed_coupling"] = np.asarray(speed_coupling, float)
    if speed is not None:
        per["speed"] = speed
    n_case = case_count(**per)
    if len(models) not in (1, n_case):
        if n_case == 1:
            n_case = len(models)
        else:
            raise InputError(f"{len(models)} models for {n_case} cases", field="models")
    if len(models) == 1:
        models = models * n_case
    if elevation is not None:
        elev = np.asarray(elevation, dtype=np.float64)
        if elev.ndim == 2:
            elev = elev[None]
        if elev.ndim != 3 or elev.shape[2] != tables.x_m.size or elev.shape[1] < 2:
            raise InputError(f"must have shape (n_case, n_t >= 2, n_stations={tables.x_m.size})",
                             field="elevation", value=np.shape(elevation))
        if elev.shape[0] == 1 and n_case > 1:
            elev = np.broadcast_to(elev, (n_case,) + elev.shape[1:])
        if n_case == 1 and elev.shape[0] > 1:
            n_case = elev.shape[0]
            models = models * n_case
        if elev.shape[0] != n_case:
            raise InputError(f"has {elev.shape[0]} cases, the batch {n_case}",
                             field="elevation", value=elev.shape)
        if not np.all(np.isfinite(elev)):
            raise InputError("must be finite", field="elevation")
        elev = np.ascontiguousarray(elev)
    else:
        elev = np.zeros((0, 2, tables.x_m.size))

    p = np.zeros((n_case, K.N_PARAM))
    dt_a = per_case("dt", dt, n_case, positive=True)
    p[:, K.P_DT] = dt_a
    n_steps = step_counts(dt_a, duration, n_case)
    p[:, K.P_RHO] = [m.rho_kg_m3 for m in models]
    p[:, K.P_MASS] = [m.mass_kg for m in models]
    p[:, K.P_XG] = [m.x_g_m for m in models]
    p[:, K.P_KG] = [m.kg_m for m in models]
    p[:, K.P_FSC] = [m.free_surface_correction_m for m in models]
    p[:, K.P_LEVEL0] = [m.level0_m for m in models]
    p[:, K.P_TANTRIM0] = [m.tan_trim0 for m in models]
    p[:, K.P_M33] = [m.mass_kg + m.a33_kg for m in models]
    p[:, K.P_M55] = [m.i55_kg_m2 + m.a55_kg_m2 for m in models]
    p[:, K.P_M44] = [m.i44_kg_m2 + m.a44_kg_m2 for m in models]
    p[:, K.P_B33] = [m.b33 for m in models]
    p[:, K.P_B55] = [m.b55 for m in models]
    p[:, K.P_B1] = [m.b1 for m in models]
    p[:, K.P_B2] = [m.b2 for m in models]
    p[:, K.P_B3] = [m.b3 for m in models]
    p[:, K.P_WAVE_AMP] = per_case("wave_amplitude", wave_amplitude, n_case, nonnegative=True)
    p[:, K.P_WAVE_KX] = per_case("wave_number_along", wave_number_along, n_case)
    p[:, K.P_WAVE_WE] = per_case("omega_e", omega_e, n_case)
    p[:, K.P_WAVE_X0] = per_case("crest_x0", crest_x0, n_case)
    p[:, K.P_RAMP] = per_case("ramp", ramp, n_case, nonnegative=True)
    if forced:
        p[:, K.P_HEAVE_FORCED] = 1.0
        p[:, K.P_FORCE_AMP] = per_case("forced_heave_amplitude", forced_heave_amplitude, n_case)
        p[:, K.P_FORCE_OMEGA] = per_case("forced_heave_omega", forced_heave_omega, n_case,
                                         nonnegative=True)
    p[:, K.P_PITCH_FIXED] = per_case("pitch_fixed", np.asarray(pitch_fixed, float), n_case) != 0
    p[:, K.P_Z0] = per_case("heave_0", heave_0, n_case)
    p[:, K.P_ZD0] = per_case("heave_rate_0", heave_rate_0, n_case)
    p[:, K.P_TH0] = per_case("pitch_0", pitch_0, n_case)
    p[:, K.P_THD0] = per_case("pitch_rate_0", pitch_rate_0, n_case)
    p[:, K.P_PHI0] = per_case("roll_0", roll_0, n_case)
    p[:, K.P_PHID0] = per_case("roll_rate_0", roll_rate_0, n_case)
    p[:, K.P_SKIP] = per_case("skip", skip, n_case)
    if capsize_angle is None:
        cap = np.array([m.capsize_angle_rad for m in models])
    else:
        cap = per_case("capsize_angle", capsize_angle, n_case, positive=True)
    if np.any(cap > tables.heel_axis_rad[-1] * (1 + 1e-12)):
        raise InputError("exceeds the table's largest heel (pi)", field="capsize_angle",
                         value=float(cap.max()))
    p[:, K.P_CAPSIZE] = cap
    u = per_case("speed", [m.speed_m_s for m in models] if speed is None else speed, n_case)
    coupled = per_case("speed_coupling", np.asarray(speed_coupling, float), n_case) != 0
    p[:, K.P_SPEED] = np.where(coupled, u, 0.0)
    if elev.shape[0] > 0:
        sdt = dt_a if elevation_dt is None else per_case("elevation_dt", elevation_dt, n_case,
                                                         positive=True)
        span = (elev.shape[1] - 1) * sdt
        short = span < n_steps * dt_a * (1 - 1e-9)
        if np.any(short):
            k = int(np.flatnonzero(short)[0])
            raise InputError(f"covers {span[k]:.6g} s but case {k} runs "
                             f"{n_steps[k] * dt_a[k]:.6g} s", field="elevation",
                             value=elev.shape)
        p[:, K.P_SERIES_DT] = sdt
    else:
        p[:, K.P_SERIES_DT] = 1.0
    use_smith = per_case("smith", np.asarray(smith, float), n_case) != 0
    if np.any(use_smith):
        if wave_number is None:
            if elev.shape[0] > 0:
                raise InputError("a Smith correction on an elevation series needs wave_number "
                                 "(a representative wave number)", field="wave_number")
            kk = np.abs(p[:, K.P_WAVE_KX])
        else:
            kk = per_case("wave_number", wave_number, n_case, nonnegative=True)
        smith_c = np.zeros((n_case, tables.x_m.size))
        for c in np.flatnonzero(use_smith):
            smith_c[c] = models[c].smith_coefficients(kk[c])
    else:
        smith_c = np.zeros((0, tables.x_m.size))
    return {"n_case": n_case, "tables": tables, "params": np.ascontiguousarray(p),
            "n_steps": n_steps, "elevation": elev, "smith": smith_c}


def run_3dof(models: ThreeDofModel | Sequence[ThreeDofModel], *, dt: ArrayLike, duration: ArrayLike,
             wave_amplitude: ArrayLike = 0.0, wave_number_along: ArrayLike = 0.0,
             omega_e: ArrayLike = 0.0, crest_x0: ArrayLike = 0.0,
             elevation: ArrayLike | None = None, elevation_dt: ArrayLike | None = None,
             ramp: ArrayLike = 0.0, forced_heave_amplitude: ArrayLike | None = None,
             forced_heave_omega: ArrayLike | None = None, pitch_fixed: ArrayLike = False,
             heave_0: ArrayLike = 0.0, heave_rate_0: ArrayLike = 0.0, pitch_0: ArrayLike = 0.0,
             pitch_rate_0: ArrayLike = 0.0, roll_0: ArrayLike = DEFAULT_INITIAL_ROLL_RAD,
             roll_rate_0: ArrayLike = 0.0, skip: ArrayLike = 0.0,
             capsize_angle: ArrayLike | None = None, record: ArrayLike = (), parallel: bool = True,
             smith: ArrayLike = False, wave_number: ArrayLike | None = None,
             speed: ArrayLike | None = None, speed_coupling: ArrayLike = True) -> ThreeDofResult:
    """Simulate a batch of 3-DOF heave-pitch-roll cases with fixed-step RK4 (numba).

    Per-case arguments are scalars or 1-D arrays over cases and broadcast together. The surface
    is calm water, a regular wave ``zeta(x, t) = a cos(kx (x - x0) - we t)`` (``a > 0``) or an
    elevation series at the stations (not both).

    Parameters
    ----------
    models : ThreeDofModel or sequence of ThreeDofModel
        One model for all cases or one per case, all of the same hull
        (:func:`~polarguide.roll.threedof_model.build_model`).
    dt : array_like
        Time step; at most ~1/50 of the shortest of the heave, pitch, roll and encounter
        periods. [s]
    duration : array_like
        Simulated time; round(duration / dt) steps. [s]
    wave_amplitude : array_like
        Regular wave amplitude a (half the height). [m]
    wave_number_along : array_like
        Wave number along the hull kx = k cos(mu) (negative in head seas). [rad m-1]
    omega_e : array_like
        Signed encounter frequency we = omega - k U cos(mu) (as
        :func:`polarguide.sea.encounter.encounter_frequency_signed`). [rad s-1]
    crest_x0 : array_like
        Crest position at t = 0, from the AP. [m]
    elevation : array_like, optional
        Elevation at the stations, (n_case, n_t, n_stations) or (n_t, n_stations), samples at
        ``k * elevation_dt`` covering the run (e.g. :func:`station_elevation`). [m]
    elevation_dt : array_like, optional
        Sample interval of ``elevation``; ``dt`` by default. [s]
    ramp : array_like
        The surface is raised smoothly over this time (0.5 (1 - cos(pi t / ramp))). [s]
    forced_heave_amplitude, forced_heave_omega : array_like, optional
        Prescribed heave of G, ``A cos(W t)``: the forced-heave experiment. [m], [rad s-1]
    pitch_fixed : array_like of bool
        Hold pitch at ``pitch_0``.
    heave_0, heave_rate_0, pitch_0, pitch_rate_0, roll_0, roll_rate_0 : array_like
        Initial state (heave of G up [m], pitch by the stern [rad], heel starboard down [rad] and
        their rates); ``heave_0`` is ignored with a prescribed heave.
    skip : array_like
        Transient excluded from the maxima. [s]
    capsize_angle : array_like, optional
        |roll| ending a run as a capsize; each model's ``capsize_angle_rad`` by default. [rad]
    record : sequence of int
        Cases whose histories are returned.
    parallel : bool
        numba ``prange`` over cases (True) or one thread (False); identical results.
    smith : array_like of bool
        Correct the heave force and pitch moment for the decay of the incident-wave pressure
        with depth (the Smith effect), linearly: ``- rho g sum_s w_s (1 - kappa_s) b_s zeta_s``
        (and its moment about G), with ``kappa_s`` from :meth:`ThreeDofModel.smith_factors`.
        The roll moment keeps the hydrostatic pressure on the instantaneous wave profile (the
        waterline geometry at the flare is what drives parametric roll). Off by default.
    wave_number : array_like, optional
        Wave number of the Smith factors; ``|wave_number_along|`` by default (head and
        following seas); required with an elevation series (then one representative value,
        e.g. at the peak period: an approximation). [rad m-1]
    speed : array_like, optional
        Ship speed U of the forward-speed term of the heave damping; each model's
        ``speed_m_s`` by default. [m s-1]
    speed_coupling : array_like of bool
        Apply the heave damping to the vertical velocity relative to the water in the ship's
        axes, ``-b33 (z' - U th)`` (module docstring); on by default, False gives ``-b33 z'``.

    Returns
    -------
    ThreeDofResult
    """
    args = prepare_3dof(models, dt=dt, duration=duration, wave_amplitude=wave_amplitude,
                        wave_number_along=wave_number_along, omega_e=omega_e, crest_x0=crest_x0,
                        elevation=elevation, elevation_dt=elevation_dt, ramp=ramp,
                        forced_heave_amplitude=forced_heave_amplitude,
                        forced_heave_omega=forced_heave_omega, pitch_fixed=pitch_fixed,
                        heave_0=heave_0, heave_rate_0=heave_rate_0, pitch_0=pitch_0,
                        pitch_rate_0=pitch_rate_0, roll_0=roll_0, roll_rate_0=roll_rate_0,
                        skip=skip, capsize_angle=capsize_angle, smith=smith,
                        wave_number=wave_number, speed=speed, speed_coupling=speed_coupling)
    return _run(args, record, parallel)


def _run(args, record, parallel) -> ThreeDofResult:
    n_case = args["n_case"]
    t = args["tables"]
    params = args["params"]
    n_steps = args["n_steps"]
    rec, rows = history_rows(record, n_case)
    n_max = int(n_steps.max())
    history = np.full((rec.size, 3, n_max + 1), np.nan)
    maxima = np.zeros((n_case, K.N_MAX))
    capsized = np.zeros(n_case, dtype=np.bool_)
    t_cap = np.full(n_case, np.nan)
    kernel = K.run_3dof_parallel if parallel else K.run_3dof_serial
    kernel(t.table, t.x_m, t.weights_m, t.x_ref_m, t.heel_step_rad, t.level_first_m,
           t.level_step_m, params, n_steps, args["elevation"], history, rows, maxima, capsized,
           t_cap, args["smith"])
    time = params[rec, K.P_DT][:, None] * np.arange(n_max + 1)[None, :]
    return ThreeDofResult(max_roll=maxima[:, K.MAX_ROLL], capsized=capsized,
                          time_to_capsize=t_cap, record=rec, history=history[:, 2],
                          history_time=time, max_heave=maxima[:, K.MAX_HEAVE],
                          max_pitch=maxima[:, K.MAX_PITCH], heave_history=history[:, 0],
                          pitch_history=history[:, 1])


# ----------------------------------------------------------------------------------------------
# the cube's call pattern

#: Time step of :func:`run_irregular` by default, the cube's 1.5-DOF step. [s]
IRREGULAR_DT_S = 0.25
#: Initial heel of irregular-sea runs, as the 1.5-DOF cube runs. [deg]
INITIAL_ROLL_IRREGULAR_DEG = 1.0


def run_irregular(models: Sequence[ThreeDofModel], params: Sequence[RollParameters],
                  table_index: ArrayLike, elevation: ArrayLike, duration_s: float,
                  dt_s: float = IRREGULAR_DT_S, record: ArrayLike = (), parallel: bool = True,
                  initial_roll_deg: float = INITIAL_ROLL_IRREGULAR_DEG, smith: ArrayLike = False,
                  wave_number: ArrayLike | None = None, speed_m_s: ArrayLike | None = None,
                  speed_coupling: ArrayLike = True) -> ThreeDofResult:
    """A batch of 3-DOF irregular-sea runs with the call pattern of
    :func:`polarguide.roll.simulate.run_irregular` (the cube's 1.5-DOF batch).

    Parameters
    ----------
    models : sequence of ThreeDofModel
        One per loading, all of one hull (:func:`~polarguide.roll.threedof_model.build_model`,
        any GM: each case's GM enters through ``params``).
    params : sequence of polarguide.roll.simulate.RollParameters
        One per case (:func:`polarguide.roll.simulate.roll_parameters`): GM (as KG_eff), total roll
        inertia (dry + added), roll damping b1, b2, b3 and capsize angle.
    table_index : array_like of int
        Loading of each case (index into ``models``).
    elevation : numpy.ndarray
        Surface elevation at the hull stations, (n_case, n_t, n_stations) at ``dt_s``
        (:func:`station_elevation` of the realisations). [m]
    duration_s : float
        Simulated time. [s]
    dt_s : float
        Time step (and sample interval of ``elevation``). [s]
    record : sequence of int
        Cases whose histories are returned.
    parallel : bool
        numba ``prange`` over cases.
    initial_roll_deg : float
        Initial heel. [deg]
    smith, wave_number : optional
        Smith correction of the heave force and pitch moment at one representative wave number
        per case (e.g. at the peak period), as :func:`run_3dof`.
    speed_m_s : array_like, optional
        Ship speed of each case for the forward-speed term of the heave damping; the models'
        ``speed_m_s`` by default. [m s-1]
    speed_coupling : array_like of bool
        That term on (default) or off, as :func:`run_3dof`.

    Returns
    -------
    ThreeDofResult
        A :class:`polarguide.roll.common.RollResult` with heave and pitch.
    """
    models = [models] if isinstance(models, ThreeDofModel) else list(models)
    params = list(params)
    ti = np.asarray(table_index, dtype=np.int64).reshape(-1)
    if ti.size != len(params):
        raise InputError(f"{ti.size} loadings for {len(params)} cases", field="table_index",
                         value=ti.size)
    if ti.size and (ti.min() < 0 or ti.max() >= len(models)):
        raise InputError(f"must index the {len(models)} models", field="table_index",
                         value=int(ti.max()))
    per_case = [models[i] for i in ti]
    args = prepare_3dof(per_case, dt=dt_s, duration=duration_s, elevation=elevation,
                        elevation_dt=dt_s, roll_0=math.radians(initial_roll_deg),
                        capsize_angle=[min(p.capsize_angle_rad, math.pi) for p in params],
                        smith=smith, wave_number=wave_number, speed=speed_m_s,
                        speed_coupling=speed_coupling)
    p = args["params"]
    p[:, K.P_KG] = [q.kg_eff_m - m.free_surface_correction_m for q, m in zip(params, per_case)]
    p[:, K.P_M44] = [q.inertia_kg_m2 for q in params]
    p[:, K.P_B1] = [q.b1 for q in params]
    p[:, K.P_B2] = [q.b2 for q in params]
    p[:, K.P_B3] = [q.b3 for q in params]
    return _run(args, record, parallel)

