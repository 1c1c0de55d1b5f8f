"""Numba kernels of the heave-pitch-driven roll model: flat arrays in, flat arrays out.

The validated entry point is :func:`polarguide.roll.hproll.simulate_hproll`. Per case::

    (I44 + A44) phi'' + b1 phi' + b2 phi'|phi'| + b3 phi'^3 + m g GZ(phi, c) = M(t)

    GZ = M(phi, c) - KG sin(phi) V(phi, c) - FSC sin(phi)

or, where the series carry the hull's transverse wave slope s as a fifth channel, the arm's odd
part in heel under that slope (:mod:`polarguide.roll.hproll`)::

    GZ = sqrt(1 + s^2) [GZ0(phi - atan s) + GZ0(phi + atan s)] / 2 - FSC sin(phi),
    GZ0 = M - KG sin(phi) V

``M = sum w S_xi / V0`` and ``V = sum w A / V0`` are tables of one loading on uniform axes: the
four relative-position coefficients c = (c0, c1, c2, c3) (:mod:`polarguide.roll.heavepitch`) and heel
``|phi|`` (odd in phi), float32, laid out ``mv[j0, j1, j2, j3, i, (M, V)]`` so that the two heel
nodes of a vertex are adjacent in memory; KG and FSC are per member (GM), so every GM of a loading
reads the same table. In c they are interpolated on the Kuhn simplex holding the point (5 reads
instead of the 16 of multilinear interpolation; clipped to the axes' ends) **with its second-order
error removed**: on a cell, the simplex interpolant of a quadratic exceeds it by

    sum_d u_d (1 - u_d) / 2 * D_dd + sum_{d<e} min(u_d, u_e) (1 - max(u_d, u_e)) * D_de

(u: the fractional parts; D_dd: the centred second difference along axis d, D_de: the cell's
mixed difference, both in table units), and that is subtracted, with the ten differences read at
the cell's base node from a second table ``curv[j0, j1, j2, j3, i, (M: 10, V: 10)]``. Exact at the
nodes, continuous, exact for quadratics (the plain simplex is exact only for linear data): the GZ
surface is strongly convex in c1, and without the correction the mean GM over a wave cycle was
2 % high (``validation/hp_table_bias.py``). Heel is linear between its nodes.

The series ``rel[c, n, :]`` and ``moment[c, n]`` are sampled at the solver step: the RK4 mid-step
value is the mean of two samples (the series' linear interpolant), and the simplex of a time node
(vertices, weights, correction weights) is found once per node and shared by the stages that use
it and by every *member* of the sea: the cube runs the GMs of a loading on the same
relative-position series, so they step in lockstep and read the same table cells. So are the
corrected M and V of a heel node on a time node: the first member (or stage) that needs them
computes them, the others read them, until the node's simplex changes (each member's arithmetic is
exactly that of a case run alone: same bits, tested). The stepping loop is compiled without
numba's reference counting (``_nrt=False``, scratch arrays made by its caller): with it, that
shared lookup ran 2-4 times slower than recomputing the sums, and 1.7-2 times faster without it.

Classical fixed-step RK4 on (phi, phi') (:func:`polarguide.roll.rk4.step_second_order`), time
``n * dt``. Seas are independent and every output element is written by one iteration, so
``*_parallel`` (prange) and ``*_serial`` give the same bits.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from polarguide.constants import G
from polarguide.roll.kernels import _after_step, _damping_moment
from polarguide.roll.rk4 import step_fractions, step_second_order

_JIT = dict(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})

#: Relative-position coefficients of the tables (c0, c1, c2, c3) and vertices of a simplex.
N_COEF = 4
N_VERT = N_COEF + 1
#: Second differences per node: N_COEF along the axes, then the mixed pairs (0,1), (0,2), (0,3),
#: (1,2), (1,3), (2,3).
N_CURV = N_COEF + N_COEF * (N_COEF - 1) // 2
#: Time nodes whose simplex a sea keeps: step start, mid-step, step end.
N_NODE = 3
#: Smallest transverse slope read as one (below it the arm is read at phi itself: the shift
#: would change GZ by a fraction of about SLOPE_MIN^2). [-]
SLOPE_MIN = 1e-6


@njit(inline="always", **_JIT)
def _axis_weight(x, first, inv_step, n):
    """Lower node and weight on a uniform axis, clipped to its ends."""
    u = (x - first) * inv_step
    if u <= 0.0:
        return 0, 0.0
    if u >= n - 1:
        return n - 2, 1.0
    j = int(u)
    return j, u - j


@njit(inline="always", **_JIT)
def _corners(rel, c, n, first, inv_step, dims, strides, idx, wgt, q, b, a_n, a_n1, j, u):
    """Time node ``b``'s simplex: vertices ``idx[b]`` (flat node offsets, ``idx[b, 0]`` the cell's
    base node), barycentric weights ``wgt[b]`` and correction weights ``q[b]`` of the time-node
    value ``a_n * rel[c, n] + a_n1 * rel[c, n + 1]`` (``j, u``: scratch of N_COEF).

    Kuhn (simplex) interpolation: with the fractional parts sorted u_(1) >= ... >= u_(N), the
    vertices walk from the cell's low corner one axis at a time in that order, with weights
    1 - u_(1), u_(1) - u_(2), ..., u_(N). The correction weights are u_d (1 - u_d) / 2 and
    min(u_d, u_e) (1 - max(u_d, u_e)), the simplex's error on x_d^2 / 2 and x_d x_e.
    """
    base = 0
    for d in range(N_COEF):
        v = a_n * rel[c, n, d] + a_n1 * rel[c, n + 1, d] if a_n1 != 0.0 else rel[c, n, d]
        jd, ud = _axis_weight(v, first[d], inv_step[d], dims[d])
        base += jd * strides[d]
        j[d] = d
        u[d] = ud
    # stable descending order of the fractional parts by branch-free ranks (ties keep the axis
    # order, as a stable sort): data-dependent branches here cost more than the whole step
    for d in range(N_COEF):
        r = 0
        for e in range(N_COEF):
            r += (u[e] > u[d]) | ((e < d) & (u[e] == u[d]))
        j[r] = d
    idx[b, 0] = base
    prev = 1.0
    for k in range(N_COEF):
        d = j[k]
        wgt[b, k] = prev - u[d]
        prev = u[d]
        idx[b, k + 1] = idx[b, k] + strides[d]
    wgt[b, N_COEF] = prev
    t = 0
    for d in range(N_COEF):
        q[b, t] = 0.5 * u[d] * (1.0 - u[d])
        t += 1
    for d in range(N_COEF):
        for e in range(d + 1, N_COEF):
            q[b, t] = min(u[d], u[e]) * (1.0 - max(u[d], u[e]))
            t += 1


@njit(inline="always", **_JIT)
def _fill_node(mv, curv, n_heel, idx, wgt, q, b, i, node_m, node_v):
    """M and V of heel node ``i`` on time node ``b``'s simplex, with the simplex's second-order
    error removed, into ``node_m[b, i]`` and ``node_v[b, i]``.

    Inlined: as a call, each of its arrays went on the stack as a numba array struct (about 60
    words per call), which cost 15-20 % of the kernel's time."""
    m = 0.0
    v = 0.0
    for k in range(N_VERT):
        o = (idx[b, k] * n_heel + i) * 2
        w = wgt[b, k]
        m += w * mv[o]
        v += w * mv[o + 1]
    o = (idx[b, 0] * n_heel + i) * (2 * N_CURV)
    for t in range(N_CURV):
        w = q[b, t]
        m -= w * curv[o + t]
        v -= w * curv[o + N_CURV + t]
    node_m[b, i] = m
    node_v[b, i] = v


