"""Numba kernel of the 3-DOF heave-pitch-roll model: flat arrays in, flat arrays out.

The validated entry point is :func:`polarguide.roll.threedof.run_3dof`; call the kernels here
directly only with arrays already shaped and typed as documented (contiguous float64 / int64 /
bool). Compiled with ``cache=True``; one case per row of ``params``.

Equations (per case; SI; see :mod:`polarguide.roll.threedof` for the derivation)::

    (m + A33) z''  = rho g sum_s w_s A_s - m g                          - b33 (z' - U th)
    (I55 + A55) th'' = rho g sum_s w_s [A_s (x_s - x_G) - th (S_w,s - A_s KG cos phi)] - b55 th'
    (I44 + A44) phi'' = -rho g sum_s w_s (S_xi,s - A_s KG sin phi) + m g FSC sin phi
                        - (b1 + b2 |phi'| + b3 phi'^2) phi'

with the local water level above the keel point of station s::

    lev_s = h0_s + zeta_s(t) - z + (x_G - x_s) th - KG (1 - cos phi),
    h0_s  = level0 + (x_ref - x_s) tan_trim0

``z`` heave of G (up positive), ``th`` pitch increment (by the stern / bow up positive), ``phi``
heel (starboard down positive). ``A_s, S_xi,s, S_w,s`` are interpolated bilinearly in
(|phi|, lev_s) from the precomputed sectional table (odd symmetry in heel for ``S_xi``).
``U = P_SPEED``: the heave damping acts on the vertical velocity relative to the water in the
ship's axes, ``z' - U th`` (0 leaves the force bit-for-bit that of ``- b33 z'``).

Parallel layer
--------------
:func:`run_3dof_parallel` uses ``numba.prange`` over cases, :func:`run_3dof_serial` a plain loop
(for callers that parallelise themselves, e.g. dask workers). Cases are independent, every output
element is written by one iteration, so results are identical between the two and between runs.

Time integration
----------------
Classical fixed-step RK4 on the pairs (z, z'), (th, th'), (phi, phi') with the stage and
combination of :mod:`polarguide.roll.rk4`; time is ``n * dt`` (never accumulated).
A prescribed heave (forced-heave experiment) replaces ``z, z'`` by ``A cos(W t), -A W sin(W t)``
at every stage; a fixed pitch keeps ``th = th0, th' = 0``. An elevation series is sampled at
``k * series_dt`` and interpolated linearly in time; a regular wave is evaluated exactly at every
stage via ``cos(kx (x_s - x0) - we t) = cos(a_s) cos(we t) + sin(a_s) sin(we t)``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from polarguide.constants import G
from polarguide.roll.rk4 import combine_pair, stage_pair, step_fractions

_JIT = dict(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})

# --- columns of the per-case parameter matrix ``params`` (float64[n_case, N_PARAM]) ----------
P_RHO = 0          #: water density [kg m-3]
P_MASS = 1         #: ship mass (= rho * table volume at rest) [kg]
P_XG = 2           #: LCG from the AP [m]
P_KG = 3           #: KG, solid [m]
P_FSC = 4          #: free-surface correction (virtual rise of G) [m]
P_LEVEL0 = 5       #: rest water level above the keel at x_ref [m]
P_TANTRIM0 = 6     #: rest trim slope, by the stern positive [-]
P_M33 = 7          #: m + A33 [kg]
P_M55 = 8          #: I55 + A55 [kg m2]
P_M44 = 9          #: I44 + A44 [kg m2]
P_B33 = 10         #: linear heave damping [N s m-1]
P_B55 = 11         #: linear pitch damping [N m s]
P_B1 = 12          #: linear roll damping [N m s]
P_B2 = 13          #: quadratic roll damping [N m s2]
P_B3 = 14          #: cubic roll damping [N m s3]
P_WAVE_AMP = 15    #: regular wave amplitude [m] (0 with an elevation series)
P_WAVE_KX = 16     #: wave number along the hull, k cos(mu) [rad m-1]
P_WAVE_WE = 17     #: signed encounter frequency [rad s-1]
P_WAVE_X0 = 18     #: crest position at t = 0, from the AP [m]
P_RAMP = 19        #: wave ramp-up time (0 = none) [s]
P_HEAVE_FORCED = 20  #: 1.0 = heave prescribed as A cos(W t), 0.0 = free
P_FORCE_AMP = 21   #: prescribed heave amplitude A [m]
P_FORCE_OMEGA = 22  #: prescribed heave frequency W [rad s-1]
P_PITCH_FIXED = 23  #: 1.0 = pitch held at th0, 0.0 = free
P_Z0 = 24          #: initial heave [m]
P_ZD0 = 25         #: initial heave rate [m s-1]
P_TH0 = 26         #: initial pitch increment [rad]
P_THD0 = 27        #: initial pitch rate [rad s-1]
P_PHI0 = 28        #: initial heel [rad]
P_PHID0 = 29       #: initial roll rate [rad s-1]
P_DT = 30          #: time step [s]
P_SKIP = 31        #: transient excluded from the maxima [s]
P_CAPSIZE = 32     #: |roll| that ends the run as a capsize [rad]
P_SERIES_DT = 33   #: sample interval of the elevation series [s]
P_SPEED = 34       #: forward speed U of the heave-damping term b33 U th (0 = none) [m s-1]
N_PARAM = 35

#: Output columns of ``maxima`` (float64[n_case, N_MAX]).
MAX_ROLL, MAX_HEAVE, MAX_PITCH = 0, 1, 2
N_MAX = 3


@njit(inline="always", **_JIT)
def _ramp(t, t_ramp):
    if t_ramp <= 0.0 or t >= t_ramp:
        return 1.0
    return 0.5 * (1.0 - math.cos(math.pi * t / t_ramp))


@njit(**_JIT)
def _fill_zeta(zeta, t, c, amp, we, ca, sa, t_ramp, elevation, inv_sdt):
    """Surface elevation at every station at time t (regular wave or series), ramped."""
    r = _ramp(t, t_ramp)
    n_st = zeta.shape[0]
    if elevation.shape[0] > 0:
        x = t * inv_sdt
        last = elevation.shape[1] - 1
        k = int(x)
        if k >= last:
            k = last - 1
        wgt = x - k
        for s in range(n_st):
            e0 = elevation[c, k, s]
            zeta[s] = r * (e0 + wgt * (elevation[c, k + 1, s] - e0))
    elif amp != 0.0:
        a = r * amp
        cw = math.cos(we * t)
        sw = math.sin(we * t)
        for s in range(n_st):
            zeta[s] = a * (ca[s] * cw + sa[s] * sw)
    else:
        for s in range(n_st):
            zeta[s] = 0.0


@njit(**_JIT)
def _sums(table, x_st, w_st, h0, zeta, z, th, phi, cphi, x_g, kg, inv_heel_step, lev_first,
          inv_lev_step):
    """Weighted station sums: sum w A, sum w A (x - x_G), sum w S_xi (signed), sum w S_w."""
    n_st = table.shape[0]
    n_heel = table.shape[1]
    n_lev = table.shape[2]
    xh = abs(phi) * inv_heel_step
    i = int(xh)
    if i >= n_heel - 1:
        i = n_heel - 2
        u = 1.0
    else:
        u = xh - i
    sgn = 1.0 if phi >= 0.0 else -1.0
    drop = kg * (1.0 - cphi)
    base = -z - drop
    sa = 0.0
    sax = 0.0
    sxi = 0.0
    sw = 0.0
    for s in range(n_st):
        dx = x_g - x_st[s]
        lev = h0[s] + zeta[s] + base + dx * th
        y = (lev - lev_first) * inv_lev_step
        if y <= 0.0:
            j = 0
            v = 0.0
        elif y >= n_lev - 1:
            j = n_lev - 2
            v = 1.0
        else:
            j = int(y)
            v = y - j
        # four corners, three quantities each: (area, S_xi, S_w)
        a00 = table[s, i, j, 0]
        a01 = table[s, i, j + 1, 0]
        a10 = table[s, i + 1, j, 0]
        a11 = table[s, i + 1, j + 1, 0]
        x00 = table[s, i, j, 1]
        x01 = table[s, i, j + 1, 1]
        x10 = table[s, i + 1, j, 1]
        x11 = table[s, i + 1, j + 1, 1]
        w00 = table[s, i, j, 2]
        w01 = table[s, i, j + 1, 2]
        w10 = table[s, i + 1, j, 2]
        w11 = table[s, i + 1, j + 1, 2]
        a0 = a00 + v * (a01 - a00)
        a1 = a10 + v * (a11 - a10)
        area = a0 + u * (a1 - a0)
        q0 = x00 + v * (x01 - x00)
        q1 = x10 + v * (x11 - x10)
        sxi_s = q0 + u * (q1 - q0)
        r0 = w00 + v * (w01 - w00)
        r1 = w10 + v * (w11 - w10)
        sw_s = r0 + u * (r1 - r0)
        ws = w_st[s]
        wa = ws * area
        sa += wa
        sax -= wa * dx
        sxi += ws * sxi_s
        sw += ws * sw_s
    return sa, sax, sgn * sxi, sw


@njit(**_JIT)
def _accel(table, x_st, w_st, h0, zeta, z, zd, th, thd, phi, phid, x_g, kg, fsc, rho_g,
           weight, inv_m33, inv_m55, inv_m44, b33, b55, b1, b2, b3, inv_heel_step, lev_first,
           inv_lev_step, d3, d5, b33u):
    """Accelerations (z'', th'', phi'') of the state at one stage.

    ``d3, d5``: the Smith correction sums ``sum c_s zeta_s`` [m2] and
    ``sum c_s zeta_s (x_s - x_G)`` [m3] (0 without it), taken off the heave force and pitch
    moment. ``b33u = b33 U``: the forward-speed term ``+ b33 U th`` of the heave damping.
    """
    cphi = math.cos(phi)
    sphi = math.sin(phi)
    sa, sax, sxi, sw = _sums(table, x_st, w_st, h0, zeta, z, th, phi, cphi, x_g, kg,
                             inv_heel_step, lev_first, inv_lev_step)
    f3 = rho_g * (sa - d3) - weight - b33 * zd
    if b33u != 0.0:
        f3 += b33u * th
    m5 = rho_g * (sax - d5 - th * (sw - kg * cphi * sa)) - b55 * thd
    m4 = (-rho_g * (sxi - kg * sphi * sa) + weight * fsc * sphi
          - (b1 + b2 * abs(phid) + b3 * phid * phid) * phid)
    return f3 * inv_m33, m5 * inv_m55, m4 * inv_m44


@njit(inline="always", **_JIT)
def _smith_sums(smith, c, zeta, x_st, x_g):
    """(sum c_s zeta_s, sum c_s zeta_s (x_s - x_G)) of case c; zeros without coefficients."""
    if smith.shape[0] == 0:
        return 0.0, 0.0
    d3 = 0.0
    d5 = 0.0
    for s in range(zeta.shape[0]):
        q = smith[c, s] * zeta[s]
        d3 += q
        d5 += q * (x_st[s] - x_g)
    return d3, d5


@njit(**_JIT)
def _one_case(c, table, x_st, w_st, x_ref, heel_step, lev_first, lev_step, params, n_steps,
              elevation, history, history_row, maxima, capsized, time_capsize, smith):
    p = params[c]
    n_st = x_st.shape[0]
    inv_heel_step = 1.0 / heel_step
    inv_lev_step = 1.0 / lev_step
    rho_g = p[P_RHO] * G
    weight = p[P_MASS] * G
    x_g = p[P_XG]
    kg = p[P_KG]
    fsc = p[P_FSC]
    inv_m33 = 1.0 / p[P_M33]
    inv_m55 = 1.0 / p[P_M55]
    inv_m44 = 1.0 / p[P_M44]
    b33 = p[P_B33]
    b33u = b33 * p[P_SPEED]
    b55 = p[P_B55]
    b1 = p[P_B1]
    b2 = p[P_B2]
    b3 = p[P_B3]
    amp = p[P_WAVE_AMP]
    kx = p[P_WAVE_KX]
    we = p[P_WAVE_WE]
    x0 = p[P_WAVE_X0]
    t_ramp = p[P_RAMP]
    forced = p[P_HEAVE_FORCED] != 0.0
    f_amp = p[P_FORCE_AMP]
    f_om = p[P_FORCE_OMEGA]
    pitch_fixed = p[P_PITCH_FIXED] != 0.0
    step = p[P_DT]
    half, sixth = step_fractions(step)
    skip = p[P_SKIP]
    cap = p[P_CAPSIZE]
    inv_sdt = 1.0 / p[P_SERIES_DT]
    row = history_row[c]

    h0 = np.empty(n_st)
    ca = np.empty(n_st)
    sa = np.empty(n_st)
    zeta = np.empty(n_st)
    for s in range(n_st):
        h0[s] = p[P_LEVEL0] + (x_ref - x_st[s]) * p[P_TANTRIM0]
        arg = kx * (x_st[s] - x0)
        ca[s] = math.cos(arg)
        sa[s] = math.sin(arg)

    th_hold = p[P_TH0]
    if forced:
        z = f_amp
        zd = 0.0
    else:
        z = p[P_Z0]
        zd = p[P_ZD0]
    th = th_hold
    thd = 0.0 if pitch_fixed else p[P_THD0]
    phi = p[P_PHI0]
    phid = p[P_PHID0]

    use = skip <= 0.0
    peak_roll = abs(phi) if use else 0.0
    peak_heave = abs(z) if use else 0.0
    peak_pitch = abs(th) if use else 0.0
    if row >= 0:
        history[row, 0, 0] = z
        history[row, 1, 0] = th
        history[row, 2, 0] = phi
    t_cap = math.nan
    is_capsized = abs(phi) > cap
    if is_capsized:
        t_cap = 0.0
    n = 0
    n_max = n_steps[c]
    while n < n_max and not is_capsized:
        t = n * step
        t_mid = t + half
        t_end = (n + 1) * step
        # stage 1
        _fill_zeta(zeta, t, c, amp, we, ca, sa, t_ramp, elevation, inv_sdt)
        d3, d5 = _smith_sums(smith, c, zeta, x_st, x_g)
        if forced:
            z1 = f_amp * math.cos(f_om * t)
            zd1 = -f_amp * f_om * math.sin(f_om * t)
        else:
            z1 = z
            zd1 = zd
        a1z, a1t, a1p = _accel(table, x_st, w_st, h0, zeta, z1, zd1, th, thd, phi, phid, x_g,
                               kg, fsc, rho_g, weight, inv_m33, inv_m55, inv_m44, b33, b55,
                               b1, b2, b3, inv_heel_step, lev_first, inv_lev_step, d3, d5, b33u)
        if pitch_fixed:
            a1t = 0.0
        # stage 2 (mid)
        _fill_zeta(zeta, t_mid, c, amp, we, ca, sa, t_ramp, elevation, inv_sdt)
        d3, d5 = _smith_sums(smith, c, zeta, x_st, x_g)
        if forced:
            z2 = f_amp * math.cos(f_om * t_mid)
            zd2 = -f_amp * f_om * math.sin(f_om * t_mid)
        else:
            z2, zd2 = stage_pair(z, zd, zd, a1z, half)
        th2, thd2 = stage_pair(th, thd, thd, a1t, half)
        phi2, phid2 = stage_pair(phi, phid, phid, a1p, half)
        a2z, a2t, a2p = _accel(table, x_st, w_st, h0, zeta, z2, zd2, th2, thd2, phi2, phid2,
                               x_g, kg, fsc, rho_g, weight, inv_m33, inv_m55, inv_m44, b33, b55,
                               b1, b2, b3, inv_heel_step, lev_first, inv_lev_step, d3, d5, b33u)
        if pitch_fixed:
            a2t = 0.0
        # stage 3 (mid, same surface)
        if forced:
            z3 = z2
            zd3 = zd2
        else:
            z3, zd3 = stage_pair(z, zd, zd2, a2z, half)
        th3, thd3 = stage_pair(th, thd, thd2, a2t, half)
        phi3, phid3 = stage_pair(phi, phid, phid2, a2p, half)
        a3z, a3t, a3p = _accel(table, x_st, w_st, h0, zeta, z3, zd3, th3, thd3, phi3, phid3,
                               x_g, kg, fsc, rho_g, weight, inv_m33, inv_m55, inv_m44, b33, b55,
                               b1, b2, b3, inv_heel_step, lev_first, inv_lev_step, d3, d5, b33u)
        if pitch_fixed:
            a3t = 0.0
        # stage 4 (end)
        _fill_zeta(zeta, t_end, c, amp, we, ca, sa, t_ramp, elevation, inv_sdt)
        d3, d5 = _smith_sums(smith, c, zeta, x_st, x_g)
        if forced:
            z4 = f_amp * math.cos(f_om * t_end)
            zd4 = -f_amp * f_om * math.sin(f_om * t_end)
        else:
            z4, zd4 = stage_pair(z, zd, zd3, a3z, step)
        th4, thd4 = stage_pair(th, thd, thd3, a3t, step)
        phi4, phid4 = stage_pair(phi, phid, phid3, a3p, step)
        a4z, a4t, a4p = _accel(table, x_st, w_st, h0, zeta, z4, zd4, th4, thd4, phi4, phid4,
                               x_g, kg, fsc, rho_g, weight, inv_m33, inv_m55, inv_m44, b33, b55,
                               b1, b2, b3, inv_heel_step, lev_first, inv_lev_step, d3, d5, b33u)
        if pitch_fixed:
            a4t = 0.0
        # update
        if forced:
            z = z4
            zd = zd4
        else:
            z, zd = combine_pair(z, zd, (zd1, zd2, zd3, zd4), (a1z, a2z, a3z, a4z), sixth)
        if pitch_fixed:
            th = th_hold
            thd = 0.0
        else:
            th, thd = combine_pair(th, thd, (thd, thd2, thd3, thd4), (a1t, a2t, a3t, a4t), sixth)
        phi_new, phid = combine_pair(phi, phid, (phid, phid2, phid3, phid4),
                                     (a1p, a2p, a3p, a4p), sixth)
        n += 1
        a_new = abs(phi_new)
        if not (math.isfinite(phi_new) and math.isfinite(z) and math.isfinite(th)):
            a_new = math.inf  # a blown-up run counts as a capsize at this step
        if t_end >= skip:
            if a_new > peak_roll:
                peak_roll = a_new
            if abs(z) > peak_heave:
                peak_heave = abs(z)
            if abs(th) > peak_pitch:
                peak_pitch = abs(th)
        if row >= 0:
            history[row, 0, n] = z
            history[row, 1, n] = th
            history[row, 2, n] = phi_new
        if a_new > cap:
            is_capsized = True
            a_old = abs(phi)
            if a_new > a_old and math.isfinite(a_new):
                t_cap = t + step * (cap - a_old) / (a_new - a_old)
            else:
                t_cap = t_end
            if a_new > peak_roll:
                peak_roll = a_new
        phi = phi_new
    maxima[c, MAX_ROLL] = peak_roll
    maxima[c, MAX_HEAVE] = peak_heave
    maxima[c, MAX_PITCH] = peak_pitch
    capsized[c] = is_capsized
    time_capsize[c] = t_cap


@njit(parallel=True, **_JIT)
def run_3dof_parallel(table: np.ndarray, x_st: np.ndarray, w_st: np.ndarray, x_ref: float,
                      heel_step: float, lev_first: float, lev_step: float, params: np.ndarray,
                      n_steps: np.ndarray, elevation: np.ndarray, history: np.ndarray,
                      history_row: np.ndarray, maxima: np.ndarray, capsized: np.ndarray,
                      time_capsize: np.ndarray, smith: np.ndarray) -> None:
    """Batched 3-DOF heave-pitch-roll, ``prange`` over cases.

    Parameters
    ----------
    table : float64[n_st, n_heel, n_lev, 3]
        Sectional table (area [m2], S_xi [m3], S_w [m3]) on the uniform heel axis
        ``i * heel_step`` (from 0) and level axis ``lev_first + j * lev_step``.
    x_st, w_st : float64[n_st]
        Station positions from the AP [m] and trapezoid weights [m].
    x_ref : float
        Reference position of ``P_LEVEL0`` (midship). [m]
    heel_step, lev_first, lev_step : float
        Axis steps [rad], [m], [m].
    params : float64[n_case, N_PARAM]
        Per-case parameters, columns ``P_*`` of this module.
    n_steps : int64[n_case]
    elevation : float64[n_case, n_t, n_st]
        Surface elevation at the stations, samples at ``k * P_SERIES_DT``; float64[0, 2, n_st]
        for none (regular wave or calm water). [m]
    history : float64[n_record, 3, max(n_steps) + 1]
        Filled with (z, th, phi) of recorded cases; pre-filled NaN by the caller.
    history_row : int64[n_case]
        Row of each case in ``history``, -1 = not recorded.
    maxima : float64[n_case, N_MAX]
        Out: max |roll| [rad], |heave| [m], |pitch| [rad] at or after ``P_SKIP``.
    capsized : bool[n_case]
        Out.
    time_capsize : float64[n_case]
        Out: time |roll| crossed ``P_CAPSIZE`` (linear between steps), NaN if not. [s]
    smith : float64[n_case, n_st]
        Smith-correction coefficients ``c_s = w_s (1 - kappa_s) b_s`` [m2 per m of elevation];
        float64[0, n_st] for none.
    """
    for c in prange(params.shape[0]):
        _one_case(c, table, x_st, w_st, x_ref, heel_step, lev_first, lev_step, params, n_steps,
                  elevation, history, history_row, maxima, capsized, time_capsize, smith)


@njit(**_JIT)
def run_3dof_serial(table: np.ndarray, x_st: np.ndarray, w_st: np.ndarray, x_ref: float,
                    heel_step: float, lev_first: float, lev_step: float, params: np.ndarray,
                    n_steps: np.ndarray, elevation: np.ndarray, history: np.ndarray,
                    history_row: np.ndarray, maxima: np.ndarray, capsized: np.ndarray,
                    time_capsize: np.ndarray, smith: np.ndarray) -> None:
    """Same as :func:`run_3dof_parallel`, one thread."""
    for c in range(params.shape[0]):
        _one_case(c, table, x_st, w_st, x_ref, heel_step, lev_first, lev_step, params, n_steps,
                  elevation, history, history_row, maxima, capsized, time_capsize, smith)
