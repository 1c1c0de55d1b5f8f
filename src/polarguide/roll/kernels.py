"""Numba kernels of the roll models: flat arrays in, flat arrays out, no Python objects.

Everything here is compiled with ``cache=True`` and works on one row per case. The public,
validated entry points are in :mod:`polarguide.roll.mathieu`, :mod:`polarguide.roll.onedof`
and :mod:`polarguide.roll.onehalfdof`; call these kernels directly only with arrays that are
already contiguous ``float64`` / ``int64`` / ``bool`` of the documented shapes.

Parallel layer
--------------
Every batched solver exists twice, built from the same per-case integrator:

* ``*_parallel``: ``numba.prange`` over cases (``parallel=True``), for direct use;
* ``*_serial``: a plain loop, for callers that parallelise themselves (dask workers), so that the
  two layers do not oversubscribe the cores.

Cases are independent and every output element is written by exactly one iteration, so results
are bit-for-bit identical between the two versions and between runs, whatever the thread count
(tested). ``fastmath={"contract"}`` only lets LLVM fuse multiply-adds (FMA): still
deterministic, but the last bits may differ on a CPU without FMA.

Time integration
----------------
Classical fixed-step RK4 on (phi, phi_dot) (:func:`polarguide.roll.rk4.step_second_order`).
Time is computed as ``n * dt`` (never accumulated).
Driving series (moment, table parameter s) are sampled at ``k * series_dt`` and interpolated
linearly in time; the RK4 mid-step stages see the linear interpolant. When ``series_dt == dt``
(the cube's case) the samples are read directly, the mid-step value being the mean of two; a
coarser series goes through the general interpolation.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from polarguide.constants import G
from polarguide.roll.rk4 import step_fractions, step_second_order

_JIT = dict(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})

TWO_PI = 2.0 * math.pi


# ---------------------------------------------------------------------------------------------
# Floquet analysis of the damped Mathieu equation
# ---------------------------------------------------------------------------------------------


@njit(inline="always", **_JIT)
def _mathieu_acc(x, v, zeta, stiffness):
    """Acceleration of the damped Mathieu equation (``zeta``: the RK4 stages' common argument,
    ``stiffness``: 1 + h cos(r t) at the stage's time)."""
    return -2.0 * zeta * v - stiffness * x


@njit(**_JIT)
def mathieu_floquet_radius_one(frequency_ratio: float, h: float, zeta: float,
                               steps_per_cycle: int) -> float:
    """Largest |Floquet multiplier| of x'' + 2 zeta x' + (1 + h cos(r t)) x = 0 (w0 = 1).

    The monodromy matrix is the fundamental solution after one excitation period
    T = 2 pi / r, integrated with RK4. Its determinant is known exactly (Liouville:
    exp(-2 zeta T)), which is used instead of the numerical one so that an undamped,
    unexcited oscillator has multipliers exactly on the unit circle.
    """
    r = frequency_ratio
    period = TWO_PI / r
    # Resolve the fastest time scale: the stiffest restoring and the damping rate.
    fastest = max(math.sqrt(1.0 + abs(h)), 2.0 * zeta, 1.0)
    n = int(math.ceil(steps_per_cycle * max(1.0, fastest * period / TWO_PI)))
    dt = period / n
    half, sixth = step_fractions(dt)
    # Two fundamental solutions, started from the identity.
    x1, v1, x2, v2 = 1.0, 0.0, 0.0, 1.0
    c_start = 1.0 + h  # cos(0) = 1
    for k in range(n):
        t = k * dt
        c_mid = 1.0 + h * math.cos(r * (t + 0.5 * dt))
        c_end = 1.0 + h * math.cos(r * (t + dt))
        x1, v1 = step_second_order(_mathieu_acc, x1, v1, zeta, c_start, c_mid, c_end, half, dt,
                                   sixth)
        x2, v2 = step_second_order(_mathieu_acc, x2, v2, zeta, c_start, c_mid, c_end, half, dt,
                                   sixth)
        c_start = c_end
    trace = x1 + v2
    if not math.isfinite(trace):
        return math.inf
    det = math.exp(-2.0 * zeta * period)
    disc = 0.25 * trace * trace - det
    if disc <= 0.0:
        return math.sqrt(det)  # complex pair on the circle of radius sqrt(det)
    return 0.5 * abs(trace) + math.sqrt(disc)


@njit(parallel=True, **_JIT)
def mathieu_floquet_radius(frequency_ratio: np.ndarray, h: np.ndarray, zeta: np.ndarray,
                           steps_per_cycle: int, out: np.ndarray) -> None:
    """Fill ``out[k]`` with the largest |Floquet multiplier| of case k (flat float64 arrays)."""
    for k in prange(frequency_ratio.shape[0]):
        out[k] = mathieu_floquet_radius_one(frequency_ratio[k], h[k], zeta[k], steps_per_cycle)


# ---------------------------------------------------------------------------------------------
# Shared helpers
# ---------------------------------------------------------------------------------------------


@njit(inline="always", **_JIT)
def _series_at(series, row, t, inv_series_dt):
    """Linear interpolation of ``series[row]`` (samples at k * series_dt) at time t."""
    x = t * inv_series_dt
    last = series.shape[1] - 1
    i = int(x)
    if i >= last:
        i = last - 1  # t at (or a rounding error past) the last sample
    w = x - i
    return series[row, i] + w * (series[row, i + 1] - series[row, i])


@njit(inline="always", **_JIT)
def _damping_moment(p, b1, b2, b3):
    return (b1 + b2 * abs(p) + b3 * p * p) * p


# ---------------------------------------------------------------------------------------------
# 1-DOF: phi'' + 2 zeta w0 phi' + c2 phi'|phi'| + c3 phi'^3 + w0^2 (1 + h cos(we t + psi)) f(phi)
#        = m(t),   f(phi) = phi (1 - phi^2 / phi_v^2)
# ---------------------------------------------------------------------------------------------


@njit(inline="always", **_JIT)
def _after_step(phi, phi_new, t, step, t_end, skip, cap, peak, t_cap):
    """Peak |roll| after ``skip`` and capsize detection for one RK4 step (shared by the kernels).

    Returns (peak, capsized, t_cap); the capsize time is the crossing of ``cap``, interpolated
    linearly between the two steps, and the peak then includes the step past ``cap``.
    """
    a_new = abs(phi_new)
    if t_end >= skip and a_new > peak:
        peak = a_new
    if a_new > cap:
        a_old = abs(phi)
        t_cap = t + step * (cap - a_old) / (a_new - a_old) if a_new > a_old else t_end
        if a_new > peak:
            peak = a_new
        return peak, True, t_cap
    return peak, False, t_cap


@njit(inline="always", **_JIT)
def _acc_1dof(phi, p, common, node):
    """Roll acceleration; ``common = (2 zeta w0, c2, c3, 1 / phi_v^2)``, ``node = (w0^2 (1 +
    h cos(we t + psi)), m)`` at the stage's time."""
    two_zeta_w0, c2, c3, inv_phi_v_sq = common
    w0_sq_mod, m = node
    restoring = w0_sq_mod * phi * (1.0 - phi * phi * inv_phi_v_sq)
    return m - _damping_moment(p, two_zeta_w0, c2, c3) - restoring


@njit(**_JIT)
def _one_case_1dof(c, omega0, zeta, c2, c3, h, omega_e, phase, inv_phi_v_sq, phi0, dphi0,
                   capsize_angle, dt, n_steps, t_skip, moment, moment_dt, history,
                   history_row, max_abs, capsized, time_capsize):
    w0_sq = omega0[c] * omega0[c]
    two_zeta_w0 = 2.0 * zeta[c] * omega0[c]
    cc2 = c2[c]
    cc3 = c3[c]
    hh = h[c]
    we = omega_e[c]
    psi = phase[c]
    ivv = inv_phi_v_sq[c]
    step = dt[c]
    half, sixth = step_fractions(step)
    cap = capsize_angle[c]
    skip = t_skip[c]
    has_moment = moment.shape[0] > 0
    inv_mdt = 1.0 / moment_dt[c] if has_moment else 0.0
    aligned = moment_dt[c] == step  # samples at the solver step: no interpolation arithmetic
    row = history_row[c]

    phi = phi0[c]
    p = dphi0[c]
    peak = abs(phi) if skip <= 0.0 else 0.0
    if row >= 0:
        history[row, 0] = phi
    stiff_start = w0_sq * (1.0 + hh * math.cos(psi))
    m_start = _series_at(moment, c, 0.0, inv_mdt) if has_moment else 0.0
    t_cap = math.nan
    is_capsized = abs(phi) > cap
    if is_capsized:
        t_cap = 0.0
    n = 0
    while n < n_steps[c] and not is_capsized:
        t = n * step
        t_mid = t + half
        t_end = (n + 1) * step
        stiff_mid = w0_sq * (1.0 + hh * math.cos(we * t_mid + psi))
        stiff_end = w0_sq * (1.0 + hh * math.cos(we * t_end + psi))
        if not has_moment:
            m_mid = 0.0
            m_end = 0.0
        elif aligned:
            m_end = moment[c, n + 1]
            m_mid = 0.5 * (m_start + m_end)
        else:
            m_mid = _series_at(moment, c, t_mid, inv_mdt)
            m_end = _series_at(moment, c, t_end, inv_mdt)
        phi_new, p = step_second_order(_acc_1dof, phi, p, (two_zeta_w0, cc2, cc3, ivv),
                                       (stiff_start, m_start), (stiff_mid, m_mid),
                                       (stiff_end, m_end), half, step, sixth)
        n += 1
        if row >= 0:
            history[row, n] = phi_new
        peak, is_capsized, t_cap = _after_step(phi, phi_new, t, step, t_end, skip, cap, peak,
                                               t_cap)
        phi = phi_new
        stiff_start = stiff_end
        m_start = m_end
    max_abs[c] = peak
    capsized[c] = is_capsized
    time_capsize[c] = t_cap


@njit(parallel=True, **_JIT)
def roll_1dof_parallel(omega0: np.ndarray, zeta: np.ndarray, c2: np.ndarray,
                       c3: np.ndarray, h: np.ndarray, omega_e: np.ndarray, phase: np.ndarray,
                       inv_phi_v_sq: np.ndarray, phi0: np.ndarray, dphi0: np.ndarray,
                       capsize_angle: np.ndarray, dt: np.ndarray, n_steps: np.ndarray,
                       t_skip: np.ndarray, moment: np.ndarray, moment_dt: np.ndarray,
                       history: np.ndarray, history_row: np.ndarray, max_abs: np.ndarray,
                       capsized: np.ndarray, time_capsize: np.ndarray) -> None:
    """Batched 1-DOF roll, ``prange`` over cases.

    All per-case inputs are float64[n_case] except ``n_steps`` (int64[n_case]) and
    ``history_row`` (int64[n_case], -1 = not recorded). ``moment`` is float64[n_case, n_t]
    (moment over inertia [rad s-2]) or float64[0, 2] for none; ``moment_dt`` float64[n_case].
    ``history`` is float64[n_record, max(n_steps) + 1], pre-filled (NaN) by the caller.
    Outputs ``max_abs`` float64, ``capsized`` bool, ``time_capsize`` float64, all [n_case].
    """
    for c in prange(omega0.shape[0]):
        _one_case_1dof(c, omega0, zeta, c2, c3, h, omega_e, phase, inv_phi_v_sq, phi0, dphi0,
                       capsize_angle, dt, n_steps, t_skip, moment, moment_dt, history,
                       history_row, max_abs, capsized, time_capsize)


@njit(**_JIT)
def roll_1dof_serial(omega0: np.ndarray, zeta: np.ndarray, c2: np.ndarray,
                     c3: np.ndarray, h: np.ndarray, omega_e: np.ndarray, phase: np.ndarray,
                     inv_phi_v_sq: np.ndarray, phi0: np.ndarray, dphi0: np.ndarray,
                     capsize_angle: np.ndarray, dt: np.ndarray, n_steps: np.ndarray,
                     t_skip: np.ndarray, moment: np.ndarray, moment_dt: np.ndarray,
                     history: np.ndarray, history_row: np.ndarray, max_abs: np.ndarray,
                     capsized: np.ndarray, time_capsize: np.ndarray) -> None:
    """Same as :func:`roll_1dof_parallel`, one thread."""
    for c in range(omega0.shape[0]):
        _one_case_1dof(c, omega0, zeta, c2, c3, h, omega_e, phase, inv_phi_v_sq, phi0, dphi0,
                       capsize_angle, dt, n_steps, t_skip, moment, moment_dt, history,
                       history_row, max_abs, capsized, time_capsize)


# ---------------------------------------------------------------------------------------------
# KN table interpolation: cubic spline in heel (odd through 0), linear in s
# ---------------------------------------------------------------------------------------------


@njit(inline="always", **_JIT)
def _s_weights_periodic(s, n_s):
    """Node pair and weight for a crest phase s on the periodic axis j / n_s."""
    x = (s - math.floor(s)) * n_s
    j0 = int(x)
    if j0 >= n_s:  # s - floor(s) rounded up to 1
        j0 = n_s - 1
    w = x - j0
    j1 = j0 + 1
    if j1 == n_s:
        j1 = 0
    return j0, j1, w


@njit(inline="always", **_JIT)
def _s_weights_clipped(s, s_first, inv_s_step, n_s):
    """Node pair and weight for s on the uniform axis s_first + j * s_step, clipped to it."""
    x = (s - s_first) * inv_s_step
    if x <= 0.0:
        return 0, 1, 0.0
    last = n_s - 1
    if x >= last:
        return last - 1, last, 1.0
    j0 = int(x)
    return j0, j0 + 1, x - j0


@njit(inline="always", **_JIT)
def _kn_at(poly, ti, phi, inv_heel_step, s0, s1, ws):
    """KN(phi, s) [m] from per-cell heel polynomials, odd in phi, linear in s.

    ``poly[ti, i, j, :]`` holds c0..c3 of KN = c0 + c1 u + c2 u^2 + c3 u^3 on heel cell i
    (u = phi / heel_step - i) at s node j; the last cell is the linear continuation beyond the
    table (c2 = c3 = 0, u unbounded). See :func:`polarguide.roll.onehalfdof.heel_polynomials`.
    Interpolating the coefficients linearly in s equals interpolating the values.
    """
    last = poly.shape[1] - 1
    x = abs(phi) * inv_heel_step
    i = int(x) if x < last else last
    u = x - i
    c0 = poly[ti, i, s0, 0] + ws * (poly[ti, i, s1, 0] - poly[ti, i, s0, 0])
    c1 = poly[ti, i, s0, 1] + ws * (poly[ti, i, s1, 1] - poly[ti, i, s0, 1])
    c2 = poly[ti, i, s0, 2] + ws * (poly[ti, i, s1, 2] - poly[ti, i, s0, 2])
    c3 = poly[ti, i, s0, 3] + ws * (poly[ti, i, s1, 3] - poly[ti, i, s0, 3])
    val = c0 + u * (c1 + u * (c2 + u * c3))
    return val if phi >= 0.0 else -val


@njit(parallel=True, **_JIT)
def evaluate_kn_table(poly: np.ndarray, table_index: np.ndarray, heel_step: float,
                      s_first: float, s_step: float, s_periodic: bool, phi: np.ndarray,
                      s: np.ndarray, out: np.ndarray) -> None:
    """KN at points (phi[k], s[k]) of table ``table_index[k]``, with the solvers' interpolation."""
    n_s = poly.shape[2]
    inv_heel_step = 1.0 / heel_step
    inv_s_step = 1.0 / s_step
    for k in prange(phi.shape[0]):
        if s_periodic:
            j0, j1, w = _s_weights_periodic(s[k], n_s)
        else:
            j0, j1, w = _s_weights_clipped(s[k], s_first, inv_s_step, n_s)
        out[k] = _kn_at(poly, table_index[k], phi[k], inv_heel_step, j0, j1, w)


# ---------------------------------------------------------------------------------------------
# 1.5-DOF: I phi'' + b1 phi' + b2 phi'|phi'| + b3 phi'^3 + m g (KN(phi, s(t)) - KG sin phi) = M(t)
# ---------------------------------------------------------------------------------------------


@njit(inline="always", **_JIT)
def _acc_15dof(phi, p, common, node):
    """Roll acceleration; ``common = (poly, table, 1 / heel_step, m g, KG, b1, b2, b3,
    1 / inertia)``, ``node = (s node pair and weight, moment)`` at the stage's time."""
    poly, ti, inv_heel_step, weight, kg, b1, b2, b3, inv_inertia = common
    s0, s1, ws, moment = node
    gz = _kn_at(poly, ti, phi, inv_heel_step, s0, s1, ws) - kg * math.sin(phi)
    return (moment - _damping_moment(p, b1, b2, b3) - weight * gz) * inv_inertia


@njit(inline="always", **_JIT)
def _s_weights(s_periodic, s_value, n_s, s_first, inv_s_step):
    if s_periodic:
        return _s_weights_periodic(s_value, n_s)
    return _s_weights_clipped(s_value, s_first, inv_s_step, n_s)


@njit(**_JIT)
def _one_case_15dof(c, poly, heel_step, s_first, s_step, s_periodic, table_index,
                    inertia, mass, kg_eff, b1, b2, b3, phi0, dphi0, capsize_angle, dt, n_steps,
                    t_skip, s_start, s_rate, s_series, moment, series_dt, history, history_row,
                    max_abs, capsized, time_capsize):
    n_s = poly.shape[2]
    inv_heel_step = 1.0 / heel_step
    inv_s_step = 1.0 / s_step
    ti = table_index[c]
    inv_i = 1.0 / inertia[c]
    weight = mass[c] * G
    kg = kg_eff[c]
    cb1 = b1[c]
    cb2 = b2[c]
    cb3 = b3[c]
    step = dt[c]
    half, sixth = step_fractions(step)
    cap = capsize_angle[c]
    skip = t_skip[c]
    has_series = s_series.shape[0] > 0
    has_moment = moment.shape[0] > 0
    inv_sdt = 1.0 / series_dt[c] if (has_series or has_moment) else 0.0
    # series sampled at the solver step: read samples directly (mid-step = mean of two)
    aligned = series_dt[c] == step
    sa = s_start[c]
    sr = s_rate[c]
    row = history_row[c]

    phi = phi0[c]
    p = dphi0[c]
    peak = abs(phi) if skip <= 0.0 else 0.0
    if row >= 0:
        history[row, 0] = phi
    # driving at the start of the step; reused from the previous step's end
    sv = _series_at(s_series, c, 0.0, inv_sdt) if has_series else sa
    j0s, j1s, ws_s = _s_weights(s_periodic, sv, n_s, s_first, inv_s_step)
    m_start = _series_at(moment, c, 0.0, inv_sdt) if has_moment else 0.0
    t_cap = math.nan
    is_capsized = abs(phi) > cap
    if is_capsized:
        t_cap = 0.0
    n = 0
    while n < n_steps[c] and not is_capsized:
        t = n * step
        t_mid = t + half
        t_end = (n + 1) * step
        if not has_series:
            sv_mid = sa + sr * t_mid
            sv_end = sa + sr * t_end
        elif aligned:
            sv_end = s_series[c, n + 1]
            sv_mid = 0.5 * (sv + sv_end)
        else:
            sv_mid = _series_at(s_series, c, t_mid, inv_sdt)
            sv_end = _series_at(s_series, c, t_end, inv_sdt)
        j0m, j1m, ws_m = _s_weights(s_periodic, sv_mid, n_s, s_first, inv_s_step)
        j0e, j1e, ws_e = _s_weights(s_periodic, sv_end, n_s, s_first, inv_s_step)
        if not has_moment:
            m_mid = 0.0
            m_end = 0.0
        elif aligned:
            m_end = moment[c, n + 1]
            m_mid = 0.5 * (m_start + m_end)
        else:
            m_mid = _series_at(moment, c, t_mid, inv_sdt)
            m_end = _series_at(moment, c, t_end, inv_sdt)
        phi_new, p = step_second_order(_acc_15dof, phi, p,
                                       (poly, ti, inv_heel_step, weight, kg, cb1, cb2, cb3,
                                        inv_i),
                                       (j0s, j1s, ws_s, m_start), (j0m, j1m, ws_m, m_mid),
                                       (j0e, j1e, ws_e, m_end), half, step, sixth)
        n += 1
        if row >= 0:
            history[row, n] = phi_new
        peak, is_capsized, t_cap = _after_step(phi, phi_new, t, step, t_end, skip, cap, peak,
                                               t_cap)
        phi = phi_new
        sv = sv_end
        j0s, j1s, ws_s = j0e, j1e, ws_e
        m_start = m_end
    max_abs[c] = peak
    capsized[c] = is_capsized
    time_capsize[c] = t_cap


@njit(parallel=True, **_JIT)
def roll_15dof_parallel(poly: np.ndarray, heel_step: float, s_first: float, s_step: float,
                        s_periodic: bool, table_index: np.ndarray, inertia: np.ndarray,
                        mass: np.ndarray, kg_eff: np.ndarray, b1: np.ndarray, b2: np.ndarray,
                        b3: np.ndarray, phi0: np.ndarray, dphi0: np.ndarray,
                        capsize_angle: np.ndarray, dt: np.ndarray, n_steps: np.ndarray,
                        t_skip: np.ndarray, s_start: np.ndarray, s_rate: np.ndarray,
                        s_series: np.ndarray, moment: np.ndarray, series_dt: np.ndarray,
                        history: np.ndarray, history_row: np.ndarray, max_abs: np.ndarray,
                        capsized: np.ndarray, time_capsize: np.ndarray) -> None:
    """Batched 1.5-DOF roll with a KN table, ``prange`` over cases.

    ``poly`` float64[n_tables, n_heel, n_s, 4]: per heel cell (step ``heel_step``) and s node
    (``s_first + j * s_step``, or j / n_s when ``s_periodic``) the cubic coefficients of KN [m]
    (see :func:`_kn_at`).
    Per case (float64[n_case] unless said): table_index int64, inertia [kg m2], mass [kg],
    kg_eff [m], b1 [N m s], b2 [N m s2], b3 [N m s3], phi0 [rad], dphi0 [rad s-1],
    capsize_angle [rad], dt [s], n_steps int64, t_skip [s], s_start and s_rate [1, 1/s]
    (used when ``s_series`` has no rows), series_dt [s], history_row int64 (-1 = none).
    ``s_series`` float64[n_case, n_t] or [0, 2]; ``moment`` [N m] float64[n_case, n_t] or [0, 2].
    """
    for c in prange(inertia.shape[0]):
        _one_case_15dof(c, poly, heel_step, s_first, s_step, s_periodic, table_index,
                        inertia, mass, kg_eff, b1, b2, b3, phi0, dphi0, capsize_angle, dt,
                        n_steps, t_skip, s_start, s_rate, s_series, moment, series_dt, history,
                        history_row, max_abs, capsized, time_capsize)


@njit(**_JIT)
def roll_15dof_serial(poly: np.ndarray, heel_step: float, s_first: float, s_step: float,
                      s_periodic: bool, table_index: np.ndarray, inertia: np.ndarray,
                      mass: np.ndarray, kg_eff: np.ndarray, b1: np.ndarray, b2: np.ndarray,
                      b3: np.ndarray, phi0: np.ndarray, dphi0: np.ndarray,
                      capsize_angle: np.ndarray, dt: np.ndarray, n_steps: np.ndarray,
                      t_skip: np.ndarray, s_start: np.ndarray, s_rate: np.ndarray,
                      s_series: np.ndarray, moment: np.ndarray, series_dt: np.ndarray,
                      history: np.ndarray, history_row: np.ndarray, max_abs: np.ndarray,
                      capsized: np.ndarray, time_capsize: np.ndarray) -> None:
    """Same as :func:`roll_15dof_parallel`, one thread."""
    for c in range(inertia.shape[0]):
        _one_case_15dof(c, poly, heel_step, s_first, s_step, s_periodic, table_index,
                        inertia, mass, kg_eff, b1, b2, b3, phi0, dphi0, capsize_angle, dt,
                        n_steps, t_skip, s_start, s_rate, s_series, moment, series_dt, history,
                        history_row, max_abs, capsized, time_capsize)