@njit(inline="always", **_JIT)
def _heel_cell(phi, inv_heel_step, n_heel):
    """Lower heel node and weight of |phi| (the last cell beyond the last node, or for NaN:
    never an index out of the tables)."""
    x = abs(phi) * inv_heel_step
    if not x < n_heel - 1:
        return n_heel - 2, 1.0
    i = int(x)
    return i, x - i


@njit(inline="always", **_JIT)
def _sin_heel(phi, inv_heel_step, n_heel, sin_heel):
    """sin(phi) linear between the heel nodes, as :func:`_gz` takes it."""
    i, v = _heel_cell(phi, inv_heel_step, n_heel)
    acc = sin_heel[i] + v * (sin_heel[i + 1] - sin_heel[i])
    return acc if phi >= 0.0 else -acc


@njit(inline="always", **_JIT)
def _shift(slope):
    """Relative heel ``atan(s)`` and pressure factor ``sqrt(1 + s^2)`` of a transverse slope
    s; (0, 1) below :data:`SLOPE_MIN`, where the shifted path would change GZ by less than
    1e-12 of itself."""
    if not abs(slope) >= SLOPE_MIN:
        return 0.0, 1.0
    return math.atan(slope), math.sqrt(1.0 + slope * slope)


@njit(inline="always", **_JIT)
def _gz(mv, curv, n_heel, inv_heel_step, sin_heel, idx, wgt, q, b, phi, kg, fsc, node_m, node_v,
        stamp, serial):
    """GZ [m] at heel phi (odd in phi) on time node ``b``: the M and V of the two heel nodes
    around |phi| (computed by the first member that needs them on this time node, whose
    ``serial[b]`` they are stamped with, then read by the others) combined with the member's KG
    and FSC, linear in heel."""
    i, v = _heel_cell(phi, inv_heel_step, n_heel)
    s = serial[b]
    if i == 0:
        # upright: M = 0 in the table (checked by the callers) and sin 0 = 0, so the sum below
        # would give exactly +0 too
        g0 = 0.0
    else:
        if stamp[b, i] != s:
            _fill_node(mv, curv, n_heel, idx, wgt, q, b, i, node_m, node_v)
            stamp[b, i] = s
        g0 = node_m[b, i] - sin_heel[i] * (kg * node_v[b, i] + fsc)
    if stamp[b, i + 1] != s:
        _fill_node(mv, curv, n_heel, idx, wgt, q, b, i + 1, node_m, node_v)
        stamp[b, i + 1] = s
    g1 = node_m[b, i + 1] - sin_heel[i + 1] * (kg * node_v[b, i + 1] + fsc)
    acc = g0 + v * (g1 - g0)
    return acc if phi >= 0.0 else -acc


