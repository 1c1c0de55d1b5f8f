"""1-DOF parametric roll: the damped Mathieu equation with softening restoring, batched.

Model (per case, time in s, roll in rad)::

    phi'' + 2 zeta w0 phi' + c2 phi'|phi'| + c3 phi'^3
          + w0^2 (1 + h cos(we t + psi)) f(phi) = m(t)

    f(phi) = phi (1 - phi^2 / phi_v^2)      (phi_v = inf: linear restoring)

``c2 = b2 / I`` and ``c3 = b3 / I`` are the nonlinear damping coefficients over the total
inertia, ``m(t) = M(t) / I`` an optional external moment over inertia. Integrated by fixed-step
RK4 in :mod:`polarguide.roll.kernels`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from polarguide.errors import InputError
from polarguide.roll import kernels
from polarguide.roll.common import (RollResult, case_count, check_series_cover, driving_series,
                     history_rows, new_history, per_case, step_counts)


def simulate_1dof(omega_0: ArrayLike, zeta: ArrayLike, h: ArrayLike, omega_e: ArrayLike, *,
                  dt: ArrayLike, duration: ArrayLike, phase: ArrayLike = 0.0,
                  phi_v: ArrayLike = np.inf, quadratic_damping: ArrayLike = 0.0,
                  cubic_damping: ArrayLike = 0.0, phi_0: ArrayLike = np.radians(5.0),
                  phi_dot_0: ArrayLike = 0.0, capsize_angle: ArrayLike | None = None,
                  skip: ArrayLike = 0.0, moment: ArrayLike | None = None,
                  moment_dt: ArrayLike | None = None, record: ArrayLike = (),
                  parallel: bool = True) -> RollResult:
    """Simulate a batch of 1-DOF parametric-roll cases with fixed-step RK4.

    Every parameter except ``moment`` and ``record`` is a scalar or a 1-D array over cases;
    they broadcast together to ``n_case`` cases.

    Parameters
    ----------
    omega_0 : array_like
        Natural roll frequency in calm water. [rad s-1]
    zeta : array_like
        Linear damping ratio. [-]
    h : array_like
        Amplitude of the GM variation over the mean GM, GM_a / GM_m. [-]
    omega_e : array_like
        Encounter (excitation) frequency of the GM variation. [rad s-1]
    dt : array_like
        Time step. Use at most T_phi / 50; convergence is tested at T_phi / 100. [s]
    duration : array_like
        Simulated time; the run takes round(duration / dt) steps. [s]
    phase : array_like, optional
        Phase psi of the GM variation at t = 0. [rad]
    phi_v : array_like, optional
        Angle of vanishing stability of the cubic restoring; ``inf`` for linear restoring. [rad]
    quadratic_damping : array_like, optional
        b2 / I, coefficient of phi'|phi'|. [rad-1]
    cubic_damping : array_like, optional
        b3 / I, coefficient of phi'^3. [s rad-2]
    phi_0, phi_dot_0 : array_like, optional
        Initial roll [rad] and roll rate [rad s-1]. The default 5 deg is the usual trigger.
    capsize_angle : array_like, optional
        |roll| beyond which the case counts as capsized and stops; default min(phi_v, pi/2).
        [rad]
    skip : array_like, optional
        Transient excluded from ``max_roll``: only steps at t >= skip count. [s]
    moment : array_like, optional
        External moment over inertia, m(t) = M(t) / I, shape (n_case, n_t) or (n_t,) for all
        cases, sampled at k * moment_dt and interpolated linearly in time. It must cover the
        whole run. [rad s-2]
    moment_dt : array_like, optional
        Sample interval of ``moment``; ``dt`` by default. [s]
    record : sequence of int, optional
        Cases whose roll history is returned.
    parallel : bool, optional
        True: numba ``prange`` over cases (all cores). False: one thread, for callers that
        parallelise themselves (dask workers). Results are identical.

    Returns
    -------
    RollResult
        ``max_roll`` [rad], ``capsized``, ``time_to_capsize`` [s] per case, and histories.
    """
    n_case = case_count(omega_0=omega_0, zeta=zeta, h=h, omega_e=omega_e, dt=dt,
                        duration=duration, phase=phase, phi_v=phi_v,
                        quadratic_damping=quadratic_damping, cubic_damping=cubic_damping,
                        phi_0=phi_0, phi_dot_0=phi_dot_0,
                        capsize_angle=0.0 if capsize_angle is None else capsize_angle,
                        skip=skip, moment_dt=0.0 if moment_dt is None else moment_dt)
    args = prepare_1dof(n_case, omega_0, zeta, h, omega_e, dt, duration, phase, phi_v,
                        quadratic_damping, cubic_damping, phi_0, phi_dot_0, capsize_angle,
                        skip, moment, moment_dt)
    record, rows = history_rows(record, n_case)
    history, history_time = new_history(record, args["dt"], args["n_steps"])
    max_abs = np.zeros(n_case)
    capsized = np.zeros(n_case, dtype=np.bool_)
    t_cap = np.full(n_case, np.nan)
    kernel = kernels.roll_1dof_parallel if parallel else kernels.roll_1dof_serial
    kernel(args["omega_0"], args["zeta"], args["c2"], args["c3"], args["h"], args["omega_e"],
           args["phase"], args["inv_phi_v_sq"], args["phi_0"], args["phi_dot_0"],
           args["capsize_angle"], args["dt"], args["n_steps"], args["skip"], args["moment"],
           args["moment_dt"], history, rows, max_abs, capsized, t_cap)
    return RollResult(max_abs, capsized, t_cap, record, history, history_time)


def prepare_1dof(n_case: int, omega_0: ArrayLike, zeta: ArrayLike, h: ArrayLike, omega_e: ArrayLike,
                 dt: ArrayLike, duration: ArrayLike, phase: ArrayLike, phi_v: ArrayLike,
                 quadratic_damping: ArrayLike, cubic_damping: ArrayLike, phi_0: ArrayLike,
                 phi_dot_0: ArrayLike, capsize_angle: ArrayLike | None, skip: ArrayLike,
                 moment: ArrayLike | None, moment_dt: ArrayLike | None) -> dict:
    """Checked, flat per-case arrays for the 1-DOF kernel (shared with the scipy reference)."""
    out = {
        "omega_0": per_case("omega_0", omega_0, n_case, positive=True),
        "zeta": per_case("zeta", zeta, n_case),
        "h": per_case("h", h, n_case),
        "omega_e": per_case("omega_e", omega_e, n_case, nonnegative=True),
        "phase": per_case("phase", phase, n_case),
        "c2": per_case("quadratic_damping", quadratic_damping, n_case),
        "c3": per_case("cubic_damping", cubic_damping, n_case),
        "phi_0": per_case("phi_0", phi_0, n_case),
        "phi_dot_0": per_case("phi_dot_0", phi_dot_0, n_case),
        "dt": per_case("dt", dt, n_case, positive=True),
        "skip": per_case("skip", skip, n_case),
    }
    pv = per_case("phi_v", phi_v, n_case, finite=False)
    if np.any(np.isnan(pv)) or np.any(pv <= 0):
        raise InputError("must be positive (inf for linear restoring)", field="phi_v",
                         value=pv[~(pv > 0)][0])
    out["phi_v"] = pv
    out["inv_phi_v_sq"] = 1.0 / pv**2
    if capsize_angle is None:
        capsize_angle = np.minimum(pv, np.pi / 2)
    out["capsize_angle"] = per_case("capsize_angle", capsize_angle, n_case, positive=True)
    out["n_steps"] = step_counts(out["dt"], duration, n_case)
    out["moment"] = driving_series("moment", moment, n_case)
    mdt = out["dt"] if moment_dt is None else moment_dt
    out["moment_dt"] = per_case("moment_dt", mdt, n_case, positive=True)
    check_series_cover("moment", out["moment"], out["moment_dt"], out["dt"], out["n_steps"])
    return out
