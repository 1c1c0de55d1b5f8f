"""Reference solutions of the 1-DOF and 1.5-DOF roll equations with scipy, case by case.

An independent implementation of the same equations as :mod:`polarguide.roll.kernels`, for
tests and benchmarks: adaptive :func:`scipy.integrate.solve_ivp` (DOP853, tight tolerances) per
case, the driving series interpolated linearly (:func:`sampled_series`), and the KN table
interpolated by :func:`kn_point`, a plain-Python version of the same cubic spline in heel
(Hermite basis on slopes that :func:`node_slopes` solves for in its own way); it shares no
code with the kernel.

The right-hand side is only piecewise smooth (linear interpolation in time and in s), and an
adaptive solver stepping across kinks wastes most of its steps on rejections, so each case is
integrated piece by piece between the kinks: series samples and the times at which s crosses a
table node (known in advance: s is linear between samples, or linear in time for regular
waves). Capsize is a terminal event of solve_ivp, so its time is exact rather than
interpolated between steps.

Only argument checking (:func:`polarguide.roll.onedof.prepare_1dof`,
:func:`polarguide.roll.onehalfdof.prepare_15dof`) is shared with the fast solvers.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from polarguide.constants import G
from polarguide.roll.common import RollResult, case_count, history_rows, new_history
from polarguide.roll.onedof import prepare_1dof
from polarguide.roll.onehalfdof import prepare_15dof

RTOL = 1e-10
ATOL = 1e-12

#: Largest solver step of the 1.5-DOF reference, under 1/20 of any ship roll period (> 10 s). [s]
MAX_STEP_15DOF = 0.5


def node_slopes(table: np.ndarray) -> np.ndarray:
    """dKN per heel step at each node of a table [n_heel, n_s]: C2 cubic spline slopes.

    Solved here in the second-derivative ("moment") form, M(j-1) + 4 M(j) + M(j+1) =
    6 (K(j+1) - 2 K(j) + K(j-1)) on unit node spacing, with M(0) = 0 (odd in heel) and the
    not-a-knot condition M(n-1) - 2 M(n-2) + M(n-3) = 0 at the top, as one dense solve. [m]
    """
    n = table.shape[0]
    a = np.zeros((n, n))
    rhs = np.zeros_like(table)
    a[0, 0] = 1.0
    for j in range(1, n - 1):
        a[j, j - 1:j + 2] = (1.0, 4.0, 1.0)
        rhs[j] = 6.0 * (table[j + 1] - 2.0 * table[j] + table[j - 1])
    a[n - 1, n - 3:] = (1.0, -2.0, 1.0)
    m = np.linalg.solve(a, rhs)
    slopes = np.empty_like(table)
    slopes[:-1] = table[1:] - table[:-1] - (2.0 * m[:-1] + m[1:]) / 6.0
    slopes[-1] = table[-1] - table[-2] + (m[-2] + 2.0 * m[-1]) / 6.0
    return slopes


def kn_point(values, slopes, heel_step, s_first, s_step, periodic, phi, s):
    """KN(phi, s) at one point from node values and slopes (nested lists [n_heel][n_s]).

    Cubic Hermite interpolation in heel written with the four Hermite basis polynomials, odd
    in phi; linear in s; beyond the last heel node, linear with the end slope. [m]
    """
    n_heel = len(values)
    n_s = len(values[0])
    if periodic:
        xs = (s % 1.0) * n_s
        j0 = min(int(xs), n_s - 1)
        ws = xs - j0
        j1 = (j0 + 1) % n_s
    else:
        xs = min(max((s - s_first) / s_step, 0.0), n_s - 1.0)
        j0 = min(int(xs), n_s - 2)
        ws = xs - j0
        j1 = j0 + 1
    vs = 1.0 - ws
    xh = abs(phi) / heel_step
    if xh >= n_heel - 1:
        last = n_heel - 1
        k_end = vs * values[last][j0] + ws * values[last][j1]
        m_end = vs * slopes[last][j0] + ws * slopes[last][j1]
        value = k_end + m_end * (xh - last)
    else:
        i = int(xh)
        u = xh - i
        k0 = vs * values[i][j0] + ws * values[i][j1]
        k1 = vs * values[i + 1][j0] + ws * values[i + 1][j1]
        m0 = vs * slopes[i][j0] + ws * slopes[i][j1]
        m1 = vs * slopes[i + 1][j0] + ws * slopes[i + 1][j1]
        h00 = (1.0 + 2.0 * u) * (1.0 - u) ** 2
        h10 = u * (1.0 - u) ** 2
        h01 = u * u * (3.0 - 2.0 * u)
        h11 = u * u * (u - 1.0)
        value = h00 * k0 + h10 * m0 + h01 * k1 + h11 * m1
    return value if phi >= 0.0 else -value


def kn_interpolate(table, heel_step, s_first, s_step, periodic, phi, s):
    """KN(phi, s) from a table [n_heel, n_s] at arrays of points, by :func:`kn_point`.

    Parameters
    ----------
    table : numpy.ndarray
        KN on heel ``j * heel_step`` x s nodes. [m]
    heel_step : float
        [rad]
    s_first, s_step : float
        s nodes ``s_first + j * s_step`` (ignored with ``periodic``: nodes ``j / n_s``).
    periodic : bool
        s is a crest phase with period 1; otherwise it is clipped to the axis.
    phi, s : array_like
        Points, broadcast together. [rad], [unit of s]

    Returns
    -------
    numpy.ndarray
        KN at the points. [m]
    """
    table = np.asarray(table, dtype=np.float64)
    values, slopes = table.tolist(), node_slopes(table).tolist()
    phi, s = np.broadcast_arrays(np.asarray(phi, dtype=np.float64),
                                 np.asarray(s, dtype=np.float64))
    out = [kn_point(values, slopes, heel_step, s_first, s_step, periodic, float(p), float(q))
           for p, q in zip(phi.ravel(), s.ravel())]
    return np.array(out, dtype=np.float64).reshape(phi.shape)


def sampled_series(values, dt: float):
    """The linear interpolant of a series sampled at k * dt, as a scalar function of t.

    Pure Python on a list (numpy.interp costs microseconds per scalar call, and solve_ivp makes
    millions of them). Beyond the last sample it extends the last segment.
    """
    v = [float(x) for x in values]
    last = len(v) - 2
    inv_dt = 1.0 / dt

    def at(t):
        x = t * inv_dt
        i = min(int(x), last)
        return v[i] + (x - i) * (v[i + 1] - v[i])
    return at


def _grid(dt: float, n_steps: int) -> np.ndarray:
    return np.arange(n_steps + 1) * dt


def _solve(rhs, y0, t_grid, capsize_angle, max_step, method, rtol, atol, breakpoints=()):
    """Integrate one case; roll on the output grid and the capsize time (or NaN).

    The right-hand side is only piecewise smooth: linear interpolation puts a kink at every
    series sample and every s-node crossing. An adaptive solver stepping across kinks wastes
    most of its steps on rejections, so the run restarts at each of ``breakpoints`` and every
    piece is smooth.
    """
    def capsize(t, y):
        return abs(y[0]) - capsize_angle
    capsize.terminal = True
    capsize.direction = 1.0
    if abs(y0[0]) > capsize_angle:
        return np.array([y0[0]]), 0.0
    t_end = t_grid[-1]
    tol = 1e-9 * (t_grid[1] - t_grid[0])
    bps = np.asarray(breakpoints, dtype=np.float64)
    bps = np.unique(np.concatenate([bps[(bps > tol) & (bps < t_end - tol)], [t_end]]))
    phi_out = [np.array([y0[0]])]
    y = np.asarray(y0, dtype=np.float64)
    t0 = 0.0
    g = 1  # next grid index to fill
    for t1 in bps:
        g1 = int(np.searchsorted(t_grid, t1 + tol, side="right"))
        inner = t_grid[g:g1]
        on_end = inner.size > 0 and abs(inner[-1] - t1) <= tol
        t_eval = inner if on_end else np.append(inner, t1)
        sol = solve_ivp(rhs, (t0, t1), y, method=method, t_eval=t_eval, events=capsize,
                        rtol=rtol, atol=atol, max_step=max_step,
                        first_step=min(t1 - t0, max_step))
        if sol.status < 0:
            raise RuntimeError(f"solve_ivp failed at t = {t0:.6g} s: {sol.message}")
        if sol.status == 1:  # capsized inside this piece (sol.y is a list if no t_eval hit)
            n_kept = int(np.searchsorted(inner, sol.t_events[0][0], side="right"))
            if n_kept:
                phi_out.append(np.asarray(sol.y)[0, :n_kept])
            return np.concatenate(phi_out), float(sol.t_events[0][0])
        phi_out.append(sol.y[0, :inner.size])
        y = sol.y[:, -1]
        t0 = t1
        g = g1
    return np.concatenate(phi_out), math.nan


def _series_node_crossings(values, dt, nodes):
    """Times at which the linear interpolant of ``values`` (samples at k dt) crosses a node."""
    v = np.asarray(values, dtype=np.float64)
    times = []
    for node in nodes:
        d = v - node
        k = np.flatnonzero(d[:-1] * d[1:] < 0)  # strict sign change inside segment k
        times.append((k + d[k] / (d[k] - d[k + 1])) * dt)
    return np.concatenate(times) if times else np.empty(0)


def _node_crossings(s0, rate, n_s, t_end):
    """Times at which s0 + rate t crosses the periodic nodes j / n_s, for 0 < t < t_end."""
    if rate == 0:
        return np.empty(0)
    x0 = s0 * n_s
    x1 = (s0 + rate * t_end) * n_s
    j = np.arange(math.ceil(min(x0, x1)), math.floor(max(x0, x1)) + 1)
    return (j / n_s - s0) / rate


def _collect(results, skip, capsize_angle, dt, n_steps, record, rows):
    n_case = len(results)
    history, history_time = new_history(record, dt, n_steps)
    max_roll = np.zeros(n_case)
    t_cap = np.array([r[1] for r in results])
    for c, (phi, tc) in enumerate(results):
        t = np.arange(phi.size) * dt[c]
        counted = np.abs(phi[t >= skip[c]])
        max_roll[c] = counted.max() if counted.size else 0.0
        if np.isfinite(tc):
            max_roll[c] = max(max_roll[c], capsize_angle[c])
        if rows[c] >= 0:
            history[rows[c], :phi.size] = phi
    return RollResult(max_roll, np.isfinite(t_cap), t_cap, record, history, history_time)


def reference_1dof(omega_0, zeta, h, omega_e, *, dt, duration, phase=0.0, phi_v=np.inf,
                   quadratic_damping=0.0, cubic_damping=0.0, phi_0=np.radians(5.0),
                   phi_dot_0=0.0, capsize_angle=None, skip=0.0, moment=None, moment_dt=None,
                   record=(), method="DOP853", rtol=RTOL, atol=ATOL) -> RollResult:
    """scipy solution of the 1-DOF model of :func:`polarguide.roll.simulate_1dof`.

    Same parameters and result as :func:`~polarguide.roll.simulate_1dof` (``dt`` only sets the
    output grid t = k dt on which ``max_roll`` and the histories are taken), plus the
    solve_ivp ``method``, ``rtol`` and ``atol``. For a capsized case ``max_roll`` is
    max(grid values before the crossing, capsize angle).
    """
    n_case = case_count(omega_0=omega_0, zeta=zeta, h=h, omega_e=omega_e, dt=dt,
                        duration=duration, phase=phase, phi_v=phi_v,
                        quadratic_damping=quadratic_damping, cubic_damping=cubic_damping,
                        phi_0=phi_0, phi_dot_0=phi_dot_0,
                        capsize_angle=0.0 if capsize_angle is None else capsize_angle,
                        skip=skip, moment_dt=0.0 if moment_dt is None else moment_dt)
    a = prepare_1dof(n_case, omega_0, zeta, h, omega_e, dt, duration, phase, phi_v,
                     quadratic_damping, cubic_damping, phi_0, phi_dot_0, capsize_angle, skip,
                     moment, moment_dt)
    record, rows = history_rows(record, n_case)
    has_moment = a["moment"].shape[0] > 0
    results = []
    for c in range(n_case):
        w0_sq = float(a["omega_0"][c]) ** 2
        two_zeta_w0 = 2.0 * float(a["zeta"][c]) * float(a["omega_0"][c])
        c2, c3, hh, we, psi = (float(a[k][c]) for k in ("c2", "c3", "h", "omega_e", "phase"))
        inv_pv_sq = 1.0 / float(a["phi_v"][c]) ** 2
        m_times = np.arange(a["moment"].shape[1]) * a["moment_dt"][c]
        moment_at = sampled_series(a["moment"][c], a["moment_dt"][c]) if has_moment else None

        def rhs(t, y, w0_sq=w0_sq, two_zeta_w0=two_zeta_w0, c2=c2, c3=c3, hh=hh, we=we,
                psi=psi, inv_pv_sq=inv_pv_sq, moment_at=moment_at):
            phi, p = y.tolist()
            m = moment_at(t) if has_moment else 0.0
            damping = two_zeta_w0 * p + c2 * p * abs(p) + c3 * p**3
            restoring = w0_sq * (1.0 + hh * math.cos(we * t + psi)) * phi * (
                1.0 - phi * phi * inv_pv_sq)
            return [p, m - damping - restoring]

        periods = [2 * math.pi / a["omega_0"][c]] + ([2 * math.pi / we] if we > 0 else [])
        max_step = min(periods) / 20.0
        if has_moment:
            max_step = min(max_step, a["moment_dt"][c])
        t_grid = _grid(a["dt"][c], a["n_steps"][c])
        breakpoints = m_times if has_moment else ()
        results.append(_solve(rhs, [a["phi_0"][c], a["phi_dot_0"][c]], t_grid,
                              a["capsize_angle"][c], max_step, method, rtol, atol, breakpoints))
    return _collect(results, a["skip"], a["capsize_angle"], a["dt"], a["n_steps"], record, rows)


def reference_15dof(kn_table, heel_axis, s_axis, *, inertia, mass, kg_eff, capsize_angle, dt,
                    duration, table_index=0, b1=0.0, b2=0.0, b3=0.0, phi_0=np.radians(5.0),
                    phi_dot_0=0.0, skip=0.0, crest_phase_0=0.0, crest_phase_rate=None,
                    s_series=None, moment=None, series_dt=None, record=(), method="DOP853",
                    rtol=RTOL, atol=ATOL) -> RollResult:
    """scipy solution of the 1.5-DOF model of :func:`polarguide.roll.simulate_15dof`.

    Same parameters and result as :func:`~polarguide.roll.simulate_15dof`, plus the solve_ivp
    ``method``, ``rtol`` and ``atol``; see :func:`reference_1dof` for ``dt`` and capsized cases.
    """
    a = prepare_15dof(kn_table, heel_axis, s_axis, inertia, mass, kg_eff, capsize_angle, dt,
                      duration, table_index, b1, b2, b3, phi_0, phi_dot_0, skip, crest_phase_0,
                      crest_phase_rate, s_series, moment, series_dt)
    n_case = a["n_case"]
    record, rows = history_rows(record, n_case)
    has_series = a["s_series"].shape[0] > 0
    has_moment = a["moment"].shape[0] > 0
    heel_step, s_first, s_step, periodic = (a[k] for k in ("heel_step", "s_first", "s_step",
                                                          "periodic"))
    results = []
    for c in range(n_case):
        table = a["table"][a["table_index"][c]]
        values, slopes = table.tolist(), node_slopes(table).tolist()
        s_times = np.arange(a["s_series"].shape[1]) * a["series_dt"][c]
        m_times = np.arange(a["moment"].shape[1]) * a["series_dt"][c]
        s_at = sampled_series(a["s_series"][c], a["series_dt"][c]) if has_series else None
        m_at = sampled_series(a["moment"][c], a["series_dt"][c]) if has_moment else None
        s0, rate = float(a["crest_phase_0"][c]), float(a["crest_phase_rate"][c])
        weight = float(a["mass"][c]) * G
        kg, b1c, b2c, b3c, inertia_c = (float(a[k][c]) for k in ("kg_eff", "b1", "b2", "b3",
                                                                  "inertia"))

        def rhs(t, y, values=values, slopes=slopes, s_at=s_at, m_at=m_at, s0=s0, rate=rate,
                weight=weight, kg=kg, b1c=b1c, b2c=b2c, b3c=b3c, inertia_c=inertia_c):
            phi, p = y.tolist()
            s = s_at(t) if has_series else s0 + rate * t
            kn = kn_point(values, slopes, heel_step, s_first, s_step, periodic, phi, s)
            m = m_at(t) if has_moment else 0.0
            damping = b1c * p + b2c * p * abs(p) + b3c * p**3
            return [p, (m - damping - weight * (kn - kg * math.sin(phi))) / inertia_c]

        t_grid = _grid(a["dt"][c], a["n_steps"][c])
        breakpoints = [m_times] if has_moment else []
        if has_series:
            # kinks: every sample, and every crossing of a table node (linear in s)
            breakpoints.append(s_times)
            s_nodes = s_first + s_step * np.arange(a["table"].shape[2])
            breakpoints.append(_series_node_crossings(a["s_series"][c], a["series_dt"][c],
                                                      s_nodes))
        else:
            breakpoints.append(_node_crossings(s0, rate, a["table"].shape[2], t_grid[-1]))
        max_step = MAX_STEP_15DOF
        results.append(_solve(rhs, [a["phi_0"][c], a["phi_dot_0"][c]], t_grid,
                              a["capsize_angle"][c], max_step, method, rtol, atol,
                              np.concatenate(breakpoints)))
    return _collect(results, a["skip"], a["capsize_angle"], a["dt"], a["n_steps"], record, rows)