@njit(inline="always", **_JIT)
def _acc(phi, p, common, node):
    """Roll acceleration of a member; ``common``: the tables, the sea's time-node simplices and
    heel-node values (see :func:`_gz`) and the member's m g, damping and 1 / inertia; ``node =
    (time node, moment, relative heel atan(s), sqrt(1 + s^2))`` of the stage (s: the hull's
    transverse wave slope; 0 and 1 where there is none)."""
    (mv, curv, n_heel, inv_heel_step, sin_heel, idx, wgt, q, kg, fsc, node_m, node_v, stamp,
     serial, weight, b1, b2, b3, inv_i) = common
    b, m, a, f = node
    if a == 0.0:
        gz = _gz(mv, curv, n_heel, inv_heel_step, sin_heel, idx, wgt, q, b, phi, kg, fsc,
                 node_m, node_v, stamp, serial)
    else:
        # the odd part in heel of the hull's arm under a surface sloped by atan(s) = a: the
        # tables at the heels relative to the surface, phi -+ a, times sqrt(1 + s^2); the tanks'
        # free surface follows gravity, at phi
        gz = f * 0.5 * (
            _gz(mv, curv, n_heel, inv_heel_step, sin_heel, idx, wgt, q, b, phi - a, kg, 0.0,
                node_m, node_v, stamp, serial)
            + _gz(mv, curv, n_heel, inv_heel_step, sin_heel, idx, wgt, q, b, phi + a, kg, 0.0,
                  node_m, node_v, stamp, serial)) - fsc * _sin_heel(phi, inv_heel_step, n_heel,
                                                                    sin_heel)
    return (m - _damping_moment(p, b1, b2, b3) - weight * gz) * inv_i


