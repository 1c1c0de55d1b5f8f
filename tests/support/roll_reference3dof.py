"""Reference 3-DOF heave-pitch-roll solver: scipy ``solve_ivp``, case by case, plain numpy.

The same equations as :mod:`polarguide.roll.kernels3dof` (see :mod:`polarguide.roll.threedof_run`),
written again without numba: the station sums use
:func:`polarguide.ship.sections.sections_at` (an independent numpy bilinear interpolation of
the same table), the surface is evaluated with ``numpy.cos`` / ``numpy.interp``, and the time
integration is adaptive (RK45 by default; the bilinear tables make the forces only C0,
which higher-order methods handle worse) with a terminal capsize event. The heave damping is
written as ``-b33 (z' - U th)``, ``U = params[:, P_SPEED]`` (the kernel adds ``b33 U th``).
For tests and benchmarks; slow.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from polarguide.constants import G
from polarguide.roll import kernels3dof as K
from polarguide.roll.threedof_run import ThreeDofResult, prepare_3dof
from polarguide.ship.sections import sections_at

#: Default relative and absolute tolerances of the reference integration.
RTOL = 1e-7
ATOL = 1e-9


def _surface(args, c, t):
    """Elevation at the stations at time t for case c (ramped). [m]"""
    p = args["params"][c]
    tables = args["tables"]
    ramp = p[K.P_RAMP]
    r = 1.0 if (ramp <= 0 or t >= ramp) else 0.5 * (1.0 - math.cos(math.pi * t / ramp))
    elev = args["elevation"]
    if elev.shape[0] > 0:
        sdt = p[K.P_SERIES_DT]
        n_t = elev.shape[1]
        grid = sdt * np.arange(n_t)
        x = min(t / sdt, n_t - 1.0)
        k = min(int(math.floor(x)), n_t - 2)
        wgt = (t - grid[k]) / sdt
        return r * ((1.0 - wgt) * elev[c, k] + wgt * elev[c, k + 1])
    amp = p[K.P_WAVE_AMP]
    if amp == 0.0:
        return np.zeros(tables.x_m.size)
    return r * amp * np.cos(p[K.P_WAVE_KX] * (tables.x_m - p[K.P_WAVE_X0]) - p[K.P_WAVE_WE] * t)


def loads(args, c, t, z, th, phi):
    """Hydrostatic + Froude-Krylov heave force [N], pitch [N m] and roll [N m] moments.

    Without damping; ``z, th, phi`` as in :mod:`polarguide.roll.threedof`.
    """
    p = args["params"][c]
    tables = args["tables"]
    x = tables.x_m
    w = tables.weights_m
    rho_g = p[K.P_RHO] * G
    weight = p[K.P_MASS] * G
    x_g = p[K.P_XG]
    kg = p[K.P_KG]
    h0 = p[K.P_LEVEL0] + (tables.x_ref_m - x) * p[K.P_TANTRIM0]
    lev = h0 + _surface(args, c, t) - z + (x_g - x) * th - kg * (1.0 - np.cos(phi))
    sec = sections_at(tables, phi, lev)
    area, s_xi, s_w = sec[:, 0], sec[:, 1], sec[:, 2]
    sa = np.dot(w, area)
    smith = args.get("smith")
    d3 = d5 = 0.0
    if smith is not None and smith.shape[0] > 0:
        q = smith[c] * _surface(args, c, t)
        d3 = float(np.sum(q))
        d5 = float(np.sum(q * (x - x_g)))
    f3 = rho_g * (sa - d3) - weight
    m5 = rho_g * (np.dot(w, area * (x - x_g)) - d5
                  - th * (np.dot(w, s_w) - kg * np.cos(phi) * sa))
    m4 = (-rho_g * (np.dot(w, s_xi) - kg * np.sin(phi) * sa)
          + weight * p[K.P_FSC] * np.sin(phi))
    return f3, m5, m4


def _rhs_factory(args, c):
    p = args["params"][c]
    forced = p[K.P_HEAVE_FORCED] != 0.0
    pitch_fixed = p[K.P_PITCH_FIXED] != 0.0
    amp, om = p[K.P_FORCE_AMP], p[K.P_FORCE_OMEGA]
    th_hold = p[K.P_TH0]

    def rhs(t, y):
        z, zd, th, thd, phi, phid = y
        if forced:
            z = amp * math.cos(om * t)
            zd = -amp * om * math.sin(om * t)
        if pitch_fixed:
            th, thd = th_hold, 0.0
        f3, m5, m4 = loads(args, c, t, z, th, phi)
        # heave damping on the vertical velocity relative to the water in the ship's axes
        zdd = (f3 - p[K.P_B33] * (zd - p[K.P_SPEED] * th)) / p[K.P_M33]
        thdd = (m5 - p[K.P_B55] * thd) / p[K.P_M55]
        damp = (p[K.P_B1] + p[K.P_B2] * abs(phid) + p[K.P_B3] * phid * phid) * phid
        phidd = (m4 - damp) / p[K.P_M44]
        out = np.array([zd, zdd, thd, thdd, phid, phidd])
        if forced:
            out[0] = out[1] = 0.0
        if pitch_fixed:
            out[2] = out[3] = 0.0
        return out

    return rhs


def run_3dof_reference(models, *, record=(), cases=None, method: str = "RK45",
                       rtol: float = RTOL, atol: float = ATOL, **kwargs) -> ThreeDofResult:
    """Integrate the cases of :func:`polarguide.roll.threedof.run_3dof` with ``solve_ivp``.

    Parameters
    ----------
    models, **kwargs
        As :func:`polarguide.roll.threedof.run_3dof` (same checks via ``prepare_3dof``).
    record : sequence of int
        Cases whose histories (sampled at ``k * dt``) are returned.
    cases : sequence of int, optional
        Only these cases are integrated (the others get NaN); all by default.
    method : str
        ``solve_ivp`` method.
    rtol, atol : float
        ``solve_ivp`` tolerances.

    Returns
    -------
    ThreeDofResult
        Maxima taken over the samples ``k * dt`` at or after ``skip`` (as the kernel).
    """
    args = prepare_3dof(models, **kwargs)
    n_case = args["n_case"]
    params = args["params"]
    n_steps = args["n_steps"]
    rec = np.atleast_1d(np.asarray(record, dtype=np.int64))
    n_max = int(n_steps.max())
    hist = np.full((rec.size, 3, n_max + 1), np.nan)
    maxima = np.full((n_case, 3), np.nan)
    capsized = np.zeros(n_case, dtype=bool)
    t_cap = np.full(n_case, np.nan)
    todo = range(n_case) if cases is None else [int(c) for c in cases]
    for c in todo:
        p = params[c]
        dt = p[K.P_DT]
        cap = p[K.P_CAPSIZE]
        forced = p[K.P_HEAVE_FORCED] != 0.0
        pitch_fixed = p[K.P_PITCH_FIXED] != 0.0
        y0 = np.array([p[K.P_FORCE_AMP] if forced else p[K.P_Z0], 0.0 if forced else p[K.P_ZD0],
                       p[K.P_TH0], 0.0 if pitch_fixed else p[K.P_THD0], p[K.P_PHI0],
                       p[K.P_PHID0]])
        t_end = n_steps[c] * dt
        t_eval = dt * np.arange(n_steps[c] + 1)

        def event(t, y, cap=cap):
            return abs(y[4]) - cap

        event.terminal = True
        if abs(y0[4]) > cap:
            sol_t, sol_y, tc = np.array([0.0]), y0[:, None], 0.0
        else:
            sol = solve_ivp(_rhs_factory(args, c), (0.0, t_end), y0, method=method,
                            t_eval=t_eval, events=event, rtol=rtol, atol=atol, max_step=4 * dt)
            sol_t, sol_y = sol.t, sol.y
            tc = sol.t_events[0][0] if sol.t_events[0].size else math.nan
        z = sol_y[0].copy()
        if forced:
            z = p[K.P_FORCE_AMP] * np.cos(p[K.P_FORCE_OMEGA] * sol_t)
        th = sol_y[2]
        phi = sol_y[4]
        use = sol_t >= p[K.P_SKIP]
        mr = float(np.max(np.abs(phi[use]))) if use.any() else 0.0
        if math.isfinite(tc):
            capsized[c] = True
            t_cap[c] = tc
            mr = max(mr, cap)
        maxima[c] = (mr, float(np.max(np.abs(z[use]))) if use.any() else 0.0,
                     float(np.max(np.abs(th[use]))) if use.any() else 0.0)
        hit = np.flatnonzero(rec == c)
        if hit.size:
            n = sol_t.size
            hist[hit[0], 0, :n] = z
            hist[hit[0], 1, :n] = th
            hist[hit[0], 2, :n] = phi
    time = params[rec, K.P_DT][:, None] * np.arange(n_max + 1)[None, :]
    return ThreeDofResult(max_roll=maxima[:, 0], capsized=capsized, time_to_capsize=t_cap,
                          record=rec, history=hist[:, 2], history_time=time,
                          max_heave=maxima[:, 1], max_pitch=maxima[:, 2],
                          heave_history=hist[:, 0], pitch_history=hist[:, 1])
