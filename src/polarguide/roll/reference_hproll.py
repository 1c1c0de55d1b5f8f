"""Reference solution of the heave-pitch-driven roll equation with scipy, case by case.

An independent implementation of the equation of :mod:`polarguide.roll.kernels_hproll`, for tests
and benchmarks: adaptive :func:`scipy.integrate.solve_ivp` (DOP853, tight tolerances) per case,
the driving series interpolated linearly in time with :func:`numpy.interp`, and the GZ table
interpolated by :func:`simplex_gz`, a numpy version of the Kuhn-simplex interpolation written
from its definition (barycentric weights of the simplex ``x_(1) >= ... >= x_(N)`` of the unit
cell); it shares no code with the kernel. The right-hand side is piecewise smooth (linear in time
between samples), so each case is integrated sample interval by sample interval.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from ..constants import G

RTOL = 1e-10
ATOL = 1e-12


def simplex_gz(table: np.ndarray, first, step, heel_step: float, c, phi) -> np.ndarray:
    """GZ [m] at points ``c`` (n, N) and heels ``phi`` (n,) of one table (n_0..n_N-1, n_heel).

    Coefficients outside the axes are clipped to their ends; heel is linear and odd.
    """
    tab = np.asarray(table)  # indexed in place (a float64 copy of the table would dominate)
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

    def heel_value(vertex):
        idx = tuple(vertex[:, d] for d in range(n_dim))
        g0 = tab[idx + (i,)].astype(float)
        return g0 + v * (tab[idx + (i + 1,)] - g0)

    vertex = low.copy()
    sorted_frac = frac[rows[:, None], order]
    weights = np.concatenate([1.0 - sorted_frac[:, :1],
                              sorted_frac[:, :-1] - sorted_frac[:, 1:],
                              sorted_frac[:, -1:]], axis=1)
    out = weights[:, 0] * heel_value(vertex)
    for k in range(n_dim):
        vertex[rows, order[:, k]] += 1
        out += weights[:, k + 1] * heel_value(vertex)
    return np.where(phi < 0, -out, out)


def reference_hproll(table, first, step, heel_step, *, inertia, mass, b1, b2, b3, phi_0,
                     phi_dot_0, dt, duration, rel, moment=None, capsize_angle=math.pi / 2):
    """One case: max |roll| [rad], capsized flag and the roll at t = k dt [rad].

    Parameters as :func:`polarguide.roll.hproll.simulate_hproll` for a single case: ``table``
    (n_0, .., n_heel) GZ [m]; ``rel`` (n_t, N) at ``dt``; ``moment`` (n_t,) [N m] or None.
    """
    rel = np.asarray(rel, float)
    n_steps = int(round(duration / dt))
    t_nodes = dt * np.arange(rel.shape[0])
    mom = np.zeros(rel.shape[0]) if moment is None else np.asarray(moment, float)

    def rhs(t, y):
        c = np.array([np.interp(t, t_nodes, rel[:, d]) for d in range(rel.shape[1])])
        gz = simplex_gz(table, first, step, heel_step, c[None, :], np.array([y[0]]))[0]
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
