"""Reference solution of the heave-pitch-driven roll equation with scipy, case by case.

An independent implementation of the equation of :mod:`polarguide.roll.kernels_hproll`, for tests
and benchmarks: adaptive :func:`scipy.integrate.solve_ivp` (DOP853, tight tolerances) per case,
the driving series interpolated linearly in time with :func:`numpy.interp`, and the GZ table
interpolated by :func:`simplex_gz`, a numpy version of the kernel's interpolation written from
its definition (barycentric weights of the simplex ``x_(1) >= ... >= x_(N)`` of the unit cell,
minus the simplex's error on the cell's quadratic, with the second differences taken here from
the node values); it shares no code with the kernel. The right-hand side is piecewise smooth (linear in time
between samples), so each case is integrated sample interval by sample interval.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from polarguide.constants import G

RTOL = 1e-10
ATOL = 1e-12


def simplex_gz(table: np.ndarray, first, step, heel_step: float, c, phi,
               second_order: bool = True) -> np.ndarray:
    """GZ [m] at points ``c`` (n, N) and heels ``phi`` (n,) of one table (n_0..n_N-1, n_heel).

    Coefficients outside the axes are clipped to their ends; heel is linear and odd. With
    ``second_order`` (the model's interpolation) the simplex interpolant's error on the cell's
    quadratic is removed: ``u_d (1 - u_d) / 2`` times the centred second difference along d at
    the cell's base node (at the axis's second node where the base is its first) and
    ``min(u_d, u_e) (1 - max(u_d, u_e))`` times the cell's mixed difference of (d, e).
    Without it, plain Kuhn-simplex interpolation.
    """
    tab = table if isinstance(table, np.ndarray) else np.asarray(table)
    c = np.atleast_2d(np.asarray(c, float))
    phi = np.atleast_1d(np.asarray(phi, float))
    n_dim = c.shape[1]
    dims = np.array(tab.shape[:n_dim])
    x = np.clip((c - np.asarray(first)) / np.asarray(step), 0.0, dims - 1.0)
    low = np.minimum(np.floor(x).astype(int), dims - 2)
    frac = x - low
    order = np.argsort(-frac, axis=1, kind="stable")
    h = np.abs(phi) / heel_step
    i = np.minimum(np.floor(h).astype(int), tab.shape[-1] - 2)
    v = np.minimum(h - i, 1.0)
    rows = np.arange(c.shape[0])

    def node(vertex, heel):
        return tab[tuple(vertex[:, d] for d in range(n_dim)) + (heel,)].astype(float)

    def at_heel(vertex):
        """The node values at ``vertex`` (n, N), linear in heel."""
        g0 = node(vertex, i)
        return g0 + v * (node(vertex, i + 1) - g0)

    vertex = low.copy()
    sorted_frac = frac[rows[:, None], order]
    weights = np.concatenate([1.0 - sorted_frac[:, :1],
                              sorted_frac[:, :-1] - sorted_frac[:, 1:],
                              sorted_frac[:, -1:]], axis=1)
    out = weights[:, 0] * at_heel(vertex)
    for k in range(n_dim):
        vertex[rows, order[:, k]] += 1
        out += weights[:, k + 1] * at_heel(vertex)
    if second_order:
        unit = np.eye(n_dim, dtype=int)
        for d in range(n_dim):
            centre = low.copy()
            centre[:, d] = np.maximum(centre[:, d], 1)  # low <= dims - 2 already
            second = (at_heel(centre - unit[d]) - 2.0 * at_heel(centre)
                      + at_heel(centre + unit[d]))
            out -= 0.5 * frac[:, d] * (1.0 - frac[:, d]) * second
        for d in range(n_dim):
            for e in range(d + 1, n_dim):
                mixed = (at_heel(low + unit[d] + unit[e]) - at_heel(low + unit[d])
                         - at_heel(low + unit[e]) + at_heel(low))
                lo_f = np.minimum(frac[:, d], frac[:, e])
                hi_f = np.maximum(frac[:, d], frac[:, e])
                out -= lo_f * (1.0 - hi_f) * mixed
    return np.where(phi < 0, -out, out)


def reference_hproll(table, first, step, heel_step, *, inertia, mass, b1, b2, b3, phi_0,
                     phi_dot_0, dt, duration, rel, moment=None, capsize_angle=math.pi / 2,
                     fsc=0.0):
    """One case: max |roll| [rad], capsized flag and the roll at t = k dt [rad].

    Parameters as :func:`polarguide.roll.hproll.simulate_hproll` for a single case: ``table``
    (n_0, .., n_heel) GZ [m] at the nodes (``GzTables.values``); ``rel`` (n_t, N) at ``dt``;
    ``moment`` (n_t,) [N m] or None. With a column more than ``table`` has coefficient axes,
    the last is the transverse slope s: the arm is then ``sqrt(1 + s^2) (T(phi - atan s) +
    T(phi + atan s)) / 2 - fsc sin(phi)``, T the table (which must then exclude the
    free-surface correction ``fsc`` [m]), sin linear between the heel nodes as the table is.
    """
    rel = np.asarray(rel, float)
    n_steps = int(round(duration / dt))
    t_nodes = dt * np.arange(rel.shape[0])
    mom = np.zeros(rel.shape[0]) if moment is None else np.asarray(moment, float)
    n_dim = np.ndim(table) - 1
    sloped = rel.shape[1] > n_dim

    def sin_linear(phi):
        h = abs(phi) / heel_step
        i = min(int(h), np.shape(table)[-1] - 2)
        lo, hi = math.sin(i * heel_step), math.sin((i + 1) * heel_step)
        return math.copysign(lo + min(h - i, 1.0) * (hi - lo), phi)

    def arm(c, phi):
        if not sloped:
            return simplex_gz(table, first, step, heel_step, c[None, :], np.array([phi]))[0]
        a = math.atan(c[n_dim])
        two = simplex_gz(table, first, step, heel_step, np.stack([c[:n_dim]] * 2),
                         np.array([phi - a, phi + a]))
        return math.sqrt(1.0 + c[n_dim] ** 2) * 0.5 * two.sum() - fsc * sin_linear(phi)

    def rhs(t, y):
        c = np.array([np.interp(t, t_nodes, rel[:, d]) for d in range(rel.shape[1])])
        gz = arm(c, y[0])
        p = y[1]
        damping = (b1 + b2 * abs(p) + b3 * p * p) * p
        return [p, (np.interp(t, t_nodes, mom) - damping - mass * G * gz) / inertia]

    def capsize(t, y):
        return abs(y[0]) - capsize_angle
    capsize.terminal = True

    y = np.array([phi_0, phi_dot_0], float)
    out = [y[0]]
    peak = abs(y[0])
    for n in range(n_steps):
        sol = solve_ivp(rhs, (n * dt, (n + 1) * dt), y, method="DOP853", rtol=RTOL, atol=ATOL,
                        events=capsize)
        if sol.status == 1:
            return max(peak, capsize_angle), True, np.array(out)
        y = sol.y[:, -1]
        out.append(y[0])
        peak = max(peak, abs(y[0]))
    return peak, False, np.array(out)