@njit(**_JIT)
def _one_sea(c, mv_table, curv_table, heel_step, first, step_c, kg, fsc, active, inertia, mass,
             b1, b2, b3, moment_scale, phi0, dphi0, capsize_angle, dt, n_steps, t_skip, rel,
             moment, history, history_row, max_abs, capsized, time_capsize):
    """Every member (GM, ...) of sea ``c`` in lockstep: the scratch arrays are made here and the
    steps run in :func:`_lockstep`, compiled without reference counting (with it, every array
    passed into the branchy node lookup was increfed and decrefed at each stage, which made the
    shared node values 2-4 times slower than recomputing them)."""
    n_member = inertia.shape[1]
    n_heel = mv_table.shape[N_COEF]
    _lockstep(c, mv_table.shape[0], mv_table.shape[1], mv_table.shape[2], mv_table.shape[3],
              n_heel, mv_table.ravel(), curv_table.ravel(), heel_step, first, step_c, kg, fsc,
              active, inertia, mass, b1, b2, b3, moment_scale, phi0, dphi0, capsize_angle, dt,
              n_steps, t_skip, rel, moment, history, history_row, max_abs, capsized,
              time_capsize, np.empty((3, N_COEF), np.int64), np.empty((2, N_COEF)),
              np.empty(n_heel), np.empty((N_NODE, N_VERT), np.int64),
              np.empty((N_NODE, N_VERT)), np.empty((N_NODE, N_CURV)),
              np.empty((N_NODE, n_heel)), np.empty((N_NODE, n_heel)),
              np.full((N_NODE, n_heel), -1, np.int64), np.zeros(N_NODE, np.int64),
              np.empty((2, n_member)), np.zeros(n_member), np.full(n_member, math.nan),
              np.zeros(n_member, np.bool_))


@njit(_nrt=False, **_JIT)
def _lockstep(c, n0, n1, n2, n3, n_heel, mv, curv, heel_step, first, step_c, kg, fsc, active,
              inertia, mass, b1, b2, b3, moment_scale, phi0, dphi0, capsize_angle, dt, n_steps,
              t_skip, rel, moment, history, history_row, max_abs, capsized, time_capsize, iscr,
              fscr, sin_heel, idx, wgt, q, node_m, node_v, stamp, serial, state, peak, t_cap,
              running):
    """The steps of :func:`_one_sea` (no allocation here: ``_nrt=False``). Scratch: ``iscr``
    int64[3, N_COEF] (dims, strides, axis order), ``fscr`` float64[2, N_COEF] (inverse steps,
    fractional parts), ``node_m``/``node_v``/``stamp`` [N_NODE, n_heel] (a time node's heel
    node values and the ``serial[b]`` they were computed for), ``state`` [2, n_member]
    (roll, roll rate)."""
    n_member = inertia.shape[1]
    dims = iscr[0]
    strides = iscr[1]
    jj = iscr[2]
    inv_step = fscr[0]
    uu = fscr[1]
    phi = state[0]
    p = state[1]
    shape = (n0, n1, n2, n3)
    stride = 1
    for d in range(N_COEF - 1, -1, -1):
        dims[d] = shape[d]
        inv_step[d] = 1.0 / step_c[d]
        strides[d] = stride
        stride *= dims[d]
    inv_heel_step = 1.0 / heel_step
    for i in range(n_heel):
        sin_heel[i] = math.sin(i * heel_step)
    step = dt[c]
    half, sixth = step_fractions(step)
    skip = t_skip[c]
    has_moment = moment.shape[0] > 0
    has_slope = rel.shape[2] > N_COEF
    n_running = 0
    for g in range(n_member):
        if not active[c, g]:
            continue
        phi[g] = phi0[c, g]
        p[g] = dphi0[c, g]
        if skip <= 0.0:
            peak[g] = abs(phi[g])
        if history_row[c, g] >= 0:
            history[history_row[c, g], 0] = phi[g]
        if abs(phi[g]) > capsize_angle[c, g]:
            t_cap[g] = 0.0
        else:
            running[g] = True
            n_running += 1
    # time nodes: bs = step start, bm = mid-step, be = step end (the next step's start); a node's
    # serial changes whenever its simplex does, which invalidates its heel node values
    bs, bm, be = 0, 1, 2
    _corners(rel, c, 0, first, inv_step, dims, strides, idx, wgt, q, bs, 1.0, 0.0, jj, uu)
    count = 1
    serial[bs] = count
    s_start = moment[c, 0] if has_moment else 0.0
    sl_start = rel[c, 0, N_COEF] if has_slope else 0.0
    n = 0
    while n < n_steps[c] and n_running > 0:
        t = n * step
        t_end = (n + 1) * step
        _corners(rel, c, n, first, inv_step, dims, strides, idx, wgt, q, bm, 0.5, 0.5, jj, uu)
        _corners(rel, c, n + 1, first, inv_step, dims, strides, idx, wgt, q, be, 1.0, 0.0, jj,
                 uu)
        serial[bm] = count + 1
        serial[be] = count + 2
        count += 2
        s_end = moment[c, n + 1] if has_moment else 0.0
        sl_end = rel[c, n + 1, N_COEF] if has_slope else 0.0
        a_start, f_start = _shift(sl_start)
        a_mid, f_mid = _shift(0.5 * (sl_start + sl_end))
        a_end, f_end = _shift(sl_end)
        for g in range(n_member):
            if not running[g]:
                continue
            inv_i = 1.0 / inertia[c, g]
            weight = mass[c, g] * G
            ckg = kg[c, g]
            cfsc = fsc[c, g]
            cb1 = b1[c, g]
            cb2 = b2[c, g]
            cb3 = b3[c, g]
            m_start = moment_scale[c, g] * s_start
            m_end = moment_scale[c, g] * s_end
            m_mid = 0.5 * (m_start + m_end)
            ph = phi[g]
            phi_new, p[g] = step_second_order(
                _acc, ph, p[g], (mv, curv, n_heel, inv_heel_step, sin_heel, idx, wgt, q, ckg,
                                 cfsc, node_m, node_v, stamp, serial, weight, cb1, cb2, cb3,
                                 inv_i),
                (bs, m_start, a_start, f_start), (bm, m_mid, a_mid, f_mid),
                (be, m_end, a_end, f_end), half, step, sixth)
            if history_row[c, g] >= 0:
                history[history_row[c, g], n + 1] = phi_new
            pk, is_capsized, tc = _after_step(ph, phi_new, t, step, t_end, skip,
                                              capsize_angle[c, g], peak[g], t_cap[g])
            peak[g] = pk
            t_cap[g] = tc
            phi[g] = phi_new
            if is_capsized:
                running[g] = False
                n_running -= 1
        n += 1
        bs, be = be, bs
        s_start = s_end
        sl_start = sl_end
    for g in range(n_member):
        if active[c, g]:
            max_abs[c, g] = peak[g]
            capsized[c, g] = not running[g]
            time_capsize[c, g] = t_cap[g]


@njit(parallel=True, **_JIT)
def roll_hp_parallel(mv_table: np.ndarray, curv_table: np.ndarray, heel_step: float,
                     first: np.ndarray, step_c: np.ndarray, kg: np.ndarray, fsc: np.ndarray,
                     active: np.ndarray, inertia: np.ndarray, mass: np.ndarray, b1: np.ndarray,
                     b2: np.ndarray, b3: np.ndarray, moment_scale: np.ndarray, phi0: np.ndarray,
                     dphi0: np.ndarray, capsize_angle: np.ndarray, dt: np.ndarray,
                     n_steps: np.ndarray, t_skip: np.ndarray, rel: np.ndarray, moment: np.ndarray,
                     history: np.ndarray, history_row: np.ndarray, max_abs: np.ndarray,
                     capsized: np.ndarray, time_capsize: np.ndarray) -> None:
    """Batched heave-pitch-driven roll, ``prange`` over seas, each with its members in lockstep.

    ``mv_table`` float32[n0, n1, n2, n3, n_heel, 2]: M [m] and V [-] on the heel axis
    ``i * heel_step`` and the coefficient axes ``first[d] + j * step_c[d]``; ``curv_table``
    float32[n0, n1, n2, n3, n_heel, 2 * N_CURV]: their second differences (:func:`curvatures`).
    Per sea c (float64[n_case] unless said): dt [s], n_steps int64, t_skip [s]; ``rel``
    float64 or float32 [n_case, n_t, 4 or 5] (c0 [m], c1 [-], c2 [m], c3 [m] and, with a fifth
    channel, the hull's transverse wave slope s [-]: the arm is then the odd part in heel under
    that slope, ``sqrt(1 + s^2) (GZ0(phi - atan s) + GZ0(phi + atan s)) / 2 - FSC sin(phi)``,
    GZ0 the tables' arm without the FSC) and the moment series
    ``moment`` float64 or float32 [n_case, n_t] (or [0, 2] for none), sampled at dt, with
    n_t > n_steps (float32 values are widened exactly; the arithmetic is float64).
    Per member (c, g) (float64[n_case, n_member] unless said): kg (solid KG) [m], fsc
    (free-surface correction) [m], active bool, inertia (with added) [kg m2], mass [kg],
    b1 [N m s], b2 [N m s2], b3 [N m s3], moment_scale [-] (the member's moment is
    ``moment_scale * moment``), phi0 [rad], dphi0 [rad s-1], capsize_angle [rad], history_row
    int64 (-1 = none); outputs max_abs, capsized, time_capsize (left untouched where not active).
    ``history`` float64[n_record, max(n_steps) + 1], NaN-filled by the caller.
    """
    for c in prange(inertia.shape[0]):
        _one_sea(c, mv_table, curv_table, heel_step, first, step_c, kg, fsc, active, inertia,
                 mass, b1, b2, b3, moment_scale, phi0, dphi0, capsize_angle, dt, n_steps, t_skip,
                 rel, moment, history, history_row, max_abs, capsized, time_capsize)


@njit(**_JIT)
def roll_hp_serial(mv_table: np.ndarray, curv_table: np.ndarray, heel_step: float,
                   first: np.ndarray, step_c: np.ndarray, kg: np.ndarray, fsc: np.ndarray,
                   active: np.ndarray, inertia: np.ndarray, mass: np.ndarray, b1: np.ndarray,
                   b2: np.ndarray, b3: np.ndarray, moment_scale: np.ndarray, phi0: np.ndarray,
                   dphi0: np.ndarray, capsize_angle: np.ndarray, dt: np.ndarray,
                   n_steps: np.ndarray, t_skip: np.ndarray, rel: np.ndarray, moment: np.ndarray,
                   history: np.ndarray, history_row: np.ndarray, max_abs: np.ndarray,
                   capsized: np.ndarray, time_capsize: np.ndarray) -> None:
    """Same as :func:`roll_hp_parallel`, one thread."""
    for c in range(inertia.shape[0]):
        _one_sea(c, mv_table, curv_table, heel_step, first, step_c, kg, fsc, active, inertia,
                 mass, b1, b2, b3, moment_scale, phi0, dphi0, capsize_angle, dt, n_steps, t_skip,
                 rel, moment, history, history_row, max_abs, capsized, time_capsize)


# ---------------------------------------------------------------------------------------------
# the tables: sums of the sectional table over stations at the fitted relative levels
# ---------------------------------------------------------------------------------------------


@njit(parallel=True, **_JIT)
def relative_sums(sections: np.ndarray, lev_first: float, inv_lev_step: float,
                  weights: np.ndarray, h_eq: np.ndarray, xi: np.ndarray, shapes: np.ndarray,
                  c0: np.ndarray, c1: np.ndarray, c2: np.ndarray, c3: np.ndarray, volume: float,
                  out: np.ndarray) -> None:
    """``out[j0, j1, j2, j3, i, 0] = sum_s w_s S_xi,s / volume`` and ``out[..., i, 1] =
    sum_s w_s A_s / volume`` (float32; float64 sums) at heel node i and levels ``h_eq[i, s] + c0[j0]
    + c1[j1] xi_s + c2[j2] shapes[0, s] + c3[j3] shapes[1, s]`` (linear in level, clipped: beyond
    the table's level range the section values are constant).

    Each sum runs over the stations in their order; the stations are the outer loop of a
    (c2, c3) plane of sums, so that a station's section rows are read once per plane (1.4 times
    faster than a pass over the stations per table entry, same bits).
    """
    n_heel = h_eq.shape[0]
    n_st = xi.shape[0]
    n_lev = sections.shape[2]
    n0, n1, n2, n3 = c0.shape[0], c1.shape[0], c2.shape[0], c3.shape[0]
    for task in prange(n_heel * n0):
        i = task // n0
        j0 = task % n0
        sn = np.empty((n2, n3))
        sv = np.empty((n2, n3))
        for j1 in range(n1):
            sn[:] = 0.0
            sv[:] = 0.0
            for s in range(n_st):
                base = h_eq[i, s] + c0[j0] + c1[j1] * xi[s]
                ws = weights[s]
                for j2 in range(n2):
                    b2 = base + c2[j2] * shapes[0, s]
                    for j3 in range(n3):
                        lev = b2 + c3[j3] * shapes[1, s]
                        j, v = _axis_weight(lev, lev_first, inv_lev_step, n_lev)
                        a0 = sections[s, i, j, 0]
                        x0 = sections[s, i, j, 1]
                        sv[j2, j3] += ws * (a0 + v * (sections[s, i, j + 1, 0] - a0))
                        sn[j2, j3] += ws * (x0 + v * (sections[s, i, j + 1, 1] - x0))
            for j2 in range(n2):
                for j3 in range(n3):
                    out[j0, j1, j2, j3, i, 0] = sn[j2, j3] / volume
                    out[j0, j1, j2, j3, i, 1] = sv[j2, j3] / volume


@njit(parallel=True, **_JIT)
def curvatures(mv: np.ndarray, out: np.ndarray) -> None:
    """Second differences of the M and V tables ``mv[j0, j1, j2, j3, i, 2]`` (any float) into
    ``out[j0, j1, j2, j3, i, 2 * N_CURV]`` (M's N_CURV, then V's), at each node j:

    * along axis d: ``f(j - e_d) - 2 f(j) + f(j + e_d)``, centred at j, or at the axis's second
      (last but one) node where j is its first (last) node;
    * mixed (d, e): ``f(j + e_d + e_e) - f(j + e_d) - f(j + e_e) + f(j)``, the difference of the
      cell whose base node is j (0 on the last node of d or e, which is no cell's base).

    A node's heel and (M, V) values are contiguous: each difference is a pass over those rows.
    """
    n0, n1, n2, n3, n_heel = mv.shape[0], mv.shape[1], mv.shape[2], mv.shape[3], mv.shape[4]
    rows = mv.reshape(n0 * n1 * n2 * n3, 2 * n_heel)
    res = out.reshape(n0 * n1 * n2 * n3, n_heel, 2 * N_CURV)
    dims = np.array([n0, n1, n2, n3])
    strides = np.array([n1 * n2 * n3, n2 * n3, n3, 1])
    for node in prange(rows.shape[0]):
        f0 = rows[node]
        for d in range(N_COEF):
            jd = (node // strides[d]) % dims[d]
            cen = node + (min(max(jd, 1), dims[d] - 2) - jd) * strides[d]
            lo = rows[cen - strides[d]]
            mid = rows[cen]
            hi = rows[cen + strides[d]]
            for i in range(n_heel):
                for w in range(2):
                    k = 2 * i + w
                    res[node, i, w * N_CURV + d] = (float(lo[k]) - 2.0 * float(mid[k])
                                                    + float(hi[k]))
        t = N_COEF
        for d in range(N_COEF):
            for e in range(d + 1, N_COEF):
                if ((node // strides[d]) % dims[d] >= dims[d] - 1
                        or (node // strides[e]) % dims[e] >= dims[e] - 1):
                    for i in range(n_heel):
                        for w in range(2):
                            res[node, i, w * N_CURV + t] = 0.0
                else:
                    fd = rows[node + strides[d]]
                    fe = rows[node + strides[e]]
                    fde = rows[node + strides[d] + strides[e]]
                    for i in range(n_heel):
                        for w in range(2):
                            k = 2 * i + w
                            res[node, i, w * N_CURV + t] = (float(fde[k]) - float(fd[k])
                                                            - float(fe[k]) + float(f0[k]))
                t += 1
